// The cellify output folder is one unit (docs/cell-tables.md): a write that
// fails at each output file in turn, an SVG that cannot be written, and
// SIGKILL or SIGTERM at random points of a run leave the earlier output byte
// for byte, and no temporary file or folder beside it.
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

class CellifyOutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    parent_ = fs::temp_directory_path() / ("cellify_output_folder_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(parent_);
    fs::create_directories(parent_);
    out_ = parent_ / "out";
    errors_ = parent_.string() + ".err";
    ASSERT_EQ(run({CELLIFY_PROGRAM, std::string(CELLSTRESS_HANDMADE_DIR) + "/hexagonal.packing", "-o", out_.string(),
                   "--svg", (out_ / "picture.svg").string()},
                  {}, errors_),
              0)
        << read_text(errors_);
    std::ofstream(out_ / "notes.txt") << "the user's own file, kept across runs\n";
    earlier_ = read_tree(out_);
    // The new run: a larger packing into the same folder.
    new_run_ = {CELLIFY_PROGRAM, std::string(CELLSTRESS_SAMPLES_DIR) + "/aniso_mu0.5_N1000.packing", "-o",
                out_.string(), "--svg", (out_ / "picture.svg").string()};
    // Its complete output, made from a copy of the earlier folder.
    const fs::path reference = parent_.string() + "_reference";
    write_tree(reference / "out", earlier_);
    std::vector<std::string> reference_run = new_run_;
    reference_run[3] = (reference / "out").string();
    reference_run[5] = (reference / "out" / "picture.svg").string();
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

TEST_F(CellifyOutputFolder, AWriteThatFailsAtEachOutputFileInTurnLeavesTheEarlierOutput) {
  // Each of the files cellify writes (all but notes.txt) failed once.
  EXPECT_EQ(check_failing_writes(new_run_, out_, earlier_, WRITE_FAULT_LIBRARY, 20, errors_),
            static_cast<int>(regular_files(complete_)) - 1);
  EXPECT_EQ(read_tree(out_), complete_);
}

TEST_F(CellifyOutputFolder, AnSvgThatCannotBeWrittenLeavesTheEarlierTables) {
  std::vector<std::string> arguments = new_run_;
  arguments[5] = (parent_ / "no_such_folder" / "picture.svg").string();
  EXPECT_EQ(run(arguments, {}, errors_), 1);
  EXPECT_NE(read_text(errors_).find("no_such_folder/picture.svg"), std::string::npos) << read_text(errors_);
  EXPECT_EQ(read_tree(out_), earlier_);
  EXPECT_EQ(names_in(parent_), std::set<std::string>{"out"});
}

TEST_F(CellifyOutputFolder, SigkillAtRandomPointsLeavesTheEarlierOrTheNewOutputWhole) {
  const Outcomes outcomes = check_signals(new_run_, out_, earlier_, complete_, SIGKILL, run_time_,
                                          std::chrono::milliseconds(20), errors_);
  RecordProperty("earlier", outcomes.earlier);
  RecordProperty("complete", outcomes.complete);
  RecordProperty("staged_left", outcomes.staged_left);
}

TEST_F(CellifyOutputFolder, SigtermAtRandomPointsLeavesTheEarlierOrTheNewOutputWholeAndNoTemporary) {
  const Outcomes outcomes = check_signals(new_run_, out_, earlier_, complete_, SIGTERM, run_time_,
                                          std::chrono::milliseconds(20), errors_);
  RecordProperty("earlier", outcomes.earlier);
  RecordProperty("complete", outcomes.complete);
}

}  // namespace
