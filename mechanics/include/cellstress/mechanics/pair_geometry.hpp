#pragma once
// The geometry of a pair of discs in contact (METHOD.md section 2).
//
// Input: the branch vector d from the centre of disc i to the centre of
// the image of disc j (box.hpp gives the image's translation) and the radii.
// Output: distance |d|, unit normal n = d / |d| (from i to j), tangent
// t = (-ny, nx), overlap delta = ri + rj - |d| (> 0 in contact) and the
// lever arms ai = ri - delta/2, aj = rj - delta/2: the distances from each
// centre to the contact point, which lies on the line of centres at
// centre_i + ai n = centre_j' - aj n; and that point's offset from centre
// i. The normal is d times 1/|d| (one division for both components, in
// the force loops); the contact offset is ai times d / |d| (each component
// rounded once). The two directions can differ in the last bit.
//
// Real is double or Vec4 (lanes.hpp): the engine's four-pair batches and
// the scalar callers compute the same bits.

#include "cellstress/mechanics/box.hpp"
#include "cellstress/mechanics/lanes.hpp"

namespace cellstress::mechanics {

template <class Real>
struct PairGeometryOf {
  Real dx, dy;        // branch vector, from i to the image of j
  Real distance;      // |d|
  Real nx, ny;        // unit normal, from i to j
  Real tx, ty;        // tangent (-ny, nx)
  Real overlap;       // ri + rj - |d|
  Real arm_i, arm_j;  // centre to contact point, from i and from j
  Real contact_x, contact_y;  // contact point - centre i
};
using PairGeometry = PairGeometryOf<double>;

// The branch vector from centre (xi, yi) to the image of centre (xj, yj).
inline Vector2 branch_vector(const Box& box, Vector2 centre_i, Vector2 centre_j, Image image_of_j) {
  const Vector2 t = box.translation(image_of_j);
  return {centre_j.x + t.x - centre_i.x, centre_j.y + t.y - centre_i.y};
}

// Whether discs at branch d with radii ri, rj overlap (|d| < ri + rj).
template <class Real>
[[gnu::always_inline]] inline auto overlapping(const Real& dx, const Real& dy, const Real& ri, const Real& rj) {
  const Real reach = ri + rj;
  return dx * dx + dy * dy < reach * reach;
}

// |d| > 0 is required (coincident centres have no normal). (Arguments by
// reference: passing a Vec4 by value has another ABI with AVX than without.)
template <class Real>
[[gnu::always_inline]] inline PairGeometryOf<Real> pair_geometry(const Real& dx, const Real& dy, const Real& ri,
                                                                 const Real& rj) {
  PairGeometryOf<Real> g;
  g.dx = dx;
  g.dy = dy;
  square_root(dx * dx + dy * dy, g.distance);
  const Real inverse = 1 / g.distance;
  g.nx = dx * inverse;
  g.ny = dy * inverse;
  g.tx = -g.ny;
  g.ty = g.nx;
  g.overlap = ri + rj - g.distance;
  g.arm_i = ri - 0.5 * g.overlap;
  g.arm_j = rj - 0.5 * g.overlap;
  g.contact_x = g.arm_i * (dx / g.distance);
  g.contact_y = g.arm_i * (dy / g.distance);
  return g;
}

}  // namespace cellstress::mechanics
