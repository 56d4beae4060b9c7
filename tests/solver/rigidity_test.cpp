// Rank of the equilibrium matrix on networks whose counts are known by hand.

#include "cellstress/solver/rigidity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numeric>

#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/solver/compression.hpp"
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

// On a jammed packing the sparse QR's rank agrees with the rank from a
// dense singular value decomposition of the same matrix, built here
// independently (singular values above 1e-10 of the largest count).
TEST(Rigidity, SparseRankAgreesWithADenseSvdOnAJammedPacking) {
  for (const double mu : {0.5, 10.0}) {
    Params p;
    p.mu = mu;
    p.n_discs = 120;
    p.seed = 4;
    Compression run(p);
    while (run.advance()) {
    }
    ASSERT_EQ(run.state().stop_reason, StopReason::stable);
    const Engine& e = run.engine();
    for (const bool frictionless : {false, true}) {
      const RigidityReport report = analyse(e, frictionless);
      const cellstress::mechanics::Backbone backbone = cellstress::mechanics::find_backbone(e.size(), e.contacts(), 2);
      const int per_disc = frictionless ? 2 : 3;
      std::vector<long> row(e.size(), -1);
      long rows = 0;
      for (std::size_t i = 0; i < e.size(); ++i)
        if (backbone.member[i]) row[i] = rows, rows += per_disc;
      const double rbar = std::accumulate(e.r().begin(), e.r().end(), 0.0) / static_cast<double>(e.size());
      std::vector<Eigen::VectorXd> columns;
      auto column = [&] { return Eigen::VectorXd::Zero(rows).eval(); };
      for (const PairView& pair : e.pairs()) {
        const std::size_t i = pair.i, j = pair.j;
        if (!pair.contact() || !backbone.member[i] || !backbone.member[j]) continue;
        const cellstress::mechanics::Vector2 d = e.branch(pair);
        const double dx = d.x, dy = d.y;
        const double dist = std::hypot(dx, dy), overlap = e.r()[i] + e.r()[j] - dist;
        const Eigen::Vector2d n(dx / dist, dy / dist), t(-n.y(), n.x());
        const double ai = e.r()[i] - overlap / 2, aj = e.r()[j] - overlap / 2;
        const double ft = pair.force.fx * t.x() + pair.force.fy * t.y();
        const bool sliding = std::fabs(ft) >= mu * pair.fn * (1 - 1e-9);
        // force direction on i, torque arm factor
        auto add = [&](const Eigen::Vector2d& f, double torque_i, double torque_j) {
          Eigen::VectorXd c = column();
          c.segment<2>(row[i]) += f;
          c.segment<2>(row[j]) -= f;
          if (!frictionless) c(row[i] + 2) += torque_i / rbar, c(row[j] + 2) += torque_j / rbar;
          columns.push_back(c);
        };
        if (frictionless) {
          add(-n, 0, 0);
        } else if (sliding) {
          const double s = ft > 0 ? mu : -mu;
          add(-n + s * t, ai * s, aj * s);
        } else {
          add(-n, 0, 0);
          add(t, ai, aj);
        }
      }
      Eigen::MatrixXd a(rows, static_cast<long>(columns.size()));
      for (std::size_t c = 0; c < columns.size(); ++c) a.col(static_cast<long>(c)) = columns[c];
      const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
      long rank = 0;
      for (long k = 0; k < sv.size(); ++k) rank += sv(k) > 1e-10 * sv(0);
      EXPECT_EQ(report.dof, rows);
      EXPECT_EQ(report.constraints, static_cast<long>(columns.size()));
      EXPECT_EQ(report.rank, rank) << "mu " << mu << (frictionless ? " frictionless" : " frictional");
      std::printf("mu %g %s: rank %ld of %ld x %ld, smallest kept singular value %.2e, next %.2e\n", mu,
                  frictionless ? "frictionless" : "frictional", rank, a.rows(), a.cols(), sv(rank - 1),
                  rank < sv.size() ? sv(rank) : 0.0);
    }
  }
}
