// Bounded packings (METHOD.md section 8): free outlines, walls, gravity,
// a box periodic in one direction, Hertzian overlaps. The hand-made
// packings are read from data/handmade (answers derived in its README.md
// and in the comment above each test); the random shear cell and the Hertz
// cases are built here.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/geometry/write_cell_tables.hpp"
#include "cellstress/geometry/write_svg.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/read_packing.hpp"
#include "lattices.hpp"

namespace cellstress::geometry {
namespace {

constexpr double kTight = 1e-12;

io::Packing read_handmade(const std::string& name) {
  return io::read_packing_file(std::string(CELLSTRESS_HANDMADE_DIR) + "/" + name + ".packing", io::ReadOptions{});
}

io::Packing bounded_box(double lx, double ly, bool periodic_x, bool periodic_y) {
  io::Packing p;
  p.box = mechanics::Box(lx, ly, 0, periodic_x, periodic_y);
  p.metadata.emplace_back("kn", "1");
  return p;
}

void add_disc(io::Packing& p, double x, double y, double r) {
  io::Disc d;
  d.id = static_cast<std::int64_t>(p.discs.size());
  d.x = x;
  d.y = y;
  d.r = r;
  d.line = 100 + static_cast<long>(p.discs.size());
  p.discs.push_back(d);
}

void add_wall(io::Packing& p, io::BoxFace face) {
  io::Wall w;
  w.face = face;
  p.walls.push_back(w);
}

Eigen::Matrix2d diagonal(double xx, double yy) { return Eigen::Vector2d(xx, yy).asDiagonal(); }

void expect_isotropic(const Eigen::Matrix2d& s, double value, double tolerance) {
  EXPECT_NEAR(s(0, 0), value, tolerance);
  EXPECT_NEAR(s(1, 1), value, tolerance);
  EXPECT_NEAR(s(0, 1), 0, tolerance);
  EXPECT_NEAR(s(1, 0), 0, tolerance);
}

void expect_plane_invariants(const CellDecomposition& d) {
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler_expected, 2);
  EXPECT_EQ(inv.euler, 2);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
}

// hexagonal_patch_open: 19 discs (two rings around a centre), spacing a,
// radius r, overlaps 2r - a (kn = 1), in a bounded box without walls.
// Faces: 24 equilateral triangles of area sqrt(3)/4 a^2 (6 n^2 for n = 2
// rings) and the outer face, of order 12 (the outer ring). V = 19, F = 25,
// so E = 42 and V - E + F = 2 = 1 + C; the orders add up to 24 * 3 + 12 =
// 84 = 2E. The 12 discs of the outer ring lie on the outer face (no area);
// the 7 others see the perfect lattice: area sqrt(3)/2 a^2, stress
// sqrt(3) fn / a. The 6 triangles around the centre have only those discs;
// the 18 others have an outline disc and no disc-weighted stress. Every
// triangle's boundary stress is 2 sqrt(3) fn / a (its three contacts,
// sum n (x) n = 3/2 I, over its area). The region the disc areas tile is the
// 24 triangles, 6 sqrt(3) a^2. Nothing holds the outline: a corner disc
// (z = 3, contacts 60 degrees apart) feels 2 fn outwards, the largest net
// force (an edge disc, z = 4, feels sqrt(3) fn).
TEST(BoundedPacking, HexagonalPatchWithAFreeOutline) {
  const double a = 0.99, r = 0.5, fn = 2 * r - a;
  const io::Packing p = read_handmade("hexagonal_patch_open");
  ASSERT_EQ(p.discs.size(), 19u);
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_TRUE(p.walls.empty());
  const CellDecomposition d = analyse_packing(p, Options{});
  expect_plane_invariants(d);
  const Measures& m = d.measures;
  EXPECT_EQ(d.backbone.n_discs, 19u);
  EXPECT_EQ(d.network.edges.size(), 42u);
  ASSERT_EQ(m.cells.size(), 25u);
  EXPECT_EQ(m.n_open_cells, 1u);
  EXPECT_EQ(m.n_wall_cells, 0u);
  EXPECT_EQ(m.order_histogram, (std::map<std::size_t, std::size_t>{{3, 24}}));
  EXPECT_EQ(m.n_outline_discs, 12u);
  EXPECT_NEAR(m.invariants.region_area, 6 * std::sqrt(3.0) * a * a, kTight);
  EXPECT_NEAR(m.invariants.max_net_force_ratio, 2, 1e-12);
  std::size_t with_disc_stress = 0;
  for (const CellMeasures& cell : m.cells) {
    if (cell.kind == CellKind::open) {
      EXPECT_EQ(cell.order, 12u);
      EXPECT_TRUE(std::isnan(cell.area));
      EXPECT_TRUE(std::isnan(cell.stress_discs.xx));
      EXPECT_TRUE(std::isnan(cell.stress_boundary.xx));
      EXPECT_TRUE(std::isnan(cell.shape_centres.aspect));
      continue;
    }
    EXPECT_EQ(cell.kind, CellKind::interior);
    EXPECT_EQ(cell.order, 3u);
    EXPECT_NEAR(cell.area, std::sqrt(3.0) / 4 * a * a, kTight);
    expect_isotropic(principal_stress(cell.stress_boundary).tensor, 2 * std::sqrt(3.0) * fn / a, kTight);
    if (!std::isnan(cell.stress_discs.xx)) {
      ++with_disc_stress;
      expect_isotropic(principal_stress(cell.stress_discs).tensor, std::sqrt(3.0) * fn / a, kTight);
    }
  }
  EXPECT_EQ(with_disc_stress, 6u);
  // The tables: the outer face's row lists the outer ring, whose discs are flagged.
  const io::CellTablesSource tables = cell_tables_source(p, d);
  std::vector<io::CellRow> rows(tables.n_cells);
  tables.cells(0, tables.n_cells, rows);
  std::size_t open_rows = 0;
  for (const io::CellRow& row : rows)
    if (row.kind == io::CellKind::open) {
      ++open_rows;
      EXPECT_EQ(row.discs.size(), 12u);
      EXPECT_TRUE(std::isnan(row.area));
      EXPECT_TRUE(std::isnan(row.h));
    }
  EXPECT_EQ(open_rows, 1u);
  std::vector<io::DiscRow> disc_rows(tables.n_discs);
  tables.discs(0, tables.n_discs, disc_rows);
  std::size_t outline_rows = 0;
  for (const io::DiscRow& row : disc_rows) outline_rows += row.outline;
  EXPECT_EQ(outline_rows, 12u);
  EXPECT_EQ(tables.summary.n_open_cells, 1u);
  EXPECT_EQ(tables.summary.n_outline_discs, 12u);
  EXPECT_EQ(tables.summary.euler_expected, 2);
  EXPECT_FALSE(tables.summary.periodic_x);
  EXPECT_FALSE(tables.summary.wall_forces.has_value());
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const DiscMeasures& disc = m.discs[g];
    const double distance = std::hypot(p.discs[g].x - 5, p.discs[g].y - 5);
    const bool outer_ring = distance > 1.5 * a;
    EXPECT_EQ(disc.outline, outer_ring) << "disc " << g;
    EXPECT_EQ(disc.z, outer_ring ? (distance > 1.9 * a ? 3 : 4) : 6);
    if (outer_ring) {
      EXPECT_TRUE(std::isnan(disc.area));
      EXPECT_TRUE(std::isnan(disc.stress()(0, 0)));
    } else {
      EXPECT_NEAR(disc.area, std::sqrt(3.0) / 2 * a * a, kTight);
      expect_isotropic(disc.stress(), std::sqrt(3.0) * fn / a, kTight);
    }
  }
}

// square_between_walls: a square lattice of nx x ny = 4 x 3 discs, spacing
// a along x (periodic) and y, radius r, between walls at y = 0 and y = ly,
// each row touching its wall with the overlap of the disc contacts,
// fn = 2r - a (kn = 1), so that every disc balances. Rows at y0 + k a,
// y0 = r - fn.
// Plane graph: V = nx ny + 2 nx (a touching point per wall disc), E = nx ny
// (along x) + nx (ny - 1) (along y) + 2 nx (wall contacts) + 2 nx (wall
// segments, closing through the image along x), F = nx (ny - 1) squares
// + 2 nx wall cells + 2 open faces: V - E + F = 2. Every measured cell has
// order 4.
// A wall cell is the rectangle of two wall discs and their touching points,
// a x r, order 4 (aspect a/r, major axis along x). Its centre is the mean
// of its disc contact (x + a/2, y0) and its touching points (x, y0 - r),
// (x + a, y0 - r): 2r/3 below the discs' centres. A wall disc's area: the upper half a^2/2 as in the
// lattice, the lower half the pentagon of its horizontal contacts, the two
// wall cell centres and its touching point, a (r + 2r/3)/2: A_w = a^2/2 +
// 5 a r/6. The triangle between a wall segment and its cell centre (base a,
// height r/3) belongs to no disc: 2 (5 a r/12) + a r/6 = a r, the wall
// cell. A wall disc's moment: a fn along x, (a/2) fn + r fn along y (its
// arm to the wall is r): its stress diag(a fn, (a/2 + r) fn) / A_w, which
// is the wall cell's disc stress too. The wall cell's boundary stress: its
// disc contact a fn along x, its two wall contacts r fn each along y, over
// a r. The region: lx (ly + 2 fn), between the two walls' touching points.
// Three files: positions only (forces from the overlaps), every force
// listed (0.01), and the disc forces listed without the wall forces (then
// from each wall disc's balance).
class SquareLatticeBetweenWalls : public ::testing::TestWithParam<std::string> {};

TEST_P(SquareLatticeBetweenWalls, HasItsKnownWallCellsAndStresses) {
  const int nx = 4, ny = 3;
  const double a = 0.99, r = 0.5, fn = 2 * r - a, y0 = r - fn;
  const std::string source = GetParam();
  const std::map<std::string, std::string> file{{"overlap", "square_between_walls"},
                                                {"listed", "square_between_walls_loaded"},
                                                {"balance", "square_between_walls_disc_forces"}};
  const io::Packing p = read_handmade(file.at(source));
  ASSERT_EQ(p.discs.size(), static_cast<std::size_t>(nx * ny));
  const double lx = p.box.lx(), ly = p.box.ly();
  EXPECT_NEAR(lx, nx * a, kTight);
  EXPECT_NEAR(ly, 2 * y0 + (ny - 1) * a, kTight);
  const CellDecomposition d = analyse_packing(p, Options{});
  EXPECT_EQ(d.walls.forces, source == "overlap"   ? WallForces::overlap
                            : source == "listed" ? WallForces::listed
                                                 : WallForces::balance);
  EXPECT_EQ(d.network.from_overlaps, source == "overlap");
  expect_plane_invariants(d);
  const Measures& m = d.measures;
  EXPECT_EQ(d.backbone.n_discs, static_cast<std::size_t>(nx * ny));
  EXPECT_EQ(d.graph.wall_vertices.size(), static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(d.graph.embedded.size(), static_cast<std::size_t>(2 * nx * ny + 3 * nx));
  ASSERT_EQ(m.cells.size(), static_cast<std::size_t>(nx * ny + nx + 2));
  EXPECT_EQ(m.n_open_cells, 2u);
  EXPECT_EQ(m.n_wall_cells, static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(m.order_histogram, (std::map<std::size_t, std::size_t>{{4, nx * (ny - 1) + 2 * nx}}));
  EXPECT_EQ(m.n_outline_discs, 0u);
  EXPECT_NEAR(m.invariants.region_area, lx * (ly + 2 * fn), 1e-12 * lx * ly);
  EXPECT_LT(m.invariants.virial_sum_residual, 1e-12);
  EXPECT_LT(m.invariants.max_net_force_ratio, 1e-12);
  for (const WallContactEdge& w : d.walls.contacts) EXPECT_NEAR(w.force.norm(), fn, 1e-14);
  // The system stress, disc contacts only: 3 rows of 4 along x, 2 x 4 along y, a fn each.
  EXPECT_LT((m.system_stress - diagonal(12 * a * fn, 8 * a * fn) / (lx * ly)).norm(), kTight);
  // A wall cell's row lists its two discs (its touching points have no id).
  const io::CellTablesSource tables = cell_tables_source(p, d);
  std::vector<io::CellRow> rows(tables.n_cells);
  tables.cells(0, tables.n_cells, rows);
  for (const io::CellRow& row : rows)
    if (row.kind == io::CellKind::wall) {
      EXPECT_EQ(row.order, 4);
      EXPECT_EQ(row.discs.size(), 2u);
    }
  EXPECT_EQ(tables.summary.n_wall_cells, static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(tables.summary.n_wall_contacts, static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(*tables.summary.wall_forces, source);
  // The picture draws the wall cells and the wall segments.
  const std::string svg = (std::filesystem::temp_directory_path() / ("bounded_" + source + ".svg")).string();
  write_svg(p, d, svg, SvgFill::order);
  std::ifstream in(svg);
  const std::string picture((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(picture.find("stroke=\"#1f5fbf\""), std::string::npos);
  EXPECT_NE(picture.find("</svg>"), std::string::npos);
  std::filesystem::remove(svg);

  const double wall_area = a * a / 2 + 5 * a * r / 6;
  const Eigen::Matrix2d wall_moment = diagonal(a * fn, (a / 2 + r) * fn);
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const DiscMeasures& disc = m.discs[g];
    const bool at_wall = g < static_cast<std::size_t>(nx) || g >= static_cast<std::size_t>(nx * (ny - 1));
    EXPECT_EQ(disc.z, 4);
    EXPECT_FALSE(disc.outline);
    EXPECT_NEAR(disc.area, at_wall ? wall_area : a * a, kTight) << "disc " << g;
    const Eigen::Matrix2d expected = at_wall ? wall_moment : Eigen::Matrix2d(a * fn * Eigen::Matrix2d::Identity());
    EXPECT_LT((disc.moment - expected).norm(), kTight);
  }
  for (const CellMeasures& cell : m.cells) {
    if (cell.kind == CellKind::open) {
      EXPECT_TRUE(std::isnan(cell.area));
      continue;
    }
    EXPECT_EQ(cell.order, 4u);
    const Eigen::Matrix2d discs = principal_stress(cell.stress_discs).tensor;
    const Eigen::Matrix2d boundary = principal_stress(cell.stress_boundary).tensor;
    if (cell.kind == CellKind::wall) {
      EXPECT_NEAR(cell.area, a * r, kTight);
      EXPECT_LT((discs - wall_moment / wall_area).norm(), kTight);
      EXPECT_NEAR(boundary(0, 0), fn / r, kTight);
      EXPECT_NEAR(boundary(1, 1), 2 * fn / a, kTight);
      EXPECT_NEAR(boundary(0, 1), 0, kTight);
      // Centred between its discs, 2r/3 below their centres.
      const double below = cell.centre.y() < ly / 2 ? y0 - cell.centre.y() : cell.centre.y() - (ly - y0);
      EXPECT_NEAR(below, 2 * r / 3, kTight);
      // Its centre polygon, the rectangle a x r: the major axis along x.
      EXPECT_NEAR(cell.shape_centres.aspect, a / r, kTight);
      EXPECT_NEAR(std::cos(2 * cell.shape_centres.theta), 1, kTight);
    } else {
      EXPECT_EQ(cell.kind, CellKind::interior);
      EXPECT_NEAR(cell.area, a * a, kTight);
      // Two wall discs and two of the middle row.
      const Eigen::Matrix2d expected =
          (2 * wall_moment + 2 * a * fn * Eigen::Matrix2d::Identity()) / (2 * wall_area + 2 * a * a);
      EXPECT_LT((discs - expected).norm(), kTight);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BoundedPacking, SquareLatticeBetweenWalls, ::testing::Values("overlap", "listed", "balance"));

// hexagonal_between_walls, a shear cell: three rows of nx = 4 discs of the
// triangular lattice (spacing a, radius r, overlaps fn = 2r - a, kn = 1)
// between a floor and a ceiling, periodic in x, the middle row moved by
// a/2. Each wall row overlaps its wall by dw = sqrt(3) fn: the wall's force
// sqrt(3) fn holds the two diagonal contacts (fn each at 60 degrees from
// the wall), so every disc balances.
// Plane graph: V = 12 + 8 touching points; E = 12 (along x) + 16
// (diagonal) + 8 wall contacts + 8 wall segments = 44; F = 16 triangles +
// 8 wall cells + 2 open faces; V - E + F = 2; orders 16 * 3 + 8 * 4 + 2 *
// 4 (an open face runs along a wall's 4 segments) = 88 = 2E.
// The wall cells are those of the square lattice (a x r, centre 2r/3 below
// the discs, aspect a/r along x). A wall disc: the upper half of the
// lattice's hexagon, sqrt(3)/4 a^2, and the pentagon below, 5 a r/6:
// A_w = sqrt(3)/4 a^2 + 5 a r/6; the middle discs the lattice's A_i = sqrt(3)/2 a^2. Moments
// (sum of arm (x) force, arms a/2 and r): a middle disc's six contacts
// (3/2) a fn I; a wall disc's two along x a fn xx, two diagonals
// (a/2) fn diag(1/2, 3/2), its wall r sqrt(3) fn yy: M_w = fn diag(5a/4,
// 3a/4 + sqrt(3) r). A wall cell's disc stress M_w / A_w, its boundary
// stress diag(a fn / (a r), 2 r sqrt(3) fn / (a r)). A triangle has area
// sqrt(3)/4 a^2 and boundary stress 2 sqrt(3) fn / a I; its disc stress is
// (2 M_w + M_i) / (2 A_w + A_i) for the 8 with two wall discs and
// (M_w + 2 M_i) / (A_w + 2 A_i) for the 8 with one.
// The sum rule: sum_g M^g = 4 M_i + 8 M_w = fn diag(16 a, 12 a + 8 sqrt(3)
// r); on the other side the walls give 4 sqrt(3) fn (ly + 2 dw) = fn (12 a
// + 8 sqrt(3) r) along yy (ly + 2 dw = 2 r + sqrt(3) a), the 3 contacts
// along x through the image (lx = 4a) 3 lx fn, the 2 diagonals through it
// 2 lx fn/2: 16 a fn along xx. The region: lx (ly + 2 dw).
TEST(BoundedPacking, HexagonalShearCellPeriodicInXWalledInY) {
  const int nx = 4;
  const double a = 0.99, r = 0.5, fn = 2 * r - a, dw = std::sqrt(3.0) * fn, y0 = r - dw;
  const io::Packing p = read_handmade("hexagonal_between_walls");
  ASSERT_EQ(p.discs.size(), static_cast<std::size_t>(3 * nx));
  EXPECT_TRUE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  const double lx = p.box.lx(), ly = p.box.ly();
  EXPECT_NEAR(lx, nx * a, kTight);
  EXPECT_NEAR(ly, 2 * y0 + std::sqrt(3.0) * a, kTight);
  const CellDecomposition d = analyse_packing(p, Options{});
  EXPECT_EQ(d.walls.forces, WallForces::overlap);
  expect_plane_invariants(d);
  const Measures& m = d.measures;
  EXPECT_EQ(d.backbone.n_discs, static_cast<std::size_t>(3 * nx));
  EXPECT_EQ(d.network.edges.size(), static_cast<std::size_t>(7 * nx));
  ASSERT_EQ(d.walls.contacts.size(), static_cast<std::size_t>(2 * nx));
  for (const WallContactEdge& w : d.walls.contacts) {
    EXPECT_NEAR(w.force.x(), 0, kTight);
    EXPECT_NEAR(std::abs(w.force.y()), std::sqrt(3.0) * fn, kTight);
  }
  ASSERT_EQ(m.cells.size(), static_cast<std::size_t>(4 * nx + 2 * nx + 2));
  EXPECT_EQ(m.n_open_cells, 2u);
  EXPECT_EQ(m.n_wall_cells, static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(m.order_histogram, (std::map<std::size_t, std::size_t>{{3, 4 * nx}, {4, 2 * nx}}));
  EXPECT_EQ(m.invariants.sum_order, 88u);
  EXPECT_EQ(m.n_outline_discs, 0u);
  EXPECT_NEAR(m.invariants.region_area, lx * (ly + 2 * dw), 1e-12 * lx * ly);
  EXPECT_LT(m.invariants.virial_sum_residual, 1e-12);
  EXPECT_LT(m.invariants.max_net_force_ratio, 1e-12);
  // The system stress, disc contacts only: 12 along x (a fn xx each), 16
  // diagonals ((a fn / 4) xx, (3 a fn / 4) yy each).
  EXPECT_LT((m.system_stress - diagonal(16 * a * fn, 12 * a * fn) / (lx * ly)).norm(), kTight);

  const double middle_area = std::sqrt(3.0) / 2 * a * a, wall_area = std::sqrt(3.0) / 4 * a * a + 5 * a * r / 6;
  const Eigen::Matrix2d middle_moment = 1.5 * a * fn * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d wall_moment = diagonal(1.25 * a * fn, (0.75 * a + std::sqrt(3.0) * r) * fn);
  Eigen::Matrix2d moment_sum = Eigen::Matrix2d::Zero();
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const DiscMeasures& disc = m.discs[g];
    const bool at_wall = g < static_cast<std::size_t>(nx) || g >= static_cast<std::size_t>(2 * nx);
    EXPECT_EQ(disc.z, at_wall ? 5 : 6) << "disc " << g;
    EXPECT_FALSE(disc.outline);
    EXPECT_NEAR(disc.area, at_wall ? wall_area : middle_area, kTight) << "disc " << g;
    EXPECT_LT((disc.moment - (at_wall ? wall_moment : middle_moment)).norm(), kTight) << "disc " << g;
    moment_sum += disc.moment;
  }
  EXPECT_LT((moment_sum - diagonal(16 * a * fn, (12 * a + 8 * std::sqrt(3.0) * r) * fn)).norm(), kTight);
  const Eigen::Matrix2d two_wall_discs = (2 * wall_moment + middle_moment) / (2 * wall_area + middle_area);
  const Eigen::Matrix2d one_wall_disc = (wall_moment + 2 * middle_moment) / (wall_area + 2 * middle_area);
  std::size_t with_two = 0, with_one = 0;
  for (const CellMeasures& cell : m.cells) {
    if (cell.kind == CellKind::open) {
      EXPECT_TRUE(std::isnan(cell.area));
      continue;
    }
    const Eigen::Matrix2d discs = principal_stress(cell.stress_discs).tensor;
    const Eigen::Matrix2d boundary = principal_stress(cell.stress_boundary).tensor;
    if (cell.kind == CellKind::wall) {
      EXPECT_EQ(cell.order, 4u);
      EXPECT_NEAR(cell.area, a * r, kTight);
      EXPECT_LT((discs - wall_moment / wall_area).norm(), kTight);
      EXPECT_NEAR(boundary(0, 0), fn / r, kTight);
      EXPECT_NEAR(boundary(1, 1), 2 * std::sqrt(3.0) * fn / a, kTight);
      EXPECT_NEAR(boundary(0, 1), 0, kTight);
      const double below = cell.centre.y() < ly / 2 ? y0 - cell.centre.y() : cell.centre.y() - (ly - y0);
      EXPECT_NEAR(below, 2 * r / 3, kTight);
      // Its centre polygon, the rectangle a x r: the major axis along x.
      EXPECT_NEAR(cell.shape_centres.aspect, a / r, kTight);
      EXPECT_NEAR(std::cos(2 * cell.shape_centres.theta), 1, kTight);
      continue;
    }
    EXPECT_EQ(cell.kind, CellKind::interior);
    EXPECT_EQ(cell.order, 3u);
    EXPECT_NEAR(cell.area, std::sqrt(3.0) / 4 * a * a, kTight);
    expect_isotropic(boundary, 2 * std::sqrt(3.0) * fn / a, kTight);
    with_two += (discs - two_wall_discs).norm() < kTight;
    with_one += (discs - one_wall_disc).norm() < kTight;
  }
  EXPECT_EQ(with_two, static_cast<std::size_t>(2 * nx));
  EXPECT_EQ(with_one, static_cast<std::size_t>(2 * nx));
}

// column_under_gravity: three discs of mass 1 and radius r stacked on a
// floor under gravity (0, -1), touching (no overlap), their contacts listed:
// the top pair carries 1, the lower pair 2, and the floor's force that
// closes the bottom disc's balance is 3 (up), at the touching point (x, 0).
// The moments -sum l (x) f along yy: the top disc r * 1, the middle r * 1 +
// r * 2, the bottom r * 2 + r * 3; 4.5 in all for r = 0.5, nothing else.
// The sum rule: -c (x) f_wall - sum_g x^g (x) b^g has yy 0 + (r + 3r + 5r)
// = 4.5 and xy -3 x + 3 x = 0. The top disc has one contact: rattler
// threshold 1. Every disc is on the outer face (the graph is a tree). The
// system stress sums the disc contacts only: |d| f = 1 * 2 + 1 * 1 over the
// box's 36.
// column_under_gravity_weights: the same with the weights listed as body
// forces (0, -1) and no masses.
TEST(BoundedPacking, ColumnUnderGravityOnAFloor) {
  const double r = 0.5;
  const io::Packing p = read_handmade("column_under_gravity");
  ASSERT_EQ(p.discs.size(), 3u);
  for (const io::Disc& disc : p.discs) EXPECT_EQ(disc.mass, 1.0);
  ASSERT_TRUE(p.has_forces);
  EXPECT_FALSE(p.has_wall_forces);
  Options options;
  options.rattler_threshold = 1;
  options.gravity = mechanics::Vector2{0, -1};

  const auto check = [&](const CellDecomposition& d) {
    ASSERT_EQ(d.walls.forces, WallForces::balance);
    ASSERT_EQ(d.walls.contacts.size(), 1u);
    EXPECT_EQ(d.walls.contacts[0].disc, 0u);
    EXPECT_NEAR(d.walls.contacts[0].force.x(), 0, kTight);
    EXPECT_NEAR(d.walls.contacts[0].force.y(), 3, kTight);
    EXPECT_NEAR(d.walls.contacts[0].point.y(), 0, kTight);
    EXPECT_EQ(d.force_balance, ForceBalance::balanced);
    const Measures& m = d.measures;
    EXPECT_EQ(m.invariants.euler, 2);
    EXPECT_EQ(m.invariants.sum_order, 6u);
    EXPECT_EQ(m.n_open_cells, 1u);
    EXPECT_EQ(m.n_outline_discs, 3u);
    EXPECT_LT(m.invariants.max_net_force_ratio, kTight);
    EXPECT_LT(m.invariants.virial_sum_residual, kTight);
    Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
    for (const DiscMeasures& disc : m.discs) sum += disc.moment;
    EXPECT_NEAR(sum(1, 1), 4.5, kTight);
    EXPECT_NEAR(sum(0, 1), 0, kTight);
    EXPECT_NEAR(sum(0, 0), 0, kTight);
    EXPECT_NEAR(m.discs[0].moment(1, 1), 2.5, kTight);
    EXPECT_EQ(m.discs[0].z, 2);
    EXPECT_EQ(m.discs[2].z, 1);
    // The system stress, disc contacts only: (1 * 2 + 1 * 1) / (6 * 6) along yy.
    EXPECT_NEAR(m.system_stress(1, 1), 1.0 / 12, kTight);
    EXPECT_NEAR(m.system_stress(0, 0), 0, kTight);
  };
  check(analyse_packing(p, options));

  // The masses from a density, or the weights as listed body forces: the same.
  io::Packing without_masses = p;
  for (io::Disc& disc : without_masses.discs) disc.mass = 0;
  EXPECT_THROW(analyse_packing(without_masses, options), io::InputError);
  Options with_density = options;
  with_density.density = 1 / (M_PI * r * r);
  check(analyse_packing(without_masses, with_density));
  const io::Packing weights = read_handmade("column_under_gravity_weights");
  ASSERT_EQ(weights.body_forces.size(), 3u);
  for (const io::Disc& disc : weights.discs) EXPECT_EQ(disc.mass, 0.0);
  Options no_gravity = options;
  no_gravity.gravity.reset();
  check(analyse_packing(weights, no_gravity));

  // Without its weight the column does not balance: the wall force closes
  // the bottom disc, the others are refused with a hint.
  try {
    analyse_packing(p, no_gravity);
    FAIL() << "an unbalanced column accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--gravity"), std::string::npos) << e.what();
  }
}

// A random shear cell: periodic in x, walls at y = 0 and y = ly, jittered
// discs of many radii (three seeds), forces from overlaps: the disorder the
// hand-made shear cell lacks. The plane invariants hold, both walls carry
// cells, the two open faces lie beyond the walls, and no interior cell
// meets a wall.
TEST(BoundedPacking, RandomShearCellPeriodicInXWalledInY) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const io::Packing jittered = testing::jittered_packing(20, 16, 0.06, 0.47, 0.57, seed);
    io::Packing p = bounded_box(jittered.box.lx(), jittered.box.ly() - std::sqrt(3.0) / 2 + 0.9, true, false);
    p.discs = jittered.discs;
    // Rows 0 to 15, the discs of row 0 wrapped to the top brought back, 0.45 above the floor.
    for (io::Disc& disc : p.discs) disc.y += (disc.y > jittered.box.ly() - 0.5 ? -jittered.box.ly() : 0) + 0.45;
    add_wall(p, io::BoxFace::ylo);
    add_wall(p, io::BoxFace::yhi);
    const CellDecomposition d = analyse_packing(p, Options{});
    expect_plane_invariants(d);
    const Measures& m = d.measures;
    EXPECT_EQ(m.n_open_cells, 2u);
    EXPECT_GT(m.n_wall_cells, 10u);
    EXPECT_EQ(m.n_outline_discs, 0u);
    EXPECT_EQ(d.walls.forces, WallForces::overlap);
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      bool at_wall = false;
      for (std::size_t w = d.faces.face_start[c]; w < d.faces.face_start[c + 1]; ++w)
        at_wall |= d.graph.is_wall_vertex(d.embedding.source[d.faces.walk[w]]);
      EXPECT_EQ(m.cells[c].kind == CellKind::wall, at_wall && m.cells[c].kind != CellKind::open);
      if (m.cells[c].kind != CellKind::open) {
        EXPECT_GT(m.cells[c].area, 0);
      }
    }
  }
}

// Hertz (METHOD.md 8): fn = kn delta sqrt(delta R), R = ri rj / (ri + rj)
// between discs and R = r against a wall. A disc of radius 0.5 on the floor
// at height 0.49 (delta 0.01) under a disc of radius 0.3 at 0.79 above it
// (delta 0.01, R = 0.15/0.8), and a disc of radius 0.4 beside the upper one
// at 0.69 (delta 0.01, R = 0.12/0.7).
TEST(BoundedPacking, HertzForcesOfTwoAndThreeDiscsByHand) {
  const double kn = 1e3, delta = 0.01;
  io::Packing p = bounded_box(6, 6, false, false);
  add_disc(p, 2, 0.49, 0.5);
  add_disc(p, 2, 0.49 + 0.79, 0.3);
  add_wall(p, io::BoxFace::ylo);
  Options options;
  options.kn = kn;
  options.contacts_from_overlaps = true;
  options.contact_law = mechanics::OverlapLaw::hertz;
  options.rattler_threshold = 1;
  {
    const CellDecomposition d = analyse_packing(p, options);
    ASSERT_EQ(d.network.edges.size(), 1u);
    EXPECT_NEAR(d.network.edges[0].force.norm(), kn * delta * std::sqrt(delta * 0.15 / 0.8), 1e-12);
    ASSERT_EQ(d.walls.contacts.size(), 1u);
    EXPECT_NEAR(d.walls.contacts[0].force.y(), kn * delta * std::sqrt(delta * 0.5), 1e-12);
    EXPECT_NEAR(d.walls.contacts[0].force.x(), 0, 1e-15);
  }
  add_disc(p, 2 + 0.69, 0.49 + 0.79, 0.4);
  const CellDecomposition d = analyse_packing(p, options);
  ASSERT_EQ(d.network.edges.size(), 2u);
  for (const ContactEdge& e : d.network.edges) {
    const double big_r = p.discs[e.i].r * p.discs[e.j].r / (p.discs[e.i].r + p.discs[e.j].r);
    EXPECT_NEAR(e.force.norm(), kn * delta * std::sqrt(delta * big_r), 1e-12);
    EXPECT_LT(e.force.dot(e.branch), 0);
  }
  EXPECT_EQ(d.backbone.n_discs, 3u);
  EXPECT_EQ(d.measures.invariants.euler, 2);
}

// Bad input: a wall on a periodic side, a listed wall contact on a disc
// away from its wall (disc 5, of the middle row, 1.48 above the floor).
TEST(BoundedPacking, BadWallsAreRefused) {
  io::Packing p = read_handmade("square_between_walls");
  add_wall(p, io::BoxFace::xlo);
  EXPECT_THROW(analyse_packing(p, Options{}), io::InputError);
  io::Packing listed = read_handmade("square_between_walls_loaded");
  listed.wall_contacts.push_back({5, 0, 0, 1, 7});
  try {
    analyse_packing(listed, Options{});
    FAIL() << "a wall contact far from its wall accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(std::string(e.what()).find("beyond the gap tolerance"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cellstress::geometry
