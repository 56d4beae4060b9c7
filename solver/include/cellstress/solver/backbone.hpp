#pragma once
// The load-bearing backbone of an engine state (METHOD.md section 2).
//
// Input: an Engine (its pair list and the normal forces of the last
// force evaluation; a contact is a pair with fn > 0).
// Output: for every disc, whether it belongs to the backbone: discs with
// fewer than min_contacts contacts among the remaining ones are removed
// repeatedly (a contact with the disc's own image counts two), then the
// largest connected component is kept. Everything else is a rattler.

#include <cstddef>
#include <vector>

#include "cellstress/solver/engine.hpp"

namespace cellstress::solver {

struct Backbone {
  std::vector<bool> member;  // per disc, in the engine's current order
  std::size_t size = 0;      // number of member discs
};

Backbone find_backbone(const Engine& engine, int min_contacts = 2);

}  // namespace cellstress::solver
