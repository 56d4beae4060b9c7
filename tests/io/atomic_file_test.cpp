#include "cellstress/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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
  fs::path dir = fs::temp_directory_path() / ("cellstress_io_" + name);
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
