// The normal force of an overlap, by hand.
#include "cellstress/mechanics/overlap_force.hpp"

#include <gtest/gtest.h>

namespace {

using cellstress::mechanics::overlap_normal_force;
using cellstress::mechanics::OverlapLaw;

TEST(OverlapForce, LinearIsStiffnessTimesOverlap) {
  EXPECT_DOUBLE_EQ(overlap_normal_force(OverlapLaw::linear, 1e5, 0.01, 1.0, 0.5), 1000.0);
}

TEST(OverlapForce, HertzIsLammpsGranHertzHistoryAtRest) {
  // Equal discs r = 1: R = 1/2; F = kn delta sqrt(delta R) = 1e5 * 0.01 * sqrt(0.005).
  EXPECT_DOUBLE_EQ(overlap_normal_force(OverlapLaw::hertz, 1e5, 0.01, 1.0, 1.0), 1e3 * std::sqrt(0.005));
  // Radii 0.25 and 0.5 (LAMMPS's pour example): R = 0.125/0.75 = 1/6.
  EXPECT_NEAR(overlap_normal_force(OverlapLaw::hertz, 2e5, 1e-3, 0.25, 0.5), 2e5 * 1e-3 * std::sqrt(1e-3 / 6), 1e-12);
  // F grows as delta^(3/2): doubling the overlap multiplies it by 2 sqrt 2.
  EXPECT_NEAR(overlap_normal_force(OverlapLaw::hertz, 1.0, 0.02, 1.0, 1.0) /
                  overlap_normal_force(OverlapLaw::hertz, 1.0, 0.01, 1.0, 1.0),
              2 * std::sqrt(2.0), 1e-12);
}

}  // namespace
