// A packing made by compress (data/samples/aniso_mu0.5_N1000.packing:
// `compress --protocol aniso --mu 0.5 -N 1000 --seed 1`): METHOD.md's
// invariants and the expected physics of a jammed frictional packing.
#include <gtest/gtest.h>

#include <fstream>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/native_format.hpp"

namespace cellstress::geometry {

TEST(SolverSample, AJammedAnisoPackingSatisfiesEveryInvariant) {
  const std::string path = std::string(CELLSTRESS_SAMPLES_DIR) + "/aniso_mu0.5_N1000.packing";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const io::Packing packing = io::read_native_packing(in, path);
  ASSERT_TRUE(packing.has_forces);
  const CellDecomposition d = analyse_packing(packing, Options{});
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.n_noncontractible_faces, 0u);
  EXPECT_EQ(inv.euler, 0);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
  // Mechanically stable: every backbone disc is in force balance.
  EXPECT_LT(inv.max_net_force_ratio, 1e-3);
  // Frictional isostaticity lies between 3 (mu -> infinity) and 4 (mu -> 0).
  EXPECT_GT(d.measures.z_mean, 3.0);
  EXPECT_LT(d.measures.z_mean, 4.0);
  // ANISO drives yy: the lateral stress is smaller.
  const auto& sigma = d.measures.system_stress_backbone;
  EXPECT_GT(sigma(1, 1), 0);
  EXPECT_LT(sigma(0, 0) / sigma(1, 1), 1.0);
}

}  // namespace cellstress::geometry
