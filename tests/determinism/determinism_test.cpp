// Determinism pinned against history. Each test holds the hash (XXH3, 64
// bits) of what a program writes for a fixed input: the final state of short
// seeded compress runs (every disc and contact record of the packing; the
// meta lines are left out, since they record the run's wall time and may gain
// fields) and cellify's cells.csv for the N = 1,000 sample.
//
// A changed hash means changed results. That may be right (a fixed bug, a
// new default), but it must be deliberate: update the hash in the same commit
// and give the reason in its message.

#include <gtest/gtest.h>
#include <xxhash.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::string dir = ::testing::TempDir();

std::string test_name() { return ::testing::UnitTest::GetInstance()->current_test_info()->name(); }

void run(const std::string& program, const std::string& args) {
  const std::string log = dir + test_name() + ".log";
  const std::string command = program + " " + args + " >" + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command << " (log: " << log << ")";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex(std::uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string hash_of(const std::string& bytes) { return hex(XXH3_64bits(bytes.data(), bytes.size())); }

// Hash of a native packing's records other than meta lines.
std::string state_hash(const std::string& packing_path) {
  std::istringstream in(slurp(packing_path));
  std::string line, state;
  while (std::getline(in, line))
    if (line.rfind("meta ", 0) != 0) state += line + "\n";
  return hash_of(state);
}

std::string compress_state(const std::string& args) {
  const std::string out = dir + test_name() + ".packing";
  std::remove(out.c_str());
  run(COMPRESS_EXE, args + " -o " + out);
  return state_hash(out);
}

}  // namespace

// A fixed number of steps through the loading phase: the engine alone.
TEST(Determinism, ShortCompressionLoadingIsoMu05) {
  EXPECT_EQ(compress_state("--protocol iso --mu 0.5 -N 500 --seed 11 --max-steps 30000"), "8bf5bbbfa68c685e");
}

// The same run on two threads: the same bits.
TEST(Determinism, ShortCompressionLoadingIsoMu05TwoThreads) {
  EXPECT_EQ(compress_state("--protocol iso --mu 0.5 -N 500 --seed 11 --max-steps 30000 --threads 2"), "8bf5bbbfa68c685e");
}

// A whole run to the stop criteria: loading, hold, polish, rigidity.
TEST(Determinism, WholeCompressionAnisoMu01) {
  EXPECT_EQ(compress_state("--protocol aniso --mu 0.1 -N 200 --seed 3"), "509bc873d2601e72");
}

TEST(Determinism, CellsOfTheAnisoSample) {
  const std::string out = dir + "aniso_sample_cells";
  run(CELLIFY_EXE, std::string(SAMPLES_DIR) + "/aniso_mu0.5_N1000.packing -o " + out);
  EXPECT_EQ(hash_of(slurp(out + "/cells.csv")), "9a5c33b412b30f3d");
}
