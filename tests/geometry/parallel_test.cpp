// The geometry layer runs its loops on OpenMP threads: its results must not
// depend on how many there are.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/geometry/write_cell_tables.hpp"
#include "cellstress/io/input_error.hpp"
#include "lattices.hpp"

namespace fs = std::filesystem;
using namespace cellstress;
using namespace cellstress::geometry;

namespace {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs work on `threads` OpenMP threads, then restores the default.
template <typename Work>
auto on_threads(int threads, const Work& work) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{before};
  return work();
}

std::string planarity_error(const io::Packing& p) {
  try {
    analyse_packing(p, Options{});
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Parallel, TablesAreByteIdenticalOnOneAndTwoThreads) {
  // About 6,000 discs: every parallel loop (cells, discs, table blocks) runs
  // on both threads.
  const io::Packing p = cellstress::testing::jittered_packing(80, 76, 0.06, 0.47, 0.57, 3);
  const fs::path dir = fs::temp_directory_path() / "cellstress_parallel_tables";
  fs::remove_all(dir);
  for (int threads : {1, 2})
    on_threads(threads, [&] {
      const CellDecomposition d = analyse_packing(p, Options{});
      EXPECT_GT(d.measures.cells.size(), 4096u);
      write_cell_tables(p, d, (dir / std::to_string(threads)).string());
      return 0;
    });
  for (const char* table : {"cells.csv", "discs.csv", "cell_neighbours.csv", "summary.json"}) {
    SCOPED_TRACE(table);
    const std::string one = slurp(dir / "1" / table), two = slurp(dir / "2" / table);
    EXPECT_GT(one.size(), 1000u);
    EXPECT_TRUE(one == two);
  }
  fs::remove_all(dir);
}

TEST(Parallel, TheFirstCrossingIsReportedWhateverTheThreads) {
  // A triangular lattice of 4,800 discs; two pairs of discs two rows apart
  // get radii large enough to touch, and each such contact crosses the
  // contact between the two discs of the row in between. One pair comes
  // early in disc order, one late: each thread meets one of them.
  const int nx = 80, ny = 60;
  io::Packing p = cellstress::testing::hexagonal_lattice(nx, ny, 1.0, 0.55);
  p.source = "two_crossings.packing";
  for (int index : {5 * nx + 10, 7 * nx + 10, 50 * nx + 40, 52 * nx + 40}) p.discs[index].r = 0.9;
  const std::string one = on_threads(1, [&] { return planarity_error(p); });
  const std::string two = on_threads(2, [&] { return planarity_error(p); });
  EXPECT_NE(one.find("two_crossings.packing: the contact network is not planar"), std::string::npos) << one;
  EXPECT_NE(one.find("410-570"), std::string::npos) << one;  // the early pair
  EXPECT_EQ(one, two);
}
