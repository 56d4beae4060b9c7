#include "cellstress/stats/estimators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"

using namespace cellstress::stats;

TEST(MeanWithError, ExactOnAHandMadeSample) {
  const auto m = mean_with_error({1, 2, 3, 4, NAN});
  EXPECT_EQ(m.n, 4u);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_DOUBLE_EQ(m.std_dev, std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(m.error, std::sqrt(5.0 / 3.0) / 2);
  EXPECT_EQ(mean_with_error({}).n, 0u);
}

TEST(StratifiedBootstrap, ErrorOfTheMeanMatchesTheAnalyticErrorAndIsReproducible) {
  // One stratum: the bootstrap variance of the mean is (n-1)/n s^2 / n.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0, 1);
  std::vector<double> x(2000);
  for (auto& v : x) v = normal(rng);
  auto mean = [](const std::vector<MeanWithError>& strata) { return strata[0].mean; };
  const double boot = stratified_bootstrap_error({x}, mean, 2000, 11);
  const double expected = mean_with_error(x).error * std::sqrt(1999.0 / 2000.0);
  EXPECT_NEAR(boot, expected, 0.05 * expected);
  EXPECT_EQ(boot, stratified_bootstrap_error({x}, mean, 2000, 11));
  EXPECT_NE(boot, stratified_bootstrap_error({x}, mean, 2000, 12));
}

TEST(StratifiedBootstrap, ErrorOfADifferenceAddsTheStrataVariances) {
  // Strata of standard deviations 1 and 3 (200 and 800 values): the
  // difference of their means has variance 1/200 + 9/800 (bootstrap factor
  // (n-1)/n aside), and each resample's errors follow its own spread.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> narrow(0, 1), wide(10, 3);
  std::vector<double> a(200), b(800);
  for (auto& v : a) v = narrow(rng);
  for (auto& v : b) v = wide(rng);
  const double sa = mean_with_error(a).std_dev, sb = mean_with_error(b).std_dev;
  std::size_t calls = 0;
  auto difference = [&](const std::vector<MeanWithError>& strata) {
    ++calls;
    EXPECT_EQ(strata.size(), 2u);
    EXPECT_EQ(strata[1].n, 800u);
    EXPECT_NEAR(strata[0].std_dev, sa, 0.2 * sa);
    EXPECT_NEAR(strata[1].error, sb / std::sqrt(800.0), 0.2 * sb / std::sqrt(800.0));
    return strata[1].mean - strata[0].mean;
  };
  const double boot = stratified_bootstrap_error({a, b}, difference, 3000, 2);
  const double expected = std::sqrt(sa * sa * 199 / 200 / 200 + sb * sb * 799 / 800 / 800);
  EXPECT_EQ(calls, 3000u);
  EXPECT_NEAR(boot, expected, 0.05 * expected);
}

TEST(StratifiedBootstrap, ConstantStratumHasNoErrorAndTooLittleDataIsRejected) {
  auto first_error = [](const std::vector<MeanWithError>& strata) { return strata[0].error; };
  EXPECT_EQ(stratified_bootstrap_error({{2.5, 2.5, 2.5}}, first_error, 10, 1), 0);
  EXPECT_THROW(stratified_bootstrap_error({{1, 2}, {3}}, first_error, 10, 1), std::invalid_argument);
  EXPECT_THROW(stratified_bootstrap_error({{1, 2}}, first_error, 1, 1), std::invalid_argument);
}

TEST(Jackknife, ErrorOfTheMeanIsExactlyTheStandardError) {
  const std::vector<double> x{1.5, 2.0, 4.0, 7.5, 3.0, 0.5};
  auto mean = [](const std::vector<double>& s) { return mean_with_error(s).mean; };
  EXPECT_NEAR(jackknife_error(x, mean), mean_with_error(x).error, 1e-14);
}

TEST(WeightedLinearFit, ExactLineIsRecoveredWithTextbookErrors) {
  // y = 1 + 2x with equal sigma: slope error sigma / sqrt(sum (x - xbar)^2).
  const auto fit = weighted_linear_fit({0, 1, 2, 3}, {1, 3, 5, 7}, {0.5, 0.5, 0.5, 0.5});
  EXPECT_NEAR(fit.slope, 2, 1e-13);
  EXPECT_NEAR(fit.intercept, 1, 1e-13);
  EXPECT_NEAR(fit.slope_error, 0.5 / std::sqrt(5.0), 1e-13);
  EXPECT_NEAR(fit.chi2, 0, 1e-20);
  EXPECT_THROW(weighted_linear_fit({1, 1}, {1, 2}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(weighted_linear_fit({1}, {1}, {1}), std::invalid_argument);
  EXPECT_THROW(weighted_linear_fit({1, 2}, {1, 2}, {1, 0}), std::invalid_argument);
}

TEST(WeightedLinearFit, VeryDifferentWeightsStillFitTheLine) {
  // One point known to 1e-17, the others to 1: the line passes through the
  // precise point and follows the others.
  const auto fit = weighted_linear_fit({3, 4, 5}, {0.5, 0.7, 0.9}, {1e-17, 1, 1});
  EXPECT_NEAR(fit.slope, 0.2, 1e-9);
  EXPECT_NEAR(fit.intercept + 3 * fit.slope, 0.5, 1e-12);
}

TEST(WeightedLinearFit, AgreesWithNumpyPolyfit) {
  const auto& ref = reference_values()["linear"];
  const auto fit = weighted_linear_fit(ref["x"].get<std::vector<double>>(), ref["y"].get<std::vector<double>>(),
                                       ref["sigma"].get<std::vector<double>>());
  EXPECT_REL_NEAR(fit.slope, ref["slope"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.intercept, ref["intercept"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.slope_error, ref["slope_err"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.intercept_error, ref["intercept_err"].get<double>(), 1e-6);
  EXPECT_REL_NEAR(fit.chi2, ref["chi2"].get<double>(), 1e-6);
}

TEST(WeightedLinearFit, SlopeErrorCoversTheTrueSlope) {
  // 400 seeded data sets with Gaussian noise of known sigma: the fraction of
  // fits within 1 and 2 reported sigma of the true slope is 68% and 95%.
  int within1 = 0, within2 = 0;
  const int trials = 400;
  for (int seed = 0; seed < trials; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 1);
    std::vector<double> x, y, s;
    for (int i = 3; i <= 10; ++i) {
      const double sigma = 0.01 * (1 + 0.2 * i);
      x.push_back(i);
      y.push_back(0.1 + 0.02 * i + sigma * noise(rng));
      s.push_back(sigma);
    }
    const auto fit = weighted_linear_fit(x, y, s);
    const double z = std::abs(fit.slope - 0.02) / fit.slope_error;
    within1 += z < 1;
    within2 += z < 2;
  }
  EXPECT_NEAR(within1 / double(trials), 0.683, 0.07);
  EXPECT_NEAR(within2 / double(trials), 0.954, 0.035);
}
