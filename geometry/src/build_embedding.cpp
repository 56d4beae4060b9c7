// The rotation system of the backbone: exact direction comparisons.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "cellstress/geometry/embedding.hpp"

namespace cellstress::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// 0 for directions with angle in [0, pi) from the positive x axis, 1 for
// [pi, 2 pi): exact, from the signs alone.
int half_plane(const Eigen::Vector2d& v) { return v.y() < 0 || (v.y() == 0 && v.x() < 0) ? 1 : 0; }

// The order of CGAL's Direction_2 (angle from the positive x axis in
// [0, 2 pi)): -1 if a comes first, 1 if b does, 0 for the same direction.
// Within one half plane a comes first exactly when a x b > 0. The computed
// cross product differs from the exact one by less than
// 2 eps (|ax by| + |ay bx|) (two rounded products and a rounded difference,
// eps = DBL_EPSILON / 2); the filter accepts a sign only beyond twice that
// and far above the underflow range. CGAL decides the rest exactly.
int compare_directions(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int half_a = half_plane(a), half_b = half_plane(b);
  if (half_a != half_b) return half_a < half_b ? -1 : 1;
  const double left = a.x() * b.y(), right = a.y() * b.x();
  const double cross = left - right;
  const double bound = 2 * DBL_EPSILON * (std::abs(left) + std::abs(right));
  if (bound > 1e-280) {
    if (cross > bound) return -1;
    if (cross < -bound) return 1;
  }
  const Kernel::Direction_2 da(a.x(), a.y()), db(b.x(), b.y());
  if (da == db) return 0;
  return da < db ? -1 : 1;
}

}  // namespace

Embedding build_embedding(std::size_t n_discs, const std::vector<ContactEdge>& edges,
                          const std::vector<std::size_t>& edge_ids) {
  Embedding em;
  em.n_discs = n_discs;
  em.edge_ids = edge_ids;
  const std::size_t n_half = 2 * edge_ids.size();
  em.source.resize(n_half);
  for (std::size_t k = 0; k < edge_ids.size(); ++k) {
    const ContactEdge& e = edges[edge_ids[k]];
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
