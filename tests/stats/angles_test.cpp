#include "cellstress/stats/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fixtures.hpp"

using namespace cellstress::stats;

namespace {
constexpr double pi = 3.14159265358979323846;

// Axial angles: a uniform, b = a + Gaussian noise of width `noise`, both in [0, pi).
void noisy_pairs(std::size_t n, double noise, std::uint64_t seed, std::vector<double>& a, std::vector<double>& b) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, pi);
  std::normal_distribution<double> normal(0, noise);
  a.resize(n);
  b.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = uniform(rng);
    b[i] = wrap_axial(a[i] + normal(rng));
  }
}
}  // namespace

TEST(Angles, WrapAxialMapsIntoTheRangeFromTheCut) {
  EXPECT_NEAR(wrap_axial(-0.5), pi - 0.5, 1e-15);
  EXPECT_NEAR(wrap_axial(3 * pi + 0.25), 0.25, 1e-14);
  EXPECT_NEAR(wrap_axial(0.1, 0.5), 0.1 + pi, 1e-15);
  EXPECT_NEAR(wrap_axial(0.7, 0.5), 0.7, 1e-15);
}

TEST(Angles, PhiAndAxialCorrelationAreOneForIdenticalAngles) {
  const std::vector<double> a{0.1, 0.7, 1.3, 2.0, 2.9};
  EXPECT_NEAR(pearson_phi(a, a).value, 1, 1e-14);
  EXPECT_NEAR(axial_correlation(a, a).value, 1, 1e-14);
  EXPECT_NEAR(alignment(a, a).value, 1, 1e-15);
  // Reflection b = pi - a: Phi = -1, axial correlation -1; alignment is the mean of cos(2pi - 4a) = cos 4a.
  std::vector<double> b;
  for (double t : a) b.push_back(pi - t);
  EXPECT_NEAR(pearson_phi(a, b).value, -1, 1e-14);
  EXPECT_NEAR(axial_correlation(a, b).value, -1, 1e-14);
}

TEST(Angles, AxialCorrelationIsOneForARotationWherePhiIsNot) {
  // b = a + pi/2 (perpendicular axes): the rotation is perfect dependence
  // for the circular coefficient; the wrap makes Phi negative.
  std::vector<double> a, b;
  for (int i = 0; i < 100; ++i) {
    a.push_back(pi * (i + 0.5) / 100);
    b.push_back(wrap_axial(a.back() + pi / 2));
  }
  EXPECT_NEAR(axial_correlation(a, b).value, 1, 1e-12);
  EXPECT_NEAR(alignment(a, b).value, -1, 1e-12);
  EXPECT_LT(pearson_phi(a, b).value, 0);
  // Exactly: a uniform on the grid, b = a + pi/2 wrapped, Phi = -1/2.
  EXPECT_NEAR(pearson_phi(a, b).value, -0.5, 1e-3);
}

TEST(Angles, AgreeWithScipyAndTheQuadraticFisherLeeDefinition) {
  const auto& ref = reference_values()["angles"];
  const auto a = ref["a"].get<std::vector<double>>(), b = ref["b"].get<std::vector<double>>();
  EXPECT_REL_NEAR(pearson_phi(a, b).value, ref["phi"].get<double>(), 1e-10);
  EXPECT_REL_NEAR(axial_correlation(a, b).value, ref["fisher_lee"].get<double>(), 1e-10);
  EXPECT_REL_NEAR(alignment(a, b).value, ref["alignment"].get<double>(), 1e-12);
  EXPECT_EQ(pearson_phi(a, b).n, a.size());
}

TEST(Angles, AxialCorrelationAndAlignmentDoNotDependOnTheCutButPhiDoes) {
  std::vector<double> a, b;
  noisy_pairs(2000, 0.3, 4, a, b);
  const double rho = axial_correlation(a, b).value, align = alignment(a, b).value, phi = pearson_phi(a, b).value;
  double largest_phi_change = 0;
  for (double cut : {0.3, 1.0, 1.9, 2.8}) {
    std::vector<double> a_cut, b_cut;
    for (std::size_t i = 0; i < a.size(); ++i) {
      a_cut.push_back(wrap_axial(a[i], cut));
      b_cut.push_back(wrap_axial(b[i], cut));
    }
    EXPECT_NEAR(axial_correlation(a_cut, b_cut).value, rho, 1e-12) << "cut " << cut;
    EXPECT_NEAR(alignment(a_cut, b_cut).value, align, 1e-12) << "cut " << cut;
    largest_phi_change = std::max(largest_phi_change, std::abs(pearson_phi(a_cut, b_cut).value - phi));
  }
  EXPECT_GT(largest_phi_change, 0.01);
}

TEST(Angles, ErrorsCoverTheTrueValuesOver200Seeds) {
  // b = a + N(0, s^2), a uniform: the population Fisher-Lee coefficient of
  // the doubled angles is exp(-4 s^2), the alignment exp(-2 s^2); Phi has no
  // closed form and is taken from one sample of 2,000,000 pairs.
  const double s = 0.4;
  std::vector<double> a, b;
  noisy_pairs(2000000, s, 99, a, b);
  const double phi_true = pearson_phi(a, b).value;
  const double rho_true = std::exp(-4 * s * s), align_true = std::exp(-2 * s * s);
  EXPECT_NEAR(axial_correlation(a, b).value, rho_true, 0.002);
  int phi_in = 0, rho_in = 0, align_in = 0, phi_in2 = 0, rho_in2 = 0, align_in2 = 0;
  const int seeds = 200;
  for (int seed = 0; seed < seeds; ++seed) {
    noisy_pairs(500, s, 100 + seed, a, b);
    const auto phi = pearson_phi(a, b), rho = axial_correlation(a, b), align = alignment(a, b);
    const double zp = std::abs(phi.value - phi_true) / phi.error, zr = std::abs(rho.value - rho_true) / rho.error,
                 za = std::abs(align.value - align_true) / align.error;
    phi_in += zp < 1, rho_in += zr < 1, align_in += za < 1;
    phi_in2 += zp < 2, rho_in2 += zr < 2, align_in2 += za < 2;
  }
  EXPECT_NEAR(phi_in / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(rho_in / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(align_in / double(seeds), 0.683, 0.1);
  EXPECT_NEAR(phi_in2 / double(seeds), 0.954, 0.045);
  EXPECT_NEAR(rho_in2 / double(seeds), 0.954, 0.045);
  EXPECT_NEAR(align_in2 / double(seeds), 0.954, 0.045);
}

TEST(Angles, IndependentAnglesGiveZeroWithinErrors) {
  std::mt19937_64 rng(100);
  std::uniform_real_distribution<double> uniform(0, pi);
  std::vector<double> a(5000), b(5000);
  for (auto& t : a) t = uniform(rng);
  for (auto& t : b) t = uniform(rng);
  const auto phi = pearson_phi(a, b), rho = axial_correlation(a, b), align = alignment(a, b);
  EXPECT_LT(std::abs(phi.value), 3 * phi.error);
  EXPECT_LT(std::abs(rho.value), 3 * rho.error);
  EXPECT_LT(std::abs(align.value), 3 * align.error);
  EXPECT_LT(std::abs(rho.value), 0.01);
}

TEST(Angles, AlignmentOfGaussianNoiseIsItsCharacteristicFunction) {
  // b - a ~ N(0, s^2) gives <cos 2(b-a)> = exp(-2 s^2).
  std::vector<double> a, b;
  noisy_pairs(50000, 0.4, 8, a, b);
  const auto align = alignment(a, b);
  EXPECT_NEAR(align.value, std::exp(-2 * 0.16), 4 * align.error);
}

TEST(Angles, NaNPairsAreLeftOutAndTooFewPairsGiveNoValue) {
  const std::vector<double> a{0.1, NAN, 1.0, 2.0, 0.5}, b{0.2, 1.0, NAN, 2.1, 0.4};
  EXPECT_EQ(pearson_phi(a, b).n, 3u);
  const auto few = axial_correlation({0.1, 0.2}, {0.3, 0.4});
  EXPECT_EQ(few.n, 2u);
  EXPECT_TRUE(std::isnan(few.value));
}

TEST(Angles, NormalisedJointDensityIsOneForIndependentAnglesAndPeaksOnTheDiagonalForAligned) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> uniform(0, pi);
  std::vector<double> a(200000), b(200000);
  for (auto& t : a) t = uniform(rng);
  for (auto& t : b) t = uniform(rng);
  const auto independent = normalised_joint_density(a, b, 6);
  for (double r : independent.ratio) EXPECT_NEAR(r, 1, 0.05);
  const auto aligned = normalised_joint_density(a, a, 6);
  // Perfect alignment: only diagonal bins are filled, with ratio N / N_i.
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j)
      EXPECT_DOUBLE_EQ(aligned.ratio[i * 6 + j], i == j ? double(a.size()) / aligned.counts[i * 6 + i] : 0.0);
  // Hand-made: two points in bin (0,0), one in (1,1) with 2 bins: ratio(0,0) = 3*2/(2*2).
  const auto small = normalised_joint_density({0.1, 0.2, 2.0}, {0.1, 0.3, 2.5}, 2);
  EXPECT_DOUBLE_EQ(small.ratio[0], 1.5);
  EXPECT_DOUBLE_EQ(small.ratio[3], 3.0);
  EXPECT_DOUBLE_EQ(small.ratio[1], 0.0);
}
