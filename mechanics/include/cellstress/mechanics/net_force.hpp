#pragma once
// The static equilibrium residual "max net force / mean contact force"
// (METHOD.md section 5), over the backbone: the largest net contact force
// on a backbone disc over the mean force of the backbone contacts.
//
// Inputs: the backbone (find_backbone), each disc's net contact force
// magnitude |sum of the forces of its backbone contacts| (read for
// backbone discs only), and each contact's force magnitude |f| (indexed as
// the contacts given to find_backbone; read for backbone contacts only).
// Output: the ratio; NaN for a backbone without contacts.

#include <vector>

#include "cellstress/mechanics/backbone.hpp"

namespace cellstress::mechanics {

double max_net_force_over_mean_force_on_backbone(const Backbone& backbone, const std::vector<double>& net_force,
                                                 const std::vector<double>& contact_force);

}  // namespace cellstress::mechanics
