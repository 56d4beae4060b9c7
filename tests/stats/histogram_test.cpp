#include "cellstress/stats/histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace cellstress::stats;

TEST(Histogram, CountsValuesIntoHalfOpenBinsWithTheTopEdgeInTheLastBin) {
  const auto h = histogram({0.0, 0.5, 0.99, 1.0, 1.5, 2.0, 2.5, -0.1, NAN}, 0.0, 2.0, 2);
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{3, 3}));
  EXPECT_EQ(h.total, 8u);    // the NaN is not a sample
  EXPECT_EQ(h.outside, 2u);  // -0.1 and 2.5
  EXPECT_DOUBLE_EQ(h.centre(1), 1.5);
  EXPECT_DOUBLE_EQ(h.density(0), 3.0 / 8.0);
  EXPECT_DOUBLE_EQ(h.density_error(0), std::sqrt(3.0) / 8.0);
}

TEST(Histogram, GivenUnequalEdges) {
  const auto h = histogram({0.1, 0.2, 0.3, 3.0}, std::vector<double>{0.0, 0.25, 1.0, 4.0});
  EXPECT_EQ(h.counts, (std::vector<std::size_t>{2, 1, 1}));
  EXPECT_DOUBLE_EQ(h.density(1), 1.0 / (4 * 0.75));
  EXPECT_THROW(histogram({1.0}, std::vector<double>{1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(histogram({1.0}, 1.0, 0.0, 3), std::invalid_argument);
}

TEST(Histogram, DensityOfALargeSampleIntegratesToOneAndMatchesTheLaw) {
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> law(2.0);
  std::vector<double> x(200000);
  for (auto& v : x) v = law(rng);
  const auto h = histogram_auto(x, 1000);
  double integral = 0;
  for (std::size_t i = 0; i < h.bins(); ++i) integral += h.density(i) * h.width(i);
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_EQ(h.outside, 0u);
  // Freedman-Diaconis: width 2 IQR n^(-1/3); IQR of Exp(2) is ln(3)/2.
  // The range is split into a whole number of bins no wider than that.
  const double fd_width = 2 * std::log(3.0) / 2 * std::cbrt(1.0 / 200000);
  EXPECT_LE(h.width(0), fd_width * 1.01);
  EXPECT_GE(h.width(0), fd_width * (h.bins() - 1.0) / h.bins() * 0.99);
  EXPECT_EQ(histogram_auto(x, 50).bins(), 50u);
  // Bin by bin within 4 sigma of the exact mean density over the bin.
  for (std::size_t i = 0; i < h.bins(); ++i) {
    if (h.counts[i] < 100) continue;
    const double exact = (std::exp(-2 * h.edges[i]) - std::exp(-2 * h.edges[i + 1])) / h.width(i);
    EXPECT_NEAR(h.density(i), exact, 4 * h.density_error(i)) << "bin " << i;
  }
}

TEST(Histogram, AutoOnConstantDataGivesOneBin) {
  const auto h = histogram_auto({2.0, 2.0, 2.0});
  ASSERT_EQ(h.bins(), 1u);
  EXPECT_EQ(h.counts[0], 3u);
}

TEST(Histogram, ConditionalHistogramsShareEdgesAndSplitByKey) {
  const auto byKey = conditional_histograms({3, 4, 3, 5}, {0.1, 0.9, 0.2, 0.6}, {0.0, 0.5, 1.0});
  ASSERT_EQ(byKey.size(), 3u);
  EXPECT_EQ(byKey.at(3).counts, (std::vector<std::size_t>{2, 0}));
  EXPECT_EQ(byKey.at(4).counts, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(byKey.at(5).edges, (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(Histogram, DiscreteDistributionProbabilitiesAndMean) {
  const auto d = discrete_distribution({3, 4, 4, 5, 4, 3, 6, 4});
  EXPECT_EQ(d.total, 8u);
  EXPECT_DOUBLE_EQ(d.probability(4), 0.5);
  EXPECT_DOUBLE_EQ(d.probability(7), 0.0);
  EXPECT_DOUBLE_EQ(d.probability_error(4), std::sqrt(0.25 / 8));
  EXPECT_DOUBLE_EQ(d.mean(), 33.0 / 8.0);
}
