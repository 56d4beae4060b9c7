// Tilted periodic boxes (METHOD.md section 8): a lattice whose cells are
// known, the same packings in tilted and untilted boxes, and the torus
// invariants where the tilt is no lattice vector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/input_error.hpp"
#include "lattices.hpp"

namespace cellstress::geometry {
namespace {

constexpr double kTight = 1e-12;

void expect_torus_invariants(const io::Packing& p, const CellDecomposition& d) {
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler, 0);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_EQ(inv.n_noncontractible_faces, 0u);
  EXPECT_LT(inv.area_sum_residual, kTight);
  EXPECT_LT(inv.stress_sum_residual, kTight);
  // The cells tile the box too, and each contact borders two cell walks.
  double cell_area = 0;
  Eigen::Matrix2d boundary_sum = Eigen::Matrix2d::Zero();
  for (const CellMeasures& cell : d.measures.cells) {
    EXPECT_GT(cell.area, 0);
    cell_area += cell.area;
    boundary_sum += cell.area * principal_stress(cell.stress_boundary).tensor;
  }
  EXPECT_NEAR(cell_area, p.box.area(), 1e-12 * p.box.area());
  const Eigen::Matrix2d bb = d.measures.system_stress_backbone * p.box.area();
  EXPECT_LT((boundary_sum - (bb + bb.transpose())).norm(), 1e-12 * bb.norm());
}

// What a cell or disc is, up to where it lies: rounded so that equal values
// up to round-off sort together.
using Signature = std::vector<long long>;
long long rounded(double x) { return std::llround(x * 1e9); }
Signature tensor_signature(const Eigen::Matrix2d& s) {
  return {rounded(s(0, 0)), rounded(s(0, 1)), rounded(s(1, 0)), rounded(s(1, 1))};
}
std::multiset<Signature> cell_signatures(const CellDecomposition& d) {
  std::multiset<Signature> out;
  for (const CellMeasures& cell : d.measures.cells) {
    Signature s{cell.order, rounded(cell.area)};
    for (const Eigen::Matrix2d& t :
         {principal_stress(cell.stress_discs).tensor, principal_stress(cell.stress_boundary).tensor}) {
      const Signature ts = tensor_signature(t);
      s.insert(s.end(), ts.begin(), ts.end());
    }
    out.insert(s);
  }
  return out;
}
std::multiset<Signature> disc_signatures(const CellDecomposition& d) {
  std::multiset<Signature> out;
  for (const DiscMeasures& disc : d.measures.discs) {
    Signature s{disc.z, disc.rattler, rounded(disc.area)};
    const Signature ts = tensor_signature(disc.moment);
    s.insert(s.end(), ts.begin(), ts.end());
    out.insert(s);
  }
  return out;
}

// A triangular lattice in a box tilted by half its length (xy = 3a, lx =
// 6a: row 6 is row 0 moved by (3a, ly), a lattice vector), with one site
// left out: as in the untilted box (HexagonalLattice.OneVacancyOpensOneHexagonalCell,
// derivations in data/handmade/README.md), 2N - 6 equilateral triangles of
// area sqrt(3)/4 a^2 and one hexagon of six of them, six discs of z = 5.
// Every contact of the perfect lattice has the overlap 2r - a, so its discs
// carry sigma = sqrt(3) (2r - a)/a I on the area sqrt(3)/2 a^2.
TEST(TiltedBox, HexagonalLatticeWithAVacancyHasItsKnownCells) {
  const int nx = 6, ny = 6;
  const double a = 0.99, r = 0.5;
  const io::Packing full = testing::tilted_hexagonal_lattice(nx, ny, a, r);
  ASSERT_TRUE(full.box.tilted());
  ASSERT_DOUBLE_EQ(full.box.xy(), 3 * a);
  const std::size_t n = full.discs.size();

  const CellDecomposition perfect = analyse_packing(full, Options{});
  expect_torus_invariants(full, perfect);
  EXPECT_EQ(perfect.measures.order_histogram.at(3), 2 * n);
  for (const DiscMeasures& disc : perfect.measures.discs) {
    EXPECT_EQ(disc.z, 6);
    EXPECT_NEAR(disc.area, std::sqrt(3.0) / 2 * a * a, kTight);
    const Eigen::Matrix2d s = disc.stress();
    EXPECT_NEAR(s(0, 0), std::sqrt(3.0) * (2 * r - a) / a, kTight);
    EXPECT_NEAR(s(1, 1), std::sqrt(3.0) * (2 * r - a) / a, kTight);
    EXPECT_NEAR(s(0, 1), 0, kTight);
  }

  const io::Packing vacancy = testing::remove_discs(full, {2 * nx + 2});
  const CellDecomposition d = analyse_packing(vacancy, Options{});
  expect_torus_invariants(vacancy, d);
  EXPECT_EQ(d.backbone.n_discs, n - 1);
  EXPECT_EQ(d.network.edges.size(), 3 * n - 6);
  EXPECT_EQ(d.measures.order_histogram.size(), 2u);
  EXPECT_EQ(d.measures.order_histogram.at(3), 2 * n - 6);
  EXPECT_EQ(d.measures.order_histogram.at(6), 1u);
  int five = 0;
  for (const DiscMeasures& disc : d.measures.discs) five += disc.z == 5;
  EXPECT_EQ(five, 6);
  for (const CellMeasures& cell : d.measures.cells)
    EXPECT_NEAR(cell.area, (cell.order == 6 ? 6 : 1) * std::sqrt(3.0) / 4 * a * a, kTight);

  // The untilted box holds the same lattice with its vacancies placed
  // otherwise, each as far from the next: the same cells and discs.
  const CellDecomposition untilted =
      analyse_packing(testing::remove_discs(testing::hexagonal_lattice(nx, ny, a, r), {2 * nx + 2}), Options{});
  EXPECT_EQ(cell_signatures(d), cell_signatures(untilted));
  EXPECT_EQ(disc_signatures(d), disc_signatures(untilted));
}

// The boundary disc ids of a cell: which cell it is, whatever the box.
std::multiset<std::int64_t> id_set(const io::Packing& p, const CellDecomposition& d, std::size_t c) {
  std::multiset<std::int64_t> ids;
  for (std::size_t g : boundary_discs(d, c)) ids.insert(p.discs[g].id);
  return ids;
}

// A box tilted by a whole multiple of lx is the same torus as the untilted
// one: a random packing in it has the same cells, discs, areas and stresses
// up to round-off, though its discs are wrapped into a parallelogram and
// many contacts and cells cross its faces and corners through other images.
class TiltedByWholeLengths : public ::testing::TestWithParam<int> {};

TEST_P(TiltedByWholeLengths, GivesTheCellsOfTheUntiltedBox) {
  const io::Packing p = testing::jittered_packing(30, 24, 0.06, 0.47, 0.57, 7);
  const double lx = p.box.lx(), ly = p.box.ly();
  const io::Packing tilted = testing::in_box(p, mechanics::Box(lx, ly, GetParam() * lx, true, true));
  const CellDecomposition a = analyse_packing(p, Options{});
  const CellDecomposition b = analyse_packing(tilted, Options{});
  expect_torus_invariants(p, a);
  expect_torus_invariants(tilted, b);
  // Contacts across both pairs of faces of the parallelogram (and, for
  // tilts -lx and 2 lx, through its corner: image (1, 1) or (-1, 1)).
  std::set<std::pair<int, int>> images;
  for (const ContactEdge& e : b.network.edges) images.insert({e.image.x, e.image.y});
  EXPECT_GE(images.size(), 5u);
  EXPECT_TRUE(images.count({1, 0}) + images.count({-1, 0}) > 0);
  EXPECT_TRUE(images.count({0, 1}) + images.count({0, -1}) > 0);

  ASSERT_EQ(a.network.edges.size(), b.network.edges.size());
  ASSERT_EQ(a.measures.cells.size(), b.measures.cells.size());
  EXPECT_EQ(a.measures.order_histogram, b.measures.order_histogram);
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const DiscMeasures& x = a.measures.discs[g];
    const DiscMeasures& y = b.measures.discs[g];
    EXPECT_EQ(x.z, y.z);
    EXPECT_EQ(x.rattler, y.rattler);
    EXPECT_NEAR(x.area, y.area, kTight);
    EXPECT_LT((x.moment - y.moment).norm(), kTight);
  }
  std::map<std::multiset<std::int64_t>, std::size_t> cells;
  for (std::size_t c = 0; c < b.measures.cells.size(); ++c) cells[id_set(tilted, b, c)] = c;
  ASSERT_EQ(cells.size(), b.measures.cells.size());
  for (std::size_t c = 0; c < a.measures.cells.size(); ++c) {
    const auto found = cells.find(id_set(p, a, c));
    ASSERT_NE(found, cells.end());
    const CellMeasures& x = a.measures.cells[c];
    const CellMeasures& y = b.measures.cells[found->second];
    SCOPED_TRACE("cell " + std::to_string(c));
    EXPECT_EQ(x.order, y.order);
    EXPECT_NEAR(x.area, y.area, kTight);
    // The centres are the same point of the torus.
    const Eigen::Vector2d shift = x.centre - y.centre;
    EXPECT_NEAR(shift.x() - lx * std::round(shift.x() / lx), 0, 1e-12 * lx);
    EXPECT_NEAR(shift.y() - ly * std::round(shift.y() / ly), 0, 1e-12 * ly);
    EXPECT_LT((principal_stress(x.stress_discs).tensor - principal_stress(y.stress_discs).tensor).norm(), 1e-12);
    EXPECT_LT((principal_stress(x.stress_boundary).tensor - principal_stress(y.stress_boundary).tensor).norm(), 1e-12);
    EXPECT_NEAR(x.shape_centres.aspect, y.shape_centres.aspect, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(TiltedBox, TiltedByWholeLengths, ::testing::Values(1, -1, 2));

// A tilt that is no lattice vector of anything (xy = 12.3 on 24 rows):
// only the box's own periodicity, and the invariants of the torus hold.
TEST(TiltedBox, AnyTiltKeepsTheTorusInvariants) {
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const io::Packing p = testing::tilted_jittered_packing(30, 24, 12.3, 0.06, 0.47, 0.57, seed);
    const CellDecomposition d = analyse_packing(p, Options{});
    EXPECT_GT(p.discs.size() - d.backbone.n_discs, 0u);
    EXPECT_GE(d.measures.order_histogram.size(), 3u);
    expect_torus_invariants(p, d);
    // Cell centres are wrapped into the parallelogram.
    for (const CellMeasures& cell : d.measures.cells) {
      const mechanics::Vector2 f = p.box.fractional({cell.centre.x(), cell.centre.y()});
      EXPECT_GE(f.x, 0);
      EXPECT_LT(f.x, p.box.lx());
      EXPECT_GE(f.y, 0);
      EXPECT_LT(f.y, p.box.ly());
    }
  }
}

// Two listed contacts that cross each other at the corner of a tilted box,
// where the four corners of the parallelogram are one point of the torus:
// each segment leaves the box through two faces.
TEST(TiltedBox, ContactsCrossingAtTheCornerAreFound) {
  io::Packing p;
  p.box = mechanics::Box(6, 5, 2.5, true, true);
  const double offsets[4][2] = {{-0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}, {0.3, -0.3}};
  std::vector<mechanics::Image> image_of(4);
  for (int k = 0; k < 4; ++k) {
    io::Disc disc;
    disc.id = k;
    disc.r = 0.43;
    const mechanics::WrappedPoint at = p.box.wrap(0.02 + offsets[k][0], 0.01 + offsets[k][1]);
    disc.x = at.position.x;
    disc.y = at.position.y;
    image_of[k] = at.image;
    p.discs.push_back(disc);
  }
  // Contacts 0-1 and 2-3 cross; 0-2 joins them into one backbone.
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{2, 3}, std::pair{0, 2}}) {
    io::Contact c;
    c.i = i;
    c.j = j;
    c.image = image_of[j] - image_of[i];
    c.fx = -(offsets[j][0] - offsets[i][0]);
    c.fy = -(offsets[j][1] - offsets[i][1]);
    c.line = 10 + i + j;
    p.contacts.push_back(c);
  }
  p.has_forces = true;
  Options options;
  options.rattler_threshold = 1;
  options.accept_unbalanced = true;
  try {
    analyse_packing(p, options);
    FAIL() << "crossing contacts accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0-1 (line 11) and 2-3 (line 15) cross"), std::string::npos) << e.what();
  }
  // Without the crossing contact the same discs are a plane graph.
  p.contacts.erase(p.contacts.begin() + 1);
  EXPECT_NO_THROW(analyse_packing(p, options));
}

}  // namespace
}  // namespace cellstress::geometry
