#pragma once
// find_backbone: rattler removal and the load-bearing backbone (METHOD.md
// section 2).
//
// Inputs: number of discs, the contact edges, the threshold K.
// Output: every disc with fewer than K contacts is removed, repeatedly
// until none is left (a self-contact counts 2); of what remains, the largest
// connected component (union-find with Boost's disjoint_sets; on a tie the
// one whose representative disc comes first) is the backbone. All other
// discs are rattlers.

#include <cstddef>
#include <vector>

#include "cellstress/geometry/contact_network.hpp"

namespace cellstress::geometry {

struct Backbone {
  std::vector<char> in_backbone;   // per disc
  std::vector<std::size_t> edges;  // indices of the edges between backbone discs, ascending
  std::vector<int> z;              // per disc: contacts within the backbone (backbone discs),
                                   // all its contacts (rattlers)
  std::size_t n_discs = 0;         // number of backbone discs
};

Backbone find_backbone(std::size_t n_discs, const std::vector<ContactEdge>& edges, int threshold);

}  // namespace cellstress::geometry
