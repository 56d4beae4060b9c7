#include "cellstress/geometry/backbone.hpp"

#include <algorithm>

#include <boost/pending/disjoint_sets.hpp>

namespace cellstress::geometry {

Backbone find_backbone(std::size_t n_discs, const std::vector<ContactEdge>& edges, int threshold) {
  // Incident edges of every disc, compressed (a self-contact appears twice).
  std::vector<std::size_t> start(n_discs + 1, 0);
  for (const ContactEdge& e : edges) {
    ++start[e.i + 1];
    ++start[e.j + 1];
  }
  for (std::size_t d = 1; d <= n_discs; ++d) start[d] += start[d - 1];
  std::vector<std::size_t> incident(start.back());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < edges.size(); ++k) {
      incident[fill[edges[k].i]++] = k;
      incident[fill[edges[k].j]++] = k;
    }
  }
  Backbone result;
  result.z.assign(n_discs, 0);
  std::vector<int> degree(n_discs);
  for (std::size_t d = 0; d < n_discs; ++d) degree[d] = static_cast<int>(start[d + 1] - start[d]);

  // Repeated removal: a stack of discs below the threshold.
  std::vector<char> removed(n_discs, 0);
  std::vector<char> edge_removed(edges.size(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t d = 0; d < n_discs; ++d)
    if (degree[d] < threshold) {
      removed[d] = 1;
      stack.push_back(d);
    }
  while (!stack.empty()) {
    const std::size_t d = stack.back();
    stack.pop_back();
    for (std::size_t a = start[d]; a < start[d + 1]; ++a) {
      const std::size_t k = incident[a];
      if (edge_removed[k]) continue;
      edge_removed[k] = 1;
      const std::size_t other = edges[k].i == d ? edges[k].j : edges[k].i;
      if (other == d) continue;
      if (--degree[other] < threshold && !removed[other]) {
        removed[other] = 1;
        stack.push_back(other);
      }
    }
  }

  // Largest connected component of what is left: union-find over the
  // remaining edges (Boost's disjoint sets, the structure behind
  // Boost.Graph's incremental_components; an adjacency_list for
  // connected_components cost 20 times more on 1e6 discs).
  std::vector<std::size_t> rank(n_discs), parent(n_discs);
  boost::disjoint_sets<std::size_t*, std::size_t*> sets(rank.data(), parent.data());
  for (std::size_t d = 0; d < n_discs; ++d) sets.make_set(d);
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (!edge_removed[k]) sets.union_set(edges[k].i, edges[k].j);
  std::vector<std::size_t> component(n_discs);
  for (std::size_t d = 0; d < n_discs; ++d) component[d] = sets.find_set(d);
  std::vector<std::size_t> size(n_discs, 0);  // by representative disc
  for (std::size_t d = 0; d < n_discs; ++d)
    if (!removed[d]) ++size[component[d]];
  const auto largest = std::max_element(size.begin(), size.end());
  result.in_backbone.assign(n_discs, 0);
  if (largest == size.end() || *largest == 0) {
    for (std::size_t d = 0; d < n_discs; ++d) result.z[d] = static_cast<int>(start[d + 1] - start[d]);
    return result;
  }
  const std::size_t backbone_component = static_cast<std::size_t>(largest - size.begin());
  result.edges.reserve(edges.size());
  for (std::size_t d = 0; d < n_discs; ++d)
    if (!removed[d] && component[d] == backbone_component) {
      result.in_backbone[d] = 1;
      ++result.n_discs;
    }
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (!edge_removed[k] && result.in_backbone[edges[k].i]) {
      result.edges.push_back(k);
      ++result.z[edges[k].i];
      ++result.z[edges[k].j];
    }
  for (std::size_t d = 0; d < n_discs; ++d)
    if (!result.in_backbone[d]) result.z[d] = static_cast<int>(start[d + 1] - start[d]);
  return result;
}

}  // namespace cellstress::geometry
