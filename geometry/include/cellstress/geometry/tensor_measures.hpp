#pragma once
// Small geometric and tensor measures used for every cell and disc
// (METHOD.md sections 4 and 5).

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace cellstress::geometry {

// An axial angle of direction v, in [0, pi).
double axial_angle(const Eigen::Vector2d& v);

// Angle difference wrapped into [-pi/2, pi/2).
double wrap_axial_difference(double angle);

// True when (l1 - l2) <= 1e-9 (|l1| + |l2|) for eigenvalues l1 >= l2:
// the tensor has no principal direction. (For a positive definite tensor the
// scale is l1 + l2, as in METHOD.md.)
bool is_isotropic(double l1, double l2);

// Principal analysis of a symmetric 2x2 stress (compression positive).
struct PrincipalStress {
  Eigen::Matrix2d tensor = Eigen::Matrix2d::Constant(NAN);  // the symmetric tensor analysed
  double s1 = NAN, s2 = NAN;  // s1 >= s2
  double p = NAN, q = NAN;    // (s1 + s2)/2, (s1 - s2)/2
  double h = NAN;             // q/p; NaN when p <= 0
  double theta = NAN;         // direction of s1 in [0, pi); NaN when isotropic
};
// The symmetric part of a 2x2 tensor, as stored for every cell.
struct SymmetricTensor {
  double xx = NAN, xy = NAN, yy = NAN;
};
SymmetricTensor symmetric_part(const Eigen::Matrix2d& tensor);

// Input: any 2x2 tensor; its symmetric part is analysed (closed form).
PrincipalStress principal_stress(const Eigen::Matrix2d& tensor);
PrincipalStress principal_stress(const SymmetricTensor& tensor);

// Signed (shoelace) area of a closed polygon; counterclockwise is positive.
double signed_area(const std::vector<Eigen::Vector2d>& polygon);

// The ellipse with the polygon's central second moments of area per unit
// area: M / A = diag(a^2, b^2) / 4 in its axes, a >= b.
struct ShapeFit {
  double theta = NAN;   // major axis in [0, pi); NaN when isotropic
  double aspect = NAN;  // a/b >= 1; NaN for a degenerate polygon (zero area or a line)
};
ShapeFit second_moment_ellipse(const std::vector<Eigen::Vector2d>& polygon);

// The least-squares ellipse through points: the direct fit of Fitzgibbon,
// Pilu and Fisher (1999) in the numerically stable form of Halir and
// Flusser (1998). Of the conics A x^2 + B xy + C y^2 + D x + E y + F = 0
// with 4AC - B^2 = 1 it takes the one with the least sum of squared
// algebraic residuals; the points are first moved to their mean and scaled
// to unit RMS distance (neither changes the axes' angle or ratio). Points on
// an ellipse give that ellipse exactly (to round-off); any 5 points in
// general position give the conic through them.
// Returns nothing for fewer than 5 points, for points that leave the fit
// undetermined (all on a line, or fewer than 5 distinct), and when the best
// conic is not a real ellipse.
std::optional<ShapeFit> conic_ellipse(const std::vector<Eigen::Vector2d>& points);

// Central second moments of area of a closed polygon (Green's theorem),
// M = integral over the polygon of (x - c)(x - c)^T, signed like the area.
Eigen::Matrix2d polygon_second_moments(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace cellstress::geometry
