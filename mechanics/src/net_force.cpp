#include "cellstress/mechanics/net_force.hpp"

#include <algorithm>
#include <cmath>

namespace cellstress::mechanics {

double max_net_force_over_mean_force_on_backbone(const Backbone& backbone, const std::vector<double>& net_force,
                                                 const std::vector<double>& contact_force) {
  if (backbone.edges.empty()) return NAN;
  double max_net_force = 0;
  for (std::size_t d = 0; d < backbone.member.size(); ++d)
    if (backbone.member[d]) max_net_force = std::max(max_net_force, net_force[d]);
  double force_sum = 0;
  for (std::size_t k : backbone.edges) force_sum += contact_force[k];
  return max_net_force / (force_sum / static_cast<double>(backbone.edges.size()));
}

}  // namespace cellstress::mechanics
