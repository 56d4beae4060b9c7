// The linear Coulomb law: dynamic evaluation (scalar and lanes), its static
// return map and tangent stiffness.

#include <gtest/gtest.h>

#include <cmath>

#include "bits.hpp"
#include "cellstress/mechanics/contact_law.hpp"

using namespace cellstress::mechanics;

namespace {

LinearCoulombLaw static_law() {
  LinearCoulombLaw law;
  law.kn = 1e7;
  law.kt = 2e6;
  law.mu = 0.5;
  return law;
}

}  // namespace

TEST(ContactLaw, RestitutionFormulaInvertsDampingRatio) {
  for (double e : {0.14, 0.2, 0.5, 0.9}) {
    EXPECT_NEAR(LinearCoulombLaw::restitution_from_zeta(LinearCoulombLaw::zeta_from_restitution(e)), e, 1e-12);
  }
  EXPECT_EQ(LinearCoulombLaw::zeta_from_restitution(1.0), 0.0);
  // Critical damping is the most a spring-dashpot cut at zero force can dissipate.
  EXPECT_NEAR(LinearCoulombLaw::restitution_from_zeta(1 - 1e-9), std::exp(-2.0), 1e-4);
  // Weak damping: the force cut hardly matters, e -> exp(-pi z).
  EXPECT_NEAR(LinearCoulombLaw::restitution_from_zeta(1e-3), std::exp(-M_PI * 1e-3), 1e-5);
  // Continuous across the two branches at z = 1/sqrt(2).
  EXPECT_NEAR(LinearCoulombLaw::restitution_from_zeta(std::sqrt(0.5) - 1e-9),
              LinearCoulombLaw::restitution_from_zeta(std::sqrt(0.5) + 1e-9), 1e-6);
}

TEST(ContactLaw, TangentialLoadBelowCoulombLimitSticksAboveItSlides) {
  LinearCoulombLaw law = static_law();
  const double overlap = 1e-4, fn = law.kn * overlap;  // 1000
  PairMotion m{overlap, 0.0, 0.0, law.normal_dashpot(1.0), law.normal_dashpot(1.0) * law.tangential_dashpot_ratio()};
  // Tangential displacement giving kt * xi = 0.8 mu fn: sticks, elastic force.
  double xi = 0;
  const double stick = 0.8 * law.mu * fn / law.kt;
  PairForce f = law.evaluate(m, xi, 1.0, stick);
  EXPECT_DOUBLE_EQ(f.fn, fn);
  EXPECT_DOUBLE_EQ(f.ft, -law.kt * stick);
  EXPECT_DOUBLE_EQ(xi, stick);
  // 1.5 mu fn: slides, force on the cone, spring cut back to it.
  xi = 0;
  const double slide = 1.5 * law.mu * fn / law.kt;
  f = law.evaluate(m, xi, 1.0, slide);
  EXPECT_DOUBLE_EQ(f.ft, -law.mu * fn);
  EXPECT_DOUBLE_EQ(xi, law.mu * fn / law.kt);
  // Further slip in the same direction keeps the force on the cone.
  f = law.evaluate(m, xi, 1.0, slide);
  EXPECT_DOUBLE_EQ(f.ft, -law.mu * fn);
  // Reversing sticks again: unloading is elastic.
  f = law.evaluate(m, xi, 1.0, -0.5 * law.mu * fn / law.kt);
  EXPECT_DOUBLE_EQ(f.ft, -0.5 * law.mu * fn);
}

// The engine evaluates four contacts at once, one per lane of a vector:
// each lane must give the bits of the scalar law (a sticking, two sliding
// and a separating contact here).
TEST(ContactLaw, EveryLaneOfAVectorEvaluationGivesTheScalarLawsBits) {
  LinearCoulombLaw law;
  law.kn = 1e7;
  law.kt = 2.5e6;
  law.mu = 0.3;
  law.zeta = 0.45;
  const double gamma_n = law.normal_dashpot(0.7), gamma_t = gamma_n * law.tangential_dashpot_ratio();
  const double dt = 3e-5;
  const Vec4 overlap{1e-4, 2e-4, 3e-5, 1e-6}, vn{0.01, -0.02, 0.003, -50.0}, vt{0.01, -4.0, 7.0, 0.1};
  const Vec4 xi_before{1e-6, -2e-5, 3e-5, 4e-6}, affine{-1e-9, 2e-9, 0.0, 1e-9};
  PairMotionOf<Vec4> lanes{overlap, vn, vt, Vec4{} + gamma_n, Vec4{} + gamma_t};
  Vec4 xi = xi_before;
  const PairForceOf<Vec4> f = law.evaluate(lanes, xi, dt, affine);
  int sliding = 0, apart = 0;
  for (int l = 0; l < 4; ++l) {
    double xi_l = xi_before[l];
    const PairForce g = law.evaluate(PairMotion{overlap[l], vn[l], vt[l], gamma_n, gamma_t}, xi_l, dt, affine[l]);
    EXPECT_EQ(bits(g.fn), bits(f.fn[l])) << "lane " << l;
    EXPECT_EQ(bits(g.ft), bits(f.ft[l])) << "lane " << l;
    EXPECT_EQ(bits(xi_l), bits(xi[l])) << "lane " << l;
    sliding += g.fn > 0 && std::fabs(g.ft) == law.mu * g.fn;
    apart += g.fn == 0;
  }
  EXPECT_EQ(sliding, 2);  // the cases the lanes were chosen to cover
  EXPECT_EQ(apart, 1);
}

TEST(ContactLaw, StaticReturnMapSticksInsideTheConeAndSlidesOnIt) {
  const LinearCoulombLaw law = static_law();
  const double overlap = 1e-4;  // fn = 1000, limit 500, kt xi = 500 at xi = 2.5e-4
  const StaticContactForce stick = law.static_force(overlap, 1e-4);
  EXPECT_EQ(stick.fn, 1000.0);
  EXPECT_EQ(stick.ft, -200.0);
  EXPECT_EQ(stick.xi, 1e-4);
  EXPECT_EQ(stick.sliding, 0);
  const StaticContactForce forward = law.static_force(overlap, 4e-4);
  EXPECT_EQ(forward.ft, -500.0);
  EXPECT_EQ(forward.sliding, -1);
  EXPECT_EQ(forward.xi, 2.5e-4);
  const StaticContactForce backward = law.static_force(overlap, -4e-4);
  EXPECT_EQ(backward.ft, 500.0);
  EXPECT_EQ(backward.sliding, 1);
  EXPECT_EQ(backward.xi, -2.5e-4);
  // Exactly on the cone still sticks.
  EXPECT_EQ(law.static_force(overlap, 2.5e-4).sliding, 0);
  // Without a spring: the normal force alone.
  const StaticContactForce normal_only = law.static_force(overlap);
  EXPECT_EQ(normal_only.fn, 1000.0);
  EXPECT_EQ(bits(normal_only.ft), bits(0.0));
  EXPECT_EQ(normal_only.sliding, 0);
}

// The residual of one sticking contact, (force, torque) on i then on j,
// at displacements q of the two discs from a start where the spring is
// unstretched: the tangent stiffness is minus its derivative at q = 0.
TEST(ContactLaw, StaticStiffnessOfAStickingContactIsMinusTheResidualsDerivative) {
  const LinearCoulombLaw law = static_law();
  const double ri = 1.1, rj = 0.9, dx0 = 1.2, dy0 = 1.4;  // |d| = 1.8439, overlap 0.156
  const PairGeometry start = pair_geometry(dx0, dy0, ri, rj);
  auto residual = [&](const double (&q)[6], double (&out)[6]) {
    const PairGeometry g = pair_geometry(dx0 + q[3] - q[0], dy0 + q[4] - q[1], ri, rj);
    const double slip = (q[0] - q[3]) * start.tx + (q[1] - q[4]) * start.ty + start.arm_i * q[2] + start.arm_j * q[5];
    const StaticContactForce f = law.static_force(g.overlap, slip);
    const double fx = -f.fn * g.nx + f.ft * g.tx, fy = -f.fn * g.ny + f.ft * g.ty;
    const double r[6] = {fx, fy, g.arm_i * f.ft, -fx, -fy, g.arm_j * f.ft};
    for (int a = 0; a < 6; ++a) out[a] = r[a];
  };
  const StaticStiffness k = law.static_stiffness(start, law.static_force(start.overlap, 0.0), true, true);
  EXPECT_EQ(k.follower, 0.0);
  const double h = 1e-7;
  for (int c = 0; c < 6; ++c) {
    double plus[6] = {}, minus[6] = {}, r_plus[6], r_minus[6];
    plus[c] = h;
    minus[c] = -h;
    residual(plus, r_plus);
    residual(minus, r_minus);
    for (int a = 0; a < 6; ++a)
      EXPECT_NEAR(k.entry(a, c), -(r_plus[a] - r_minus[a]) / (2 * h), 1e-5 * law.kn) << "K(" << a << ", " << c << ")";
  }
}

TEST(ContactLaw, StaticStiffnessOfASlidingContactHasTheFollowerTermAndNoSpring) {
  const LinearCoulombLaw law = static_law();
  const PairGeometry g = pair_geometry(1.2, 1.4, 1.1, 0.9);
  const StaticContactForce f = law.static_force(g.overlap, 1.0);  // far beyond the cone
  ASSERT_EQ(f.sliding, -1);
  const StaticStiffness full = law.static_stiffness(g, f, true, true);
  EXPECT_EQ(full.tangential, 0.0);
  EXPECT_EQ(full.follower, -law.mu * law.kn);
  EXPECT_EQ(full.geometric, f.fn / g.distance);
  // The follower term alone makes K unsymmetric: K(0, 1) - K(1, 0) = -follower (b0 w1 - b1 w0).
  EXPECT_DOUBLE_EQ(full.entry(0, 1) - full.entry(1, 0), -full.follower * (g.tx * g.ny - g.ty * g.nx));
  const StaticStiffness symmetric = law.static_stiffness(g, f, true, false);
  EXPECT_EQ(symmetric.follower, 0.0);
  for (int a = 0; a < 6; ++a)
    for (int c = 0; c < 6; ++c) EXPECT_DOUBLE_EQ(symmetric.entry(a, c), symmetric.entry(c, a));
  // A contact with no spring has no tangential stiffness while sticking either.
  EXPECT_EQ(law.static_stiffness(g, law.static_force(g.overlap), false, true).tangential, 0.0);
  EXPECT_EQ(law.static_stiffness(g, law.static_force(g.overlap, 0.0), true, true).tangential, law.kt);
}
