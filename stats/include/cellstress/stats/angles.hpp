#pragma once
// Correlations of axial angles (directions modulo pi, given in [0, pi)).
//
// pearson_phi: the linear coefficient of METHOD.md,
//   Phi = sum da db / sqrt(sum da^2 sum db^2), da = a - mean(a),
// on the angles as given; it changes when the range [0, pi) is cut elsewhere.
// axial_correlation: the Fisher-Lee circular correlation of the doubled
// angles 2a, 2b,
//   rho = sum_{i<j} sin(2a_i-2a_j) sin(2b_i-2b_j)
//         / sqrt(sum_{i<j} sin^2(2a_i-2a_j) sum_{i<j} sin^2(2b_i-2b_j)),
// which depends on differences of axes only: it does not change when either
// angle is rotated or the range is cut elsewhere; +1 when b = a + const,
// -1 when b = -a + const. Evaluated in O(n) from trigonometric sums.
// alignment: <cos 2(b - a)> with the standard error of the mean.
// Errors of Phi and rho are leave-one-out jackknife errors (O(n)). For rho
// they are conservative (too large) when the axes are independent and
// uniform, where rho is a degenerate statistic of order 1/n.
// Pairs with a NaN in either angle are left out; fewer than 3 pairs give
// n < 3 and value/error NaN (callers must check n).

#include <cstddef>
#include <vector>

namespace cellstress::stats {

struct Correlation {
  double value = 0, error = 0;
  std::size_t n = 0;
};

Correlation pearson_phi(const std::vector<double>& a, const std::vector<double>& b);
Correlation axial_correlation(const std::vector<double>& a, const std::vector<double>& b);
Correlation alignment(const std::vector<double>& a, const std::vector<double>& b);

// Normalised joint density P(a,b) / (P(a) P(b)) = N N_ij / (N_i N_j) on a
// bins x bins grid over [0, pi)^2; NaN where a marginal bin is empty.
struct JointDensity {
  std::size_t bins = 0;
  std::size_t n = 0;
  std::vector<double> ratio;  // ratio[i * bins + j]: a in bin i, b in bin j
  std::vector<std::size_t> counts;
};
JointDensity normalised_joint_density(const std::vector<double>& a, const std::vector<double>& b, std::size_t bins);

// Angle t (any real) mapped to the axial range [cut, cut + pi).
double wrap_axial(double t, double cut = 0);

}  // namespace cellstress::stats
