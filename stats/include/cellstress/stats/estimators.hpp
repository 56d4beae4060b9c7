#pragma once
// Means with standard errors, resampling errors (stratified bootstrap,
// jackknife) and weighted linear regression.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace cellstress::stats {

struct MeanWithError {
  double mean = 0;
  double std_dev = 0;  // sample standard deviation (n-1)
  double error = 0;    // standard error of the mean, std_dev / sqrt(n)
  std::size_t n = 0;
};
// Over the finite values (NaNs are left out). Needs n >= 2 for the errors
// (they are 0 for n = 1; everything is 0 for n = 0).
MeanWithError mean_with_error(const std::vector<double>& values);

// Stratified bootstrap: each resample draws, within every stratum, as many
// values as the stratum holds (with replacement); `statistic` receives the
// mean, standard deviation and standard error of every stratum's resample,
// in the order of `strata` (error and std_dev are 0 for a resample without
// spread). Returns the standard deviation of the statistic over `resamples`
// resamples, reproducible from `seed`. One stratum is the plain bootstrap of
// a statistic of the mean. The sums are taken in one pass about each
// stratum's own mean, without copying a resample.
// Needs >= 2 resamples and strata of >= 2 values; throws
// std::invalid_argument otherwise (and lets the statistic's exceptions through).
using StrataStatistic = std::function<double(const std::vector<MeanWithError>&)>;
double stratified_bootstrap_error(const std::vector<std::vector<double>>& strata, const StrataStatistic& statistic,
                                  std::size_t resamples, std::uint64_t seed);

using Statistic = std::function<double(const std::vector<double>&)>;

// Jackknife standard error from the n leave-one-out estimates
// theta_(i): sqrt((n-1)/n * sum (theta_(i) - mean)^2).
double jackknife_error(const std::vector<double>& leave_one_out);
// The same, computing the leave-one-out estimates by calling `statistic` on
// each data set with one element removed (O(n^2): for small samples).
double jackknife_error(const std::vector<double>& data, const Statistic& statistic);

// Weighted least squares y = intercept + slope x with weights 1/sigma^2.
// Errors from the unscaled covariance (X^T W X)^-1, i.e. taking sigma as
// the true errors; chi2 is the weighted residual sum, dof = n - 2.
struct LinearFit {
  double intercept = 0, slope = 0;
  double intercept_error = 0, slope_error = 0;
  double covariance = 0;  // cov(intercept, slope)
  double chi2 = 0;
  std::size_t n = 0;
};
// Needs at least two points with distinct x and positive finite sigma;
// throws std::invalid_argument otherwise.
LinearFit weighted_linear_fit(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& sigma);

}  // namespace cellstress::stats
