#include "cellstress/geometry/tensor_measures.hpp"

namespace cellstress::geometry {
namespace {

// Eigen-decomposition of the symmetric tensor [[a, b], [b, c]] in closed
// form: l1 >= l2, and the axial angle of l1's eigenvector, 0.5 atan2(2b, a - c).
// (Eigen's SelfAdjointEigenSolver::computeDirect gives the same values but
// took a quarter of the time of all cell measures.)
struct SymmetricEigen {
  double l1, l2, angle;
};

SymmetricEigen symmetric_eigen(double a, double b, double c) {
  const double half_difference = (a - c) / 2;
  const double mean = (a + c) / 2, radius = std::sqrt(half_difference * half_difference + b * b);
  double angle = 0.5 * std::atan2(2 * b, a - c);
  if (angle < 0) angle += M_PI;
  if (angle >= M_PI) angle -= M_PI;
  return {mean + radius, mean - radius, angle};
}

}  // namespace

double axial_angle(const Eigen::Vector2d& v) {
  double angle = std::atan2(v.y(), v.x());
  if (angle < 0) angle += M_PI;
  if (angle >= M_PI) angle -= M_PI;
  return angle;
}

double wrap_axial_difference(double angle) {
  double wrapped = angle - M_PI * std::floor((angle + M_PI / 2) / M_PI);
  // Rounding can leave the result just outside [-pi/2, pi/2).
  if (wrapped < -M_PI / 2) wrapped = -M_PI / 2;
  if (wrapped >= M_PI / 2) wrapped -= M_PI;
  return wrapped;
}

bool is_isotropic(double l1, double l2) { return (l1 - l2) <= 1e-9 * (std::abs(l1) + std::abs(l2)); }

SymmetricTensor symmetric_part(const Eigen::Matrix2d& tensor) {
  return {tensor(0, 0), 0.5 * (tensor(0, 1) + tensor(1, 0)), tensor(1, 1)};
}

PrincipalStress principal_stress(const Eigen::Matrix2d& tensor) { return principal_stress(symmetric_part(tensor)); }

PrincipalStress principal_stress(const SymmetricTensor& t) {
  PrincipalStress out;
  out.tensor << t.xx, t.xy, t.xy, t.yy;
  if (!out.tensor.allFinite()) return out;
  const SymmetricEigen eigen = symmetric_eigen(t.xx, t.xy, t.yy);
  out.s1 = eigen.l1;
  out.s2 = eigen.l2;
  out.p = (out.s1 + out.s2) / 2;
  out.q = (out.s1 - out.s2) / 2;
  out.h = out.p > 0 ? out.q / out.p : NAN;
  if (!is_isotropic(out.s1, out.s2)) out.theta = eigen.angle;
  return out;
}

double signed_area(const std::vector<Eigen::Vector2d>& polygon) {
  if (polygon.size() < 3) return 0;
  // Relative to the first vertex: no cancellation from far-off coordinates.
  const Eigen::Vector2d o = polygon.front();
  double twice = 0;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k] - o, b = polygon[k + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

Eigen::Matrix2d polygon_second_moments(const std::vector<Eigen::Vector2d>& polygon) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  if (polygon.size() < 3) return m;
  const Eigen::Vector2d o = polygon.front();
  double area = 0;
  Eigen::Vector2d first{0, 0};
  double ixx = 0, iyy = 0, ixy = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k] - o, b = polygon[(k + 1) % polygon.size()] - o;
    const double cross = a.x() * b.y() - b.x() * a.y();
    area += cross / 2;
    first += cross / 6 * (a + b);
    ixx += cross / 12 * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x());
    iyy += cross / 12 * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y());
    ixy += cross / 24 * (a.x() * b.y() + 2 * a.x() * a.y() + 2 * b.x() * b.y() + b.x() * a.y());
  }
  if (area == 0) return m;
  const Eigen::Vector2d c = first / area;
  m << ixx - area * c.x() * c.x(), ixy - area * c.x() * c.y(), ixy - area * c.x() * c.y(), iyy - area * c.y() * c.y();
  return m;
}

ShapeFit second_moment_ellipse(const std::vector<Eigen::Vector2d>& polygon) {
  ShapeFit fit;
  const double area = signed_area(polygon);
  if (!(area != 0)) return fit;
  const Eigen::Matrix2d per_area = polygon_second_moments(polygon) / area;
  const SymmetricEigen eigen = symmetric_eigen(per_area(0, 0), per_area(0, 1), per_area(1, 1));
  if (!(eigen.l2 > 0)) return fit;
  fit.aspect = std::sqrt(eigen.l1 / eigen.l2);
  if (!is_isotropic(eigen.l1, eigen.l2)) fit.theta = eigen.angle;
  return fit;
}

}  // namespace cellstress::geometry
