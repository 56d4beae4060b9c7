#include "cellstress/stats/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cellstress::stats {

double Histogram::density(std::size_t i) const {
  return total == 0 ? 0.0 : static_cast<double>(counts[i]) / (static_cast<double>(total) * width(i));
}

double Histogram::density_error(std::size_t i) const {
  return total == 0 ? 0.0 : std::sqrt(static_cast<double>(counts[i])) / (static_cast<double>(total) * width(i));
}

Histogram histogram(const std::vector<double>& values, const std::vector<double>& edges) {
  if (edges.size() < 2) throw std::invalid_argument("histogram: need at least two edges");
  for (std::size_t i = 1; i < edges.size(); ++i)
    if (!(edges[i] > edges[i - 1])) throw std::invalid_argument("histogram: edges must increase");
  Histogram h;
  h.edges = edges;
  h.counts.assign(edges.size() - 1, 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++h.total;
    if (v < edges.front() || v > edges.back()) {
      ++h.outside;
      continue;
    }
    // upper_bound gives the first edge > v; the bin is the one before it,
    // and v == edges.back() goes into the last bin.
    std::size_t bin = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), v) - edges.begin());
    bin = std::min(bin, edges.size() - 1) - 1;
    ++h.counts[bin];
  }
  return h;
}

Histogram histogram(const std::vector<double>& values, double lo, double hi, std::size_t bins) {
  if (bins == 0 || !(hi > lo)) throw std::invalid_argument("histogram: need bins > 0 and hi > lo");
  std::vector<double> edges(bins + 1);
  for (std::size_t i = 0; i <= bins; ++i) edges[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(bins);
  edges.back() = hi;
  return histogram(values, edges);
}

Histogram histogram_auto(const std::vector<double>& values, std::size_t max_bins) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.empty()) throw std::invalid_argument("histogram_auto: no finite values");
  std::sort(finite.begin(), finite.end());
  const double lo = finite.front(), hi = finite.back();
  if (!(hi > lo)) return histogram(values, lo - 0.5, hi + 0.5, 1);
  const double n = static_cast<double>(finite.size());
  auto quantile = [&](double q) {
    const double pos = q * (n - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double frac = pos - static_cast<double>(i);
    return i + 1 < finite.size() ? finite[i] * (1 - frac) + finite[i + 1] * frac : finite[i];
  };
  const double iqr = quantile(0.75) - quantile(0.25);
  double bins = iqr > 0 ? std::ceil((hi - lo) / (2 * iqr * std::cbrt(1 / n))) : std::ceil(std::log2(n)) + 1;
  bins = std::clamp(bins, 1.0, static_cast<double>(std::max<std::size_t>(max_bins, 1)));
  return histogram(values, lo, hi, static_cast<std::size_t>(bins));
}

std::map<std::int64_t, Histogram> conditional_histograms(const std::vector<std::int64_t>& keys,
                                                         const std::vector<double>& values,
                                                         const std::vector<double>& edges) {
  if (keys.size() != values.size()) throw std::invalid_argument("conditional_histograms: sizes differ");
  std::map<std::int64_t, std::vector<double>> groups;
  for (std::size_t i = 0; i < keys.size(); ++i) groups[keys[i]].push_back(values[i]);
  std::map<std::int64_t, Histogram> result;
  for (const auto& [key, group] : groups) result.emplace(key, histogram(group, edges));
  return result;
}

double DiscreteDistribution::probability(std::int64_t value) const {
  auto it = counts.find(value);
  return it == counts.end() || total == 0 ? 0.0 : static_cast<double>(it->second) / static_cast<double>(total);
}

double DiscreteDistribution::probability_error(std::int64_t value) const {
  if (total == 0) return 0.0;
  const double p = probability(value);
  return std::sqrt(p * (1 - p) / static_cast<double>(total));
}

double DiscreteDistribution::mean() const {
  double sum = 0;
  for (const auto& [value, count] : counts) sum += static_cast<double>(value) * static_cast<double>(count);
  return total == 0 ? 0.0 : sum / static_cast<double>(total);
}

DiscreteDistribution discrete_distribution(const std::vector<std::int64_t>& values) {
  DiscreteDistribution d;
  for (auto v : values) ++d.counts[v];
  d.total = values.size();
  return d;
}

}  // namespace cellstress::stats
