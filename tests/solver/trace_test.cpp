// The trace of a compression run: its rows, its columns, and a resumed run
// that writes the uninterrupted run's trace byte for byte.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../io/input_error_matchers.hpp"
#include "cellstress/io/csv.hpp"
#include "cellstress/solver/checkpoint.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/trace.hpp"

using namespace cellstress;
using namespace cellstress::solver;

namespace {

Params small_run(long max_steps) {
  Params p;
  p.n_discs = 80;
  p.seed = 5;
  p.mu = 0.5;
  p.max_steps = max_steps;
  return p;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Advances the run to `last_step` (or its stop), recording every step as
// compress does.
void run_traced(Compression& run, TraceFile& trace, long last_step) {
  trace.record(run);
  while (run.state().step < last_step && run.advance()) trace.record(run);
  trace.record(run);
}

}  // namespace

TEST(Trace, HasARowAtEveryIntervalAndAtTheStop) {
  const std::string path = "trace_rows.csv";
  Compression run(small_run(2500));
  TraceFile trace(path, 1000, 0);
  run_traced(run, trace, 2500);
  ASSERT_TRUE(run.done());

  const io::CsvTable table = io::CsvTable::read(path);
  EXPECT_EQ(table.columns(), trace_columns());
  EXPECT_EQ(table.integers("step"), (std::vector<std::int64_t>{0, 1000, 2000, 2500}));
  const std::vector<double> time = table.numbers("time"), phi = table.numbers("phi");
  EXPECT_EQ(time[2], 2000 * run.dt());
  EXPECT_EQ(phi.back(), run.phi());
  EXPECT_NE(phi.back(), phi.front());  // the servo moved the box
  EXPECT_EQ(table.numbers("z").back(), run.mean_contacts());
  EXPECT_EQ(table.numbers("driven_over_sigma_c").back(), run.driven_stress() / run.params().sigma_c());
  EXPECT_EQ(table.numbers("ek_per_disc_over_kn").back(), run.ek_per_disc() / run.params().kn);
  EXPECT_EQ(table.integers("contacts").back(), run.engine().totals().contacts);
  EXPECT_EQ(table.strings("phase").front(), "disperse");
  std::remove(path.c_str());
}

TEST(Trace, AResumedRunWritesTheTraceOfTheUninterruptedRun) {
  const std::string whole = "trace_whole.csv", resumed = "trace_resumed.csv", checkpoint = "trace_run.ckpt";
  {
    Compression run(small_run(3000));
    TraceFile trace(whole, 400, 0);
    run_traced(run, trace, 3000);
  }
  {
    // Checkpoint at step 1300; the run goes on to 2100 and is killed, in
    // the middle of writing a row.
    Compression run(small_run(3000));
    TraceFile trace(resumed, 400, 0);
    run_traced(run, trace, 1300);
    save_checkpoint(run, checkpoint);
    run_traced(run, trace, 2100);
  }
  std::ofstream(resumed, std::ios::binary | std::ios::app) << "2400,0.0";
  ASSERT_NE(read_text(resumed).find("\n2000,"), std::string::npos);

  Compression run = load_checkpoint(checkpoint);
  TraceFile trace(resumed, 400, run.state().step);
  EXPECT_EQ(read_text(resumed).find("\n1600,"), std::string::npos);  // rows after the checkpoint dropped
  run_traced(run, trace, 3000);
  EXPECT_EQ(read_text(resumed), read_text(whole));
  for (const std::string& path : {whole, resumed, checkpoint}) std::remove(path.c_str());
}

TEST(Trace, AFileToResumeThatIsNotATraceIsAnErrorNamingTheLine) {
  const std::string path = "trace_bad.csv";
  std::string header;
  for (const std::string& column : trace_columns()) header += (header.empty() ? "" : ",") + column;
  write_text(path, "step,phi\n0,0.7\n");
  expect_input_error([&] { TraceFile(path, 10, 5); }, path, 1, "not a compress trace");
  write_text(path, header + "\n0,0,disperse\nabc,1\n");
  expect_input_error([&] { TraceFile(path, 10, 5); }, path, 3, "without a step");
  // Nothing was overwritten.
  EXPECT_EQ(read_text(path), header + "\n0,0,disperse\nabc,1\n");
  std::remove(path.c_str());
}
