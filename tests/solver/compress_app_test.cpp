// The compress program: exit codes, untouched outputs on bad input, the
// written packing, and resume through the command line.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "cellstress/io/native_format.hpp"

namespace {

const std::string dir = ::testing::TempDir();

// Per-test log of the last compress run (tests may run in parallel).
std::string log_path() {
  return dir + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
}

// The exit code of compress with these arguments (-1 if it did not exit).
int compress(const std::string& args) {
  const std::string command = std::string(COMPRESS_EXE) + " " + args + " >" + log_path() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const std::string& path, const std::string& content) { std::ofstream(path) << content; }

// The packing without the records that differ between runs of the same physics.
std::string physics_only(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line, kept;
  while (std::getline(in, line)) {
    if (line.rfind("meta wall-seconds", 0) == 0 || line.rfind("meta start", 0) == 0) continue;
    kept += line + "\n";
  }
  return kept;
}

}  // namespace

TEST(CompressApp, ImpossibleParametersFailWithoutTouchingTheOutput) {
  const std::string out = dir + "kept.packing";
  for (const std::string bad : {"--kn -1", "--mu -0.5", "--phi0 1", "-N 0", "--dt-fraction 0.5",
                                "--protocol diagonal", "--restitution 0.1", "--polish maybe", "--rigidity 1",
                                "--polish-tolerance 0", "--confirm-crossings -1", "--polish-at-ek-over-kn 1e-20",
                                "--checkpoint-interval 5x", "--polish-max-iterations 0", "--trace-interval 0"}) {
    put(out, "previous content\n");
    EXPECT_EQ(compress(bad + " -o " + out), 2) << bad;  // bad usage
    EXPECT_EQ(slurp(out), "previous content\n") << bad;
  }
  EXPECT_NE(slurp(log_path()).find("trace-interval"), std::string::npos);
}

TEST(CompressApp, WritesAPackingThatSaysHowItWasMade) {
  const std::string out = dir + "small.packing";
  ASSERT_EQ(compress("--protocol aniso --mu 0.2 -N 40 --seed 9 --max-steps 2000 -o " + out), 0);
  std::ifstream in(out);
  const auto packing = cellstress::io::read_native_packing(in, out);
  EXPECT_EQ(packing.discs.size(), 40u);
  EXPECT_TRUE(packing.has_velocities);
  for (const char* key : {"protocol", "mu", "seed", "N", "program", "kn", "kt-over-kn", "restitution", "drag",
                          "density", "dt", "final-phi", "Sigma-xx", "Sigma-yy", "steps", "wall-seconds",
                          "stop-reason", "ek-over-elastic", "inertial-number-at-load-end",
                          "max-net-force-over-mean-contact-force"})
    EXPECT_NE(cellstress::io::find_metadata(packing, key), nullptr) << key;
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "protocol"), "aniso");
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "steps"), "2000");
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "stop-reason"), "max-steps");
  for (std::size_t k = 1; k < packing.discs.size(); ++k) EXPECT_LT(packing.discs[k - 1].id, packing.discs[k].id);
  EXPECT_EQ(cellstress::io::find_metadata(packing, "polish-attempts"), nullptr);  // stopped before any
}

TEST(CompressApp, StableRunRecordsThePolishAndTheRigidity) {
  const std::string out = dir + "polished.packing";
  // The drag of 0.01 leaves the polish work to do (compression_test.cpp, needs_polish).
  ASSERT_EQ(compress("--mu 0.5 -N 100 --seed 2 --drag 0.01 -o " + out), 0);
  std::ifstream in(out);
  const auto packing = cellstress::io::read_native_packing(in, out);
  auto meta = [&](const char* key) {
    const std::string* value = cellstress::io::find_metadata(packing, key);
    EXPECT_NE(value, nullptr) << key;
    return value ? *value : std::string();
  };
  auto number = [&](const char* key) { return std::stod(meta(key)); };
  EXPECT_EQ(meta("stop-reason"), "stable");
  EXPECT_EQ(meta("polish"), "on");
  EXPECT_EQ(meta("polish-converged"), "yes");
  EXPECT_LT(number("residual-force-after"), std::max(1e-9, number("residual-round-off-floor")));
  EXPECT_LT(number("residual-force-after"), number("residual-force-before"));
  EXPECT_GE(number("sliding-contacts"), 0);
  EXPECT_EQ(number("rigidity-dof"), 3 * number("rigidity-backbone-discs"));
  EXPECT_EQ(number("rigidity-rank"), number("rigidity-dof") - 2 - number("floppy-modes"));
  EXPECT_EQ(number("self-stress-states"), number("rigidity-constraints") - number("rigidity-rank"));
  EXPECT_GE(number("self-stress-states"), 1);  // the forces of the packing are one
  EXPECT_TRUE(meta("isostatic") == "yes" || meta("isostatic") == "no");
  const std::string log = slurp(log_path());
  EXPECT_NE(log.find("polish: converged"), std::string::npos) << log;
  EXPECT_NE(log.find("rigidity (frictional)"), std::string::npos) << log;

  ASSERT_EQ(compress("--mu 0.5 -N 100 --seed 2 --rigidity off -o " + out), 0);
  std::ifstream again(out);
  EXPECT_EQ(cellstress::io::find_metadata(cellstress::io::read_native_packing(again, out), "rigidity-rank"), nullptr);
}

TEST(CompressApp, ResumeEndsWithTheSamePackingAsAnUninterruptedRun) {
  const std::string whole = dir + "whole.packing", part = dir + "part.packing", resumed = dir + "resumed.packing";
  const std::string checkpoint = dir + "resume.ckpt";
  std::remove(checkpoint.c_str());
  const std::string run = "--protocol iso --mu 0.5 -N 60 --seed 4 ";
  const std::string whole_trace = dir + "whole.csv", resumed_trace = dir + "resumed.csv";
  ASSERT_EQ(compress(run + "--max-steps 6000 --trace " + whole_trace + " --trace-interval 1000 -o " + whole), 0);
  ASSERT_EQ(compress(run + "--max-steps 2500 --checkpoint " + checkpoint + " --checkpoint-interval 1000 --trace " +
                     resumed_trace + " --trace-interval 1000 -o " + part),
            0);
  ASSERT_EQ(compress("--resume --checkpoint " + checkpoint + " --max-steps 6000 --trace " + resumed_trace +
                     " --trace-interval 1000 -o " + resumed),
            0);
  EXPECT_EQ(physics_only(resumed), physics_only(whole));
  // The trace too, though the first run wrote a stop row at step 2500.
  EXPECT_NE(slurp(whole_trace).find("\n6000,"), std::string::npos);
  EXPECT_EQ(slurp(resumed_trace), slurp(whole_trace));
  // A resumed run must not silently change the physics.
  put(resumed, "previous content\n");
  EXPECT_NE(compress("--resume --checkpoint " + checkpoint + " --mu 0.2 -o " + resumed), 0);
  EXPECT_NE(slurp(log_path()).find("--mu"), std::string::npos);
  EXPECT_EQ(slurp(resumed), "previous content\n");
  // Nor read a damaged checkpoint.
  std::string bytes = slurp(checkpoint);
  bytes[bytes.size() / 3] ^= 0x55;
  put(checkpoint, bytes);
  EXPECT_NE(compress("--resume --checkpoint " + checkpoint + " -o " + resumed), 0);
  EXPECT_NE(slurp(log_path()).find("checksum"), std::string::npos);
  EXPECT_EQ(slurp(resumed), "previous content\n");
}

TEST(CompressApp, StartsFromAPackingFile) {
  const std::string start = dir + "start.packing", out = dir + "continued.packing";
  ASSERT_EQ(compress("--protocol iso --mu 0.5 -N 50 --seed 2 --max-steps 500 -o " + start), 0);
  ASSERT_EQ(compress("--from " + start + " --max-steps 500 -o " + out), 0);
  std::ifstream in(out);
  const auto packing = cellstress::io::read_native_packing(in, out);
  EXPECT_EQ(packing.discs.size(), 50u);
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "start"), start);
  EXPECT_NE(compress("--from " + dir + "missing.packing -o " + out), 0);
}

TEST(CompressApp, WritesTheStartStateAsALammpsDataFileAndStops) {
  const std::string start = dir + "data-start.packing", data = dir + "start.data";
  ASSERT_EQ(compress("--protocol iso --mu 0.5 -N 30 --seed 4 --max-steps 300 -o " + start), 0);
  ASSERT_EQ(compress("--from " + start + " --write-lammps-data " + data), 0);
  std::ifstream in(start);
  const auto packing = cellstress::io::read_native_packing(in, start);
  // Every disc of the packing, its radius, position and velocity to the last bit.
  std::istringstream lines(slurp(data));
  std::string line;
  while (std::getline(lines, line) && line != "Atoms # sphere") {
  }
  std::getline(lines, line);
  for (const auto& d : packing.discs) {
    long id = 0, type = 0;
    double diameter = 0, density = 0, x = 0, y = 0, z = 1;
    ASSERT_TRUE(lines >> id >> type >> diameter >> density >> x >> y >> z);
    EXPECT_EQ(id, d.id);
    EXPECT_EQ(diameter, 2 * d.r);
    EXPECT_DOUBLE_EQ(density * 4.0 / 3 * M_PI * d.r * d.r * d.r, M_PI * d.r * d.r);  // the disc's mass
    EXPECT_EQ(x, d.x);
    EXPECT_EQ(y, d.y);
    EXPECT_EQ(z, 0);
  }
  while (std::getline(lines, line) && line != "Velocities") {
  }
  std::getline(lines, line);
  for (const auto& d : packing.discs) {
    long id = 0;
    double vx = 0, vy = 0, vz = 1, wx = 1, wy = 1, wz = 0;
    ASSERT_TRUE(lines >> id >> vx >> vy >> vz >> wx >> wy >> wz);
    EXPECT_EQ(id, d.id);
    EXPECT_EQ(vx, d.vx);
    EXPECT_EQ(vy, d.vy);
    EXPECT_EQ(wz, d.omega);
  }
  const std::string random = dir + "random.data";
  ASSERT_EQ(compress("-N 20 --seed 1 --write-lammps-data " + random), 0);
  EXPECT_NE(slurp(random).find("20 atoms"), std::string::npos);
  EXPECT_EQ(compress("-N 20 --write-lammps-data " + random + " -o " + start), 2);  // no run: no -o
}

TEST(CompressApp, PolishOnlyGivesTheStaticEquilibriumWithoutDynamics) {
  const std::string rest = dir + "unpolished.packing", out = dir + "polish-only.packing";
  // At rest above Sigma_c, unpolished: what a LAMMPS run leaves.
  ASSERT_EQ(compress("--mu 0.5 -N 100 --seed 2 --drag 0.01 --polish off -o " + rest), 0);
  ASSERT_EQ(compress("--mu 0.5 --from " + rest + " --polish-only -o " + out), 0);
  std::ifstream in(out);
  const auto packing = cellstress::io::read_native_packing(in, out);
  auto meta = [&](const char* key) {
    const std::string* value = cellstress::io::find_metadata(packing, key);
    EXPECT_NE(value, nullptr) << key;
    return value ? *value : std::string();
  };
  EXPECT_EQ(meta("steps"), "0");
  EXPECT_EQ(meta("stop-reason"), "stable");
  EXPECT_EQ(meta("polish-converged"), "yes");
  EXPECT_LT(std::stod(meta("residual-force-after")), std::max(1e-9, std::stod(meta("residual-round-off-floor"))));
  EXPECT_GT(std::stod(meta("residual-force-before")), 1e-6);  // there was something to polish
  EXPECT_EQ(compress("--mu 0.5 --polish-only -o " + out), 2);  // nothing to polish
  EXPECT_EQ(compress("--mu 0.5 --from " + rest + " --polish-only --polish off -o " + out), 2);
}

TEST(CompressApp, ReadsParametersFromAFileAndNamesItOnError) {
  const std::string params = dir + "soft.params", out = dir + "params.packing";
  put(params, "# softer tangential springs\nkt-over-kn = 0.5\nrestitution = 0.3\n");
  ASSERT_EQ(compress("-N 30 --max-steps 10 --params " + params + " -o " + out), 0);
  std::ifstream in(out);
  const auto packing = cellstress::io::read_native_packing(in, out);
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "kt-over-kn"), "0.5");
  EXPECT_EQ(*cellstress::io::find_metadata(packing, "kt"), "5000000");
  // The command line wins over the file.
  ASSERT_EQ(compress("-N 30 --max-steps 10 --params " + params + " --kt-over-kn 0.25 -o " + out), 0);
  std::ifstream again(out);
  EXPECT_EQ(*cellstress::io::find_metadata(cellstress::io::read_native_packing(again, out), "kt-over-kn"), "0.25");
  put(params, "kt-over-kn = 0.5\nstiffness = 3\n");
  EXPECT_NE(compress("-N 30 --max-steps 10 --params " + params + " -o " + out), 0);
  EXPECT_NE(slurp(log_path()).find(params), std::string::npos) << slurp(log_path());
}

TEST(CompressApp, DiscCountsBeyondTheEngineOrTheMemoryAreRefusedBeforeTheRun) {
  const std::string out = dir + "too_many.packing";
  put(out, "previous content\n");
  EXPECT_EQ(compress("-N 100000000000 -o " + out), 2);  // beyond 32-bit disc indices
  EXPECT_NE(slurp(log_path()).find("N = 100000000000: must be in [1, 2147483647]"), std::string::npos)
      << slurp(log_path());
  EXPECT_EQ(compress("-N 2000000000 -o " + out), 2);  // 1.56 TB at 780 bytes a disc
  EXPECT_NE(slurp(log_path()).find("-N: 2000000000 discs need at least 1.56e+03 GB of memory"), std::string::npos)
      << slurp(log_path());
  EXPECT_EQ(slurp(out), "previous content\n");
}

TEST(CompressApp, StartingFromADiscLargerThanTheBoxNamesTheFileAndLine) {
  const std::string start = dir + "huge_disc.packing", out = dir + "huge_disc_out.packing";
  put(start, "cellstress-packing 1\nbox 1 1\ndiscs 2 id x y r\n1 0.2 0.2 0.3\n2 0.7 0.7 3000\nend\n");
  EXPECT_EQ(compress("--from " + start + " -o " + out), 2);
  EXPECT_NE(slurp(log_path()).find(start + ":5: disc 2 has radius 3000, not smaller than the box (1 x 1)"),
            std::string::npos)
      << slurp(log_path());
  EXPECT_FALSE(std::ifstream(out).good());
}

// -o and --checkpoint are written at the end (and at intervals): a path
// that cannot be written is refused before the first step, naming it.
TEST(CompressApp, OutputPathsAreCheckedBeforeTheRunStarts) {
  const std::string missing = dir + "no_such_folder/";
  for (const auto& [args, path] :
       {std::pair<std::string, std::string>{"-o " + missing + "a.packing", missing + "a.packing"},
        {"-o " + dir + "ok.packing --checkpoint " + missing + "a.ckpt", missing + "a.ckpt"},
        {"-o " + dir, dir}}) {
    EXPECT_EQ(compress("-N 30 --max-steps 10 " + args), 1) << args;
    const std::string log = slurp(log_path());
    EXPECT_NE(log.find("compress: error: " + path + ": "), std::string::npos) << log;
    EXPECT_EQ(log.find("dt "), std::string::npos) << log;  // the run's first line: it never started
  }
}

// Velocities of 1e200 give an infinite kinetic energy at the first step:
// the run stops there, naming the step and the cause, and writes nothing.
TEST(CompressApp, StopsAtTheFirstNonFiniteState) {
  const std::string start = dir + "fast.packing", out = dir + "fast_out.packing", checkpoint = dir + "fast.ckpt";
  put(start, "cellstress-packing 1\nbox 10 10\ndiscs 3 id x y r vx vy omega\n1 2 2 1 1e200 0 0\n2 5 5 1 0 0 0\n"
             "3 7 2 1 0 0 0\nend\n");
  std::remove(checkpoint.c_str());
  EXPECT_EQ(compress("--from " + start + " --checkpoint " + checkpoint + " --checkpoint-interval 1 -o " + out), 1);
  const std::string log = slurp(log_path());
  EXPECT_NE(log.find("compress: error: step 1: the state is not finite: the kinetic energy is inf; no checkpoint was "
                     "written (" + checkpoint + " is untouched); " + out + " was not written"),
            std::string::npos)
      << log;
  EXPECT_FALSE(std::ifstream(out).good());
  EXPECT_FALSE(std::ifstream(checkpoint).good());
}
