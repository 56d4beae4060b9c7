// The stresscorr output folder is one unit (docs/stresscorr.md): a write that
// fails at each output file in turn (fits.json, the tables, every file under
// figures/) and SIGKILL at random points of a run leave the earlier output
// byte for byte, and no temporary file or folder beside it.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../io/output_faults.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cellstress::output_faults;
using Clock = std::chrono::steady_clock;

class StresscorrOutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    parent_ = fs::temp_directory_path() / ("stresscorr_output_folder_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(parent_);
    fs::create_directories(parent_);
    out_ = parent_ / "out";
    errors_ = parent_.string() + ".err";
    const std::string data = CELLSTRESS_STATS_DATA;
    // Without gnuplot, so that no drawing process outlives a killed run.
    ASSERT_EQ(run({STRESSCORR_EXE, data + "/tiny_iso", "--min-cells", "5", "--gnuplot", "/nonexistent", "-o",
                   out_.string()},
                  {}, errors_),
              0)
        << read_text(errors_);
    std::ofstream(out_ / "job.log") << "the log of a study that runs stresscorr here\n";
    earlier_ = read_tree(out_);
    new_run_ = {STRESSCORR_EXE, data + "/tiny_iso", data + "/tiny_iso_seed2", "--min-cells", "5",
                "--gnuplot", "/nonexistent", "-o", out_.string()};
    const fs::path reference = parent_.string() + "_reference";
    write_tree(reference / "out", earlier_);
    std::vector<std::string> reference_run = new_run_;
    reference_run.back() = (reference / "out").string();
    const auto start = Clock::now();
    ASSERT_EQ(run(reference_run, {}, errors_), 0) << read_text(errors_);
    run_time_ = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start);
    complete_ = read_tree(reference / "out");
    fs::remove_all(reference);
    ASSERT_NE(complete_, earlier_);
  }
  void TearDown() override {
    fs::remove_all(parent_);
    fs::remove(errors_);
  }

  fs::path parent_, out_, errors_;
  Tree earlier_, complete_;
  std::vector<std::string> new_run_;
  std::chrono::microseconds run_time_{};
};

TEST_F(StresscorrOutputFolder, AWriteThatFailsAtEachOutputFileInTurnLeavesTheEarlierOutput) {
  // Each of the files stresscorr writes (all but job.log) failed once.
  EXPECT_EQ(check_failing_writes(new_run_, out_, earlier_, WRITE_FAULT_LIBRARY, 100, errors_),
            static_cast<int>(regular_files(complete_)) - 1);
  EXPECT_EQ(read_tree(out_), complete_);
}

TEST_F(StresscorrOutputFolder, SigkillAtRandomPointsLeavesTheEarlierOrTheNewOutputWhole) {
  const Outcomes outcomes = check_signals(new_run_, out_, earlier_, complete_, SIGKILL, run_time_,
                                          std::chrono::milliseconds(100), errors_);
  RecordProperty("earlier", outcomes.earlier);
  RecordProperty("complete", outcomes.complete);
  RecordProperty("staged_left", outcomes.staged_left);
}

}  // namespace
