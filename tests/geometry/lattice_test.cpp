// Lattices whose cells, areas and stresses are known in closed form
// (derivations in data/handmade/README.md).
#include <gtest/gtest.h>

#include <algorithm>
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
    expect_isotropic(disc.stress(), disc_stress, kTight);
    EXPECT_LT(disc.torque_residual, kTight);
    EXPECT_LT(disc.net_force, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    const ChosenMeasures chosen = chosen_measures(cell, d.options);
    EXPECT_EQ(cell.order, 3u);
    EXPECT_TRUE(cell.simple);
    EXPECT_NEAR(cell.area, std::sqrt(3.0) / 4 * a * a, kTight);
    EXPECT_NEAR(chosen.shape.aspect, 1, 1e-9);
    EXPECT_TRUE(std::isnan(chosen.shape.theta));  // equilateral: no axis
    expect_isotropic(principal_stress(cell.stress_discs).tensor, disc_stress, kTight);
    // The boundary stress counts each contact in both cells it borders.
    expect_isotropic(principal_stress(cell.stress_boundary).tensor, 2 * disc_stress, kTight);
    EXPECT_TRUE(std::isnan(chosen.stress.theta));
    EXPECT_NEAR(chosen.stress.h, 0, kTight);
    EXPECT_TRUE(std::isnan(chosen.dtheta));
  }
  expect_isotropic(d.measures.system_stress, disc_stress, kTight);
  expect_isotropic(d.measures.system_stress_backbone, disc_stress, kTight);
  // Every cell borders three others.
  std::vector<int> neighbours(d.measures.cells.size(), 0);
  for (std::size_t k = 0; k < d.embedding.edge_ids.size(); ++k) {
    const auto [a_cell, b_cell] = d.faces.cells_beside(k);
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
    expect_isotropic(disc.stress(), fn / a, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_EQ(cell.order, 4u);
    EXPECT_NEAR(cell.area, a * a, kTight);
    EXPECT_TRUE(std::isnan(cell.shape_centres.theta));
    EXPECT_TRUE(std::isnan(cell.shape_contacts.theta));
    expect_isotropic(principal_stress(cell.stress_boundary).tensor, 2 * fn / a, kTight);
  }
}


// Axial angles are compared modulo pi.
void expect_axial_near(double angle, double expected, double tolerance) {
  EXPECT_NEAR(std::cos(2 * angle), std::cos(2 * expected), tolerance);
  EXPECT_NEAR(std::sin(2 * angle), std::sin(2 * expected), tolerance);
}

std::size_t hexagonal_index(int nx, int i, int j) { return static_cast<std::size_t>(j * nx + i); }

TEST(HexagonalLattice, OneVacancyOpensOneHexagonalCell) {
  const int nx = 6, ny = 6;
  const io::Packing full = hexagonal_lattice(nx, ny, 0.99, 0.5);
  const std::size_t n = full.discs.size();
  const CellDecomposition d = analyse(testing::remove_discs(full, {hexagonal_index(nx, 2, 2)}));
  expect_exact_invariants(d);
  EXPECT_EQ(d.backbone.n_discs, n - 1);
  EXPECT_EQ(d.network.edges.size(), 3 * n - 6);
  EXPECT_EQ(d.measures.order_histogram.at(3), 2 * n - 6);
  EXPECT_EQ(d.measures.order_histogram.at(6), 1u);
  EXPECT_EQ(d.measures.order_histogram.size(), 2u);
  int five = 0;
  for (const DiscMeasures& disc : d.measures.discs) five += disc.z == 5;
  EXPECT_EQ(five, 6);
  for (const CellMeasures& cell : d.measures.cells)
    if (cell.order == 6) {
      EXPECT_NEAR(cell.area, 6 * std::sqrt(3.0) / 4 * 0.99 * 0.99, kTight);
    }
}

TEST(HexagonalLattice, TwoVacanciesApartOrNextToEachOther) {
  const int nx = 8, ny = 8;
  const io::Packing full = hexagonal_lattice(nx, ny, 0.99, 0.5);
  const std::size_t n = full.discs.size();
  const CellDecomposition apart =
      analyse(testing::remove_discs(full, {hexagonal_index(nx, 1, 2), hexagonal_index(nx, 5, 5)}));
  expect_exact_invariants(apart);
  EXPECT_EQ(apart.measures.order_histogram.at(6), 2u);
  EXPECT_EQ(apart.measures.order_histogram.at(3), 2 * n - 12);
  // Neighbours in a row: their two hexagons and the two triangles between
  // them merge into one cell of order 8.
  const CellDecomposition adjacent =
      analyse(testing::remove_discs(full, {hexagonal_index(nx, 3, 3), hexagonal_index(nx, 4, 3)}));
  expect_exact_invariants(adjacent);
  EXPECT_EQ(adjacent.network.edges.size(), 3 * n - 11);
  EXPECT_EQ(adjacent.measures.order_histogram.at(8), 1u);
  EXPECT_EQ(adjacent.measures.order_histogram.at(3), 2 * n - 10);
  EXPECT_EQ(adjacent.measures.order_histogram.size(), 2u);
}

TEST(SquareTriangleTiling, StripsOfSquaresAndTriangles) {
  const int nx = 5, periods = 2;
  const double a = 0.99, r = 0.5, fn = 2 * r - a;
  const io::Packing p = testing::square_triangle_tiling(nx, periods, a, r);
  const CellDecomposition d = analyse(p);
  expect_exact_invariants(d);
  EXPECT_EQ(d.measures.order_histogram.at(3), static_cast<std::size_t>(4 * nx * periods));
  EXPECT_EQ(d.measures.order_histogram.at(4), static_cast<std::size_t>(2 * nx * periods));
  EXPECT_DOUBLE_EQ(d.measures.z_mean, 5);
  const double area = a * a * (0.5 + std::sqrt(3.0) / 4);
  for (const DiscMeasures& disc : d.measures.discs) {
    EXPECT_EQ(disc.z, 5);
    EXPECT_NEAR(disc.area, area, kTight);
    // Two contacts along x, one along y, two at 60 and 120 degrees: the
    // fabric sum n (x) n is 5/2 I, so the disc stress is isotropic.
    expect_isotropic(disc.stress(), 1.25 * a * fn / area, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells)
    EXPECT_NEAR(cell.area, cell.order == 4 ? a * a : std::sqrt(3.0) / 4 * a * a, kTight);
}

// The vacancy of a centred rectangular lattice (rows b apart along x, c
// apart along y, equal radii) is a hexagon whose contact points are its
// edge midpoints (+-3b/4, +-c/2) and (0, +-c): they lie on the ellipse of
// semi-axes sqrt(3) b / 2 along x and c along y. Its triangles have too few
// contact points for a conic and fall back to the centres ellipse.
TEST(CentredRectangularLattice, ConicShapeOfAVacancyAndFallbackForTriangles) {
  const double b = 0.96, c = 0.7, r = 0.5;
  const io::Packing full = testing::centred_rectangular_lattice(6, 4, b, c, r);
  Options options;
  options.cell_shape = CellShape::conic;
  const CellDecomposition d = analyse(testing::remove_discs(full, {2 * 6 + 2}), options);
  ASSERT_EQ(d.measures.order_histogram.at(6), 1u);
  EXPECT_EQ(d.measures.n_cells_conic_fallback, d.measures.order_histogram.at(3));
  EXPECT_EQ(d.measures.n_cells_conic_fallback + 1, d.measures.cells.size());
  for (const CellMeasures& cell : d.measures.cells) {
    const ChosenMeasures chosen = chosen_measures(cell, d.options);
    if (cell.order == 6) {
      ASSERT_TRUE(cell.conic_fitted);
      EXPECT_NEAR(chosen.shape.aspect, std::sqrt(3.0) / 2 * b / c, 1e-12);
      expect_axial_near(chosen.shape.theta, 0, 1e-12);
      // The hexagon is an affine image of a regular one: its conic and both
      // second-moment ellipses are the images of concentric circles.
      EXPECT_NEAR(cell.shape_centres.aspect, chosen.shape.aspect, 1e-12);
      EXPECT_NEAR(cell.shape_contacts.aspect, chosen.shape.aspect, 1e-12);
    } else {
      EXPECT_FALSE(cell.conic_fitted);
      EXPECT_EQ(chosen.shape.aspect, cell.shape_centres.aspect);
    }
  }
}

// Isosceles triangles of base b and height c in a rectangular box, loaded
// by overlaps of two sizes: disc stress derived in data/handmade/README.md.
TEST(CentredRectangularLattice, LoadedLatticeMatchesTheHandDerivation) {
  const double b = 0.96, c = 0.7, r = 0.5;
  const io::Packing p = testing::centred_rectangular_lattice(6, 4, b, c, r);
  const CellDecomposition d = analyse(p);
  expect_exact_invariants(d);
  EXPECT_EQ(d.measures.order_histogram.at(3), 2 * p.discs.size());
  const double leg = std::sqrt(b * b / 4 + c * c);
  const double overlap_row = 2 * r - b, overlap_leg = 2 * r - leg;
  const double sxx = (overlap_row + overlap_leg * b / (2 * leg)) / c;
  const double syy = 2 * overlap_leg * c / (leg * b);
  const double h = (syy - sxx) / (syy + sxx);
  for (const DiscMeasures& disc : d.measures.discs) {
    EXPECT_NEAR(disc.area, b * c, kTight);
    EXPECT_NEAR(disc.stress()(0, 0), sxx, kTight);
    EXPECT_NEAR(disc.stress()(1, 1), syy, kTight);
    EXPECT_NEAR(disc.stress()(0, 1), 0, kTight);
    EXPECT_NEAR(disc.stress()(1, 0), 0, kTight);
  }
  const double aspect = b / c * std::sqrt(3.0) / 2;  // sqrt((b^2/24) / (c^2/18))
  for (const CellMeasures& cell : d.measures.cells) {
    const ChosenMeasures chosen = chosen_measures(cell, d.options);
    EXPECT_NEAR(cell.area, b * c / 2, kTight);
    EXPECT_NEAR(cell.shape_centres.aspect, aspect, 1e-12);
    expect_axial_near(cell.shape_centres.theta, 0, 1e-12);
    // Equal discs: the contact points are the edge midpoints, a triangle
    // similar to the centre triangle, with the same axis.
    EXPECT_NEAR(cell.shape_contacts.aspect, aspect, 1e-12);
    expect_axial_near(cell.shape_contacts.theta, 0, 1e-12);
    EXPECT_NEAR(chosen.stress.s1, syy, kTight);
    EXPECT_NEAR(chosen.stress.s2, sxx, kTight);
    EXPECT_NEAR(chosen.stress.h, h, 1e-12);
    expect_axial_near(chosen.stress.theta, M_PI / 2, 1e-12);
    EXPECT_NEAR(std::abs(chosen.dtheta), M_PI / 2, 1e-9);
    EXPECT_GE(chosen.dtheta, -M_PI / 2);
    EXPECT_LT(chosen.dtheta, M_PI / 2);
    EXPECT_NEAR(chosen.tau_over_p, 0, 1e-9);
    EXPECT_NEAR(principal_stress(cell.stress_boundary).tensor(0, 0), 2 * sxx, kTight);
    EXPECT_NEAR(principal_stress(cell.stress_boundary).tensor(1, 1), 2 * syy, kTight);
  }
  EXPECT_NEAR(d.measures.system_stress(0, 0), sxx, kTight);
  EXPECT_NEAR(d.measures.system_stress(1, 1), syy, kTight);
}

TEST(ShiftedLattice, DiscsStraddlingTheBoundaryChangeNothing) {
  const double a = 0.99;
  const CellDecomposition base = analyse(hexagonal_lattice(6, 4, a, 0.5));
  const io::Packing shifted = hexagonal_lattice(6, 4, a, 0.5, 0.37 * a, 0.21 * a);
  int straddling = 0;
  for (const io::Disc& disc : shifted.discs)
    straddling += disc.x < 0.5 || disc.x > shifted.box.lx() - 0.5 || disc.y < 0.5 || disc.y > shifted.box.ly() - 0.5;
  EXPECT_GE(straddling, 8);  // the precondition of this test
  const CellDecomposition d = analyse(shifted);
  expect_exact_invariants(d);
  EXPECT_EQ(d.measures.order_histogram, base.measures.order_histogram);
  for (std::size_t g = 0; g < shifted.discs.size(); ++g) {
    EXPECT_NEAR(d.measures.discs[g].area, base.measures.discs[g].area, kTight);
    EXPECT_NEAR((d.measures.discs[g].stress() - base.measures.discs[g].stress()).norm(), 0, kTight);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_NEAR(cell.area, std::sqrt(3.0) / 4 * a * a, kTight);
    EXPECT_GE(cell.centre.x(), 0);
    EXPECT_LT(cell.centre.x(), shifted.box.lx());
    EXPECT_GE(cell.centre.y(), 0);
    EXPECT_LT(cell.centre.y(), shifted.box.ly());
  }
}

io::Packing single_disc(double lx, double ly) {
  io::Packing p;
  p.metadata.emplace_back("kn", "1");
  p.box = mechanics::Box(lx, ly);
  p.discs.push_back(io::Disc{7, lx / 3, ly / 4, 0.5});
  return p;
}

TEST(SelfContact, OneDiscTouchingItsFourImagesIsOneSquareCell) {
  const double l = 0.99, fn = 1 - l, arm = 0.5 - fn / 2;
  const CellDecomposition d = analyse(single_disc(l, l));
  ASSERT_EQ(d.network.edges.size(), 2u);
  for (const ContactEdge& e : d.network.edges) {
    EXPECT_EQ(e.i, 0u);
    EXPECT_EQ(e.j, 0u);
    EXPECT_EQ(std::abs(e.image.x) + std::abs(e.image.y), 1);
  }
  expect_exact_invariants(d);
  EXPECT_EQ(d.measures.discs[0].z, 4);
  ASSERT_EQ(d.measures.cells.size(), 1u);
  const CellMeasures& cell = d.measures.cells[0];
  EXPECT_EQ(cell.order, 4u);
  EXPECT_FALSE(cell.simple);
  EXPECT_TRUE(cell.contractible);
  EXPECT_NEAR(cell.area, l * l, kTight);
  EXPECT_NEAR(cell.centre.x(), l / 3 + l / 2, kTight);
  EXPECT_NEAR(cell.centre.y(), l / 4 + l / 2, kTight);
  EXPECT_NEAR(d.measures.discs[0].area, l * l, kTight);
  expect_isotropic(d.measures.discs[0].stress(), 2 * arm * fn / (l * l), kTight);
  EXPECT_EQ(d.measures.n_nonsimple_cells, 1u);
  ASSERT_EQ(d.embedding.edge_ids.size(), 2u);
  EXPECT_EQ(d.faces.cells_beside(0), std::make_pair(std::size_t{0}, std::size_t{0}));
}

TEST(SelfContact, TouchingOnlyAlongXLeavesTwoNonContractibleFaces) {
  const CellDecomposition d = analyse(single_disc(0.99, 3.0));
  ASSERT_EQ(d.network.edges.size(), 1u);
  EXPECT_EQ(d.measures.discs[0].z, 2);
  EXPECT_EQ(d.measures.cells.size(), 2u);
  EXPECT_EQ(d.measures.invariants.n_noncontractible_faces, 2u);
  EXPECT_EQ(d.measures.invariants.euler, 2);
  EXPECT_EQ(d.measures.invariants.sum_order, d.measures.invariants.twice_edges);
}

TEST(Cluster, ABackboneThatDoesNotWrapTheBoxHasAnOuterFace) {
  // A disc and its six neighbours, alone in a large box.
  io::Packing p;
  p.metadata.emplace_back("kn", "1");
  p.box = mechanics::Box(20, 20);
  p.discs.push_back(io::Disc{0, 10, 10, 0.5});
  for (int k = 0; k < 6; ++k)
    p.discs.push_back(io::Disc{k + 1, 10 + 0.99 * std::cos(k * M_PI / 3), 10 + 0.99 * std::sin(k * M_PI / 3), 0.5});
  const CellDecomposition d = analyse(p);
  ASSERT_EQ(d.measures.cells.size(), 7u);
  EXPECT_EQ(d.measures.invariants.euler, 2);  // 7 - 12 + 7: the plane, not the torus
  EXPECT_EQ(d.measures.invariants.n_noncontractible_faces, 1u);
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_EQ(cell.contractible, cell.order == 3);
    if (cell.order == 6) {
      EXPECT_NEAR(cell.area, -6 * std::sqrt(3.0) / 4 * 0.99 * 0.99, 1e-12);  // walked clockwise
    }
  }
}

// A small disc in a vacancy, touching one neighbour only: with threshold 1
// it stays, and the hexagonal cell's walk meets its host twice.
TEST(DanglingDisc, CellMeetsItsHostTwiceAndTheWeightingOptionCounts) {
  const int nx = 6;
  const double a = 0.99;
  const io::Packing full = hexagonal_lattice(nx, 6, a, 0.5);
  const std::size_t vacancy = hexagonal_index(nx, 2, 2);
  io::Packing p = testing::remove_discs(full, {vacancy});
  io::Disc small{100, full.discs[vacancy].x + 0.3, full.discs[vacancy].y, 0.25};
  p.discs.push_back(small);
  Options distinct;
  distinct.rattler_threshold = 1;
  Options per_occurrence = distinct;
  per_occurrence.disc_weighting = DiscWeighting::per_occurrence;
  const CellDecomposition d = analyse(p, distinct);
  const CellDecomposition o = analyse(p, per_occurrence);
  const std::size_t dangler = p.discs.size() - 1;
  EXPECT_EQ(d.measures.discs[dangler].z, 1);
  EXPECT_FALSE(d.measures.discs[dangler].rattler);
  EXPECT_EQ(d.measures.discs[dangler].area, 0);  // one contact point and one cell centre
  EXPECT_TRUE(std::isnan(d.measures.discs[dangler].stress()(0, 0)));
  EXPECT_EQ(d.measures.invariants.euler, 0);
  EXPECT_LT(d.measures.invariants.area_sum_residual, kTight);
  ASSERT_EQ(d.measures.order_histogram.at(8), 1u);  // 6 discs + the dangling edge walked both ways
  for (std::size_t c = 0; c < d.measures.cells.size(); ++c) {
    const CellMeasures& cell = d.measures.cells[c];
    if (cell.order != 8) {
      EXPECT_TRUE(cell.simple);
      continue;
    }
    EXPECT_FALSE(cell.simple);
    // The hand-made weighted means over the walk's discs.
    const std::vector<std::size_t> walk = boundary_discs(d, c);
    std::vector<std::size_t> unique = walk;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    EXPECT_EQ(unique.size(), 7u);
    const auto weighted_mean = [&](const std::vector<std::size_t>& discs) {
      Eigen::Matrix2d moment = Eigen::Matrix2d::Zero();
      double area = 0;
      for (std::size_t g : discs) {
        moment += d.measures.discs[g].moment;
        area += d.measures.discs[g].area;
      }
      const Eigen::Matrix2d s = moment / area;
      return Eigen::Matrix2d(0.5 * (s + s.transpose()));
    };
    EXPECT_LT((principal_stress(cell.stress_discs).tensor - weighted_mean(unique)).norm(), kTight);
    EXPECT_LT((principal_stress(o.measures.cells[c].stress_discs).tensor - weighted_mean(walk)).norm(), kTight);
    EXPECT_GT((principal_stress(cell.stress_discs).tensor - principal_stress(o.measures.cells[c].stress_discs).tensor).norm(), 1e-6);
  }
}

TEST(TwoImages, TwoDiscsTouchingThroughTwoImagesHaveTwoEdges) {
  io::Packing p;
  p.metadata.emplace_back("kn", "1");
  p.box = mechanics::Box(2 * 0.99, 3);
  p.discs.push_back(io::Disc{0, 0.2, 1.0, 0.5});
  p.discs.push_back(io::Disc{1, 0.2 + 0.99, 1.0, 0.5});
  const CellDecomposition d = analyse(p);
  ASSERT_EQ(d.network.edges.size(), 2u);
  EXPECT_NE(d.network.edges[0].image.x, d.network.edges[1].image.x);
  EXPECT_EQ(d.measures.discs[0].z, 2);
  EXPECT_EQ(d.measures.discs[1].z, 2);
  EXPECT_EQ(d.measures.invariants.n_noncontractible_faces, 2u);
}

}  // namespace
}  // namespace cellstress::geometry
