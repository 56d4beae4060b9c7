// Engine physics on hand-made cases: binary collisions, energy, friction,
// Newton's third law, affine rescaling, periodic images and wraps.

#include <gtest/gtest.h>

#include <cstdint>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "cellstress/solver/compression.hpp"
#include "cellstress/solver/engine.hpp"

#include <omp.h>

using namespace cellstress::solver;

namespace {

EngineSettings settings(double mu, double restitution, double dt_fraction = 0.02) {
  EngineSettings s;
  s.law.kn = 1e7;
  s.law.kt = 1e7 * 2 / 7;
  s.law.mu = mu;
  s.law.zeta = LinearCoulombLaw::zeta_from_restitution(restitution);
  s.dt = dt_fraction * contact_time(1e7, 1.0, 1.0);
  return s;
}

std::vector<std::int64_t> ids(std::size_t n) {
  std::vector<std::int64_t> v(n);
  std::iota(v.begin(), v.end(), 1);
  return v;
}

// Index of the disc with the given id (the engine sorts discs).
std::size_t find(const Engine& e, std::int64_t id) {
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e.id()[i] == id) return i;
  ADD_FAILURE() << "no disc " << id;
  return 0;
}

double total_energy(const Engine& e) { return e.totals().kinetic + e.totals().elastic; }

// A dense random system with velocities (overlapping discs, forces at work).
Engine random_dense(double mu, double restitution, unsigned seed, std::size_t n = 60) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(n), y(n), r(n);
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = 0.667 + 0.666 * u(rng);
    area += M_PI * r[i] * r[i];
  }
  const double side = std::sqrt(area / 0.86);
  for (std::size_t i = 0; i < n; ++i) x[i] = side * u(rng), y[i] = side * u(rng);
  Engine e;
  e.init(settings(mu, restitution), side, side, x, y, r, ids(n));
  std::vector<double> vx(n), vy(n), omega(n);
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] = 2 * u(rng) - 1;
    vy[i] = 2 * u(rng) - 1;
    omega[i] = 2 * u(rng) - 1;
  }
  e.set_velocities(vx, vy, omega);
  return e;
}

}  // namespace

// Restitution of a head-on collision of two unit discs at timestep dt_fraction t_c.
double measured_restitution(double e, double dt_fraction) {
  Engine eng;
  eng.init(settings(0.5, e, dt_fraction), 40, 40, {10.0, 12.2}, {20.0, 20.0}, {1.0, 1.0}, ids(2));
  std::vector<double> vx(2, 0.0);
  vx[find(eng, 1)] = 1;
  vx[find(eng, 2)] = -1;
  eng.set_velocities(vx, {0.0, 0.0}, {0.0, 0.0});
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    eng.step(1, 1);
    if (eng.totals().contacts > 0) touched = true;
    if (touched && eng.totals().contacts == 0) break;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(eng.totals().contacts, 0);
  EXPECT_NEAR(eng.vx()[0] + eng.vx()[1], 0.0, 1e-12);  // momentum
  return (eng.vx()[find(eng, 2)] - eng.vx()[find(eng, 1)]) / 2.0;
}

TEST(Engine, HeadOnCollisionHasTheAnalyticRestitution) {
  // The dashpot sees the half-step velocity: the error is first order in dt.
  for (double e : {0.2, 0.5, 0.9}) {
    const double coarse = measured_restitution(e, 0.04), fine = measured_restitution(e, 0.0025);
    EXPECT_NEAR(coarse, e, 0.25 * e) << "restitution " << e;
    EXPECT_NEAR(fine, e, 0.02 * e) << "restitution " << e;
    EXPECT_LT(std::fabs(fine - e), 0.15 * std::fabs(coarse - e) + 1e-4) << "restitution " << e;
  }
}

// Square lattice of spacing 2 with slightly larger, jittered discs: every
// disc in contact with its neighbours, random velocities and spins.
Engine lattice(double mu, double restitution, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int side = 8;
  std::vector<double> x, y, r;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      x.push_back(2.0 * a + 0.05 * u(rng));
      y.push_back(2.0 * b + 0.05 * u(rng));
      r.push_back(1.0 + 0.02 * u(rng));
    }
  Engine e;
  e.init(settings(mu, restitution), 2.0 * side, 2.0 * side, x, y, r, ids(x.size()));
  std::vector<double> vx(e.size()), vy(e.size()), omega(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    vx[i] = 20 * (u(rng) - 0.5);
    vy[i] = 20 * (u(rng) - 0.5);
    omega[i] = 20 * (u(rng) - 0.5);
  }
  e.set_velocities(vx, vy, omega);
  return e;
}

TEST(Engine, EnergyIsConservedWithoutDamping) {
  Engine e = lattice(0.0, 1.0, 3);
  const double e0 = total_energy(e);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    e.step(1, 1);
    worst = std::max(worst, std::fabs(total_energy(e) - e0));
  }
  EXPECT_GT(e.totals().kinetic, 0.1 * e0);  // energy moves between kinetic and elastic
  EXPECT_LT(worst, 3e-3 * e0) << "E0 " << e0;
}

TEST(Engine, FrictionWithoutDampingNeverCreatesEnergy) {
  Engine e = lattice(0.3, 1.0, 4);
  const double e0 = total_energy(e);
  for (int k = 0; k < 20000; ++k) e.step(1, 1);
  EXPECT_LT(total_energy(e), e0 * (1 + 1e-3));
}

TEST(Engine, DampingOnlyRemovesEnergy) {
  Engine e = random_dense(0.5, 0.3, 4);
  const double start = total_energy(e);
  for (int k = 0; k < 5000; ++k) e.step(1, 1);
  EXPECT_LT(total_energy(e), 0.5 * start);
}

TEST(Engine, ForcesAndTorquesBalanceNewtonsThirdLaw) {
  Engine e = random_dense(0.5, 0.3, 5);
  for (int k = 0; k < 300; ++k) e.step(1, 1);  // build up tangential springs
  double sum_fx = 0, sum_fy = 0, sum_t = 0, scale = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    sum_fx += e.fx()[i];
    sum_fy += e.fy()[i];
    sum_t += e.torque()[i];
    scale += std::fabs(e.fx()[i]) + std::fabs(e.fy()[i]);
  }
  // Orbital moment of the pair forces about the origin, through branch vectors.
  double orbital = 0;
  long sliding_or_sticking = 0;
  for (const PairView& pair : e.pairs()) {
    if (!pair.contact()) continue;  // forces are stored for contacts only
    const cellstress::mechanics::Vector2 d = e.branch(pair);
    const double dx = d.x, dy = d.y;
    orbital -= dx * pair.force.fy - dy * pair.force.fx;  // the force on j is -F_i at offset d from i
    if (pair.force.ti != 0) ++sliding_or_sticking;
  }
  ASSERT_GT(scale, 0);
  ASSERT_GT(sliding_or_sticking, 10);
  EXPECT_LT(std::fabs(sum_fx), 1e-12 * scale);
  EXPECT_LT(std::fabs(sum_fy), 1e-12 * scale);
  EXPECT_LT(std::fabs(sum_t + orbital), 1e-10 * scale);
}

TEST(Engine, AffineRescalingKeepsScaledCoordinates) {
  // Dilute, at rest: only the box deformation moves the discs.
  Engine e;
  e.init(settings(0.5, 0.5), 30, 20, {1.0, 12.0, 25.0}, {3.0, 17.0, 9.0}, {1.0, 0.8, 1.2}, ids(3));
  std::vector<double> sx(3), sy(3);
  for (std::size_t i = 0; i < 3; ++i) sx[i] = e.x()[i] / e.lx(), sy[i] = e.y()[i] / e.ly();
  for (int k = 0; k < 100; ++k) e.step(0.999, 0.998);
  EXPECT_NEAR(e.lx(), 30 * std::pow(0.999, 100), 1e-12);
  EXPECT_NEAR(e.ly(), 20 * std::pow(0.998, 100), 1e-12);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.x()[i] / e.lx(), sx[i], 1e-14);
    EXPECT_NEAR(e.y()[i] / e.ly(), sy[i], 1e-14);
  }
}

TEST(Engine, DiscTouchesItsOwnImagesInASmallBox) {
  // One disc of radius 1 in a 1.8 x 1.9 box: it overlaps its image in x and in y.
  Engine e;
  e.init(settings(0.5, 0.5), 1.8, 1.9, {0.5}, {0.7}, {1.0}, ids(1));
  int contacts = 0;
  for (const PairView& pair : e.pairs())
    if (pair.contact()) {
      ++contacts;
      EXPECT_EQ(pair.j, 0u);
      EXPECT_TRUE((pair.image == cellstress::mechanics::Image{1, 0}) || (pair.image == cellstress::mechanics::Image{0, 1}));
    }
  EXPECT_EQ(contacts, 2);  // each image pair once
  EXPECT_EQ(e.fx()[0], 0.0);
  EXPECT_EQ(e.fy()[0], 0.0);
  // Stress: Sxx = kn (2 - 1.8) * 1.8 / A, Syy = kn (2 - 1.9) * 1.9 / A.
  const double area = 1.8 * 1.9;
  EXPECT_NEAR(e.totals().sxx, 1e7 * 0.2 * 1.8 / area, 1e-6);
  EXPECT_NEAR(e.totals().syy, 1e7 * 0.1 * 1.9 / area, 1e-6);
}

TEST(Engine, TwoDiscsTouchThroughTwoImages) {
  // Centres 1.8 apart in a box 3.6 wide: in contact directly and across the boundary.
  Engine e;
  e.init(settings(0.5, 0.5), 3.6, 10, {0.2, 2.0}, {5.0, 5.0}, {1.0, 1.0}, ids(2));
  int contacts = 0;
  for (const PairView& pair : e.pairs()) contacts += pair.contact();
  EXPECT_EQ(contacts, 2);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(e.fx()[i], 0.0, 1e-6);  // pushed equally from both sides
}

TEST(Engine, TangentialSpringSurvivesWrapAndRebuild) {
  // Two discs pressed together through both y images (box 3.98 high) drift
  // across the x boundary while one spins: the springs must evolve exactly
  // as in a copy that stays inside the box.
  auto make = [](double x0) {
    Engine e;
    e.init(settings(10.0, 0.5), 40, 3.98, {x0, x0}, {0.5, 2.49}, {1.0, 1.0}, ids(2));
    std::vector<double> omega(2, 0.0);
    omega[find(e, 1)] = 0.3;
    e.set_velocities({50.0, 50.0}, {0.0, 0.0}, omega);
    return e;
  };
  Engine crossing = make(39.0), inside = make(5.0);
  for (int k = 0; k < 4000; ++k) {
    crossing.step(1, 1);
    inside.step(1, 1);
  }
  EXPECT_GT(crossing.rebuilds(), 2);
  EXPECT_EQ(crossing.totals().contacts, 2);
  auto spring = [](const Engine& e) {
    double xi = 0;
    for (double spring : e.springs()) xi += std::fabs(spring);
    return xi;
  };
  ASSERT_GT(spring(inside), 0.0);
  EXPECT_NEAR(spring(crossing), spring(inside), 1e-9 * spring(inside));
  EXPECT_NEAR(crossing.omega()[find(crossing, 1)], inside.omega()[find(inside, 1)], 1e-9);
}

TEST(Engine, StepsInsideACallersParallelRegionAsOutsideIt) {
  // One engine per thread of the caller's team, each stepping on one
  // thread: the step's barriers and its single (the rebuild) must stay
  // with the engine, not bind to the caller's team.
  const Engine start = random_dense(0.5, 0.5, 7, 200);
  Engine alone = start;
  for (int k = 0; k < 400; ++k) alone.step(1, 1);
  ASSERT_GT(alone.rebuilds(), start.rebuilds());
  std::vector<Engine> copies(2, start);
#pragma omp parallel num_threads(2)
  for (int k = 0; k < 400; ++k) copies[omp_get_thread_num()].step(1, 1);
  for (const Engine& copy : copies) {
    EXPECT_EQ(copy.rebuilds(), alone.rebuilds());
    EXPECT_EQ(copy.x(), alone.x());
    EXPECT_EQ(copy.vx(), alone.vx());
  }
}

TEST(Engine, ASpringSurvivesARebuildThatWrapsADiscOntoTheBoxEdge) {
  // Disc 1 sits 1e-17 left of x = 0, where wrapping rounds onto the far
  // edge: x + lx is lx in doubles. The wrap puts it at 0 of the image it
  // is in (counting no period), so the pair with disc 2 keeps its image and
  // its spring at the rebuild; counting a period there while placing the
  // disc at 0 lost the spring. The discs are so heavy that the step moves
  // neither; the box shrinks in y by more than the skin allows (rebuild).
  EngineSettings s;
  s.law.kn = 1e7;
  s.law.kt = 2e6;
  s.law.mu = 0.5;
  s.dt = 1e-6;
  s.density = 1e30;
  Engine e;
  e.init(s, 40, 40, {0.5, 2.4}, {20.0, 20.0}, {1.0, 1.0}, ids(2));
  const std::size_t first = find(e, 1), second = find(e, 2);
  std::vector<double> x(2), y(2, 20.0);
  x[first] = -1e-17;
  x[second] = 1.9;
  ASSERT_EQ(x[first] + 40.0, 40.0);
  e.set_positions(x, y);
  std::vector<double> springs(e.pair_count(), 0.0);
  const std::vector<PairView> pairs = e.pairs();
  ASSERT_EQ(pairs.size(), 1u);
  ASSERT_TRUE(pairs[0].contact());
  springs[0] = 1e-3;
  e.set_springs(springs);
  const long rebuilds = e.rebuilds();
  e.step(1, 0.8);
  ASSERT_EQ(e.rebuilds(), rebuilds + 1);
  EXPECT_EQ(e.x()[find(e, 1)], 0.0);
  ASSERT_EQ(e.pair_count(), 1u);
  EXPECT_TRUE(e.pairs()[0].contact());
  EXPECT_NEAR(std::fabs(e.springs()[0]), 1e-3, 1e-12);
}
