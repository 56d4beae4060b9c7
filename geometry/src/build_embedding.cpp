// The rotation system of the backbone: CGAL's exact direction comparisons.
#include <algorithm>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "cellstress/geometry/embedding.hpp"

namespace cellstress::geometry {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Embedding build_embedding(std::size_t n_discs, const std::vector<ContactEdge>& edges,
                          const std::vector<std::size_t>& edge_ids) {
  Embedding em;
  em.n_discs = n_discs;
  em.edge_ids = edge_ids;
  const std::size_t n_half = 2 * edge_ids.size();
  em.source.resize(n_half);
  em.target.resize(n_half);
  em.shift.resize(n_half);
  em.branch.resize(n_half);
  for (std::size_t k = 0; k < edge_ids.size(); ++k) {
    const ContactEdge& e = edges[edge_ids[k]];
    em.source[2 * k] = e.i;
    em.target[2 * k] = e.j;
    em.shift[2 * k] = {e.sx, e.sy};
    em.branch[2 * k] = e.branch;
    em.source[2 * k + 1] = e.j;
    em.target[2 * k + 1] = e.i;
    em.shift[2 * k + 1] = {-e.sx, -e.sy};
    em.branch[2 * k + 1] = -e.branch;
  }
  em.ring_start.assign(n_discs + 1, 0);
  for (std::size_t h = 0; h < n_half; ++h) ++em.ring_start[em.source[h] + 1];
  for (std::size_t d = 1; d <= n_discs; ++d) em.ring_start[d] += em.ring_start[d - 1];
  em.ring.resize(n_half);
  {
    std::vector<std::size_t> fill(em.ring_start.begin(), em.ring_start.end() - 1);
    for (std::size_t h = 0; h < n_half; ++h) em.ring[fill[em.source[h]]++] = h;
  }
  std::vector<Kernel::Direction_2> direction;
  direction.reserve(n_half);
  for (std::size_t h = 0; h < n_half; ++h) direction.emplace_back(em.branch[h].x(), em.branch[h].y());
  const auto counterclockwise = [&](std::size_t a, std::size_t b) { return direction[a] < direction[b]; };
  em.ring_position.resize(n_half);
  for (std::size_t d = 0; d < n_discs; ++d) {
    const auto first = em.ring.begin() + static_cast<std::ptrdiff_t>(em.ring_start[d]);
    const auto last = em.ring.begin() + static_cast<std::ptrdiff_t>(em.ring_start[d + 1]);
    std::sort(first, last, counterclockwise);
    for (auto it = first; it != last; ++it) {
      if (it + 1 != last && direction[*it] == direction[*(it + 1)])
        throw std::invalid_argument("two contacts leave a disc in the same direction");
      em.ring_position[*it] = static_cast<std::size_t>(it - em.ring.begin());
    }
  }
  return em;
}

}  // namespace cellstress::geometry
