#include "cellstress/geometry/tensor_measures.hpp"

#include <Eigen/Dense>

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

std::optional<ShapeFit> conic_ellipse(const std::vector<Eigen::Vector2d>& points) {
  const std::size_t n = points.size();
  if (n < 5) return std::nullopt;
  Eigen::Vector2d mean{0, 0};
  for (const Eigen::Vector2d& x : points) mean += x;
  mean /= static_cast<double>(n);
  double spread = 0;
  for (const Eigen::Vector2d& x : points) spread += (x - mean).squaredNorm();
  spread = std::sqrt(spread / static_cast<double>(n));
  if (!(spread > 0) || !std::isfinite(spread)) return std::nullopt;
  // Scatter matrices of the quadratic part (x^2, xy, y^2) and the linear
  // part (x, y, 1) of the design matrix.
  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero(), s2 = Eigen::Matrix3d::Zero(), s3 = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector2d& point : points) {
    const Eigen::Vector2d x = (point - mean) / spread;
    const Eigen::Vector3d quadratic(x.x() * x.x(), x.x() * x.y(), x.y() * x.y()), linear(x.x(), x.y(), 1);
    s1 += quadratic * quadratic.transpose();
    s2 += quadratic * linear.transpose();
    s3 += linear * linear.transpose();
  }
  // Points on a line leave s3 singular.
  const Eigen::FullPivLU<Eigen::Matrix3d> s3_lu(s3);
  if (!s3_lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d t = -s3_lu.solve(s2.transpose());  // linear part = t * quadratic part
  const Eigen::Matrix3d reduced = s1 + s2 * t;
  // The residual form of the quadratic part: positive semidefinite, with a
  // null vector for an exact fit. Two or more (fewer than 5 distinct points)
  // leave the conic undetermined.
  const Eigen::Vector3d residual_form = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(reduced, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(residual_form(1) > 1e-9 * residual_form(2))) return std::nullopt;
  // Multiply by the inverse of the constraint matrix [[0, 0, 2], [0, -1, 0], [2, 0, 0]].
  Eigen::Matrix3d m;
  m.row(0) = reduced.row(2) / 2;
  m.row(1) = -reduced.row(1);
  m.row(2) = reduced.row(0) / 2;
  const Eigen::EigenSolver<Eigen::Matrix3d> eigen(m);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  // Exactly one eigenvector satisfies the ellipse constraint 4AC - B^2 > 0.
  std::optional<Eigen::Vector3d> quadratic;
  double best = 0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = eigen.eigenvectors().col(k).real();
    const double constraint = (4 * v(0) * v(2) - v(1) * v(1)) / v.squaredNorm();
    if (constraint > best) {
      best = constraint;
      quadratic = v;
    }
  }
  if (!quadratic) return std::nullopt;
  const Eigen::Vector3d q = *quadratic, l = t * q;
  // Centre where the gradient vanishes; the conic there is
  // (x - c)^T Q (x - c) = -f_centre with Q = [[A, B/2], [B/2, C]].
  const double a = q(0), b = q(1) / 2, c = q(2), d = l(0) / 2, e = l(1) / 2, f = l(2);
  const double det = a * c - b * b;
  const Eigen::Vector2d centre((b * e - c * d) / det, (b * d - a * e) / det);
  const double f_centre = f + d * centre.x() + e * centre.y();
  // A real ellipse: Q definite with -f_centre of its sign. Its semi-axes
  // squared are -f_centre / (eigenvalues of Q).
  const double sign = f_centre < 0 ? 1.0 : -1.0;
  const SymmetricEigen form = symmetric_eigen(sign * a, sign * b, sign * c);
  if (!(form.l2 > 0) || !(f_centre != 0)) return std::nullopt;
  ShapeFit fit;
  fit.aspect = std::sqrt(form.l1 / form.l2);
  // The major axis lies along the eigenvector of the smaller eigenvalue.
  if (!is_isotropic(1 / form.l2, 1 / form.l1)) {
    double angle = form.angle + M_PI / 2;
    if (angle >= M_PI) angle -= M_PI;
    fit.theta = angle;
  }
  return fit;
}

}  // namespace cellstress::geometry
