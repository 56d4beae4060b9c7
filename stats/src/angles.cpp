#include "cellstress/stats/angles.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cellstress/stats/estimators.hpp"

namespace cellstress::stats {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void finite_pairs(const std::vector<double>& a, const std::vector<double>& b, std::vector<double>& fa,
                  std::vector<double>& fb) {
  if (a.size() != b.size()) throw std::invalid_argument("angle correlation: sizes differ");
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      fa.push_back(a[i]);
      fb.push_back(b[i]);
    }
}

double ratio(double numerator, double denominator_squared) {
  return denominator_squared > 0 ? numerator / std::sqrt(denominator_squared) : nan;
}

}  // namespace

double wrap_axial(double t, double cut) {
  double r = std::fmod(t - cut, pi);
  if (r < 0) r += pi;
  if (r >= pi) r -= pi;
  return cut + r;
}

Correlation pearson_phi(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  std::vector<double> a, b;
  finite_pairs(a_in, b_in, a, b);
  Correlation c;
  c.n = a.size();
  if (c.n < 3) return {nan, nan, c.n};
  const double n = static_cast<double>(c.n);
  double mean_a = 0, mean_b = 0;
  for (std::size_t i = 0; i < c.n; ++i) {
    mean_a += a[i];
    mean_b += b[i];
  }
  mean_a /= n;
  mean_b /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < c.n; ++i) {
    const double da = a[i] - mean_a, db = b[i] - mean_b;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  c.value = ratio(sab, saa * sbb);
  // Leave-one-out from the centred sums: without i the sums of da, db are
  // -da_i, -db_i, and the co-moments lose da_i db_i minus the mean shift.
  std::vector<double> leave_one_out(c.n);
  for (std::size_t i = 0; i < c.n; ++i) {
    const double da = a[i] - mean_a, db = b[i] - mean_b;
    const double k = n / (n - 1);
    leave_one_out[i] = ratio(sab - k * da * db, (saa - k * da * da) * (sbb - k * db * db));
  }
  c.error = jackknife_error(leave_one_out);
  return c;
}

Correlation axial_correlation(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  std::vector<double> a, b;
  finite_pairs(a_in, b_in, a, b);
  Correlation c;
  c.n = a.size();
  if (c.n < 3) return {nan, nan, c.n};
  // With s, c the sine and cosine of the doubled angles,
  // sum_{i<j} sin(x_i-x_j) sin(y_i-y_j) = S(sx sy) S(cx cy) - S(sx cy) S(cx sy).
  struct Terms {
    double ss = 0, cc = 0, sc = 0, cs = 0, aa_s = 0, aa_c = 0, aa_sc = 0, bb_s = 0, bb_c = 0, bb_sc = 0;
  };
  std::vector<Terms> terms(c.n);
  Terms sum;
  for (std::size_t i = 0; i < c.n; ++i) {
    const double sa = std::sin(2 * a[i]), ca = std::cos(2 * a[i]);
    const double sb = std::sin(2 * b[i]), cb = std::cos(2 * b[i]);
    Terms& t = terms[i];
    t = {sa * sb, ca * cb, sa * cb, ca * sb, sa * sa, ca * ca, sa * ca, sb * sb, cb * cb, sb * cb};
    sum.ss += t.ss, sum.cc += t.cc, sum.sc += t.sc, sum.cs += t.cs;
    sum.aa_s += t.aa_s, sum.aa_c += t.aa_c, sum.aa_sc += t.aa_sc;
    sum.bb_s += t.bb_s, sum.bb_c += t.bb_c, sum.bb_sc += t.bb_sc;
  }
  auto rho = [](const Terms& s) {
    return ratio(s.ss * s.cc - s.sc * s.cs,
                 (s.aa_s * s.aa_c - s.aa_sc * s.aa_sc) * (s.bb_s * s.bb_c - s.bb_sc * s.bb_sc));
  };
  c.value = rho(sum);
  std::vector<double> leave_one_out(c.n);
  for (std::size_t i = 0; i < c.n; ++i) {
    const Terms& t = terms[i];
    Terms s = sum;
    s.ss -= t.ss, s.cc -= t.cc, s.sc -= t.sc, s.cs -= t.cs;
    s.aa_s -= t.aa_s, s.aa_c -= t.aa_c, s.aa_sc -= t.aa_sc;
    s.bb_s -= t.bb_s, s.bb_c -= t.bb_c, s.bb_sc -= t.bb_sc;
    leave_one_out[i] = rho(s);
  }
  c.error = jackknife_error(leave_one_out);
  return c;
}

Correlation alignment(const std::vector<double>& a_in, const std::vector<double>& b_in) {
  std::vector<double> a, b;
  finite_pairs(a_in, b_in, a, b);
  if (a.size() < 3) return {nan, nan, a.size()};
  std::vector<double> cosines(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) cosines[i] = std::cos(2 * (b[i] - a[i]));
  const MeanWithError m = mean_with_error(cosines);
  return {m.mean, m.error, m.n};
}

JointDensity normalised_joint_density(const std::vector<double>& a_in, const std::vector<double>& b_in,
                                      std::size_t bins) {
  if (bins == 0) throw std::invalid_argument("normalised_joint_density: bins must be > 0");
  std::vector<double> a, b;
  finite_pairs(a_in, b_in, a, b);
  JointDensity d;
  d.bins = bins;
  d.n = a.size();
  d.counts.assign(bins * bins, 0);
  std::vector<std::size_t> count_a(bins, 0), count_b(bins, 0);
  auto bin_of = [bins](double t) {
    const auto i = static_cast<std::size_t>(wrap_axial(t) / pi * static_cast<double>(bins));
    return std::min(i, bins - 1);
  };
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::size_t i = bin_of(a[k]), j = bin_of(b[k]);
    ++d.counts[i * bins + j];
    ++count_a[i];
    ++count_b[j];
  }
  d.ratio.assign(bins * bins, nan);
  for (std::size_t i = 0; i < bins; ++i)
    for (std::size_t j = 0; j < bins; ++j)
      if (count_a[i] > 0 && count_b[j] > 0)
        d.ratio[i * bins + j] = static_cast<double>(d.n) * static_cast<double>(d.counts[i * bins + j]) /
                                (static_cast<double>(count_a[i]) * static_cast<double>(count_b[j]));
  return d;
}

}  // namespace cellstress::stats
