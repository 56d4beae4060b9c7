// Static-equilibrium polish on hand-made lattices and on small jammed packings.

#include "cellstress/solver/equilibrium.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/solver/compression.hpp"
#include "lattices.hpp"

using namespace cellstress::solver;

namespace {

// Moves every disc by a random vector of length up to `amount`, keeping
// the springs as they are, and re-evaluates the forces at rest.
void shake(Engine& e, double amount, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  std::vector<double> x = e.x(), y = e.y();
  for (std::size_t i = 0; i < e.size(); ++i) x[i] += u(rng), y[i] += u(rng);
  e.set_positions(x, y);
}

double largest_coulomb_excess(const Engine& e) {
  double worst = -INFINITY;
  for (const PairView& pair : e.pairs()) {
    if (!pair.contact()) continue;
    worst = std::max(worst, std::fabs(e.settings().law.kt * pair.spring) - e.settings().law.mu * pair.fn);
  }
  return worst;
}

}  // namespace

TEST(Equilibrium, ShakenFrictionlessLatticeReturnsToTheLattice) {
  Engine lattice = lattices::triangular(lattices::settings(0.5, 0.0), 6, 6, 0.02);
  const Engine exact = lattice;
  Engine e = lattice;
  shake(e, 2e-3, 1);
  PolishOptions options;
  options.tolerance = 1e-12;
  const PolishReport report = polish_equilibrium(e, options);
  ASSERT_TRUE(report.converged) << report.message;
  EXPECT_GT(report.before.force, 1e-2);
  EXPECT_LT(report.after.force, 1e-12);
  EXPECT_LT(report.after.torque, 1e-12);
  EXPECT_EQ(report.backbone, 36);
  EXPECT_EQ(report.contacts, 36 * 3);
  // The lattice, up to the free global translation.
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < e.size(); ++i) mx += e.x()[i] - exact.x()[i], my += e.y()[i] - exact.y()[i];
  mx /= static_cast<double>(e.size()), my /= static_cast<double>(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    ASSERT_EQ(e.id()[i], exact.id()[i]);
    EXPECT_NEAR(e.x()[i] - mx, exact.x()[i], 1e-11);
    EXPECT_NEAR(e.y()[i] - my, exact.y()[i], 1e-11);
  }
  EXPECT_NEAR(e.totals().sxx, exact.totals().sxx, 1e-9 * exact.totals().sxx);
}

TEST(Equilibrium, ShakenFrictionalLatticeBalancesWithinCoulomb) {
  Engine e = lattices::triangular(lattices::settings(0.1), 6, 6, 0.02);
  shake(e, 2e-3, 2);
  // Loaded tangential springs, some beyond mu fn (the engine puts those on
  // the Coulomb limit: sliding contacts).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e-2, 1e-2);
  std::vector<double> springs = e.springs();
  const std::vector<PairView> pairs = e.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (pairs[p].contact()) springs[p] = u(rng);
  e.set_springs(springs);
  PolishOptions options;
  options.tolerance = 1e-12;
  const PolishReport report = polish_equilibrium(e, options);
  ASSERT_TRUE(report.converged) << report.message;
  EXPECT_GT(report.before.torque, 1e-2);
  EXPECT_LT(report.after.force, 1e-12);
  EXPECT_LT(report.after.torque, 1e-12);
  EXPECT_GT(report.sliding, 0);
  EXPECT_LT(report.sliding, report.contacts);
  EXPECT_LE(largest_coulomb_excess(e), 1e-12 * e.settings().law.kn * 0.02);
  for (double v : e.vx()) EXPECT_EQ(v, 0.0);
}

// skip_above: a state whose starting residual is above it is left as it
// is, without a Newton step, and says why; the same state below the limit
// is polished.
TEST(Equilibrium, AStateWhoseResidualGrewIsNotPolished) {
  Engine e = lattices::triangular(lattices::settings(0.5), 6, 6, 0.02);
  shake(e, 2e-3, 4);
  const Engine shaken = e;
  PolishOptions options;
  options.skip_above = 1e-3;
  const PolishReport skipped = polish_equilibrium(e, options);
  EXPECT_FALSE(skipped.converged);
  EXPECT_EQ(skipped.message, "residual grew since the last try");
  EXPECT_EQ(skipped.iterations, 0);
  EXPECT_GT(skipped.before.force, options.skip_above);
  EXPECT_EQ(skipped.after.force, skipped.before.force);
  EXPECT_EQ(skipped.contacts, 36 * 3);
  EXPECT_EQ(e.x(), shaken.x());
  EXPECT_EQ(e.y(), shaken.y());
  EXPECT_EQ(e.springs(), shaken.springs());
  options.skip_above = 2 * skipped.before.force;
  const PolishReport polished = polish_equilibrium(e, options);
  EXPECT_TRUE(polished.converged) << polished.message;
  EXPECT_EQ(polished.before.force, skipped.before.force);
}

// Jammed packings of the protocol (without the polish in the stop) polished
// to the round-off floor (below 1e-9 of the mean contact force; 1e-10 with
// the ten times larger overlaps of Sigma_c = 1e-3 kn), within Coulomb, with
// the stress changed by no more than the order of the residual removed.
TEST(Equilibrium, PolishesJammedPackingsToTheRoundOffFloor) {
  struct Case {
    double mu, sigma_c_over_kn, tolerance;
  };
  for (const Case c : {Case{0.01, 1e-5, 1e-9}, Case{0.5, 1e-5, 1e-9}, Case{10.0, 1e-5, 1e-9}, Case{0.5, 1e-3, 1e-10}}) {
    const double mu = c.mu;
    Params p;
    p.mu = mu;
    p.n_discs = 160;
    p.seed = 1;
    p.drag = 0.01;  // further from equilibrium at the stop than with the default drag: work for the polish
    p.polish = false;
    p.sigma_c_over_kn = c.sigma_c_over_kn;
    Compression run(p);
    while (run.advance()) {
    }
    Engine e = run.engine();
    const Totals before = e.totals();
    PolishOptions options;
    options.tolerance = c.tolerance / 10;
    const PolishReport report = polish_equilibrium(e, options);
    std::printf("mu %g: before %.3e %.3e after %.3e %.3e floor %.2e it %d sliding %ld of %ld backbone %ld %s\n", mu,
                report.before.force, report.before.torque, report.after.force, report.after.torque, report.floor,
                report.iterations, report.sliding, report.contacts, report.backbone, report.message.c_str());
    EXPECT_TRUE(report.converged) << report.message;
    EXPECT_LT(report.after.force, c.tolerance);
    EXPECT_LT(report.after.torque, c.tolerance);
    EXPECT_LE(largest_coulomb_excess(e), 1e-9 * e.settings().law.mu * p.sigma_c());
    const double change = std::max(report.before.force, report.before.torque) * 10 + 1e-9;
    EXPECT_NEAR(e.totals().sxx, before.sxx, change * before.sxx);
    EXPECT_NEAR(e.totals().syy, before.syy, change * before.syy);
    std::printf("  stress change %.2e %.2e\n", e.totals().sxx / before.sxx - 1, e.totals().syy / before.syy - 1);
  }
}

// Rattlers the polished backbone comes to touch: a compressed frictionless
// lattice with two vacancies, whose six neighbours each close in, and in
// each vacancy a smaller disc (radius 0.97: a gap of 0.01 all round), moved
// off its centre by 0.01 in opposite directions (so that no global
// translation centres both). At the start they touch nothing: rattlers,
// pinned. Polished, the neighbours reach them; they join the backbone with
// the forces they were pinned under, and a second round balances them.
TEST(Equilibrium, RattlersThatTheBackboneComesToTouchAreBalancedInASecondRound) {
  const EngineSettings s = lattices::settings(0.0, 0.0);
  const Engine lattice = lattices::triangular(s, 6, 6, 0.02);
  const std::int64_t small_a = 15, small_b = 24;
  std::vector<double> x, y, r;
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    const double shift = lattice.id()[i] == small_a ? 0.01 : lattice.id()[i] == small_b ? -0.01 : 0.0;
    x.push_back(lattice.x()[i] + shift), y.push_back(lattice.y()[i]);
    r.push_back(shift != 0 ? 0.97 : 1.0);
  }
  Engine e;
  e.init(s, lattice.lx(), lattice.ly(), x, y, r, lattice.id());
  ASSERT_EQ(cellstress::mechanics::find_backbone(e.size(), e.contacts(), 2).n_discs, 34u);
  PolishOptions options;
  options.tolerance = 1e-12;
  const PolishReport report = polish_equilibrium(e, options);
  ASSERT_TRUE(report.converged) << report.message;
  EXPECT_EQ(report.backbone, 36);
  EXPECT_GT(report.before.force, 0.5);
  const EquilibriumResidual residual = engine_residual(e);
  EXPECT_LT(residual.force, 1e-12);
  EXPECT_LT(residual.torque, 1e-12);
  const cellstress::mechanics::Backbone backbone = cellstress::mechanics::find_backbone(e.size(), e.contacts(), 2);
  EXPECT_EQ(backbone.n_discs, 36u);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e.id()[i] != small_a && e.id()[i] != small_b) continue;
    EXPECT_TRUE(backbone.member[i]) << e.id()[i];
    EXPECT_LT(std::hypot(e.fx()[i], e.fy()[i]), 1e-12 * 1e7 * 0.02) << e.id()[i];
  }
}
