#include "cellstress/solver/trace.hpp"

#include <charconv>
#include <sstream>
#include <stdexcept>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/number_text.hpp"

namespace cellstress::solver {
namespace {

std::string header_line() {
  std::string line;
  for (const std::string& column : trace_columns()) line += (line.empty() ? "" : ",") + column;
  return line;
}

// The rows of an existing trace up to from_step, header included; the step
// of the last one kept (-1: none). A row at from_step off the interval is
// the stop row of a run stopped there (--max-steps): the resumed run writes
// its own. A last line without its newline was torn by a kill and is
// dropped.
std::string rows_up_to(const std::string& path, long interval, long from_step, long& last_step) {
  std::ifstream in(path, std::ios::binary);
  last_step = -1;
  if (!in) return header_line() + "\n";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::string kept;
  long line_number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (line_number == 1) {
      if (line != header_line())
        throw io::InputError(path, 1, "not a compress trace of format version 1 (another header)");
      kept += line + "\n";
      continue;
    }
    long step = -1;
    const auto parsed = std::from_chars(line.data(), line.data() + line.size(), step);
    if (parsed.ec != std::errc() || parsed.ptr == line.data() + line.size() || *parsed.ptr != ',' || step < 0)
      throw io::InputError(path, line_number, "trace row without a step");
    if (step > from_step || (step == from_step && step % interval != 0)) break;
    kept += line + "\n";
    last_step = step;
  }
  if (kept.empty()) kept = header_line() + "\n";
  return kept;
}

}  // namespace

std::vector<std::string> trace_columns() {
  return {"step",   "time",  "phase", "phi",   "lx",  "ly", "sxx", "syy", "sxy", "driven_over_sigma_c",
          "ek_per_disc_over_kn", "ek_over_elastic", "strain_rate", "inertial_number", "contacts", "z"};
}

TraceFile::TraceFile(std::string path, long interval, long from_step) : path_(std::move(path)), interval_(interval) {
  if (interval_ < 1) throw std::invalid_argument("trace interval must be >= 1 step");
  const std::string kept = from_step > 0 ? rows_up_to(path_, interval_, from_step, last_step_) : header_line() + "\n";
  io::write_file_atomically(path_, [&](std::ostream& out) { out << kept; });
  out_.open(path_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error(path_ + ": cannot open the trace for writing");
}

void TraceFile::record(const Compression& run) {
  const long step = run.state().step;
  if (step <= last_step_ || (step % interval_ != 0 && !run.done())) return;
  const Engine& engine = run.engine();
  const Params& params = run.params();
  char buffer[io::number_text_room];
  std::string row;
  auto add = [&](double value) {
    row += ',';
    row.append(buffer, io::write_shortest(buffer, value));
  };
  row.append(buffer, io::write_integer(buffer, step));
  add(static_cast<double>(step) * run.dt());
  row += "," + to_string(run.state().phase);
  add(run.phi());
  add(engine.lx());
  add(engine.ly());
  add(engine.totals().sxx);
  add(engine.totals().syy);
  add(engine.totals().sxy);
  add(run.driven_stress() / params.sigma_c());
  add(run.ek_per_disc() / params.kn);
  add(run.ek_to_elastic());
  add(run.state().strain_rate);
  add(run.inertial_number());
  row += ',';
  row.append(buffer, io::write_integer(buffer, engine.totals().contacts));
  add(run.mean_contacts());
  row += '\n';
  out_ << row;
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": writing the trace failed");
  last_step_ = step;
}

}  // namespace cellstress::solver
