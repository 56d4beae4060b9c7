// LAMMPS's own kinds of packing, read end to end (data/lammps/README.md):
// - pour.atoms / pour.contacts: examples/pour/in.pour.2d with its physics
//   unchanged (boundary f fm p, fix wall/gran, gravity, gran/hertz/history,
//   1,000 discs), brought to rest (in.pour.2d);
// - sheared.atoms / sheared.contacts: 60 discs sheared in a triclinic box by
//   fix deform xy erate, at rest (in.sheared).
// Every invariant of METHOD.md sections 3 and 8 must hold, every backbone
// disc balance with gravity and the walls, and the forces cellify takes
// from the overlaps with the Hertz law equal LAMMPS's own.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/read_packing.hpp"

namespace cellstress::geometry {
namespace {

const std::string lammps_dir = CELLSTRESS_LAMMPS_DIR;

io::Packing read(const std::string& name, bool with_contacts, std::vector<std::string> wall_fixes = {}) {
  io::ReadOptions options;
  if (with_contacts) options.contacts_path = lammps_dir + "/" + name + ".contacts";
  options.wall_contact_fixes = std::move(wall_fixes);
  return io::read_packing_file(lammps_dir + "/" + name + ".atoms", options);
}

Options with_gravity() {
  Options options;
  options.gravity = mechanics::Vector2{0.0, -1.0};  // fix gravity 1.0 spherical 0.0 -180.0
  return options;
}

double mean_contact_force(const CellDecomposition& d) {
  double sum = 0;
  for (const ContactEdge& e : d.network.edges) sum += e.force.norm();
  return sum / static_cast<double>(d.network.edges.size());
}

void expect_invariants(const CellDecomposition& d) {
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler, inv.euler_expected);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
  EXPECT_LT(inv.virial_sum_residual, 1e-7);
  EXPECT_LT(inv.max_net_force_ratio, 1e-6);
  EXPECT_EQ(d.force_balance, ForceBalance::balanced);
}

// The pour: walls at x = 0, x = 100 and the floor; the top is open.
TEST(LammpsPour, EveryInvariantHoldsWithWallForcesFromEachDiscsBalance) {
  const io::Packing p = read("pour", true);
  ASSERT_EQ(p.discs.size(), 1000u);
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  ASSERT_EQ(p.walls.size(), 3u);  // f f in x, f in y below; the m face above is open
  const CellDecomposition d = analyse_packing(p, with_gravity());
  expect_invariants(d);
  EXPECT_EQ(d.walls.forces, WallForces::balance);
  EXPECT_EQ(d.measures.invariants.euler_expected, 2);
  const Measures& m = d.measures;
  EXPECT_EQ(m.n_open_cells, 1u);  // the outer face: above the free surface
  EXPECT_GT(m.n_wall_cells, 50u);
  EXPECT_GT(m.n_outline_discs, 50u);
  for (const CellMeasures& cell : m.cells) {
    if (cell.kind == io::CellKind::open) {
      EXPECT_TRUE(std::isnan(cell.area));
      continue;
    }
    EXPECT_GT(cell.area, 0);  // a closed face, walked counterclockwise
    EXPECT_TRUE(cell.contractible);
  }
  for (const DiscMeasures& disc : m.discs)
    if (disc.outline) EXPECT_TRUE(std::isnan(disc.area));
}

// The walls' own per-atom contacts (fix wall/gran ... contacts) give the
// same wall forces as closing each disc's balance: the pile is at rest.
TEST(LammpsPour, ListedWallForcesEqualTheBalanceOfEachDisc) {
  const CellDecomposition listed = analyse_packing(read("pour", true, {"xwalls", "ywalls"}), with_gravity());
  const CellDecomposition balance = analyse_packing(read("pour", true), with_gravity());
  expect_invariants(listed);
  ASSERT_EQ(listed.walls.forces, WallForces::listed);
  std::map<std::pair<std::size_t, std::size_t>, Eigen::Vector2d> by_balance;
  for (const WallContactEdge& w : balance.walls.contacts) by_balance[{w.disc, w.wall}] = w.force;
  ASSERT_EQ(listed.walls.contacts.size(), by_balance.size());
  const double scale = mean_contact_force(listed);
  for (const WallContactEdge& w : listed.walls.contacts) {
    const auto other = by_balance.find({w.disc, w.wall});
    ASSERT_NE(other, by_balance.end()) << "disc " << w.disc;
    EXPECT_LT((w.force - other->second).norm(), 1e-6 * scale) << "disc " << w.disc;
  }
}

// Positions only, with LAMMPS's stiffness and the Hertz law: every contact
// LAMMPS lists, with its normal force (the listed force along the line of
// centres; at rest the damping adds nothing).
TEST(LammpsPour, HertzForcesFromTheOverlapsEqualLammpsNormalForces) {
  Options hertz = with_gravity();
  hertz.contacts_from_overlaps = true;
  hertz.contact_law = mechanics::OverlapLaw::hertz;
  hertz.kn = 4000.0;  // pair_style gran/hertz/history 4000.0 ...
  const CellDecomposition from_overlaps = analyse_packing(read("pour", false), hertz);
  const CellDecomposition listed = analyse_packing(read("pour", true), with_gravity());
  std::map<std::pair<std::size_t, std::size_t>, Eigen::Vector2d> normal_force;
  for (const ContactEdge& e : listed.network.edges) {
    const Eigen::Vector2d n = e.branch.normalized();
    normal_force[std::minmax(e.i, e.j)] = (e.i < e.j ? 1.0 : -1.0) * e.force.dot(n) * n;
  }
  ASSERT_EQ(from_overlaps.network.edges.size(), normal_force.size());
  const double scale = mean_contact_force(listed);
  for (const ContactEdge& e : from_overlaps.network.edges) {
    const auto lammps = normal_force.find(std::minmax(e.i, e.j));
    ASSERT_NE(lammps, normal_force.end()) << e.i << " " << e.j;
    const Eigen::Vector2d mine = (e.i < e.j ? 1.0 : -1.0) * e.force;
    EXPECT_LT((mine - lammps->second).norm(), 1e-6 * scale) << e.i << " " << e.j;
  }
}

// The sheared packing: a triclinic box read with its tilt; on the tilted
// torus Euler is 0 and the disc areas tile lx ly.
TEST(LammpsSheared, TriclinicBoxReadEndToEndWithEveryInvariant) {
  const io::Packing p = read("sheared", true);
  ASSERT_EQ(p.discs.size(), 60u);
  EXPECT_TRUE(p.box.fully_periodic());
  EXPECT_NEAR(p.box.xy(), 0.4 * 14.9, 1e-12);  // fix deform xy erate 0.02 for 20 time units
  const CellDecomposition d = analyse_packing(p, Options{});
  expect_invariants(d);
  EXPECT_EQ(d.measures.invariants.euler, 0);
  EXPECT_EQ(d.measures.invariants.n_noncontractible_faces, 0u);
  EXPECT_NEAR(d.measures.invariants.region_area, p.box.area(), 1e-12 * p.box.area());
}

}  // namespace
}  // namespace cellstress::geometry
