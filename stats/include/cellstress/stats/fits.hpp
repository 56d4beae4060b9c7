#pragma once
// Maximum-likelihood fits with errors from the observed information matrix
// (the inverse of minus the Hessian of the log-likelihood at its maximum).
//
// Truncated Weibull on (0, hmax]:
//   f(h) = C (m/lambda) (h/lambda)^(m-1) exp(-(h/lambda)^m),
//   C = [1 - exp(-(hmax/lambda)^m)]^-1.
// k-Gamma (mean 1): P(x) = k^k x^(k-1) exp(-k x) / Gamma(k).
//
// The fits take samples > 0 (and <= hmax for the Weibull) and throw
// std::invalid_argument otherwise or when fewer than `minimum_sample` are
// given; std::runtime_error when the maximisation does not converge.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace cellstress::stats {

struct TruncatedWeibull {
  double lambda = 1, m = 1, hmax = 0;  // hmax <= 0 or infinite: no truncation
  double pdf(double h) const;
  double cdf(double h) const;
  // Hazard f/(1-F) of the untruncated Weibull, m h^(m-1) / lambda^m.
  double weibull_hazard(double h) const;
  // Hazard of this truncated density, f/(1-F); infinite at hmax.
  double hazard(double h) const;
  double log_likelihood(const std::vector<double>& sample) const;
};

struct WeibullFit {
  TruncatedWeibull model;
  double lambda_error = 0, m_error = 0, covariance = 0;
  double log_likelihood = 0;
  std::size_t n = 0;
  double ks_statistic = 0;  // sup |F_n - F| against the fitted cdf
  double ks_p = 0;          // Kolmogorov p-value (see ks_p_value)
  int iterations = 0;
};

inline constexpr std::size_t minimum_weibull_sample = 10;

// Free fit of lambda and m (Newton's method on the log-likelihood with its
// analytic gradient and Hessian, with step halving).
WeibullFit fit_truncated_weibull(const std::vector<double>& sample, double hmax);
// Fit of lambda with m held fixed (m_error = 0): the Rayleigh case is m = 2.
WeibullFit fit_truncated_weibull_fixed_m(const std::vector<double>& sample, double hmax, double m);

// Likelihood-ratio test of m = m0 inside the free fit: lnL_diff =
// lnL(free) - lnL(m = m0) >= 0, p from chi-square with 1 degree of freedom
// of 2 lnL_diff.
struct LikelihoodRatioTest {
  double lnL_diff = 0;
  double p = 1;
};
LikelihoodRatioTest weibull_shape_test(const std::vector<double>& sample, double hmax, double m0);

struct KGammaFit {
  double k = 0, k_error = 0;
  double log_likelihood = 0;
  std::size_t n = 0;
};
inline constexpr std::size_t minimum_kgamma_sample = 10;
double kgamma_pdf(double x, double k);
// Maximum likelihood of the continuous density; k_error from the Fisher
// information n (psi'(k) - 1/k).
KGammaFit fit_kgamma(const std::vector<double>& sample);

// The k-Gamma on the integers: in a group with scale s, an integer e >= 1
// (a cell's order less 2) has P(e) = f_k(e/s) / sum_{e' >= 1} f_k(e'/s).
// Maximum likelihood over all groups at once (Brent's method on ln k in
// [ln 0.05, ln 200]); k_error from the curvature of the log-likelihood at
// its maximum. At least minimum_kgamma_sample counts in all.
struct ScaledIntegerCounts {
  double scale = 1;                             // > 0
  std::map<std::int64_t, std::size_t> counts;  // e >= 1 -> how many
};
KGammaFit fit_discrete_kgamma(const std::vector<ScaledIntegerCounts>& groups);

// Weighted least squares of the density to points (x_i, y_i +- error_i),
// e.g. a histogram or a collapse of several; points with error <= 0 are
// left out. k_error from chi^2's curvature (delta chi^2 = 1), times
// sqrt(chi^2 / dof) when that exceeds 1; log_likelihood is -chi^2/2 (the
// Gaussian one, up to a constant); n counts the points.
KGammaFit fit_kgamma_to_points(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& error);

// Kolmogorov-Smirnov distance of `sample` from a continuous cdf.
template <class Cdf>
double ks_statistic(std::vector<double> sample, const Cdf& cdf);
// Asymptotic Kolmogorov p-value of distance d for a sample of n, with
// Stephens' finite-n correction: Q_KS((sqrt(n) + 0.12 + 0.11/sqrt(n)) d).
// With fitted parameters the true p-value is larger (the test is conservative).
double ks_p_value(double d, std::size_t n);

// Empirical hazard rate of a positive sample in bins (life-table estimate):
// g_i = d_i / (w_i (N_i - d_i/2)), with d_i the samples in bin i and N_i
// those at or above its lower edge; error g_i sqrt((1 - (g_i w_i/2)^2) / d_i).
// Bins with d_i = 0 are left out.
struct HazardPoint {
  double lo = 0, hi = 0, rate = 0, error = 0;
  std::size_t events = 0, at_risk = 0;
};
std::vector<HazardPoint> empirical_hazard(const std::vector<double>& sample, const std::vector<double>& edges);

}  // namespace cellstress::stats

#include <algorithm>
#include <cmath>

template <class Cdf>
double cellstress::stats::ks_statistic(std::vector<double> sample, const Cdf& cdf) {
  std::sort(sample.begin(), sample.end());
  const double n = static_cast<double>(sample.size());
  double d = 0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const double f = cdf(sample[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}
