#include "cellstress/stats/estimators.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace cellstress::stats {

MeanWithError mean_with_error(const std::vector<double>& values) {
  MeanWithError r;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++r.n;
    }
  if (r.n == 0) return r;
  r.mean = sum / static_cast<double>(r.n);
  if (r.n < 2) return r;
  double squares = 0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - r.mean) * (v - r.mean);
  r.std_dev = std::sqrt(squares / static_cast<double>(r.n - 1));
  r.error = r.std_dev / std::sqrt(static_cast<double>(r.n));
  return r;
}

double stratified_bootstrap_error(const std::vector<std::vector<double>>& strata, const StrataStatistic& statistic,
                                  std::size_t resamples, std::uint64_t seed) {
  if (resamples < 2) throw std::invalid_argument("stratified_bootstrap_error: need >= 2 resamples");
  std::vector<double> centres;
  for (const auto& values : strata) {
    if (values.size() < 2) throw std::invalid_argument("stratified_bootstrap_error: need >= 2 values per stratum");
    centres.push_back(mean_with_error(values).mean);
  }
  std::mt19937_64 rng(seed);
  std::vector<MeanWithError> resampled(strata.size());
  std::vector<double> estimates(resamples);
  for (auto& estimate : estimates) {
    for (std::size_t k = 0; k < strata.size(); ++k) {
      const double* values = strata[k].data();
      const std::size_t count = strata[k].size();
      const double centre = centres[k], n = static_cast<double>(count);
      std::uniform_int_distribution<std::size_t> pick(0, count - 1);
      double sum = 0, squares = 0;
      for (std::size_t draw = 0; draw < count; ++draw) {
        const double d = values[pick(rng)] - centre;
        sum += d;
        squares += d * d;
      }
      const double variance = (squares - sum * sum / n) / (n - 1);
      MeanWithError& m = resampled[k];
      m.mean = centre + sum / n;
      m.std_dev = variance > 0 ? std::sqrt(variance) : 0;
      m.error = variance > 0 ? std::sqrt(variance / n) : 0;
      m.n = count;
    }
    estimate = statistic(resampled);
  }
  return mean_with_error(estimates).std_dev;
}

double jackknife_error(const std::vector<double>& leave_one_out) {
  const std::size_t n = leave_one_out.size();
  if (n < 2) throw std::invalid_argument("jackknife_error: need at least two estimates");
  double mean = 0;
  for (double t : leave_one_out) mean += t;
  mean /= static_cast<double>(n);
  double squares = 0;
  for (double t : leave_one_out) squares += (t - mean) * (t - mean);
  return std::sqrt(static_cast<double>(n - 1) / static_cast<double>(n) * squares);
}

double jackknife_error(const std::vector<double>& data, const Statistic& statistic) {
  std::vector<double> estimates(data.size()), without;
  without.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    without.assign(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(i));
    without.insert(without.end(), data.begin() + static_cast<std::ptrdiff_t>(i) + 1, data.end());
    estimates[i] = statistic(without);
  }
  return jackknife_error(estimates);
}

LinearFit weighted_linear_fit(const std::vector<double>& x, const std::vector<double>& y,
                              const std::vector<double>& sigma) {
  const std::size_t n = x.size();
  if (y.size() != n || sigma.size() != n) throw std::invalid_argument("weighted_linear_fit: sizes differ");
  if (n < 2) throw std::invalid_argument("weighted_linear_fit: need at least two points");
  Eigen::MatrixX2d design(n, 2);
  Eigen::VectorXd weight(n), target(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(sigma[i] > 0) || !std::isfinite(sigma[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("weighted_linear_fit: non-finite point or sigma <= 0");
    design(i, 0) = 1;
    design(i, 1) = x[i];
    weight(i) = 1 / (sigma[i] * sigma[i]);
    target(i) = y[i];
  }
  if (std::all_of(x.begin(), x.end(), [&](double xi) { return xi == x.front(); }))
    throw std::invalid_argument("weighted_linear_fit: x values must not all be equal");
  // Least squares on the rows scaled by 1/sigma with Householder QR, not the
  // normal equations: weights may span many orders of magnitude.
  const Eigen::VectorXd root_weight = weight.cwiseSqrt();
  const Eigen::MatrixX2d scaled = root_weight.asDiagonal() * design;
  const Eigen::HouseholderQR<Eigen::MatrixX2d> qr(scaled);
  const Eigen::Vector2d beta = qr.solve(Eigen::VectorXd(root_weight.cwiseProduct(target)));
  const Eigen::Matrix2d r = qr.matrixQR().topRows<2>().triangularView<Eigen::Upper>();
  if (!(std::abs(r(0, 0)) > 0) || !(std::abs(r(1, 1)) > 0))
    throw std::invalid_argument("weighted_linear_fit: singular design");
  const Eigen::Matrix2d r_inverse = r.inverse();
  const Eigen::Matrix2d covariance = r_inverse * r_inverse.transpose();
  LinearFit fit;
  fit.intercept = beta(0);
  fit.slope = beta(1);
  fit.intercept_error = std::sqrt(covariance(0, 0));
  fit.slope_error = std::sqrt(covariance(1, 1));
  fit.covariance = covariance(0, 1);
  fit.chi2 = (weight.array() * (target - design * beta).array().square()).sum();
  fit.n = n;
  return fit;
}

}  // namespace cellstress::stats
