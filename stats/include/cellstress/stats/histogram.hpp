#pragma once
// Histograms and probability densities of samples.
//
// A Histogram holds bin edges, counts and the number of samples it was built
// from (values outside the edges and NaNs are counted in `outside`, not in
// any bin). density(i) = counts[i] / (total * width(i)), with the Poisson
// error sqrt(counts[i]) / (total * width(i)); `total` counts every finite
// sample, so a density over a range that misses part of the sample
// integrates to less than 1 on purpose.

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace cellstress::stats {

struct Histogram {
  std::vector<double> edges;           // size bins+1, increasing
  std::vector<std::size_t> counts;     // size bins
  std::size_t total = 0;               // finite samples, in or out of range
  std::size_t outside = 0;             // finite samples outside [edges.front(), edges.back()]

  std::size_t bins() const { return counts.size(); }
  double centre(std::size_t i) const { return 0.5 * (edges[i] + edges[i + 1]); }
  double width(std::size_t i) const { return edges[i + 1] - edges[i]; }
  double density(std::size_t i) const;
  double density_error(std::size_t i) const;
};

// Equal-width bins over [lo, hi] (a value equal to hi falls in the last bin).
Histogram histogram(const std::vector<double>& values, double lo, double hi, std::size_t bins);
// Given edges (increasing, at least two).
Histogram histogram(const std::vector<double>& values, const std::vector<double>& edges);
// Data-driven: equal-width bins over [min, max] with the Freedman-Diaconis
// width 2 IQR n^(-1/3) (Sturges' rule when IQR = 0), at most max_bins.
Histogram histogram_auto(const std::vector<double>& values, std::size_t max_bins = 200);

// Conditional histograms: for every key, the histogram of the values with
// that key, all over the same edges.
std::map<std::int64_t, Histogram> conditional_histograms(const std::vector<std::int64_t>& keys,
                                                         const std::vector<double>& values,
                                                         const std::vector<double>& edges);

// Discrete distribution of integer values: probability of each value with
// its binomial error sqrt(p(1-p)/N).
struct DiscreteDistribution {
  std::map<std::int64_t, std::size_t> counts;
  std::size_t total = 0;
  double probability(std::int64_t value) const;
  double probability_error(std::int64_t value) const;
  double mean() const;
};
DiscreteDistribution discrete_distribution(const std::vector<std::int64_t>& values);

}  // namespace cellstress::stats
