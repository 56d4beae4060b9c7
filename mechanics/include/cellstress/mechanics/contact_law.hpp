#pragma once
// The contact law between two discs, kept apart from the pair loop: the loop
// computes the geometry and relative motion of pairs and calls evaluate();
// the law returns the forces and updates the pairs' history. No virtual call:
// the engine is written for this one law and the compiler inlines it.
//
// Linear spring-dashpot in the normal direction, Cundall-Strack tangential
// spring with Coulomb limit. In 2D the tangential spring is a scalar
// elongation xi along the current tangent t = (-ny, nx); keeping it as a
// scalar rotates it with the contact as the pair rolls (the Cundall-Strack
// rotation) and keeps it in the tangent line (the projection).
//
// Real is double (one pair) or Vec4 (lanes.hpp: one pair per lane, as the
// engine evaluates four contacts at once): the law has no branches, only
// per-lane selects, so every lane does the arithmetic of the scalar law and
// gets its bits.
//
// The same law at rest (no dashpots, quasi-static steps) for the static
// equilibrium: static_force() is its Coulomb return map and
// static_stiffness() its tangent stiffness, the derivative of the contact's
// force and torques with respect to the two discs' displacements.

#include <array>
#include <cmath>

#include "cellstress/mechanics/lanes.hpp"
#include "cellstress/mechanics/pair_geometry.hpp"

namespace cellstress::mechanics {

template <class Real>
struct PairMotionOf {
  Real overlap;  // delta = ri + rj - |d| > 0
  Real vn;       // approach speed along n (n points from i to j), > 0 when closing
  Real vt;       // tangential slip speed of i's contact point relative to j's, along t
  Real gamma_n;  // normal dashpot coefficient of the pair (normal_dashpot)
  Real gamma_t;  // tangential dashpot coefficient (gamma_n * tangential_dashpot_ratio)
};
using PairMotion = PairMotionOf<double>;

template <class Real>
struct PairForceOf {
  Real fn;  // normal force on i, along -n (> 0 repulsive)
  Real ft;  // tangential force on i, along t
};
using PairForce = PairForceOf<double>;

// A contact of the law at rest.
struct StaticContactForce {
  double fn = 0;    // kn * overlap, normal force on i along -n
  double ft = 0;    // tangential force on i along t
  double xi = 0;    // the spring's elongation, cut back to the Coulomb limit when sliding
  int sliding = 0;  // 0: sticking; +1 / -1: ft = sliding mu fn (the trial force was beyond the limit)
};

// Stiffness of one contact at rest: with the pair's vectors over the
// unknowns (dx_i, dy_i, dtheta_i, dx_j, dy_j, dtheta_j)
//   w = (n, 0, -n, 0), wt = (t, 0, -t, 0), b = (t, ai, -t, aj),
// the derivative of (force on i, torque on i, force on j, torque on j)
// with respect to them is
//   K(a, c) = normal w_a w_c - geometric wt_a wt_c + tangential b_a b_c - follower b_a w_c.
// The follower term (a sliding contact's tangential force follows its
// normal one) is the only unsymmetric part.
struct StaticStiffness {
  double normal = 0;      // kn
  double geometric = 0;   // fn / |d|: the normal force turning with the branch vector
  double tangential = 0;  // kt for a sticking contact with a spring, else 0
  double follower = 0;    // sliding mu kn, when asked for, else 0
  std::array<double, 6> w{}, wt{}, b{};

  double entry(int a, int c) const {
    return normal * w[a] * w[c] - geometric * wt[a] * wt[c] + tangential * b[a] * b[c] - follower * b[a] * w[c];
  }
};

struct LinearCoulombLaw {
  double kn = 0, kt = 0, mu = 0;
  // Dashpot coefficients relative to the critical ones 2 sqrt(m_eff k):
  // the same damping ratio for every pair, so the restitution does not
  // depend on the masses.
  double zeta = 0;

  // Restitution of a binary collision with damping ratio z. The normal
  // force is cut at zero (no attraction), so the contact ends before the
  // overlap does (Schwager & Poeschel, Granular Matter 9, 465 (2007)):
  //   e = exp(-(b/w) (pi - atan(2bw / (w^2 - b^2))))  for z < 1/sqrt(2),
  //   e = exp(-(b/w) atan(2bw / (b^2 - w^2)))         for 1/sqrt(2) < z < 1,
  // with b = z w0, w = w0 sqrt(1 - z^2).
  static double restitution_from_zeta(double z) {
    if (z <= 0) return 1;
    const double w = std::sqrt(1 - z * z), b = z;
    if (z * z < 0.5) return std::exp(-(b / w) * (M_PI - std::atan(2 * b * w / (w * w - b * b))));
    return std::exp(-(b / w) * std::atan(2 * b * w / (b * b - w * w)));
  }
  // Inverse of restitution_from_zeta (decreasing in z) by bisection.
  static double zeta_from_restitution(double e) {
    if (e >= 1) return 0;
    double lo = 0, hi = 1 - 1e-12;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (restitution_from_zeta(mid) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  // Normal dashpot coefficient 2 zeta sqrt(m_eff kn) of a pair of reduced
  // mass m_eff = mi mj / (mi + mj); it depends on the pair only through the
  // masses, so the engine computes it once per pair and neighbour list.
  double normal_dashpot(double m_eff) const { return 2 * zeta * std::sqrt(m_eff * kn); }
  // gamma_t / gamma_n = sqrt(kt / kn): the same damping ratio for both springs.
  double tangential_dashpot_ratio() const { return kn > 0 ? std::sqrt(kt / kn) : 0.0; }

  // xi: tangential spring elongation of the pair, updated in place.
  // dt: timestep; affine_t: tangential relative displacement of i from the
  // box deformation during this step (not seen in the velocities).
  template <class Real>
  PairForceOf<Real> evaluate(const PairMotionOf<Real>& m, Real& xi, double dt, Real affine_t) const {
    const Real zero{};
    const Real fn = kn * m.overlap + m.gamma_n * m.vn;
    const Real xi_stick = xi + (m.vt * dt + affine_t);
    const Real ft_stick = -kt * xi_stick - m.gamma_t * m.vt;
    // Slip: the force sits on the Coulomb cone; the spring keeps only the
    // elongation consistent with it.
    const Real f_max = mu * fn;
    const auto slip = (ft_stick < zero ? -ft_stick : ft_stick) > f_max;
    const Real ft_slip = ft_stick > zero ? f_max : -f_max;
    const Real xi_slip = kt > 0 ? -(ft_slip + m.gamma_t * m.vt) / kt : zero;
    // Separating faster than the spring pushes (fn <= 0): no attraction, no
    // friction, no spring.
    const auto apart = fn <= zero;
    xi = apart ? zero : (slip ? xi_slip : xi_stick);
    return PairForceOf<Real>{apart ? zero : fn, apart ? zero : (slip ? ft_slip : ft_stick)};
  }

  // At rest, a contact without a tangential spring (not in contact before
  // the static step): the normal force only.
  StaticContactForce static_force(double overlap) const {
    StaticContactForce f;
    f.fn = kn * overlap;
    return f;
  }
  // At rest, a contact whose spring would be stretched to xi_trial: the
  // Coulomb return map. Beyond the limit the contact slides, the force sits
  // on the cone and the spring keeps the elongation of the limit force, as
  // in evaluate().
  StaticContactForce static_force(double overlap, double xi_trial) const {
    StaticContactForce f = static_force(overlap);
    f.xi = xi_trial;
    f.ft = -kt * f.xi;
    if (std::fabs(f.ft) > mu * f.fn) {
      f.sliding = f.ft > 0 ? 1 : -1;
      f.ft = f.sliding * mu * f.fn;
      f.xi = kt > 0 ? -f.ft / kt : 0.0;
    }
    return f;
  }

  // The tangent stiffness of contact f at geometry g. has_spring: whether
  // f came from static_force(overlap, xi_trial). with_follower: whether to
  // keep the unsymmetric follower term of a sliding contact.
  StaticStiffness static_stiffness(const PairGeometry& g, const StaticContactForce& f, bool has_spring,
                                   bool with_follower) const {
    StaticStiffness k;
    k.normal = kn;
    k.geometric = f.fn / g.distance;
    k.tangential = f.sliding == 0 && has_spring ? kt : 0.0;
    k.follower = with_follower ? f.sliding * mu * kn : 0.0;
    k.w = {g.nx, g.ny, 0, -g.nx, -g.ny, 0};
    k.wt = {g.tx, g.ty, 0, -g.tx, -g.ty, 0};
    k.b = {g.tx, g.ty, g.arm_i, -g.tx, -g.ty, g.arm_j};
    return k;
  }
};

}  // namespace cellstress::mechanics
