#include "cellstress/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using cellstress::io::write_file_atomically;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("cellstress_io_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(AtomicFile, WritesTheWholeContent) {
  auto dir = fresh_dir("writes");
  write_file_atomically((dir / "a.txt").string(), [](std::ostream& out) { out << "hello\n"; });
  EXPECT_EQ(slurp(dir / "a.txt"), "hello\n");
}

TEST(AtomicFile, FailureInsideFillKeepsTheOldFileAndLeavesNoTemporary) {
  auto dir = fresh_dir("keeps");
  const auto path = (dir / "a.txt").string();
  write_file_atomically(path, [](std::ostream& out) { out << "old\n"; });
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "partial";
                                       throw std::runtime_error("interrupted");
                                     }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "old\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UnwritableDirectoryIsAnErrorNamingThePath) {
  try {
    write_file_atomically("/nonexistent_dir_cellstress/x.txt", [](std::ostream& out) { out << "x"; });
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_cellstress/x.txt"), std::string::npos);
  }
}

TEST(AtomicFile, ClassWritesInPiecesAndAppearsOnlyOnCommit) {
  auto dir = fresh_dir("class");
  const fs::path path = dir / "b.txt";
  cellstress::io::AtomicFile file(path.string());
  file.write("one,");
  file.write("two\n");
  EXPECT_FALSE(fs::exists(path));
  file.commit();
  EXPECT_EQ(slurp(path), "one,two\n");
  EXPECT_THROW(file.write("more"), std::logic_error);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, ClassWithoutCommitKeepsTheOldFileAndLeavesNoTemporary) {
  auto dir = fresh_dir("class_abandoned");
  const auto path = (dir / "c.txt").string();
  write_file_atomically(path, [](std::ostream& out) { out << "old\n"; });
  {
    cellstress::io::AtomicFile file(path);
    file.write("new, unfinished");
  }
  EXPECT_EQ(slurp(path), "old\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, LargeContentThroughTheStreamArrivesWhole) {
  auto dir = fresh_dir("large");
  const auto path = (dir / "d.txt").string();
  std::string expected;
  for (int k = 0; k < 100000; ++k) expected += std::to_string(k) + (k % 7 ? "," : "\n");
  expected += std::string(200000, 'x');  // one piece larger than the stream's block
  write_file_atomically(path, [&](std::ostream& out) {
    out << expected.substr(0, 1000);
    out.write(expected.data() + 1000, static_cast<std::streamsize>(expected.size() - 1000));
  });
  EXPECT_EQ(slurp(path), expected);
}

TEST(AtomicFile, TemporariesOfEndedProcessesForThePathAreRemoved) {
  auto dir = fresh_dir("stale");
  const pid_t ended = ::fork();
  if (ended == 0) ::_exit(0);
  ::waitpid(ended, nullptr, 0);
  const std::string stale = "e.txt.tmp." + std::to_string(ended);
  const std::string live = "e.txt.tmp." + std::to_string(::getppid());
  const std::string other_path = "f.txt.tmp." + std::to_string(ended);
  for (const auto& name : {stale, live, other_path}) std::ofstream(dir / name) << "torn";
  write_file_atomically((dir / "e.txt").string(), [](std::ostream& out) { out << "whole\n"; });
  EXPECT_EQ(slurp(dir / "e.txt"), "whole\n");
  EXPECT_FALSE(fs::exists(dir / stale));
  EXPECT_TRUE(fs::exists(dir / live));
  EXPECT_TRUE(fs::exists(dir / other_path));
}
