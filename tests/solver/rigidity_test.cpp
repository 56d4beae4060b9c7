// Rank of the equilibrium matrix on networks whose counts are known by hand.

#include "cellstress/solver/rigidity.hpp"

#include <gtest/gtest.h>

#include "lattices.hpp"

using namespace cellstress::solver;

namespace {

RigidityReport analyse(const Engine& e, bool frictionless, int min_contacts = 2) {
  RigidityOptions options;
  options.frictionless = frictionless;
  options.min_contacts = min_contacts;
  return analyse_rigidity(e, options);
}

}  // namespace

// Triangular lattice, n discs, 3n contacts, rigid: only the two global
// translations move it. Frictionless: 2n rows, rank 2n - 2, self-stress
// 3n - (2n - 2) = n + 2. Frictional: 3n rows, 6n columns; rotations are
// locked by the odd cycles, rank 3n - 2, self-stress 3n + 2.
TEST(Rigidity, TriangularLatticeIsRigidWithOrWithoutFriction) {
  const Engine e = lattices::triangular(lattices::settings(0.5), 6, 4, 1e-3);
  const long n = 24;
  const RigidityReport frictionless = analyse(e, true);
  EXPECT_EQ(frictionless.discs, n);
  EXPECT_EQ(frictionless.rattlers, 0);
  EXPECT_EQ(frictionless.contacts, 3 * n);
  EXPECT_EQ(frictionless.dof, 2 * n);
  EXPECT_EQ(frictionless.constraints, 3 * n);
  EXPECT_EQ(frictionless.rank, 2 * n - 2);
  EXPECT_EQ(frictionless.floppy_modes, 0);
  EXPECT_EQ(frictionless.self_stress, n + 2);
  EXPECT_FALSE(frictionless.isostatic);

  const RigidityReport frictional = analyse(e, false);
  EXPECT_EQ(frictional.dof, 3 * n);
  EXPECT_EQ(frictional.constraints, 6 * n);
  EXPECT_EQ(frictional.sliding, 0);
  EXPECT_EQ(frictional.rank, 3 * n - 2);
  EXPECT_EQ(frictional.floppy_modes, 0);
  EXPECT_EQ(frictional.self_stress, 3 * n + 2);
}

// Frictionless square lattice nx by ny: 2n contacts; every row can slide
// along x and every column along y: nx + ny zero modes, of which two are the
// global translations; rank 2n - nx - ny, self-stress nx + ny (one per line).
TEST(Rigidity, FrictionlessSquareLatticeHasARowAndColumnShearModes) {
  const Engine e = lattices::square(lattices::settings(0.5), 5, 4, 1e-3);
  const long n = 20, nx = 5, ny = 4;
  const RigidityReport r = analyse(e, true);
  EXPECT_EQ(r.contacts, 2 * n);
  EXPECT_EQ(r.rank, 2 * n - nx - ny);
  EXPECT_EQ(r.floppy_modes, nx + ny - 2);
  EXPECT_EQ(r.self_stress, nx + ny);
}

// A lone pair is removed as rattlers with the threshold 2. Kept (threshold 1):
// frictional 6 rows, 2 columns of rank 2: 6 - 2 - 2 = 2 floppy modes (the
// relative tangential motion and the common rolling); frictionless 4 rows,
// 1 column: 1 floppy mode (sliding past each other). No self-stress.
TEST(Rigidity, LonePairCounts) {
  const Engine e = lattices::lone_pair(lattices::settings(0.5), 1e-3);
  const RigidityReport removed = analyse(e, false);
  EXPECT_EQ(removed.discs, 0);
  EXPECT_EQ(removed.rattlers, 2);
  EXPECT_FALSE(removed.isostatic);

  const RigidityReport frictional = analyse(e, false, 1);
  EXPECT_EQ(frictional.dof, 6);
  EXPECT_EQ(frictional.constraints, 2);
  EXPECT_EQ(frictional.rank, 2);
  EXPECT_EQ(frictional.floppy_modes, 2);
  EXPECT_EQ(frictional.self_stress, 0);

  const RigidityReport frictionless = analyse(e, true, 1);
  EXPECT_EQ(frictionless.dof, 4);
  EXPECT_EQ(frictionless.rank, 1);
  EXPECT_EQ(frictionless.floppy_modes, 1);
  EXPECT_EQ(frictionless.self_stress, 0);
}
