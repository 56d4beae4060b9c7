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

double bootstrap_error(std::size_t n, const IndexStatistic& statistic, std::size_t resamples, std::uint64_t seed) {
  if (n == 0 || resamples < 2) throw std::invalid_argument("bootstrap_error: need data and >= 2 resamples");
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> indices(n);
  std::vector<double> estimates(resamples);
  for (auto& estimate : estimates) {
    for (auto& i : indices) i = pick(rng);
    estimate = statistic(indices);
  }
  return mean_with_error(estimates).std_dev;
}

double bootstrap_error(const std::vector<double>& data, const Statistic& statistic, std::size_t resamples,
                       std::uint64_t seed) {
  std::vector<double> resample(data.size());
  return bootstrap_error(
      data.size(),
      [&](const std::vector<std::size_t>& indices) {
        for (std::size_t k = 0; k < indices.size(); ++k) resample[k] = data[indices[k]];
        return statistic(resample);
      },
      resamples, seed);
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
