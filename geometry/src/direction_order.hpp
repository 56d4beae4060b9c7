#pragma once
// The exact order of two directions (nonzero vectors), as CGAL's
// Direction_2 orders them, with a floating-point filter in front: the
// rotation system and the planarity check decide with it. Include only in
// the translation units that already use CGAL.
#include <cfloat>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Core>

namespace cellstress::geometry {

// 0 for directions with angle in [0, pi) from the positive x axis, 1 for
// [pi, 2 pi): exact, from the signs alone.
inline int half_plane(const Eigen::Vector2d& v) { return v.y() < 0 || (v.y() == 0 && v.x() < 0) ? 1 : 0; }

// The order of CGAL's Direction_2 (angle from the positive x axis in
// [0, 2 pi)): -1 if a comes first, 1 if b does, 0 for the same direction.
// Within one half plane a comes first exactly when a x b > 0. The computed
// cross product differs from the exact one by less than
// 2 eps (|ax by| + |ay bx|) (two rounded products and a rounded difference,
// eps = DBL_EPSILON / 2); the filter accepts a sign only beyond twice that
// and far above the underflow range. CGAL decides the rest exactly.
inline int compare_directions(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int half_a = half_plane(a), half_b = half_plane(b);
  if (half_a != half_b) return half_a < half_b ? -1 : 1;
  const double left = a.x() * b.y(), right = a.y() * b.x();
  const double cross = left - right;
  const double bound = 2 * DBL_EPSILON * (std::abs(left) + std::abs(right));
  if (bound > 1e-280) {
    if (cross > bound) return -1;
    if (cross < -bound) return 1;
  }
  using Direction = CGAL::Exact_predicates_inexact_constructions_kernel::Direction_2;
  const Direction da(a.x(), a.y()), db(b.x(), b.y());
  if (da == db) return 0;
  return da < db ? -1 : 1;
}

}  // namespace cellstress::geometry
