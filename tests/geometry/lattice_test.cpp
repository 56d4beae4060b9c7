// Lattices whose cells, areas and stresses are known in closed form
// (derivations in data/handmade/README.md).
#include <gtest/gtest.h>

#include <cmath>

#include "cellstress/geometry/analyse_packing.hpp"
#include "lattices.hpp"

namespace cellstress::geometry {
namespace {

using testing::hexagonal_lattice;
using testing::square_lattice;

constexpr double kTight = 1e-12;

CellDecomposition analyse(const io::Packing& p, Options options = {}) { return analyse_packing(p, options); }

void expect_isotropic(const Eigen::Matrix2d& s, double value, double tolerance) {
  EXPECT_NEAR(s(0, 0), value, tolerance);
  EXPECT_NEAR(s(1, 1), value, tolerance);
  EXPECT_NEAR(s(0, 1), 0, tolerance);
  EXPECT_NEAR(s(1, 0), 0, tolerance);
}

void expect_exact_invariants(const CellDecomposition& d) {
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler, 0);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_EQ(inv.n_noncontractible_faces, 0u);
  EXPECT_LT(inv.area_sum_residual, kTight);
  EXPECT_LT(inv.stress_sum_residual, kTight);
}

TEST(HexagonalLattice, AllCellsAreTrianglesAndEveryDiscHasSixContacts) {
  const double a = 0.99, r = 0.5, fn = 2 * r - a;  // kn = 1
  const io::Packing p = hexagonal_lattice(6, 4, a, r);
  const CellDecomposition d = analyse(p);
  const std::size_t n = p.discs.size();
  EXPECT_EQ(d.network.edges.size(), 3 * n);
  EXPECT_EQ(d.backbone.n_discs, n);
  ASSERT_EQ(d.measures.cells.size(), 2 * n);
  EXPECT_EQ(d.measures.order_histogram.size(), 1u);
  EXPECT_EQ(d.measures.order_histogram.at(3), 2 * n);
  EXPECT_DOUBLE_EQ(d.measures.z_mean, 6);
  EXPECT_DOUBLE_EQ(d.measures.z_std, 0);
  expect_exact_invariants(d);

  const double disc_area = std::sqrt(3.0) / 2 * a * a;
  const double disc_stress = std::sqrt(3.0) * fn / a;
  for (const DiscMeasures& disc : d.measures.discs) {
    EXPECT_EQ(disc.z, 6);
    EXPECT_FALSE(disc.rattler);
    EXPECT_NEAR(disc.area, disc_area, kTight);
    expect_isotropic(disc.stress, disc_stress, kTight);
    EXPECT_LT(disc.torque_residual, kTight);
    EXPECT_LT(disc.net_force, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_EQ(cell.order, 3u);
    EXPECT_TRUE(cell.simple);
    EXPECT_NEAR(cell.area, std::sqrt(3.0) / 4 * a * a, kTight);
    EXPECT_NEAR(cell.shape.aspect, 1, 1e-9);
    EXPECT_TRUE(std::isnan(cell.shape.theta));  // equilateral: no axis
    expect_isotropic(cell.stress_discs.tensor, disc_stress, kTight);
    // The boundary stress counts each contact in both cells it borders.
    expect_isotropic(cell.stress_boundary.tensor, 2 * disc_stress, kTight);
    EXPECT_TRUE(std::isnan(cell.stress.theta));
    EXPECT_NEAR(cell.stress.h, 0, kTight);
    EXPECT_TRUE(std::isnan(cell.dtheta));
  }
  expect_isotropic(d.measures.system_stress, disc_stress, kTight);
  expect_isotropic(d.measures.system_stress_backbone, disc_stress, kTight);
  // Every cell borders three others.
  std::vector<int> neighbours(d.measures.cells.size(), 0);
  for (const auto& [a_cell, b_cell] : d.measures.cell_neighbours) {
    EXPECT_NE(a_cell, b_cell);
    ++neighbours[a_cell];
    ++neighbours[b_cell];
  }
  for (int count : neighbours) EXPECT_EQ(count, 3);
}

TEST(SquareLattice, CoCircularCentresGiveSquareCells) {
  const double a = 0.99, r = 0.5, fn = 2 * r - a;
  const io::Packing p = square_lattice(5, 4, a, r);
  const CellDecomposition d = analyse(p);
  const std::size_t n = p.discs.size();
  EXPECT_EQ(d.network.edges.size(), 2 * n);
  ASSERT_EQ(d.measures.cells.size(), n);
  EXPECT_EQ(d.measures.order_histogram.at(4), n);
  EXPECT_DOUBLE_EQ(d.measures.z_mean, 4);
  expect_exact_invariants(d);
  for (const DiscMeasures& disc : d.measures.discs) {
    EXPECT_EQ(disc.z, 4);
    EXPECT_NEAR(disc.area, a * a, kTight);
    expect_isotropic(disc.stress, fn / a, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_EQ(cell.order, 4u);
    EXPECT_NEAR(cell.area, a * a, kTight);
    EXPECT_TRUE(std::isnan(cell.shape_centres.theta));
    EXPECT_TRUE(std::isnan(cell.shape_contacts.theta));
    expect_isotropic(cell.stress_boundary.tensor, 2 * fn / a, kTight);
  }
}

}  // namespace
}  // namespace cellstress::geometry
