#include "cellstress/stats/fits.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cellstress::stats {
namespace {

constexpr double pi = 3.14159265358979323846;

bool truncated(double hmax) { return hmax > 0 && std::isfinite(hmax); }

// Log-likelihood of the truncated Weibull with its gradient and Hessian in
// (lambda, m). With l_i = ln(h_i/lambda), w_i = exp(m l_i), u = (hmax/lambda)^m
// and T(u) = -ln(1 - exp(-u)) = ln C:
//   lnL = n ln m - n m ln lambda + (m-1) sum ln h - sum w + n T(u).
struct WeibullLikelihood {
  std::vector<double> log_h;
  double hmax;
  double sum_log_h = 0;

  WeibullLikelihood(const std::vector<double>& sample, double h) : log_h(sample.size()), hmax(h) {
    for (std::size_t i = 0; i < sample.size(); ++i) sum_log_h += log_h[i] = std::log(sample[i]);
  }

  double value(double lambda, double m, Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian) const {
    const double n = static_cast<double>(log_h.size());
    const double log_lambda = std::log(lambda);
    double sw = 0, swl = 0, swll = 0;
    for (double log_x : log_h) {
      const double l = log_x - log_lambda;
      const double w = std::exp(m * l);
      sw += w;
      swl += w * l;
      swll += w * l * l;
    }
    const double sum_l = sum_log_h - n * log_lambda;
    double lnL = n * std::log(m) - n * m * log_lambda + (m - 1) * sum_log_h - sw;
    Eigen::Vector2d g(m / lambda * (sw - n), n / m + sum_l - swl);
    Eigen::Matrix2d H;
    H(0, 0) = n * m / (lambda * lambda) - m * (m + 1) * sw / (lambda * lambda);
    H(1, 1) = -n / (m * m) - swll;
    H(0, 1) = H(1, 0) = -n / lambda + sw / lambda + m / lambda * swl;
    if (truncated(hmax)) {
      const double L = std::log(hmax / lambda);
      const double u = std::exp(m * L);
      const double T = -std::log(-std::expm1(-u));
      const double em1 = std::expm1(u);
      const double T1 = std::isfinite(em1) ? -1 / em1 : 0.0;
      const double T2 = std::isfinite(em1) ? 1 / (em1 * -std::expm1(-u)) : 0.0;
      const double u_l = -m * u / lambda, u_m = u * L;
      const double u_ll = m * (m + 1) * u / (lambda * lambda), u_mm = u * L * L;
      const double u_lm = -(u / lambda) * (1 + m * L);
      lnL += n * T;
      g(0) += n * T1 * u_l;
      g(1) += n * T1 * u_m;
      H(0, 0) += n * (T2 * u_l * u_l + T1 * u_ll);
      H(1, 1) += n * (T2 * u_m * u_m + T1 * u_mm);
      H(0, 1) += n * (T2 * u_l * u_m + T1 * u_lm);
      H(1, 0) = H(0, 1);
    }
    if (gradient) *gradient = g;
    if (hessian) *hessian = H;
    return lnL;
  }
};

void check_sample(const std::vector<double>& sample, double hmax, std::size_t minimum, const char* what) {
  if (sample.size() < minimum)
    throw std::invalid_argument(std::string(what) + ": need at least " + std::to_string(minimum) + " values, got " +
                                std::to_string(sample.size()));
  for (double x : sample) {
    if (!(x > 0) || !std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": values must be finite and > 0");
    if (truncated(hmax) && x > hmax * (1 + 1e-12))
      throw std::invalid_argument(std::string(what) + ": value above the truncation point");
  }
  const auto [lo, hi] = std::minmax_element(sample.begin(), sample.end());
  if (!(*hi > *lo * (1 + 1e-12))) throw std::invalid_argument(std::string(what) + ": sample has no spread");
}

// Starting point from the untruncated Weibull's log-moments:
// sd(ln h) = pi / (m sqrt 6), mean(ln h) = ln lambda - gamma_E / m.
void log_moment_start(const std::vector<double>& sample, double& lambda, double& m) {
  double mean = 0, squares = 0;
  for (double x : sample) mean += std::log(x);
  mean /= static_cast<double>(sample.size());
  for (double x : sample) squares += (std::log(x) - mean) * (std::log(x) - mean);
  const double sd = std::sqrt(squares / static_cast<double>(sample.size()));
  m = sd > 0 ? pi / (std::sqrt(6.0) * sd) : 10.0;
  lambda = std::exp(mean + 0.5772156649015329 / m);
}

void finish_fit(WeibullFit& fit, const std::vector<double>& sample) {
  fit.n = sample.size();
  const TruncatedWeibull& model = fit.model;
  fit.ks_statistic = ks_statistic(sample, [&](double h) { return model.cdf(h); });
  fit.ks_p = ks_p_value(fit.ks_statistic, fit.n);
}

}  // namespace

double TruncatedWeibull::cdf(double h) const {
  if (!(h > 0)) return 0;
  if (truncated(hmax) && h >= hmax) return 1;
  const boost::math::weibull_distribution<double> weibull(m, lambda);
  const double F = boost::math::cdf(weibull, h);
  return truncated(hmax) ? F / boost::math::cdf(weibull, hmax) : F;
}

double TruncatedWeibull::pdf(double h) const {
  if (!(h > 0) || (truncated(hmax) && h > hmax)) return 0;
  const boost::math::weibull_distribution<double> weibull(m, lambda);
  const double f = boost::math::pdf(weibull, h);
  return truncated(hmax) ? f / boost::math::cdf(weibull, hmax) : f;
}

double TruncatedWeibull::weibull_hazard(double h) const { return m * std::pow(h, m - 1) / std::pow(lambda, m); }

double TruncatedWeibull::hazard(double h) const {
  const double survival = 1 - cdf(h);
  return survival > 0 ? pdf(h) / survival : std::numeric_limits<double>::infinity();
}

double TruncatedWeibull::log_likelihood(const std::vector<double>& sample) const {
  return WeibullLikelihood(sample, hmax).value(lambda, m, nullptr, nullptr);
}

WeibullFit fit_truncated_weibull(const std::vector<double>& sample, double hmax) {
  check_sample(sample, hmax, minimum_weibull_sample, "fit_truncated_weibull");
  const WeibullLikelihood likelihood(sample, hmax);
  double lambda, m;
  log_moment_start(sample, lambda, m);
  // Newton in (ln lambda, ln m), which keeps both positive. Where the
  // Hessian is not negative definite, it is shifted until it is
  // (Levenberg); every step is halved until the likelihood does not drop.
  Eigen::Vector2d g;
  Eigen::Matrix2d H;
  double lnL = likelihood.value(lambda, m, &g, &H);
  WeibullFit fit;
  bool converged = false;
  for (int iteration = 0; iteration < 200 && !converged; ++iteration) {
    fit.iterations = iteration + 1;
    const Eigen::Vector2d scale(lambda, m);
    const Eigen::Vector2d g_log = scale.cwiseProduct(g);
    Eigen::Matrix2d H_log = scale.asDiagonal() * H * scale.asDiagonal();
    H_log.diagonal() += g_log;
    Eigen::Matrix2d A = -H_log;
    double shift = 0;
    Eigen::LLT<Eigen::Matrix2d> llt(A);
    while (llt.info() != Eigen::Success) {
      shift = shift == 0 ? 1e-6 * (1 + A.diagonal().cwiseAbs().maxCoeff()) : 10 * shift;
      llt.compute(A + shift * Eigen::Matrix2d::Identity());
    }
    Eigen::Vector2d step = llt.solve(g_log);
    step = step.cwiseMax(-2.0).cwiseMin(2.0);
    double factor = 1;
    for (int halving = 0; halving < 60; ++halving, factor *= 0.5) {
      const double lambda_new = lambda * std::exp(factor * step(0));
      const double m_new = m * std::exp(factor * step(1));
      Eigen::Vector2d g_new;
      Eigen::Matrix2d H_new;
      const double lnL_new = likelihood.value(lambda_new, m_new, &g_new, &H_new);
      if (std::isfinite(lnL_new) && lnL_new >= lnL - 1e-12 * std::abs(lnL)) {
        lambda = lambda_new;
        m = m_new;
        lnL = lnL_new;
        g = g_new;
        H = H_new;
        break;
      }
    }
    converged = shift == 0 && (factor * step).cwiseAbs().maxCoeff() < 1e-11;
  }
  // With truncation the family's limit lambda -> infinity is the power law
  // m h^(m-1) / hmax^m; a sample closer to it than to any Weibull has no
  // finite maximum and the iteration runs away.
  if (truncated(hmax) && lambda > 1e6 * hmax)
    throw std::runtime_error("fit_truncated_weibull: no finite maximum (lambda runs to infinity: the sample looks "
                             "like the power law m h^(m-1)/hmax^m)");
  if (!converged) throw std::runtime_error("fit_truncated_weibull: Newton iteration did not converge");
  const Eigen::Matrix2d information = -H;
  if (!(information.determinant() > 0) || !(information(0, 0) > 0))
    throw std::runtime_error("fit_truncated_weibull: information matrix not positive definite");
  const Eigen::Matrix2d covariance = information.inverse();
  fit.model = {lambda, m, hmax};
  fit.lambda_error = std::sqrt(covariance(0, 0));
  fit.m_error = std::sqrt(covariance(1, 1));
  fit.covariance = covariance(0, 1);
  fit.log_likelihood = lnL;
  finish_fit(fit, sample);
  return fit;
}

WeibullFit fit_truncated_weibull_fixed_m(const std::vector<double>& sample, double hmax, double m) {
  check_sample(sample, hmax, minimum_weibull_sample, "fit_truncated_weibull_fixed_m");
  if (!(m > 0)) throw std::invalid_argument("fit_truncated_weibull_fixed_m: m must be > 0");
  const WeibullLikelihood likelihood(sample, hmax);
  double lambda, m_start;
  log_moment_start(sample, lambda, m_start);
  Eigen::Vector2d g;
  Eigen::Matrix2d H;
  double lnL = likelihood.value(lambda, m, &g, &H);
  WeibullFit fit;
  bool converged = false;
  for (int iteration = 0; iteration < 200 && !converged; ++iteration) {
    fit.iterations = iteration + 1;
    // Newton in ln lambda; the curvature is replaced by a safe negative value
    // where it is not negative.
    const double g_log = lambda * g(0);
    double h_log = lambda * lambda * H(0, 0) + g_log;
    if (!(h_log < 0)) h_log = -std::abs(g_log) - 1;
    const double step = std::clamp(-g_log / h_log, -2.0, 2.0);
    double factor = 1;
    for (int halving = 0; halving < 60; ++halving, factor *= 0.5) {
      const double lambda_new = lambda * std::exp(factor * step);
      Eigen::Vector2d g_new;
      Eigen::Matrix2d H_new;
      const double lnL_new = likelihood.value(lambda_new, m, &g_new, &H_new);
      if (std::isfinite(lnL_new) && lnL_new >= lnL - 1e-12 * std::abs(lnL)) {
        lambda = lambda_new;
        lnL = lnL_new;
        g = g_new;
        H = H_new;
        break;
      }
    }
    converged = std::abs(factor * step) < 1e-11;
  }
  if (!converged || !(H(0, 0) < 0)) throw std::runtime_error("fit_truncated_weibull_fixed_m: did not converge");
  fit.model = {lambda, m, hmax};
  fit.lambda_error = std::sqrt(-1 / H(0, 0));
  fit.log_likelihood = lnL;
  finish_fit(fit, sample);
  return fit;
}

LikelihoodRatioTest weibull_shape_test(const std::vector<double>& sample, double hmax, double m0) {
  const WeibullFit free_fit = fit_truncated_weibull(sample, hmax);
  const WeibullFit fixed_fit = fit_truncated_weibull_fixed_m(sample, hmax, m0);
  LikelihoodRatioTest test;
  // The free maximum is at least the constrained one; clamp round-off.
  test.lnL_diff = std::max(0.0, free_fit.log_likelihood - fixed_fit.log_likelihood);
  test.p = boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(1), 2 * test.lnL_diff));
  return test;
}

double kgamma_pdf(double x, double k) {
  if (!(x > 0)) return 0;
  return std::exp(k * std::log(k) + (k - 1) * std::log(x) - k * x - std::lgamma(k));
}

KGammaFit fit_kgamma(const std::vector<double>& sample) {
  check_sample(sample, 0, minimum_kgamma_sample, "fit_kgamma");
  const double n = static_cast<double>(sample.size());
  double sum_x = 0, sum_log_x = 0;
  for (double x : sample) {
    sum_x += x;
    sum_log_x += std::log(x);
  }
  // Score equation: ln k - psi(k) = mean(x) - mean(ln x) - 1 =: c >= 0; the
  // left side falls monotonically from +infinity to 0, so the root is unique.
  const double c = sum_x / n - sum_log_x / n - 1;
  if (!(c > 1e-14)) throw std::invalid_argument("fit_kgamma: sample has no spread (k would be infinite)");
  auto score = [c](double k) { return std::log(k) - boost::math::digamma(k) - c; };
  boost::math::tools::eps_tolerance<double> tolerance(52);
  std::uintmax_t max_iterations = 200;
  const auto [lo, hi] = boost::math::tools::bracket_and_solve_root(score, 1.0, 2.0, false, tolerance, max_iterations);
  KGammaFit fit;
  fit.k = 0.5 * (lo + hi);
  fit.n = sample.size();
  const double information = n * (boost::math::trigamma(fit.k) - 1 / fit.k);
  fit.k_error = 1 / std::sqrt(information);
  fit.log_likelihood = n * (fit.k * std::log(fit.k) - std::lgamma(fit.k)) + (fit.k - 1) * sum_log_x - fit.k * sum_x;
  return fit;
}

namespace {

// The k of the largest objective on [0.05, 200] (Brent on ln k, to about
// eight digits) and the objective's second derivative in k there.
struct OneParameterMaximum {
  double k = 0, value = 0, curvature = 0;
};
template <class Objective>
OneParameterMaximum maximise_over_k(const Objective& objective) {
  std::uintmax_t max_iterations = 200;
  const auto [log_k, minus_value] = boost::math::tools::brent_find_minima(
      [&](double u) { return -objective(std::exp(u)); }, std::log(0.05), std::log(200.0), 30, max_iterations);
  OneParameterMaximum m;
  m.k = std::exp(log_k);
  m.value = -minus_value;
  const double step = 1e-3 * m.k;
  m.curvature = (objective(m.k + step) - 2 * m.value + objective(m.k - step)) / (step * step);
  return m;
}

double log_kgamma_pdf(double x, double k) { return k * std::log(k) + (k - 1) * std::log(x) - k * x - std::lgamma(k); }

}  // namespace

KGammaFit fit_discrete_kgamma(const std::vector<ScaledIntegerCounts>& groups) {
  std::size_t n = 0;
  for (const ScaledIntegerCounts& g : groups) {
    if (!(g.scale > 0) || !std::isfinite(g.scale))
      throw std::invalid_argument("fit_discrete_kgamma: a group's scale must be finite and > 0");
    for (const auto& [e, count] : g.counts) {
      if (e < 1) throw std::invalid_argument("fit_discrete_kgamma: values must be integers >= 1");
      n += count;
    }
  }
  if (n < minimum_kgamma_sample)
    throw std::invalid_argument("fit_discrete_kgamma: need at least " + std::to_string(minimum_kgamma_sample) +
                                " values, got " + std::to_string(n));
  // The normalisation runs to e/s = 60: beyond it f_k is below e^-50 of its
  // peak for any k >= 0.05 that the data allow.
  const auto log_likelihood = [&](double k) {
    double sum = 0;
    for (const ScaledIntegerCounts& g : groups) {
      if (g.counts.empty()) continue;
      const auto last = std::max(g.counts.rbegin()->first, static_cast<std::int64_t>(std::ceil(60 * g.scale)));
      double norm = 0;
      for (std::int64_t e = 1; e <= last; ++e) norm += std::exp(log_kgamma_pdf(e / g.scale, k));
      const double log_norm = std::log(norm);
      for (const auto& [e, count] : g.counts)
        sum += static_cast<double>(count) * (log_kgamma_pdf(static_cast<double>(e) / g.scale, k) - log_norm);
    }
    return sum;
  };
  const OneParameterMaximum best = maximise_over_k(log_likelihood);
  if (!(best.curvature < 0)) throw std::runtime_error("fit_discrete_kgamma: the likelihood has no maximum in k");
  KGammaFit fit;
  fit.k = best.k;
  fit.k_error = 1 / std::sqrt(-best.curvature);
  fit.log_likelihood = best.value;
  fit.n = n;
  return fit;
}

KGammaFit fit_kgamma_to_points(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& error) {
  if (x.size() != y.size() || x.size() != error.size())
    throw std::invalid_argument("fit_kgamma_to_points: x, y and error differ in length");
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(error[i] > 0)) continue;
    if (!(x[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(error[i]))
      throw std::invalid_argument("fit_kgamma_to_points: x must be finite and > 0, y and error finite");
    used.push_back(i);
  }
  if (used.size() < 3) throw std::invalid_argument("fit_kgamma_to_points: fewer than three points with an error");
  const auto chi2 = [&](double k) {
    double sum = 0;
    for (std::size_t i : used) {
      const double residual = (y[i] - kgamma_pdf(x[i], k)) / error[i];
      sum += residual * residual;
    }
    return sum;
  };
  const OneParameterMaximum best = maximise_over_k([&](double k) { return -chi2(k); });
  if (!(best.curvature < 0)) throw std::runtime_error("fit_kgamma_to_points: chi^2 has no minimum in k");
  KGammaFit fit;
  fit.k = best.k;
  const double chi2_min = -best.value, dof = static_cast<double>(used.size() - 1);
  // delta chi^2 = 1: chi^2 ~ chi2_min + (k - k0)^2 / sigma^2, its curvature 2 / sigma^2.
  fit.k_error = std::sqrt(2 / -best.curvature) * std::max(1.0, std::sqrt(chi2_min / dof));
  fit.log_likelihood = -0.5 * chi2_min;
  fit.n = used.size();
  return fit;
}

double ks_p_value(double d, std::size_t n) {
  if (n == 0) return 1;
  const double root_n = std::sqrt(static_cast<double>(n));
  const double x = (root_n + 0.12 + 0.11 / root_n) * d;
  if (x <= 0) return 1;
  double q = 0;
  if (x < 1) {
    // Q = 1 - sqrt(2 pi)/x sum_k exp(-(2k-1)^2 pi^2 / (8 x^2)), fast for small x.
    double sum = 0;
    for (int k = 1; k <= 20; ++k) sum += std::exp(-(2 * k - 1) * (2 * k - 1) * pi * pi / (8 * x * x));
    q = 1 - std::sqrt(2 * pi) / x * sum;
  } else {
    // Q = 2 sum_k (-1)^(k-1) exp(-2 k^2 x^2), fast for large x.
    for (int k = 1; k <= 100; ++k) q += (k % 2 ? 2 : -2) * std::exp(-2.0 * k * k * x * x);
  }
  return std::clamp(q, 0.0, 1.0);
}

std::vector<HazardPoint> empirical_hazard(const std::vector<double>& sample, const std::vector<double>& edges) {
  if (edges.size() < 2) throw std::invalid_argument("empirical_hazard: need at least two edges");
  std::vector<double> sorted;
  for (double x : sample)
    if (std::isfinite(x)) sorted.push_back(x);
  std::sort(sorted.begin(), sorted.end());
  std::vector<HazardPoint> points;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const bool last = i + 2 == edges.size();
    const auto first = std::lower_bound(sorted.begin(), sorted.end(), edges[i]);
    const auto end = last ? std::upper_bound(sorted.begin(), sorted.end(), edges[i + 1])
                          : std::lower_bound(sorted.begin(), sorted.end(), edges[i + 1]);
    HazardPoint p;
    p.lo = edges[i];
    p.hi = edges[i + 1];
    p.events = static_cast<std::size_t>(end - first);
    p.at_risk = static_cast<std::size_t>(sorted.end() - first);
    if (p.events == 0) continue;
    const double w = p.hi - p.lo, d = static_cast<double>(p.events);
    p.rate = d / (w * (static_cast<double>(p.at_risk) - d / 2));
    p.error = p.rate * std::sqrt(std::max(0.0, 1 - (p.rate * w / 2) * (p.rate * w / 2)) / d);
    points.push_back(p);
  }
  return points;
}

}  // namespace cellstress::stats
