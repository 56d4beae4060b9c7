#include "cellstress/solver/backbone.hpp"

#include <algorithm>
#include <numeric>

namespace cellstress::solver {

Backbone find_backbone(const Engine& engine, int min_contacts) {
  const std::size_t n = engine.size();
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (const PairView& pair : engine.pairs())
    if (pair.contact()) edges.emplace_back(pair.i, pair.j);

  Backbone backbone;
  backbone.member.assign(n, true);
  std::vector<bool>& alive = backbone.member;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> z(n, 0);
    for (const auto& [i, j] : edges)
      if (alive[i] && alive[j]) ++z[i], ++z[j];
    for (std::size_t i = 0; i < n; ++i)
      if (alive[i] && z[i] < min_contacts) alive[i] = false, changed = true;
  }

  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& [i, j] : edges)
    if (alive[i] && alive[j]) parent[root(i)] = root(j);
  std::vector<std::size_t> component_size(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) ++component_size[root(i)];
  const std::size_t largest =
      static_cast<std::size_t>(std::max_element(component_size.begin(), component_size.end()) - component_size.begin());
  for (std::size_t i = 0; i < n; ++i) alive[i] = alive[i] && root(i) == largest;
  backbone.size = static_cast<std::size_t>(std::count(alive.begin(), alive.end(), true));
  return backbone;
}

}  // namespace cellstress::solver
