// The rotation system of the backbone: exact direction comparisons.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "cellstress/geometry/embedding.hpp"
#include "direction_order.hpp"

namespace cellstress::geometry {

Embedding build_embedding(std::size_t n_discs, const std::vector<ContactEdge>& edges,
                          const std::vector<std::size_t>& edge_ids) {
  Embedding em;
  em.n_discs = n_discs;
  em.edge_ids = edge_ids;
  const std::size_t n_half = 2 * edge_ids.size();
  em.source.resize(n_half);
  for (std::size_t k = 0; k < edge_ids.size(); ++k) {
    const ContactEdge& e = edges[edge_ids[k]];
    if (e.i >= n_discs || e.j >= n_discs)
      throw std::invalid_argument("build_embedding: an edge names vertex " + std::to_string(std::max(e.i, e.j)) +
                                  " of " + std::to_string(n_discs));
    em.source[2 * k] = e.i;
    em.source[2 * k + 1] = e.j;
  }
  em.ring_start.assign(n_discs + 1, 0);
  for (std::size_t h = 0; h < n_half; ++h) ++em.ring_start[em.source[h] + 1];
  for (std::size_t d = 1; d <= n_discs; ++d) em.ring_start[d] += em.ring_start[d - 1];
  em.ring.resize(n_half);
  {
    std::vector<std::size_t> fill(em.ring_start.begin(), em.ring_start.end() - 1);
    for (std::size_t h = 0; h < n_half; ++h) em.ring[fill[em.source[h]]++] = h;
  }
  const auto counterclockwise = [&](std::size_t a, std::size_t b) {
    return compare_directions(em.branch(edges, a), em.branch(edges, b)) < 0;
  };
  em.ccw_prev_of.resize(n_half);
  for (std::size_t d = 0; d < n_discs; ++d) {
    const auto first = em.ring.begin() + static_cast<std::ptrdiff_t>(em.ring_start[d]);
    const auto last = em.ring.begin() + static_cast<std::ptrdiff_t>(em.ring_start[d + 1]);
    if (first == last) continue;
    std::sort(first, last, counterclockwise);
    for (auto it = first; it + 1 != last; ++it)
      if (compare_directions(em.branch(edges, *it), em.branch(edges, *(it + 1))) == 0)
        throw std::invalid_argument("two contacts leave a disc in the same direction");
    std::size_t previous = *(last - 1);
    for (auto it = first; it != last; ++it) {
      em.ccw_prev_of[*it] = previous;
      previous = *it;
    }
  }
  return em;
}

}  // namespace cellstress::geometry
