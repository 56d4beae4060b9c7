#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "cellstress/geometry/tensor_measures.hpp"

namespace cellstress::geometry {
namespace {

Eigen::Matrix2d rotated(const Eigen::Matrix2d& m, double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r * m * r.transpose();
}

TEST(Angles, AxialAnglesAndDifferences) {
  EXPECT_DOUBLE_EQ(axial_angle({1, 0}), 0);
  EXPECT_DOUBLE_EQ(axial_angle({-1, 0}), 0);
  EXPECT_DOUBLE_EQ(axial_angle({0, -1}), M_PI / 2);
  EXPECT_NEAR(axial_angle({-1, 1}), 3 * M_PI / 4, 1e-15);
  EXPECT_DOUBLE_EQ(wrap_axial_difference(0.3), 0.3);
  EXPECT_DOUBLE_EQ(wrap_axial_difference(M_PI / 2), -M_PI / 2);
  EXPECT_DOUBLE_EQ(wrap_axial_difference(-M_PI / 2), -M_PI / 2);
  EXPECT_NEAR(wrap_axial_difference(M_PI - 0.1), -0.1, 1e-15);
  EXPECT_NEAR(wrap_axial_difference(-M_PI + 0.1), 0.1, 1e-15);
  EXPECT_TRUE(std::isnan(wrap_axial_difference(NAN)));
}

TEST(PrincipalStress, ValuesRatioAndDirection) {
  Eigen::Matrix2d s;
  s << 3, 0, 0, 1;
  const PrincipalStress a = principal_stress(rotated(s, M_PI / 6));
  EXPECT_NEAR(a.s1, 3, 1e-14);
  EXPECT_NEAR(a.s2, 1, 1e-14);
  EXPECT_NEAR(a.p, 2, 1e-14);
  EXPECT_NEAR(a.q, 1, 1e-14);
  EXPECT_NEAR(a.h, 0.5, 1e-14);
  EXPECT_NEAR(a.theta, M_PI / 6, 1e-14);
  // The antisymmetric part is dropped.
  Eigen::Matrix2d with_torque = s;
  with_torque(0, 1) += 0.2;
  with_torque(1, 0) -= 0.2;
  EXPECT_NEAR(principal_stress(with_torque).theta, 0, 1e-14);
  // Isotropic: no direction. Tension: no h.
  EXPECT_TRUE(std::isnan(principal_stress(Eigen::Matrix2d::Identity()).theta));
  EXPECT_TRUE(std::isnan(principal_stress(-s).h));
}

TEST(SecondMomentEllipse, RectangleAndRotation) {
  const double w = 3, h = 1;
  for (double angle : {0.0, 0.4, 2.0}) {
    std::vector<Eigen::Vector2d> rect;
    for (const Eigen::Vector2d& v : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0), Eigen::Vector2d(w, h), Eigen::Vector2d(0, h)}) {
      const Eigen::Vector2d u(v.x() + 5, v.y() - 2);
      rect.emplace_back(std::cos(angle) * u.x() - std::sin(angle) * u.y(), std::sin(angle) * u.x() + std::cos(angle) * u.y());
    }
    EXPECT_NEAR(signed_area(rect), w * h, 1e-13);
    // M = A diag(w^2, h^2) / 12 in the rectangle's axes.
    const Eigen::Matrix2d expected = rotated(Eigen::Vector2d(w * w, h * h).asDiagonal(), angle) * (w * h / 12);
    EXPECT_LT((polygon_second_moments(rect) - expected).norm(), 1e-12);
    const ShapeFit fit = second_moment_ellipse(rect);
    EXPECT_NEAR(fit.aspect, w / h, 1e-12);
    EXPECT_NEAR(fit.theta, std::fmod(angle, M_PI), 1e-12);
  }
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(std::isnan(second_moment_ellipse(square).theta));
  EXPECT_NEAR(second_moment_ellipse(square).aspect, 1, 1e-12);
}

// Three rigid discs in mutual contact, at the corners of a tall isosceles
// triangle: their contact points are where the incircle touches the sides,
// a wide triangle. The contact-point ellipse is turned by 90 degrees.
TEST(SecondMomentEllipse, ContactTriangleOfTouchingDiscsTurnsByNinetyDegrees) {
  const double leg = 1.6, r_base = 0.5, r_apex = leg - r_base;
  const Eigen::Vector2d a(0, 0), b(1, 0), c(0.5, std::sqrt(leg * leg - 0.25));
  const std::vector<Eigen::Vector2d> centres = {a, b, c};
  const std::vector<Eigen::Vector2d> contacts = {a + r_base * (b - a), b + r_base * (c - b) / leg,
                                                 c + r_apex * (a - c) / leg};
  const ShapeFit centre_fit = second_moment_ellipse(centres), contact_fit = second_moment_ellipse(contacts);
  EXPECT_NEAR(centre_fit.theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(std::sin(2 * contact_fit.theta), 0, 1e-12);
  EXPECT_NEAR(std::cos(2 * contact_fit.theta), 1, 1e-12);
  EXPECT_GT(centre_fit.aspect, 1.2);
  EXPECT_GT(contact_fit.aspect, 1.2);
}

// n points at parameters t_k on the ellipse of semi-axes a >= b whose major
// axis makes angle theta with x, centred at c.
std::vector<Eigen::Vector2d> on_ellipse(double a, double b, double theta, Eigen::Vector2d c,
                                        const std::vector<double>& parameters) {
  std::vector<Eigen::Vector2d> points;
  for (double t : parameters) {
    const Eigen::Vector2d local(a * std::cos(t), b * std::sin(t));
    points.push_back(c + Eigen::Vector2d(std::cos(theta) * local.x() - std::sin(theta) * local.y(),
                                         std::sin(theta) * local.x() + std::cos(theta) * local.y()));
  }
  return points;
}

TEST(ConicEllipse, PointsOnAnEllipseGiveItsAxesAndAngle) {
  // Unevenly spread points, 5 (the conic through them) to 9 of them.
  const std::vector<double> all = {0.1, 0.9, 1.7, 2.2, 3.5, 4.1, 4.9, 5.6, 6.0};
  for (std::size_t n = 5; n <= all.size(); ++n) {
    SCOPED_TRACE(n);
    const std::vector<double> t(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
    const std::optional<ShapeFit> fit = conic_ellipse(on_ellipse(3, 1.25, 0.7, {0, 0}, t));
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(fit->aspect, 2.4, 1e-12);
    EXPECT_NEAR(fit->theta, 0.7, 1e-12);
  }
}

TEST(ConicEllipse, RotatedAndTranslatedCopiesGiveTheRotatedAngle) {
  const std::vector<double> t = {0.3, 1.1, 2.0, 2.9, 4.0, 5.2};
  for (double theta : {0.0, 0.4, M_PI / 2, 2.5, 3.1}) {
    SCOPED_TRACE(theta);
    // Far from the origin, as cells of a large box are.
    const std::optional<ShapeFit> fit = conic_ellipse(on_ellipse(1.6, 1.0, theta, {412.5, 96.25}, t));
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(fit->aspect, 1.6, 1e-12);
    EXPECT_NEAR(std::sin(2 * (fit->theta - theta)), 0, 1e-12);  // equal modulo pi
    EXPECT_GE(fit->theta, 0);
    EXPECT_LT(fit->theta, M_PI);
  }
}

TEST(ConicEllipse, CircleHasNoAxis) {
  const std::optional<ShapeFit> fit = conic_ellipse(on_ellipse(2, 2, 0, {5, -3}, {0.2, 1.0, 2.5, 3.0, 4.4, 5.9}));
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->aspect, 1, 1e-12);
  EXPECT_TRUE(std::isnan(fit->theta));
}

TEST(ConicEllipse, NoisyPointsGiveANearbyEllipse) {
  std::vector<Eigen::Vector2d> points = on_ellipse(2, 1, 0.3, {1, 1}, {0, 0.7, 1.4, 2.1, 2.8, 3.5, 4.2, 4.9, 5.6});
  for (std::size_t k = 0; k < points.size(); ++k) points[k] += 0.01 * Eigen::Vector2d(std::sin(7.0 * k), std::cos(5.0 * k));
  const std::optional<ShapeFit> fit = conic_ellipse(points);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->aspect, 2, 0.05);
  EXPECT_NEAR(fit->theta, 0.3, 0.02);
}

TEST(ConicEllipse, DegenerateInputsGiveNoFit) {
  const std::vector<Eigen::Vector2d> four = on_ellipse(2, 1, 0.3, {0, 0}, {0, 1, 2, 3});
  EXPECT_FALSE(conic_ellipse(four).has_value());  // fewer than 5 points
  std::vector<Eigen::Vector2d> repeated = four;
  repeated.push_back(four[0]);
  EXPECT_FALSE(conic_ellipse(repeated).has_value());  // 5 points, 4 distinct
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k < 7; ++k) line.emplace_back(1.0 + k, 2.0 - 0.5 * k);
  EXPECT_FALSE(conic_ellipse(line).has_value());  // collinear
  const std::vector<Eigen::Vector2d> same(6, Eigen::Vector2d(3, 4));
  EXPECT_FALSE(conic_ellipse(same).has_value());
}

TEST(ConicEllipse, IsEllipseSpecific) {
  // Points on the hyperbola x y = 1 (both branches) still give an ellipse:
  // the constraint 4AC - B^2 = 1 admits no other conic. The data are
  // symmetric under x <-> y and under x -> -x, y -> -y; the fit here is the
  // circle about the origin.
  std::vector<Eigen::Vector2d> hyperbola;
  for (double x : {0.5, 1.0, 2.0, -0.5, -1.0, -2.0}) hyperbola.emplace_back(x, 1 / x);
  const std::optional<ShapeFit> fit = conic_ellipse(hyperbola);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->aspect, 1, 1e-12);
  EXPECT_TRUE(std::isnan(fit->theta));
}

}  // namespace
}  // namespace cellstress::geometry
