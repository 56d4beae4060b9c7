#pragma once
// find_backbone: rattler removal and the load-bearing backbone (METHOD.md
// section 2).
//
// Inputs: the number of discs, the contacts as pairs of disc indices (one
// entry per contact: two discs touching through two images are two
// entries, a disc touching its own image is an entry with i == j), and the
// threshold K (min_contacts).
// Output: every disc with fewer than K contacts is removed, repeatedly
// until none is left (a self-contact counts 2); of what remains, the
// largest connected component is the backbone. Between components of the
// same size the one holding the disc of lowest index wins. All other discs
// are rattlers.

#include <cstddef>
#include <vector>

namespace cellstress::mechanics {

struct DiscPair {
  std::size_t i = 0, j = 0;
};

struct Backbone {
  std::vector<char> member;        // per disc: in the backbone
  std::vector<std::size_t> edges;  // indices of the contacts between backbone discs, ascending
  std::vector<int> z;              // per disc: its contacts within the backbone (backbone discs),
                                   // all its contacts (rattlers)
  std::size_t n_discs = 0;         // number of backbone discs
};

Backbone find_backbone(std::size_t n_discs, const std::vector<DiscPair>& contacts, int min_contacts);

}  // namespace cellstress::mechanics
