#pragma once
// The normal force of a contact at rest from its overlap alone, for packings
// given by positions only (an experiment's discs, a simulation's snapshot
// without forces).
//
// Input: the law, its stiffness kn, the overlap delta = ri + rj - |d| > 0
// and the radii. Output: the magnitude of the repulsive normal force.
//   linear: kn delta (kn a force per length, compress's law at rest);
//   hertz:  kn delta sqrt(delta R), R = ri rj / (ri + rj): LAMMPS's
//           gran/hertz/history at rest (kn a force per area, LAMMPS's kn).

#include <cmath>

namespace cellstress::mechanics {

enum class OverlapLaw { linear, hertz };

inline double overlap_normal_force(OverlapLaw law, double kn, double overlap, double ri, double rj) {
  if (law == OverlapLaw::linear) return kn * overlap;
  return kn * overlap * std::sqrt(overlap * ri * rj / (ri + rj));
}

}  // namespace cellstress::mechanics
