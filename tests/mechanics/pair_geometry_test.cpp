// Pair geometry on a hand-made pair, and the lanes against the scalar.

#include <gtest/gtest.h>

#include <utility>

#include "bits.hpp"
#include "cellstress/mechanics/pair_geometry.hpp"

using namespace cellstress::mechanics;

// Disc i (r 1.5) at (9, 1) in a 10 x 10 box; disc j (r 1.25) at (0.5, 3)
// touches it through the image (1, 0): d = (1.5, 2), |d| = 2.5, overlap 0.25.
TEST(PairGeometry, BranchNormalTangentOverlapAndArmsOfAPairAcrossTheBoundary) {
  const Box box(10, 10);
  const Vector2 d = branch_vector(box, {9, 1}, {0.5, 3}, Image{1, 0});
  EXPECT_EQ(d.x, 1.5);
  EXPECT_EQ(d.y, 2.0);
  EXPECT_TRUE(overlapping(d.x, d.y, 1.5, 1.25));
  EXPECT_FALSE(overlapping(d.x, d.y, 1.25, 1.25));  // 2.5 exactly: touching is not overlapping
  const PairGeometry g = pair_geometry(d.x, d.y, 1.5, 1.25);
  EXPECT_EQ(g.distance, 2.5);
  EXPECT_DOUBLE_EQ(g.nx, 0.6);
  EXPECT_DOUBLE_EQ(g.ny, 0.8);
  EXPECT_EQ(g.tx, -g.ny);
  EXPECT_EQ(g.ty, g.nx);
  EXPECT_EQ(g.overlap, 0.25);
  EXPECT_EQ(g.arm_i, 1.375);
  EXPECT_EQ(g.arm_j, 1.125);
  // One contact point, seen from both centres.
  EXPECT_DOUBLE_EQ(9 + g.arm_i * g.nx, 10.5 - g.arm_j * g.nx);
  EXPECT_DOUBLE_EQ(1 + g.arm_i * g.ny, 3 - g.arm_j * g.ny);
  EXPECT_DOUBLE_EQ(9 + g.arm_i * g.nx, 9.825);
  EXPECT_DOUBLE_EQ(g.contact_x, 0.825);
  EXPECT_DOUBLE_EQ(g.contact_y, 1.1);
}

TEST(PairGeometry, EveryLaneGivesTheScalarBits) {
  const Vec4 dx{1.5, -0.3, 1e-3, 2.0000001}, dy{2.0, 1.1, -0.7, 1e-9}, ri{1.5, 0.667, 1.333, 1.0},
      rj{1.25, 0.9, 0.667, 1.0000001};
  const PairGeometryOf<Vec4> lanes = pair_geometry(dx, dy, ri, rj);
  for (int l = 0; l < 4; ++l) {
    const PairGeometry g = pair_geometry(dx[l], dy[l], ri[l], rj[l]);
    for (auto [scalar, lane] : {std::pair{g.distance, lanes.distance[l]}, std::pair{g.nx, lanes.nx[l]},
                                std::pair{g.ny, lanes.ny[l]}, std::pair{g.tx, lanes.tx[l]}, std::pair{g.ty, lanes.ty[l]},
                                std::pair{g.overlap, lanes.overlap[l]}, std::pair{g.arm_i, lanes.arm_i[l]},
                                std::pair{g.arm_j, lanes.arm_j[l]}, std::pair{g.contact_x, lanes.contact_x[l]},
                                std::pair{g.contact_y, lanes.contact_y[l]}})
      EXPECT_EQ(bits(scalar), bits(lane)) << "lane " << l;
  }
}
