#include "cellstress/stats/fits.hpp"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <cmath>
#include <map>
#include <random>

#include "fixtures.hpp"

using namespace cellstress::stats;

namespace {

// n draws of the Weibull truncated at hmax, by inverting its cdf.
std::vector<double> truncated_weibull_sample(double lambda, double m, double hmax, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  const double f_max = -std::expm1(-std::pow(hmax / lambda, m));
  std::vector<double> sample(n);
  for (auto& h : sample) h = lambda * std::pow(-std::log1p(-uniform(rng) * f_max), 1 / m);
  return sample;
}

std::vector<double> kgamma_sample(double k, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::gamma_distribution<double> gamma(k, 1 / k);
  std::vector<double> sample(n);
  for (auto& x : sample) x = gamma(rng);
  return sample;
}

}  // namespace

TEST(TruncatedWeibull, DensityIntegratesToOneOverTheTruncatedRange) {
  for (double hmax : {0.5, 1.0, 2.5}) {
    const TruncatedWeibull w{0.8, 2.3, hmax};
    const double integral =
        boost::math::quadrature::gauss_kronrod<double, 61>::integrate([&](double h) { return w.pdf(h); }, 0.0, hmax);
    EXPECT_NEAR(integral, 1.0, 1e-10) << "hmax " << hmax;
    EXPECT_DOUBLE_EQ(w.cdf(hmax), 1.0);
    EXPECT_EQ(w.pdf(hmax * 1.01), 0.0);
  }
}

TEST(TruncatedWeibull, HazardOfTheUntruncatedFormIsTheWeibullHazard) {
  const TruncatedWeibull w{0.8, 2.3, 0};
  for (double h : {0.1, 0.5, 1.2}) EXPECT_NEAR(w.hazard(h), w.weibull_hazard(h), 1e-12 * w.weibull_hazard(h));
  EXPECT_NEAR(w.weibull_hazard(0.5), 2.3 * std::pow(0.5, 1.3) / std::pow(0.8, 2.3), 1e-14);
}

TEST(TruncatedWeibullFit, AgreesWithScipyOnFixedData) {
  const auto& ref = reference_values()["truncated_weibull"];
  const auto sample = ref["sample"].get<std::vector<double>>();
  const auto fit = fit_truncated_weibull(sample, ref["hmax"].get<double>());
  EXPECT_REL_NEAR(fit.model.lambda, ref["lambda"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.model.m, ref["m"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.log_likelihood, ref["log_likelihood"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.ks_statistic, ref["ks_statistic"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.model.pdf(1.0), ref["pdf_at_1"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.model.cdf(1.0), ref["cdf_at_1"].get<double>(), 1e-6);
  // The reference errors come from a finite-difference Hessian (about 1e-7 accurate).
  EXPECT_REL_NEAR(fit.lambda_error, ref["lambda_err"].get<double>(), 1e-5);
  EXPECT_REL_NEAR(fit.m_error, ref["m_err"].get<double>(), 1e-5);
  EXPECT_EQ(fit.n, sample.size());
}

TEST(TruncatedWeibullFit, RayleighTestAgreesWithScipy) {
  const auto& ref = reference_values()["truncated_weibull"];
  const auto sample = ref["sample"].get<std::vector<double>>();
  const double hmax = ref["hmax"].get<double>();
  const auto rayleigh = fit_truncated_weibull_fixed_m(sample, hmax, 2.0);
  EXPECT_REL_NEAR(rayleigh.model.lambda, ref["rayleigh_lambda"].get<double>(), 1e-6);
  const auto test = weibull_shape_test(sample, hmax, 2.0);
  EXPECT_REL_NEAR(test.lnL_diff, ref["rayleigh_lnL_diff"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(test.p, ref["rayleigh_p"].get<double>(), 1e-6);
}

TEST(TruncatedWeibullFit, UntruncatedFitAgreesWithScipyWeibullMin) {
  const auto& ref = reference_values()["weibull"];
  const auto fit = fit_truncated_weibull(ref["sample"].get<std::vector<double>>(), 0);
  EXPECT_REL_NEAR(fit.model.lambda, ref["lambda"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.model.m, ref["m"].get<double>(), 1e-6);
  // scipy's own weibull_min.fit stops at a looser tolerance.
  EXPECT_REL_NEAR(fit.model.m, ref["scipy_fit_m"].get<double>(), 1e-4);
}

TEST(TruncatedWeibullFit, RecoversParametersWithCorrectCoverageOver200Seeds) {
  // Truncation at 1.6 lambda cuts about 1/5 of the Weibull's mass for m = 1.8.
  const double lambda = 1.1, m = 1.8, hmax = 1.76;
  int lambda_in1 = 0, lambda_in2 = 0, m_in1 = 0, m_in2 = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto fit = fit_truncated_weibull(truncated_weibull_sample(lambda, m, hmax, 800, seed), hmax);
    const double zl = std::abs(fit.model.lambda - lambda) / fit.lambda_error;
    const double zm = std::abs(fit.model.m - m) / fit.m_error;
    lambda_in1 += zl < 1, lambda_in2 += zl < 2, m_in1 += zm < 1, m_in2 += zm < 2;
  }
  // Binomial spread with 200 trials: 0.033 at 68%, 0.015 at 95%.
  EXPECT_NEAR(lambda_in1 / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(m_in1 / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(lambda_in2 / double(seeds), 0.954, 0.045);
  EXPECT_NEAR(m_in2 / double(seeds), 0.954, 0.045);
}

TEST(TruncatedWeibullFit, KsPValueIsNotSmallForTheRightModelAndTinyForAWrongOne) {
  const auto sample = truncated_weibull_sample(1.0, 2.0, 2.0, 2000, 5);
  EXPECT_GT(fit_truncated_weibull(sample, 2.0).ks_p, 0.01);
  // Two narrow peaks: no Weibull has that shape.
  std::vector<double> two_peaks(2000);
  for (std::size_t i = 0; i < two_peaks.size(); ++i)
    two_peaks[i] = (i % 2 ? 0.3 : 1.5) + 0.02 * ((i % 7) - 3.0) / 3.0;
  EXPECT_LT(fit_truncated_weibull(two_peaks, 2.0).ks_p, 1e-6);
}

TEST(TruncatedWeibullFit, RayleighTestRejectsAtTheNominalRateUnderTheNull) {
  int rejected = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed)
    rejected += weibull_shape_test(truncated_weibull_sample(0.7, 2.0, 1.2, 500, 1000 + seed), 1.2, 2.0).p < 0.05;
  EXPECT_NEAR(rejected / double(seeds), 0.05, 0.04);
  EXPECT_LT(weibull_shape_test(truncated_weibull_sample(0.7, 3.0, 1.2, 2000, 1), 1.2, 2.0).p, 1e-6);
}

TEST(TruncatedWeibullFit, PowerLawSampleHasNoFiniteMaximumAndSaysSo) {
  // Density 0.3 h^(-0.7) on (0, 1]: the truncated Weibull's lambda -> infinity limit.
  std::vector<double> sample(2000);
  for (std::size_t i = 0; i < sample.size(); ++i) sample[i] = std::pow((i + 0.5) / sample.size(), 1 / 0.3);
  try {
    fit_truncated_weibull(sample, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no finite maximum"), std::string::npos) << e.what();
  }
}

TEST(TruncatedWeibullFit, RejectsBadSamples) {
  EXPECT_THROW(fit_truncated_weibull(std::vector<double>(20, 1.0), 0), std::invalid_argument);  // no spread
  EXPECT_THROW(fit_truncated_weibull({1, 2, 3}, 0), std::invalid_argument);
  std::vector<double> with_zero(20, 1.0);
  with_zero[3] = 0;
  EXPECT_THROW(fit_truncated_weibull(with_zero, 0), std::invalid_argument);
  std::vector<double> above(20, 1.0);
  above[0] = 3;
  EXPECT_THROW(fit_truncated_weibull(above, 2.0), std::invalid_argument);
}

TEST(KGammaFit, AgreesWithScipyOnFixedData) {
  const auto& ref = reference_values()["kgamma"];
  const auto fit = fit_kgamma(ref["sample"].get<std::vector<double>>());
  EXPECT_REL_NEAR(fit.k, ref["k"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.log_likelihood, ref["log_likelihood"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.k_error, ref["k_err"].get<double>(), 1e-5);
  EXPECT_REL_NEAR(kgamma_pdf(0.7, fit.k), ref["pdf_at_0_7"].get<double>(), 1e-6);
}

TEST(KGammaFit, RecoversKWithCorrectCoverageOver200Seeds) {
  int in1 = 0, in2 = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto fit = fit_kgamma(kgamma_sample(4.5, 600, seed));
    const double z = std::abs(fit.k - 4.5) / fit.k_error;
    in1 += z < 1, in2 += z < 2;
  }
  EXPECT_NEAR(in1 / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(in2 / double(seeds), 0.954, 0.045);
}

TEST(KGammaFit, DensityHasMeanOneAndIntegratesToOne) {
  for (double k : {0.7, 2.0, 9.0}) {
    // tanh-sinh copes with the integrable singularity at 0 when k < 1.
    boost::math::quadrature::tanh_sinh<double> quadrature;
    auto integrate = [&](auto f) { return quadrature.integrate(f, 0.0, INFINITY); };
    EXPECT_NEAR(integrate([&](double x) { return kgamma_pdf(x, k); }), 1.0, 1e-8) << k;
    EXPECT_NEAR(integrate([&](double x) { return x * kgamma_pdf(x, k); }), 1.0, 1e-8) << k;
  }
  EXPECT_THROW(fit_kgamma(std::vector<double>(20, 1.0)), std::invalid_argument);
}

TEST(KolmogorovSmirnov, PValueMatchesScipyKstwobign) {
  for (const auto& point : reference_values()["kolmogorov"]) {
    // n so large that Stephens' correction vanishes: x = sqrt(n) d.
    const std::size_t n = 100000000;
    const double d = point["x"].get<double>() / (std::sqrt(double(n)) + 0.12 + 0.11 / std::sqrt(double(n)));
    EXPECT_NEAR(ks_p_value(d, n), point["q"].get<double>(), 1e-9) << "x " << point["x"];
  }
}

TEST(KolmogorovSmirnov, StatisticOfAHandMadeSample) {
  // Uniform cdf, sorted sample {0.1, 0.5, 0.9}: the empirical cdf steps to
  // 1/3, 2/3, 1; the largest gap is 1/3 - 0.1 just after the first point.
  const double d = ks_statistic({0.9, 0.1, 0.5}, [](double x) { return x; });
  EXPECT_NEAR(d, 1 / 3.0 - 0.1, 1e-15);
}

TEST(EmpiricalHazard, ExponentialSampleHasConstantHazard) {
  std::mt19937_64 rng(9);
  std::exponential_distribution<double> law(1.5);
  std::vector<double> x(100000);
  for (auto& v : x) v = law(rng);
  std::vector<double> edges;
  for (int i = 0; i <= 20; ++i) edges.push_back(0.1 * i);
  const auto points = empirical_hazard(x, edges);
  ASSERT_EQ(points.size(), 20u);
  for (const auto& p : points) EXPECT_NEAR(p.rate, 1.5, 4 * p.error) << "bin at " << p.lo;
  EXPECT_EQ(points[0].at_risk, x.size());
}

TEST(EmpiricalHazard, HandMadeCounts) {
  // Values 0.5, 1.5, 1.5, 2.5 in bins of width 1: at risk 4, 3, 1.
  const auto points = empirical_hazard({0.5, 1.5, 1.5, 2.5}, {0, 1, 2, 3});
  ASSERT_EQ(points.size(), 3u);
  EXPECT_DOUBLE_EQ(points[0].rate, 1 / (4 - 0.5));
  EXPECT_DOUBLE_EQ(points[1].rate, 2 / (3 - 1.0));
  EXPECT_DOUBLE_EQ(points[2].rate, 1 / (1 - 0.5));
  EXPECT_EQ(points[1].at_risk, 3u);
}

namespace {

// Integers e >= 1 drawn from the discrete k-Gamma of scale s (inverse cdf).
ScaledIntegerCounts discrete_kgamma_sample(double k, double scale, std::size_t n, std::uint64_t seed) {
  std::vector<double> weights;
  for (int e = 1; e <= static_cast<int>(60 * scale); ++e) weights.push_back(kgamma_pdf(e / scale, k));
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> draw(weights.begin(), weights.end());
  ScaledIntegerCounts group;
  group.scale = scale;
  for (std::size_t i = 0; i < n; ++i) ++group.counts[draw(rng) + 1];
  return group;
}

}  // namespace

TEST(DiscreteKGammaFit, RecoversKWithCorrectCoverageOver100Seeds) {
  // Two groups of different scales, as two classes n' of Q(n | n') are.
  int in1 = 0, in2 = 0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    const auto fit = fit_discrete_kgamma(
        {discrete_kgamma_sample(3.0, 2.5, 300, 2 * seed), discrete_kgamma_sample(3.0, 3.4, 300, 2 * seed + 1)});
    const double z = std::abs(fit.k - 3.0) / fit.k_error;
    in1 += z < 1, in2 += z < 2;
    EXPECT_EQ(fit.n, 600u);
  }
  EXPECT_NEAR(in1 / double(seeds), 0.683, 0.12);
  EXPECT_NEAR(in2 / double(seeds), 0.954, 0.06);
}

TEST(DiscreteKGammaFit, ApproachesTheContinuousFitWhenTheScaleIsLarge) {
  // At scale 400 the integers e/s sample the density finely: the two fits agree.
  const ScaledIntegerCounts group = discrete_kgamma_sample(2.0, 400, 2000, 7);
  std::vector<double> x;
  for (const auto& [e, count] : group.counts) x.insert(x.end(), count, e / group.scale);
  EXPECT_REL_NEAR(fit_discrete_kgamma({group}).k, fit_kgamma(x).k, 2e-3);
}

TEST(DiscreteKGammaFit, RefusesEmptyAndImpossibleInput) {
  EXPECT_THROW(fit_discrete_kgamma({}), std::invalid_argument);
  EXPECT_THROW(fit_discrete_kgamma({ScaledIntegerCounts{1.0, {{0, 50}}}}), std::invalid_argument);
  EXPECT_THROW(fit_discrete_kgamma({ScaledIntegerCounts{0.0, {{1, 50}}}}), std::invalid_argument);
}

namespace {

// A histogram of a k-Gamma sample as points (bin centre, density +- sqrt(count)/(n w)).
struct Points {
  std::vector<double> x, y, error;
};
Points histogram_points(const std::vector<double>& sample, double width) {
  std::map<std::size_t, std::size_t> counts;
  for (double v : sample) ++counts[static_cast<std::size_t>(v / width)];
  Points p;
  const double n = static_cast<double>(sample.size());
  for (const auto& [bin, count] : counts) {
    p.x.push_back((static_cast<double>(bin) + 0.5) * width);
    p.y.push_back(static_cast<double>(count) / (n * width));
    p.error.push_back(std::sqrt(static_cast<double>(count)) / (n * width));
  }
  return p;
}

}  // namespace

TEST(KGammaPointsFit, GivesKExactlyOnPointsOfTheDensity) {
  Points p;
  for (double x = 0.1; x < 4; x += 0.1) {
    p.x.push_back(x);
    p.y.push_back(kgamma_pdf(x, 3.7));
    p.error.push_back(0.01);
  }
  const auto fit = fit_kgamma_to_points(p.x, p.y, p.error);
  EXPECT_NEAR(fit.k, 3.7, 1e-6);
  EXPECT_NEAR(fit.log_likelihood, 0, 1e-8);
  EXPECT_EQ(fit.n, p.x.size());
}

TEST(KGammaPointsFit, RecoversKFromHistogramsWithinItsErrorsOver100Seeds) {
  // Errors from the counts (Neyman's chi^2) bias k where bins hold a few
  // counts; bins of hundreds, as here, cover the true k as they should.
  int in2 = 0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    const Points p = histogram_points(kgamma_sample(4.0, 20000, 1000 + seed), 0.1);
    const auto fit = fit_kgamma_to_points(p.x, p.y, p.error);
    in2 += std::abs(fit.k - 4.0) < 2 * fit.k_error;
  }
  EXPECT_GE(in2 / double(seeds), 0.9);
}

TEST(KGammaPointsFit, RefusesMismatchedOrTooFewPoints) {
  EXPECT_THROW(fit_kgamma_to_points({1, 2, 3}, {0.1, 0.2}, {0.1, 0.1, 0.1}), std::invalid_argument);
  EXPECT_THROW(fit_kgamma_to_points({1, 2, 3}, {0.1, 0.2, 0.3}, {0.1, 0, 0.1}), std::invalid_argument);
  EXPECT_THROW(fit_kgamma_to_points({-1, 2, 3}, {0.1, 0.2, 0.3}, {0.1, 0.1, 0.1}), std::invalid_argument);
}
