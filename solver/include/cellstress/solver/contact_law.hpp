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
// Real is double (one pair) or a GCC vector of doubles (one pair per lane,
// as the engine evaluates four contacts at once): the law has no branches,
// only per-lane selects, so every lane does the arithmetic of the scalar
// law and gets its bits.

#include <cmath>

namespace cellstress::solver {

// Four doubles, one pair per lane: the lane type of the engine's batches.
using Vec4 = double __attribute__((vector_size(32)));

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
};

}  // namespace cellstress::solver
