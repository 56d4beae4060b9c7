// Random packings with overlaps: METHOD.md's invariants hold on every one,
// and nothing depends on the order of the discs.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/input_error.hpp"
#include "lattices.hpp"

namespace cellstress::geometry {
namespace {

void expect_same(double a, double b, double tolerance) {
  if (std::isnan(a) || std::isnan(b)) {
    EXPECT_EQ(std::isnan(a), std::isnan(b));
    return;
  }
  EXPECT_NEAR(a, b, tolerance);
}

// Seed, smallest and largest radius (lattice spacing 1).
using RandomCase = std::tuple<std::uint64_t, double, double>;
class RandomPacking : public ::testing::TestWithParam<RandomCase> {};

TEST_P(RandomPacking, InvariantsHold) {
  const auto [seed, r_min, r_max] = GetParam();
  const io::Packing p = testing::jittered_packing(30, 24, 0.06, r_min, r_max, seed);
  const CellDecomposition d = analyse_packing(p, Options{});
  const Measures& m = d.measures;
  const Invariants& inv = m.invariants;
  // The packing is varied: rattlers, and cells of several orders.
  EXPECT_GT(p.discs.size() - d.backbone.n_discs, 0u);
  EXPECT_GE(m.order_histogram.size(), 3u);
  EXPECT_EQ(inv.n_noncontractible_faces, 0u);
  EXPECT_EQ(inv.euler, 0);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
  // Positive cell areas; the cells tile the box too.
  double cell_area = 0;
  for (const CellMeasures& cell : m.cells) {
    EXPECT_GT(cell.area, 0);
    cell_area += cell.area;
  }
  EXPECT_NEAR(cell_area, p.box.lx() * p.box.ly(), 1e-10 * p.box.lx() * p.box.ly());
  // Each contact borders two cell walks, so the boundary stresses add up to
  // twice the system stress.
  Eigen::Matrix2d boundary_sum = Eigen::Matrix2d::Zero();
  for (const CellMeasures& cell : m.cells) boundary_sum += cell.area * principal_stress(cell.stress_boundary).tensor;
  const Eigen::Matrix2d bb = m.system_stress_backbone * p.box.lx() * p.box.ly();
  EXPECT_LT((boundary_sum - (bb + bb.transpose())).norm(), 1e-12 * bb.norm());
  // z statistics over backbone discs only.
  double z = 0;
  for (const DiscMeasures& disc : m.discs)
    if (!disc.rattler) {
      EXPECT_GE(disc.z, 2);
      z += disc.z;
    }
  EXPECT_NEAR(m.z_mean, z / d.backbone.n_discs, 1e-12);
  EXPECT_NEAR(m.z_mean * d.backbone.n_discs, static_cast<double>(inv.twice_edges), 1e-9);
  // Forces from overlaps of a random packing are not balanced: the net-force
  // check must see it.
  EXPECT_GT(inv.max_net_force_ratio, 0.1);
  for (const CellMeasures& cell : m.cells) {
    const ChosenMeasures chosen = chosen_measures(cell, d.options);
    if (!std::isnan(chosen.dtheta)) {
      EXPECT_GE(chosen.dtheta, -M_PI / 2);
      EXPECT_LT(chosen.dtheta, M_PI / 2);
    }
    for (double angle : {chosen.shape.theta, chosen.stress.theta})
      if (!std::isnan(angle)) {
        EXPECT_GE(angle, 0);
        EXPECT_LT(angle, M_PI);
      }
  }
}

// Dense networks (z about 4.5), and sparse ones (z about 3.5) whose large
// non-convex cells put some cell centres outside their cells: some disc
// areas are then negative, and the signed areas still tile the box.
INSTANTIATE_TEST_SUITE_P(Dense, RandomPacking,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u, 4u), ::testing::Values(0.47),
                                            ::testing::Values(0.57)));
INSTANTIATE_TEST_SUITE_P(Sparse, RandomPacking,
                         ::testing::Combine(::testing::Values(1u, 2u), ::testing::Values(0.44), ::testing::Values(0.56)));

// A cell's identity across orderings: the set of its boundary disc ids
// (with images relative to the first walk entry, to tell apart two cells of
// a small box with the same discs).
std::multiset<std::int64_t> id_set(const io::Packing& p, const CellDecomposition& d, std::size_t c) {
  std::multiset<std::int64_t> ids;
  for (std::size_t g : boundary_discs(d, c)) ids.insert(p.discs[g].id);
  return ids;
}

// Listed contacts with tangential forces that balance nothing: the stress
// identities still hold (they are algebraic), while the torque and net-force
// checks see the imbalance.
TEST(ListedForces, IdentitiesHoldAndTheImbalanceShows) {
  io::Packing p = testing::jittered_packing(20, 16, 0.06, 0.47, 0.57, 21);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> tangential(-0.3, 0.3);
  for (const ContactEdge& e : build_contact_network(p, Options{}).edges) {
    const Eigen::Vector2d t(-e.branch.y(), e.branch.x());
    const Eigen::Vector2d f = e.force + tangential(rng) * e.force.norm() * t.normalized();
    io::Contact c;
    c.i = e.i;
    c.j = e.j;
    c.image = e.image;
    c.fx = f.x();
    c.fy = f.y();
    c.line = static_cast<long>(p.contacts.size()) + 10;
    p.contacts.push_back(c);
  }
  p.has_forces = true;
  // Random tangential parts do not balance: refused, unless accepted.
  EXPECT_THROW(analyse_packing(p, Options{}), io::InputError);
  Options accepting;
  accepting.accept_unbalanced = true;
  const CellDecomposition d = analyse_packing(p, accepting);
  EXPECT_EQ(d.force_balance, ForceBalance::accepted_unbalanced);
  EXPECT_FALSE(d.network.from_overlaps);
  EXPECT_EQ(d.network.edges.size(), p.contacts.size());
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler, 0);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
  EXPECT_GT(inv.max_torque_residual, 0.05);
  for (const DiscMeasures& disc : d.measures.discs) {
    if (disc.rattler || disc.torque_residual < 1e-3) continue;
    // The antisymmetric part of sigma^g is the net torque over 2 A^g.
    EXPECT_GT(std::abs(disc.stress()(0, 1) - disc.stress()(1, 0)), 1e-12);
  }
}

TEST(RattlerThreshold, InvariantsHoldForEveryThreshold) {
  const io::Packing p = testing::jittered_packing(24, 20, 0.06, 0.47, 0.57, 9);
  std::size_t previous_backbone = p.discs.size() + 1;
  for (int threshold : {1, 2, 3}) {
    SCOPED_TRACE("threshold " + std::to_string(threshold));
    Options options;
    options.rattler_threshold = threshold;
    const CellDecomposition d = analyse_packing(p, options);
    const Invariants& inv = d.measures.invariants;
    EXPECT_EQ(inv.euler, 0);
    EXPECT_EQ(inv.sum_order, inv.twice_edges);
    EXPECT_LT(inv.area_sum_residual, 1e-12);
    EXPECT_LT(inv.stress_sum_residual, 1e-12);
    for (const DiscMeasures& disc : d.measures.discs)
      if (!disc.rattler) {
        EXPECT_GE(disc.z, threshold);
      }
    // A higher threshold removes more discs.
    EXPECT_LT(d.backbone.n_discs, previous_backbone);
    previous_backbone = d.backbone.n_discs;
  }
}

TEST(Reordering, ShufflingTheDiscsChangesNothing) {
  const io::Packing p = testing::jittered_packing(20, 16, 0.06, 0.47, 0.57, 11);
  io::Packing shuffled = p;
  std::mt19937_64 rng(5);
  std::shuffle(shuffled.discs.begin(), shuffled.discs.end(), rng);
  const CellDecomposition a = analyse_packing(p, Options{});
  const CellDecomposition b = analyse_packing(shuffled, Options{});
  ASSERT_EQ(a.measures.cells.size(), b.measures.cells.size());
  EXPECT_EQ(a.measures.order_histogram, b.measures.order_histogram);
  EXPECT_EQ(a.backbone.n_discs, b.backbone.n_discs);
  // Discs by id.
  std::map<std::int64_t, const DiscMeasures*> by_id;
  for (std::size_t g = 0; g < shuffled.discs.size(); ++g) by_id[shuffled.discs[g].id] = &b.measures.discs[g];
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const DiscMeasures& x = a.measures.discs[g];
    const DiscMeasures& y = *by_id.at(p.discs[g].id);
    EXPECT_EQ(x.z, y.z);
    EXPECT_EQ(x.rattler, y.rattler);
    EXPECT_NEAR(x.area, y.area, 1e-12);
    if (!x.rattler) {
      EXPECT_LT((x.stress() - y.stress()).norm(), 1e-12 * x.stress().norm());
    }
  }
  // Cells by their boundary discs.
  std::map<std::multiset<std::int64_t>, const CellMeasures*> cells;
  for (std::size_t c = 0; c < b.measures.cells.size(); ++c) cells[id_set(shuffled, b, c)] = &b.measures.cells[c];
  ASSERT_EQ(cells.size(), b.measures.cells.size());
  for (std::size_t c = 0; c < a.measures.cells.size(); ++c) {
    const auto found = cells.find(id_set(p, a, c));
    ASSERT_NE(found, cells.end());
    const CellMeasures& x = a.measures.cells[c];
    const CellMeasures& y = *found->second;
    const ChosenMeasures chosen_x = chosen_measures(x, a.options), chosen_y = chosen_measures(y, b.options);
    SCOPED_TRACE("cell " + std::to_string(c) + " of order " + std::to_string(x.order));
    EXPECT_EQ(x.order, y.order);
    EXPECT_NEAR(x.area, y.area, 1e-12);
    EXPECT_NEAR((x.centre - y.centre).norm(), 0, 1e-9);
    expect_same(chosen_x.stress.h, chosen_y.stress.h, 1e-9);
    expect_same(chosen_x.stress.theta, chosen_y.stress.theta, 1e-9);
    expect_same(chosen_x.shape.aspect, chosen_y.shape.aspect, 1e-9);
    expect_same(chosen_x.shape.theta, chosen_y.shape.theta, 1e-9);
  }
}

}  // namespace
}  // namespace cellstress::geometry
