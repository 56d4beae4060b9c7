#pragma once
// The contact law between two discs, kept apart from the pair loop: the loop
// computes the geometry and relative motion of a pair and calls evaluate();
// the law returns the force and updates the pair's history. No virtual call:
// the engine is written for this one law and the compiler inlines it.
//
// Linear spring-dashpot in the normal direction, Cundall-Strack tangential
// spring with Coulomb limit. In 2D the tangential spring is a scalar
// elongation xi along the current tangent t = (-ny, nx); keeping it as a
// scalar rotates it with the contact as the pair rolls (the Cundall-Strack
// rotation) and keeps it in the tangent line (the projection).

#include <cmath>

namespace cellstress::solver {

struct PairMotion {
  double overlap;  // delta = ri + rj - |d| > 0
  double vn;       // approach speed along n (n points from i to j), > 0 when closing
  double vt;       // tangential slip speed of i's contact point relative to j's, along t
  double m_eff;    // mi mj / (mi + mj)
};

struct PairForce {
  double fn;  // normal force on i, along -n (> 0 repulsive)
  double ft;  // tangential force on i, along t
};

struct LinearCoulombLaw {
  double kn = 0, kt = 0, mu = 0;
  // Dashpot coefficients relative to the critical ones 2 sqrt(m_eff k):
  // the same damping ratio for every pair, so the restitution does not
  // depend on the masses.
  double zeta = 0;

  // Damping ratio giving restitution e of a binary collision of the linear
  // spring-dashpot: e = exp(-pi zeta / sqrt(1 - zeta^2)).
  static double zeta_from_restitution(double e) {
    if (e >= 1) return 0;
    const double l = std::log(e);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  static double restitution_from_zeta(double z) { return std::exp(-M_PI * z / std::sqrt(1 - z * z)); }

  // xi: tangential spring elongation of the pair, updated in place.
  // dt: timestep; affine_t: tangential relative displacement of i from the
  // box deformation during this step (not seen in the velocities).
  PairForce evaluate(const PairMotion& m, double& xi, double dt, double affine_t) const {
    const double sqrt_m = std::sqrt(m.m_eff);
    const double gamma_n = 2 * zeta * sqrt_m * std::sqrt(kn);
    const double gamma_t = 2 * zeta * sqrt_m * std::sqrt(kt);
    PairForce f;
    f.fn = kn * m.overlap + gamma_n * m.vn;
    xi += m.vt * dt + affine_t;
    f.ft = -kt * xi - gamma_t * m.vt;
    const double f_max = mu * (f.fn > 0 ? f.fn : 0.0);
    if (std::fabs(f.ft) > f_max) {
      // Slip: the force sits on the Coulomb cone; the spring keeps only the
      // elongation consistent with it.
      f.ft = std::copysign(f_max, f.ft);
      xi = kt > 0 ? -(f.ft + gamma_t * m.vt) / kt : 0.0;
    }
    return f;
  }
};

}  // namespace cellstress::solver
