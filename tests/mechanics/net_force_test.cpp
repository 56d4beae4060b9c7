// The backbone's equilibrium residual on hand-made numbers.

#include <gtest/gtest.h>

#include <cmath>

#include "cellstress/mechanics/net_force.hpp"

using namespace cellstress::mechanics;

// Triangle 0-1-2 plus a rattler 3 hanging on disc 2: only backbone discs
// and backbone contacts enter.
TEST(NetForce, MaxOverBackboneDiscsOverMeanOverBackboneContacts) {
  const std::vector<DiscPair> contacts{{0, 1}, {1, 2}, {2, 0}, {2, 3}};
  const Backbone b = find_backbone(4, contacts, 2);
  ASSERT_EQ(b.n_discs, 3u);
  const std::vector<double> net_force{0.5, 2.0, 1.0, 100.0};      // the rattler's 100 is not read
  const std::vector<double> contact_force{4.0, 6.0, 8.0, 1000.0};  // nor the rattler's contact
  EXPECT_DOUBLE_EQ(max_net_force_over_mean_force_on_backbone(b, net_force, contact_force), 2.0 / 6.0);
}

TEST(NetForce, ABackboneWithoutContactsHasNoRatio) {
  const Backbone b = find_backbone(2, {}, 0);
  EXPECT_TRUE(std::isnan(max_net_force_over_mean_force_on_backbone(b, {0.0, 0.0}, {})));
}
