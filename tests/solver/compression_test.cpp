// The compression protocol: reproducibility, resume, parameter checks and
// the physics of the jammed packings it makes.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "cellstress/io/input_error.hpp"
#include "cellstress/solver/checkpoint.hpp"
#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/equilibrium.hpp"

using namespace cellstress::solver;

namespace {

Params small(Protocol protocol, double mu, long n, std::uint64_t seed) {
  Params p;
  p.protocol = protocol;
  p.mu = mu;
  p.n_discs = n;
  p.seed = seed;
  return p;
}

// A run whose state at the stop criteria is a polish's work: with the
// drag of 0.01 (ten times the default) the packing reaches Ek < 1e-17 kn
// with a static residual of 1e-5-1e-4 of the mean contact force, where the
// default drag's dynamics come down to about 1e-9 by themselves (iso mu
// 0.5, N = 160, seed 1: 7e-10, no Newton step needed).
Params needs_polish(Protocol protocol, double mu, long n, std::uint64_t seed) {
  Params p = small(protocol, mu, n, seed);
  p.drag = 0.01;
  return p;
}

void expect_same_state(const Engine& a, const Engine& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.pair_count(), b.pair_count());
  EXPECT_EQ(a.lx(), b.lx());
  EXPECT_EQ(a.ly(), b.ly());
  EXPECT_EQ(a.id(), b.id());
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.vx(), b.vx());
  EXPECT_EQ(a.vy(), b.vy());
  EXPECT_EQ(a.omega(), b.omega());
  const std::vector<PairView> pa = a.pairs(), pb = b.pairs();
  for (std::size_t p = 0; p < a.pair_count(); ++p) {
    EXPECT_EQ(pa[p].j, pb[p].j);
    EXPECT_EQ(pa[p].spring, pb[p].spring);
    EXPECT_EQ(pa[p].fn, pb[p].fn);
    EXPECT_EQ(pa[p].force.fx, pb[p].force.fx);
    EXPECT_EQ(pa[p].force.ti, pb[p].force.ti);
  }
}

// Mean contact number of the backbone: repeatedly drop discs with fewer
// than two contacts (a self-contact counts two), then keep the largest
// connected component.
double backbone_z(const Engine& e) {
  const std::size_t n = e.size();
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (const PairView& pair : e.pairs())
    if (pair.contact()) edges.emplace_back(pair.i, pair.j);
  std::vector<bool> alive(n, true);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> z(n, 0);
    for (auto [i, j] : edges)
      if (alive[i] && alive[j]) ++z[i], ++z[j];
    for (std::size_t i = 0; i < n; ++i)
      if (alive[i] && z[i] < 2) alive[i] = false, changed = true;
  }
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (auto [i, j] : edges)
    if (alive[i] && alive[j]) parent[root(i)] = root(j);
  std::map<std::size_t, long> size;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) ++size[root(i)];
  if (size.empty()) return 0;
  const std::size_t big = std::max_element(size.begin(), size.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                          })->first;
  long contacts = 0;
  for (auto [i, j] : edges)
    if (alive[i] && alive[j] && root(i) == big) contacts += 2;
  return static_cast<double>(contacts) / static_cast<double>(size[big]);
}

std::string read_bytes(const std::string& path) {
  std::string bytes;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, f)) > 0;) bytes.append(buffer, got);
  std::fclose(f);
  return bytes;
}

void write_bytes(const std::string& path, const std::string& content) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(content.data(), 1, content.size(), f);
  std::fclose(f);
}

Compression run_to_end(const Params& p) {
  Compression run(p);
  while (run.advance()) {
  }
  return run;
}

}  // namespace

TEST(Params, ImpossibleValuesAreRejectedWithTheirName) {
  auto rejects = [](auto change, const std::string& name) {
    Params p;
    change(p);
    try {
      validate(p);
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  };
  rejects([](Params& p) { p.kn = -1; }, "kn");
  rejects([](Params& p) { p.kn = 0; }, "kn");
  rejects([](Params& p) { p.mu = -0.1; }, "mu");
  rejects([](Params& p) { p.phi0 = 1.0; }, "phi0");
  rejects([](Params& p) { p.n_discs = 0; }, "N");
  rejects([](Params& p) { p.n_discs = max_discs + 1; }, "N");
  rejects([](Params& p) { p.dt_fraction = 0.3; }, "dt fraction");
  rejects([](Params& p) { p.restitution = 0; }, "restitution");
  rejects([](Params& p) { p.r_max = 0.5; }, "r_max");
  rejects([](Params& p) { p.polish_tolerance = 0; }, "polish tolerance");
  rejects([](Params& p) { p.polish_tolerance = 1; }, "polish tolerance");
  rejects([](Params& p) { p.polish_at_ek_over_kn = 1e-18; }, "polish at Ek/kn");
  rejects([](Params& p) { p.polish_at_ek_over_kn = -1; }, "polish at Ek/kn");
  rejects([](Params& p) { p.polish_max_iterations = 0; }, "polish max iterations");
  rejects([](Params& p) { p.confirm_crossings = 0; }, "confirm crossings");
  EXPECT_NO_THROW(validate(Params{}));
}

TEST(Compression, AStartWithADiscAsLargeAsTheBoxIsRefused) {
  StartDiscs start;
  start.lx = 4;
  start.ly = 2;
  start.x = {1, 3};
  start.y = {1, 1};
  start.r = {0.5, 2};
  start.id = {1, 2};
  EXPECT_THROW(Compression(Params{}, start), std::invalid_argument);
  start.r[1] = 1.9;
  EXPECT_NO_THROW(Compression(Params{}, start));
}

// A disc at 1e200 per time unit: the kinetic energy is infinite after the
// first step, and advance says so with the step and the disc.
TEST(Compression, ANonFiniteStateStopsTheRunAtItsStep) {
  StartDiscs start;
  start.lx = start.ly = 10;
  start.x = {2, 5, 7};
  start.y = {2, 5, 2};
  start.r = {1, 1, 1};
  start.id = {1, 2, 3};
  start.vx = {0, 0, 0};
  start.vy = {0, 1e200, 0};
  start.omega = {0, 0, 0};
  Compression run(Params{}, start);
  try {
    run.advance();
    FAIL() << "no error";
  } catch (const NonFiniteState& error) {
    EXPECT_EQ(error.step, 1);
    EXPECT_EQ(std::string(error.what()), "step 1: the state is not finite: the kinetic energy is inf");
  }
}

TEST(Compression, RandomStartHasTheBoxOfPhi0) {
  const Compression run(small(Protocol::iso, 0.5, 300, 7));
  EXPECT_NEAR(run.phi(), 0.7, 1e-12);
  EXPECT_EQ(run.engine().lx(), run.engine().ly());
  for (double r : run.engine().r()) {
    EXPECT_GE(r, 0.667);
    EXPECT_LE(r, 1.333);
  }
}

TEST(Compression, SameSeedGivesTheSameStateBitForBit) {
  Params p = small(Protocol::aniso, 0.5, 200, 11);
  p.max_steps = 3000;
  const Compression a = run_to_end(p), b = run_to_end(p);
  expect_same_state(a.engine(), b.engine());
  p.seed = 12;
  const Compression c = run_to_end(p);
  EXPECT_NE(a.engine().x(), c.engine().x());
}

TEST(Compression, AnyThreadCountGivesTheSameStateBitForBit) {
  // Large enough for the parallel regions to run with one block per thread;
  // long enough for neighbour-list rebuilds and for the blocks to move with
  // the threads' measured speeds (three threads on fewer cores are uneven).
  Params p = small(Protocol::iso, 0.5, 3000, 5);
  p.max_steps = 700;
  std::vector<Compression> runs;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    runs.push_back(run_to_end(p));
  }
  omp_set_num_threads(1);
  ASSERT_GT(runs[0].engine().rebuilds(), 1);
  ASSERT_GT(runs[0].engine().totals().contacts, 1000);
  for (int k : {1, 2}) {
    SCOPED_TRACE(k + 1);
    expect_same_state(runs[0].engine(), runs[k].engine());
    const Totals &a = runs[0].engine().totals(), &b = runs[k].engine().totals();
    EXPECT_EQ(a.sxx, b.sxx);
    EXPECT_EQ(a.sxy, b.sxy);
    EXPECT_EQ(a.kinetic, b.kinetic);
    EXPECT_EQ(a.elastic, b.elastic);
    EXPECT_EQ(a.contacts, b.contacts);
  }
}

TEST(Checkpoint, ResumedRunEqualsUninterruptedRun) {
  Params p = small(Protocol::aniso, 1.0, 200, 3);
  p.max_steps = 6000;
  const Compression whole = run_to_end(p);

  Compression first(p);
  for (int k = 0; k < 2500; ++k) first.advance();
  const std::string path = ::testing::TempDir() + "resume_test.ckpt";
  save_checkpoint(first, path);
  Compression resumed = load_checkpoint(path);
  EXPECT_EQ(resumed.state().step, 2500);
  while (resumed.advance()) {
  }
  EXPECT_EQ(resumed.state().step, 6000);
  expect_same_state(whole.engine(), resumed.engine());
  std::remove(path.c_str());
}

TEST(Checkpoint, ARunResumedWithAnotherThreadCountEqualsTheUninterruptedRun) {
  // Two blocks of discs before the checkpoint, one after it: the per-block
  // state (blocks, ghost pairs and their springs) is derived again after
  // loading and does not change the bits.
  Params p = small(Protocol::iso, 0.5, 3000, 4);
  p.max_steps = 1200;
  omp_set_num_threads(2);
  const Compression whole = run_to_end(p);
  Compression first(p);
  for (int k = 0; k < 500; ++k) first.advance();
  const std::string path = ::testing::TempDir() + "resume_two_threads_test.ckpt";
  save_checkpoint(first, path);
  omp_set_num_threads(1);
  Compression resumed = load_checkpoint(path);
  while (resumed.advance()) {
  }
  EXPECT_EQ(resumed.state().step, 1200);
  expect_same_state(whole.engine(), resumed.engine());
  std::remove(path.c_str());
}

TEST(Checkpoint, CorruptOrForeignFilesAreRefused) {
  Params p = small(Protocol::iso, 0.5, 50, 3);
  Compression run(p);
  for (int k = 0; k < 10; ++k) run.advance();
  const std::string path = ::testing::TempDir() + "corrupt_test.ckpt";
  save_checkpoint(run, path);
  const std::string bytes = read_bytes(path);
  auto refuses = [&](const std::string& content, const std::string& why) {
    write_bytes(path, content);
    try {
      load_checkpoint(path);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const cellstress::io::InputError& error) {
      EXPECT_NE(std::string(error.what()).find(why), std::string::npos) << error.what();
      EXPECT_EQ(error.file(), path);
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  refuses(flipped, "checksum");
  refuses(bytes.substr(0, bytes.size() - 100), "truncated");
  refuses("cellstress-packing 1\n", "not a compress checkpoint");
  std::string other_version = bytes;
  other_version[sizeof("cellstress-compress-checkpoint") + 4] = 9;
  refuses(other_version, "version 9");
  write_bytes(path, bytes);
  EXPECT_NO_THROW(load_checkpoint(path));
  std::remove(path.c_str());
}

// The stop with the polish: "stable" only with a converged polish, whose
// state is the one left in the engine (at rest, balanced to the tolerance
// or the round-off floor, stress at least Sigma_c, not above the band).
TEST(Compression, PolishedStopIsBalancedAtRestAboveSigmaC) {
  for (const double early : {0.0, 1e-13}) {
    Params p = needs_polish(Protocol::iso, 0.5, 160, 1);
    p.polish_at_ek_over_kn = early;
    const Compression run = run_to_end(p);
    const CompressionState& s = run.state();
    ASSERT_EQ(s.stop_reason, StopReason::stable);
    EXPECT_TRUE(s.last_polish.converged);
    EXPECT_GE(s.polish_attempts, 1);
    const EquilibriumResidual residual = engine_residual(run.engine());
    EXPECT_LT(residual.force, std::max(p.polish_tolerance, s.last_polish.floor));
    EXPECT_LT(residual.torque, std::max(p.polish_tolerance, s.last_polish.floor));
    EXPECT_EQ(residual.force, s.last_polish.after.force);
    EXPECT_EQ(run.ek_per_disc(), 0.0);
    EXPECT_GE(run.driven_stress(), p.sigma_c());
    EXPECT_LT(run.driven_stress() / p.sigma_c(), p.hold_target + p.hold_band);
    std::printf("polish at Ek/kn %g: steps %ld, attempts %ld, failed confirmations %ld, residual %.2e -> %.2e\n",
                early, s.step, s.polish_attempts, s.failed_confirmations, s.last_polish.before.force,
                s.last_polish.after.force);
  }
}

// Hundreds of contacts at the Coulomb limit (aniso mu = 0.01, N = 300,
// seed 1, drag 0.01: about 200 of some 550 contacts end sliding). The packing creeps
// along a soft mode while its mean Ek is below the threshold; its contacts
// switch between sticking and sliding in the first Newton iterates, so the
// polish needs some 20 iterations. It converges at the first try, and the
// stop is the polished state: at rest, balanced, on the Coulomb limit.
// (Holding flipping contacts sliding, and giving up after 5 iterations,
// failed three times here and stopped unpolished.) About 10 s in Release;
// too slow under the sanitizers.
TEST(Compression, ManyContactsAtTheCoulombLimitArePolishedAtTheFirstTry) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "run by the Release tests";
#endif
  Params p = needs_polish(Protocol::aniso, 0.01, 300, 1);
  const Compression run = run_to_end(p);
  const CompressionState& s = run.state();
  ASSERT_EQ(s.stop_reason, StopReason::stable);
  EXPECT_TRUE(s.last_polish.converged) << s.last_polish.message;
  EXPECT_EQ(s.polish_attempts, 1);
  EXPECT_GT(s.last_polish.iterations, 5);
  EXPECT_GT(s.last_polish.sliding, 100);
  const EquilibriumResidual residual = engine_residual(run.engine());
  EXPECT_LT(residual.force, std::max(p.polish_tolerance, s.last_polish.floor));
  EXPECT_LT(residual.torque, std::max(p.polish_tolerance, s.last_polish.floor));
  EXPECT_EQ(run.ek_per_disc(), 0.0);
  EXPECT_GE(run.driven_stress(), p.sigma_c());
  const Engine& e = run.engine();
  long at_limit = 0;
  for (const PairView& pair : e.pairs()) {
    if (!pair.contact()) continue;
    const double tangential = std::fabs(e.settings().law.kt * pair.spring), limit = p.mu * pair.fn;
    EXPECT_LE(tangential, limit * (1 + 1e-12));
    at_limit += tangential >= limit * (1 - 1e-9);
  }
  EXPECT_GT(at_limit, 100);
}

// The windows at rest after a failed polish (compression.hpp), on a run
// whose polish is cut to one Newton iteration so that it fails at first
// (iso mu 0.5, N = 160, seed 1, drag 0.01: with the default 50 iterations it
// converges at the first try, at step 339,319). Each window at rest is checked
// against the rule: within a series the polish runs again exactly when the
// static residual has fallen 4x below the last reference; a residual above
// the reference starts the series again from it; otherwise the window
// only counts.
struct WindowsAtRest {
  long windows = 0;  // windows at rest seen
  long skipped = 0;  // of which the polish did not run
  long rerun = 0;    // polishes that ran inside a series
};

// The residual a polish starts from (the static model's, without the
// damping forces of the engine's velocities), measured without polishing.
double static_residual(const Engine& engine) {
  Engine copy = engine;
  PolishOptions measure_only;
  measure_only.skip_above = -1;
  return polish_equilibrium(copy, measure_only).before.force;
}

WindowsAtRest check_windows_at_rest(Compression& run) {
  WindowsAtRest seen;
  while (!run.done()) {
    const CompressionState before = run.state();
    run.advance();
    const CompressionState& now = run.state();
    // A window at rest that did not end in a converged polish moves the
    // next try on by a window (the defaults have no early polish).
    if (now.next_polish_step == before.next_polish_step || now.last_polish.converged) continue;
    ++seen.windows;
    const bool ran = now.polish_attempts > before.polish_attempts;
    const double residual = static_residual(run.engine());
    const double reference = before.last_polish.before.force;
    if (before.windows_at_rest == 0) {
      EXPECT_TRUE(ran) << "step " << now.step << ": the first failure starts the series";
      EXPECT_EQ(now.windows_at_rest, 1);
    } else if (residual <= reference / 4) {
      EXPECT_TRUE(ran) << "step " << now.step << ": residual " << residual << " fell 4x below " << reference;
      EXPECT_EQ(now.windows_at_rest, before.windows_at_rest + 1);
      ++seen.rerun;
    } else if (residual > reference) {
      EXPECT_FALSE(ran) << "step " << now.step;
      EXPECT_EQ(now.windows_at_rest, 1) << "step " << now.step << ": a growing residual starts again";
      EXPECT_EQ(now.last_polish.before.force, residual);
      ++seen.skipped;
    } else {
      EXPECT_FALSE(ran) << "step " << now.step << ": residual " << residual << " not 4x below " << reference;
      EXPECT_EQ(now.windows_at_rest, before.windows_at_rest + 1);
      ++seen.skipped;
    }
  }
  return seen;
}

TEST(Compression, AfterAFailedPolishAtRestThePolishRunsAgainOnceTheResidualFell4x) {
  Params p = needs_polish(Protocol::iso, 0.5, 160, 1);
  p.polish_max_iterations = 1;
  Compression run(p);
  const WindowsAtRest seen = check_windows_at_rest(run);
  const CompressionState& s = run.state();
  ASSERT_EQ(s.stop_reason, StopReason::stable);
  EXPECT_TRUE(s.last_polish.converged) << s.last_polish.message;
  EXPECT_GT(seen.skipped, 0);
  EXPECT_GT(seen.rerun, 0);
  EXPECT_LT(s.polish_attempts, seen.windows) << "every window polished";
  EXPECT_EQ(run.ek_per_disc(), 0.0);
  EXPECT_LT(engine_residual(run.engine()).force, std::max(p.polish_tolerance, s.last_polish.floor));
}

TEST(Compression, AfterPolishAttemptsAtRestWindowsTheRunStopsUnpolished) {
  Params p = needs_polish(Protocol::iso, 0.5, 160, 1);
  p.polish_max_iterations = 1;
  p.polish_attempts_at_rest = 3;
  Compression run(p);
  const WindowsAtRest seen = check_windows_at_rest(run);
  const CompressionState& s = run.state();
  ASSERT_EQ(s.stop_reason, StopReason::stable);
  EXPECT_FALSE(s.last_polish.converged);
  EXPECT_EQ(s.windows_at_rest, 3);
  EXPECT_GT(seen.skipped, 0);
  // The state left is the dynamics' own, at rest and loaded, not a polish's.
  EXPECT_GT(run.ek_per_disc(), 0.0);
  EXPECT_LT(run.ek_per_disc(), run.ek_threshold());
  EXPECT_GE(run.driven_stress(), p.sigma_c());
  EXPECT_GT(engine_residual(run.engine()).force, std::max(p.polish_tolerance, s.last_polish.floor));
}

// Without the polish the run stops earlier or at the same step, never
// balanced as well: the polish is what brings the residual down.
TEST(Compression, WithoutPolishTheResidualIsThatOfTheDynamics) {
  Params p = needs_polish(Protocol::iso, 0.5, 160, 1);
  p.polish = false;
  const Compression run = run_to_end(p);
  ASSERT_EQ(run.state().stop_reason, StopReason::stable);
  EXPECT_EQ(run.state().polish_attempts, 0);
  EXPECT_GT(run.ek_per_disc(), 0.0);
  EXPECT_GT(engine_residual(run.engine()).force, 1e-7);
}

TEST(Checkpoint, ResumeInsideTheConfirmationWindowEqualsUninterruptedRun) {
  Params p = small(Protocol::iso, 0.5, 160, 1);
  p.polish_at_ek_over_kn = 1e-13;
  const Compression whole = run_to_end(p);
  Compression first(p);
  while (first.advance() && first.state().confirm_until < 0) {
  }
  ASSERT_FALSE(first.done());
  for (int k = 0; k < 10; ++k) first.advance();
  const std::string path = ::testing::TempDir() + "confirm_resume_test.ckpt";
  save_checkpoint(first, path);
  Compression resumed = load_checkpoint(path);
  EXPECT_EQ(resumed.state().confirm_until, first.state().confirm_until);
  EXPECT_EQ(resumed.state().polish_attempts, first.state().polish_attempts);
  while (resumed.advance()) {
  }
  EXPECT_EQ(resumed.state().step, whole.state().step);
  EXPECT_EQ(resumed.state().stop_reason, StopReason::stable);
  EXPECT_EQ(resumed.state().last_polish.after.force, whole.state().last_polish.after.force);
  expect_same_state(whole.engine(), resumed.engine());
  std::remove(path.c_str());
}

// An older checkpoint is the current payload without the fields added
// since; rewrites the file at path as that version.
void rewrite_as_older_version(const std::string& path, std::uint32_t version, std::size_t newer_fields) {
  const std::string bytes = read_bytes(path);
  const std::size_t magic = sizeof("cellstress-compress-checkpoint"), header = magic + 4 + 4 + 8;
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + magic + 8, 8);
  ASSERT_EQ(bytes.size(), header + size + 8);
  const std::string payload = bytes.substr(header, size - newer_fields);
  std::uint64_t sum = 1469598103934665603ull;
  for (unsigned char c : payload) sum = (sum ^ c) * 1099511628211ull;
  const std::uint64_t new_size = payload.size();
  std::string older = bytes.substr(0, magic + 4);
  older.append(reinterpret_cast<const char*>(&version), 4);
  older.append(reinterpret_cast<const char*>(&new_size), 8);
  older += payload;
  older.append(reinterpret_cast<const char*>(&sum), 8);
  write_bytes(path, older);
}

constexpr std::size_t version_3_fields = 4;  // the polish's iteration limit
// Polish, tolerance, early level, crossings, attempts at rest; five state
// counters; the report: five doubles, iterations, three counts, converged,
// empty message.
constexpr std::size_t version_2_fields = 1 + 4 * 8 + 5 * 8 + 5 * 8 + 4 + 3 * 8 + 1 + 8;

// A version-1 checkpoint (before the polish) resumes, without the polish.
TEST(Checkpoint, VersionOneFilesResumeWithoutThePolish) {
  Params p = small(Protocol::iso, 0.5, 50, 3);
  p.polish = false;
  p.max_steps = 400;
  const Compression whole = run_to_end(p);
  Compression first(p);
  for (int k = 0; k < 200; ++k) first.advance();
  const std::string path = ::testing::TempDir() + "version1_test.ckpt";
  save_checkpoint(first, path);
  rewrite_as_older_version(path, 1, version_2_fields + version_3_fields);
  Compression resumed = load_checkpoint(path);
  EXPECT_FALSE(resumed.params().polish);
  EXPECT_EQ(resumed.state().step, 200);
  while (resumed.advance()) {
  }
  expect_same_state(whole.engine(), resumed.engine());
  std::remove(path.c_str());
}

// A version-2 checkpoint resumes with the polish's iteration limit of then.
TEST(Checkpoint, VersionTwoFilesResumeWithTheirIterationLimit) {
  Params p = small(Protocol::iso, 0.5, 160, 1);
  const Compression whole = run_to_end(p);
  ASSERT_EQ(whole.state().stop_reason, StopReason::stable);
  Compression first(p);
  for (long k = 0; k < whole.state().step / 2; ++k) first.advance();
  const std::string path = ::testing::TempDir() + "version2_test.ckpt";
  save_checkpoint(first, path);
  rewrite_as_older_version(path, 2, version_3_fields);
  Compression resumed = load_checkpoint(path);
  EXPECT_EQ(resumed.params().polish_max_iterations, 50);
  while (resumed.advance()) {
  }
  EXPECT_EQ(resumed.state().step, whole.state().step);
  expect_same_state(whole.engine(), resumed.engine());
  std::remove(path.c_str());
}

// Small jammed packings of the study's extreme frictions.
struct Jammed {
  Protocol protocol;
  double mu;
  double z_low, z_high;
  bool check_anisotropy;  // ANISO: Sxx / Syy < 1
};

class JammedPacking : public ::testing::TestWithParam<Jammed> {};

TEST_P(JammedPacking, MeetsTheStopCriteriaWithTheExpectedCoordination) {
  const Jammed c = GetParam();
  const Params p = small(c.protocol, c.mu, 160, 1);
  const Compression run = run_to_end(p);
  EXPECT_EQ(run.state().stop_reason, StopReason::stable);
  EXPECT_LT(run.ek_per_disc(), 1e-17 * p.kn);
  EXPECT_GE(run.driven_stress(), 1e-5 * p.kn);
  EXPECT_LT(run.state().inertial_at_load_end, 2e-3);
  // Static equilibrium: every disc's net force is tiny next to a contact force.
  const Engine& e = run.engine();
  double mean_force = 0, max_net = 0;
  long contacts = 0;
  for (const PairView& pair : e.pairs())
    if (pair.contact()) mean_force += std::hypot(pair.force.fx, pair.force.fy), ++contacts;
  ASSERT_GT(contacts, 0);
  mean_force /= static_cast<double>(contacts);
  for (std::size_t i = 0; i < e.size(); ++i) max_net = std::max(max_net, std::hypot(e.fx()[i], e.fy()[i]));
  EXPECT_LT(max_net, 1e-3 * mean_force);
  const double z = backbone_z(run.engine());
  EXPECT_GT(z, c.z_low);
  EXPECT_LT(z, c.z_high);
  const Totals& t = run.engine().totals();
  if (c.check_anisotropy) {
    EXPECT_LT(t.sxx / t.syy, 1.0);
  }
  // Isotropic stress under iso compression, where one packing of 160 discs
  // can show it: at mu = 10, Sxx/Syy of single packings spreads over
  // 0.8-1.7 between seeds (measured, seeds 1-8), as wide as the gap to the
  // aniso packings (0.7-0.9).
  if (c.protocol == Protocol::iso && c.mu < 1) {
    EXPECT_NEAR(t.sxx / t.syy, 1.0, 0.3);
  }
  std::printf("mu %g %s: phi %.4f z %.3f Sxx/Syy %.3f steps %ld\n", c.mu, to_string(c.protocol).c_str(), run.phi(),
              z, t.sxx / t.syy, run.state().step);
}

INSTANTIATE_TEST_SUITE_P(StudyExtremes, JammedPacking,
                         ::testing::Values(Jammed{Protocol::iso, 0.01, 3.7, 4.2, false},
                                           Jammed{Protocol::iso, 10, 2.9, 3.35, false},
                                           Jammed{Protocol::aniso, 10, 2.9, 3.35, false},
                                           Jammed{Protocol::aniso, 1, 2.9, 3.6, true}),
                         [](const ::testing::TestParamInfo<Jammed>& info) {
                           char mu[32];
                           std::snprintf(mu, sizeof mu, "%g", info.param.mu);
                           std::string name = to_string(info.param.protocol) + "_mu" + mu;
                           for (char& c : name)
                             if (c == '.') c = 'p';
                           return name;
                         });
