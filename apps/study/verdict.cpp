#include "verdict.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellstress/io/csv.hpp"
#include "read_text.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace cellstress::study {
namespace {

constexpr double agreement_sigmas = 2;
const std::vector<double> study_mus = {0.01, 0.1, 0.2, 0.5, 1, 10};

bool same_mu(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

std::string mu_text(double mu) {
  std::ostringstream s;
  s << mu;
  return s.str();
}

std::string fixed(double value, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

// Digits after the point that show an error's first significant digit (and one more when it is 1).
int digits_for(double error) {
  if (!(error > 0) || !std::isfinite(error)) return 4;
  return std::clamp(1 - static_cast<int>(std::floor(std::log10(error))), 0, 6);
}

std::string with_error(double value, std::optional<double> error) {
  if (!error || !(*error > 0)) return fixed(value, 4);
  const int digits = digits_for(*error);
  return fixed(value, digits) + " ± " + fixed(*error, digits);
}

// One system of fits.json with the errors of stresscorr's CSV tables.
struct SystemNumbers {
  std::string label, protocol;
  std::optional<double> mu;
  json fits;
  std::optional<double> z_mean_error, stress_ratio_error, backbone_discs, slope_error;
};

std::optional<double> number_at(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number()) return std::nullopt;
  const double value = object[key].get<double>();
  return std::isfinite(value) ? std::optional<double>(value) : std::nullopt;
}

// Per-label value of `column` in a stresscorr CSV table (rows whose field is empty or not a number are left out).
std::map<std::string, double> column_by_system(const fs::path& path, const std::string& column) {
  std::map<std::string, double> values;
  if (!fs::exists(path)) return values;
  const io::CsvTable table = io::CsvTable::read(path.string());
  if (!table.has_column(column)) return values;
  const auto systems = table.strings("system");
  const auto texts = table.strings(column);
  for (std::size_t row = 0; row < table.rows(); ++row) {
    double value = 0;
    if (io::parse_number(texts[row], value) && std::isfinite(value)) values[systems[row]] = value;
  }
  return values;
}

std::optional<double> find(const std::map<std::string, double>& values, const std::string& key) {
  const auto it = values.find(key);
  return it == values.end() ? std::nullopt : std::optional<double>(it->second);
}

Comparison compare(const PublishedValue& published, const std::string& system, std::optional<double> value,
                   std::optional<double> error, const std::string& note) {
  Comparison c;
  c.quantity = published.quantity;
  c.system = system;
  c.value = value;
  c.error = error;
  c.published = published.value;
  c.published_error = published.error;
  c.published_rounding = published.rounding;
  c.note = note;
  if (value) {
    const double run_error = error && *error > 0 ? *error : 0;
    if (!(run_error > 0) && published.rounding) {
      c.note += (c.note.empty() ? "" : "; ") +
                std::string("not judged: no error for this run (one seed), and the study gives none");
      return c;
    }
    const double combined = std::hypot(run_error, published.error);
    c.sigmas = combined > 0 ? (*value - published.value) / combined : 0;
    c.agrees = std::abs(*c.sigmas) <= agreement_sigmas;
    if (!(run_error > 0)) c.note += (c.note.empty() ? "" : "; ") + std::string("no error for this run (one seed)");
  }
  return c;
}

const PublishedValue* published(const std::string& quantity, const std::string& protocol, std::optional<double> mu) {
  for (const PublishedValue& p : published_values())
    if (p.quantity == quantity && p.protocol == protocol && p.mu.has_value() == mu.has_value() &&
        (!mu || same_mu(*p.mu, *mu)))
      return &p;
  return nullptr;
}

// "falls with mu" within errors: no step up by more than agreement_sigmas combined errors, and the last
// value below the first by more than that.
TrendCheck falls_with_mu(const std::string& quantity, const std::vector<std::pair<double, std::pair<double, double>>>& by_mu) {
  TrendCheck t;
  t.quantity = quantity;
  t.published = "falls monotonically with μ";
  if (by_mu.size() < 2) {
    t.run = "fewer than two friction values measured";
    return t;
  }
  t.measured = true;
  t.judged = std::all_of(by_mu.begin(), by_mu.end(), [](const auto& point) { return point.second.second > 0; });
  bool rises = false;
  for (std::size_t k = 0; k < by_mu.size(); ++k) {
    const auto& [mu, value] = by_mu[k];
    t.run += (k ? ", " : "") + mu_text(mu) + ": " + with_error(value.first, value.second);
    if (k > 0) {
      const auto& before = by_mu[k - 1].second;
      if (value.first - before.first > agreement_sigmas * std::hypot(value.second, before.second)) rises = true;
    }
  }
  const auto& first = by_mu.front().second;
  const auto& last = by_mu.back().second;
  const bool falls = first.first - last.first > agreement_sigmas * std::hypot(first.second, last.second);
  t.agrees = t.judged && falls && !rises;
  return t;
}

// A published value as the study gives it: alone when its error is the rounding.
std::string published_text(const Comparison& row) {
  if (!row.published_rounding) return with_error(row.published, row.published_error);
  return fixed(row.published, static_cast<int>(-std::floor(std::log10(2 * row.published_error) + 1e-9)));
}

const char* verdict(bool agrees) { return agrees ? "agrees" : "**differs**"; }

std::string quantity_name(const std::string& quantity) {
  static const std::map<std::string, std::string> names = {
      {"z_mean", "z̄ (backbone)"},
      {"z_std", "std of z"},
      {"stress_ratio", "Σxx/Σyy"},
      {"k", "k (k-Gamma of Q(n | n'))"},
      {"hbar_slope", "∂h̄/∂n"},
      {"lambda", "Weibull λ of ĥ (pooled)"},
      {"m", "Weibull m of ĥ (pooled)"},
      {"phi_n3", "Φ(n = 3)"},
      {"phi_n4plus", "Φ(n ≥ 4)"}};
  const auto it = names.find(quantity);
  return it == names.end() ? quantity : it->second;
}

}  // namespace

const std::vector<PublishedValue>& published_values() {
  // Values without a stated error carry half a unit of their last digit.
  static const std::vector<PublishedValue> values = [] {
    std::vector<PublishedValue> v;
    const double z_mean[] = {3.98, 3.70, 3.51, 3.21, 3.11, 3.07};
    const double z_std_iso[] = {0.85, 0.83, 0.83, 0.84, 0.84, 0.82};
    const double z_std_aniso[] = {0.86, 0.82, 0.83, 0.84, 0.83, 0.82};
    for (std::size_t k = 0; k < study_mus.size(); ++k) {
      for (const char* protocol : {"iso", "aniso"}) v.push_back({"z_mean", protocol, study_mus[k], z_mean[k], 0.005, true});
      v.push_back({"z_std", "iso", study_mus[k], z_std_iso[k], 0.005, true});
      v.push_back({"z_std", "aniso", study_mus[k], z_std_aniso[k], 0.005, true});
      for (const char* protocol : {"iso", "aniso"}) v.push_back({"hbar_slope", protocol, study_mus[k], -0.015, 0.001});
    }
    v.push_back({"stress_ratio", "aniso", 0.01, 0.948, 0.0005, true});
    v.push_back({"stress_ratio", "aniso", 10.0, 0.815, 0.0005, true});
    for (const char* protocol : {"iso", "aniso"}) {
      v.push_back({"k", protocol, 0.01, 4.2, 0.5});
      v.push_back({"k", protocol, 10.0, 2.9, 0.3});
    }
    v.push_back({"lambda", "", std::nullopt, 1.128, 0.006});
    v.push_back({"m", "", std::nullopt, 2.09, 0.015});
    v.push_back({"phi_n3", "", std::nullopt, 0.57, 0.02});
    v.push_back({"phi_n4plus", "", std::nullopt, 0.73, 0.03});
    return v;
  }();
  return values;
}

PublishedComparison compare_with_published(const fs::path& stats_dir) {
  PublishedComparison result;
  const json fits = read_json(stats_dir / "fits.json");
  if (!fits.is_object() || !fits.contains("systems")) {
    result.problem = "no statistics to compare: " + (stats_dir / "fits.json").string() + " is missing or unreadable";
    return result;
  }
  const auto z_mean_err = column_by_system(stats_dir / "coordination.csv", "z_mean_err");
  const auto ratio_err = column_by_system(stats_dir / "coordination.csv", "stress_ratio_err");
  const auto backbone = column_by_system(stats_dir / "coordination.csv", "backbone_discs");
  const auto slope_fit_err = column_by_system(stats_dir / "hbar_slope.csv", "slope_err");
  const auto slope_boot_err = column_by_system(stats_dir / "hbar_slope.csv", "slope_err_bootstrap");

  std::vector<SystemNumbers> systems;
  for (const auto& [label, entry] : fits["systems"].items()) {
    SystemNumbers s;
    s.label = label;
    s.protocol = entry.value("protocol", json()).is_string() ? entry["protocol"].get<std::string>() : "";
    s.mu = number_at(entry, "mu");
    s.fits = entry;
    s.z_mean_error = find(z_mean_err, label);
    s.stress_ratio_error = find(ratio_err, label);
    s.backbone_discs = find(backbone, label);
    // The larger of the fit's and the bootstrap's error: the fit's assumes independent classes.
    const auto fit_error = find(slope_fit_err, label), boot_error = find(slope_boot_err, label);
    if (fit_error || boot_error) s.slope_error = std::max(fit_error.value_or(0), boot_error.value_or(0));
    systems.push_back(std::move(s));
  }
  // ISO before ANISO, each in mu order, as the study's Table 1.
  std::sort(systems.begin(), systems.end(), [](const SystemNumbers& a, const SystemNumbers& b) {
    if (a.protocol != b.protocol) return a.protocol == "iso" || (b.protocol != "iso" && a.protocol < b.protocol);
    return a.mu.value_or(-1) < b.mu.value_or(-1);
  });

  // Per system, one quantity after the other: z, std z, stress ratio, k, slope.
  std::vector<double> slopes, slope_errors;
  for (const char* quantity : {"z_mean", "z_std", "stress_ratio", "k", "hbar_slope"}) {
    for (const SystemNumbers& s : systems) {
      if (!s.mu) continue;
      const auto* p = published(quantity, s.protocol, s.mu);
      if (!p) {
        // k where the study publishes none: a row of the side-by-side tables only.
        if (std::string(quantity) != "k") continue;
        const json kgamma = s.fits.value("kgamma", json());
        if (const auto k = number_at(kgamma, "k"))
          result.unpublished.push_back({quantity, s.label, *k, number_at(kgamma, "k_err"), result.rows.size()});
        continue;
      }
      if (p->quantity == "z_mean")
        result.rows.push_back(compare(*p, s.label, number_at(s.fits, "z_mean"), s.z_mean_error,
                                      "standard error over backbone discs"));
      if (p->quantity == "z_std") {
        const auto z_std = number_at(s.fits, "z_std");
        std::optional<double> error;
        if (z_std && s.backbone_discs && *s.backbone_discs > 1) error = *z_std / std::sqrt(2 * (*s.backbone_discs - 1));
        result.rows.push_back(compare(*p, s.label, z_std, error, "error s / sqrt(2 (n - 1)) over backbone discs"));
      }
      if (p->quantity == "stress_ratio")
        result.rows.push_back(compare(*p, s.label, number_at(s.fits, "stress_ratio"), s.stress_ratio_error,
                                      "standard error over seeds"));
      if (p->quantity == "k") {
        const json kgamma = s.fits.value("kgamma", json());
        result.rows.push_back(compare(*p, s.label, number_at(kgamma, "k"), number_at(kgamma, "k_err"),
                                      kgamma.is_object() ? "maximum likelihood over every neighbour pair"
                                                         : "not fitted (see stresscorr's notes)"));
        const json estimates = s.fits.value("kgamma_estimates", json());
        if (estimates.is_object() && !estimates.empty()) {
          KEstimatorRange range;
          range.system = s.label;
          range.published = p->value;
          range.published_error = p->error;
          bool any = false;
          for (const auto& [name, estimate] : estimates.items()) {
            const auto k = number_at(estimate, "k"), error = number_at(estimate, "k_err");
            if (!k || !error) continue;
            range.low = any ? std::min(range.low, *k) : *k;
            range.high = any ? std::max(range.high, *k) : *k;
            any = true;
            if (std::abs(*k - p->value) <= agreement_sigmas * std::hypot(*error, p->error))
              range.reaching.push_back(name);
          }
          if (any) result.k_ranges.push_back(range);
        }
      }
      if (p->quantity == "hbar_slope") {
        const json fit = s.fits.value("hbar_slope", json());
        const auto slope = number_at(fit, "value");
        result.rows.push_back(compare(*p, s.label, slope, s.slope_error,
                                      "weighted fit of h̄(n); error: the larger of the fit's and the bootstrap's"));
        if (slope && s.slope_error && *s.slope_error > 0) {
          slopes.push_back(*slope);
          slope_errors.push_back(*s.slope_error);
        }
      }
    }
  }

  // Trends against mu.
  for (const auto& [quantity, protocol] : std::vector<std::pair<std::string, std::string>>{
           {"stress_ratio", "aniso"}, {"k", "iso"}, {"k", "aniso"}}) {
    std::vector<std::pair<double, std::pair<double, double>>> by_mu;
    for (const SystemNumbers& s : systems) {
      if (s.protocol != protocol || !s.mu) continue;
      std::optional<double> value, error;
      if (quantity == "stress_ratio") {
        value = number_at(s.fits, "stress_ratio");
        error = s.stress_ratio_error;
      } else {
        const json kgamma = s.fits.value("kgamma", json());
        value = number_at(kgamma, "k");
        error = number_at(kgamma, "k_err");
      }
      if (value) by_mu.push_back({*s.mu, {*value, error.value_or(0)}});
    }
    result.trends.push_back(falls_with_mu(quantity_name(quantity) + " (" + protocol + ")", by_mu));
  }

  // "Roughly the same rate in all the systems": the slopes against their weighted mean.
  if (slopes.size() >= 2) {
    SlopeConsistency c;
    c.systems = slopes.size();
    double weights = 0, sum = 0;
    for (std::size_t k = 0; k < slopes.size(); ++k) {
      const double w = 1 / (slope_errors[k] * slope_errors[k]);
      weights += w;
      sum += w * slopes[k];
    }
    c.weighted_mean = sum / weights;
    c.weighted_mean_error = 1 / std::sqrt(weights);
    for (std::size_t k = 0; k < slopes.size(); ++k)
      c.chi2 += std::pow((slopes[k] - c.weighted_mean) / slope_errors[k], 2);
    c.p_value = boost::math::cdf(
        boost::math::complement(boost::math::chi_squared(static_cast<double>(slopes.size() - 1)), c.chi2));
    result.slopes = c;
  }

  // Pooled: the collapse and Phi.
  const json pooled = fits.value("pooled", json());
  const json weibull = pooled.value("weibull", json());
  result.rows.push_back(compare(*published("lambda", "", std::nullopt), "pooled", number_at(weibull, "lambda"),
                                number_at(weibull, "lambda_err"), "maximum likelihood, every kept order"));
  result.rows.push_back(compare(*published("m", "", std::nullopt), "pooled", number_at(weibull, "m"),
                                number_at(weibull, "m_err"), "maximum likelihood, every kept order"));
  const json phi = pooled.value("phi", json::object());
  std::vector<std::pair<long, json>> phi_orders;
  for (const auto& [order, entry] : phi.items()) phi_orders.emplace_back(std::stol(order), entry);
  std::sort(phi_orders.begin(), phi_orders.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, entry] : phi_orders) {
    const auto* p = published(order == 3 ? "phi_n3" : "phi_n4plus", "", std::nullopt);
    if (order < 3) continue;
    result.rows.push_back(compare(*p, "pooled, n = " + std::to_string(order), number_at(entry, "value"),
                                  number_at(entry, "err"), "cellify's default definitions; jackknife error"));
  }

  // Phi, and the other measures of the angle correlation, over every definition of cell shape and cell stress
  // (robustness.csv, pooled cells).
  const fs::path robustness = stats_dir / "robustness.csv";
  if (fs::exists(robustness)) {
    const io::CsvTable table = io::CsvTable::read(robustness.string());
    const auto system = table.strings("system"), shape = table.strings("shape"), stress = table.strings("stress");
    const auto order = table.integers("n");
    const auto range_of = [&](const std::string& measure, bool triangles) {
      const auto value = table.numbers(measure), error = table.numbers(measure + "_err");
      const auto& target = *published(triangles ? "phi_n3" : "phi_n4plus", "", std::nullopt);
      PhiDefinitionRange range;
      range.measure = measure;
      range.orders = triangles ? "n = 3" : "n ≥ 4";
      bool any = false;
      std::map<std::string, bool> reaches;
      for (std::size_t row = 0; row < table.rows(); ++row) {
        if (system[row] != "pooled" || (order[row] == 3) != triangles || order[row] < 3 || !std::isfinite(value[row]))
          continue;
        range.low = any ? std::min(range.low, value[row]) : value[row];
        range.high = any ? std::max(range.high, value[row]) : value[row];
        any = true;
        const std::string definition = shape[row] + " × " + stress[row];
        const bool close =
            std::abs(value[row] - target.value) <= agreement_sigmas * std::hypot(error[row], target.error);
        // n >= 4: a definition reaches the value when it does at every order.
        auto [it, inserted] = reaches.try_emplace(definition, close);
        if (!inserted) it->second = it->second && close;
      }
      for (const auto& [definition, close] : reaches)
        if (close) range.reaching.push_back(definition);
      return any ? std::optional<PhiDefinitionRange>(range) : std::nullopt;
    };
    for (const std::string measure : {"phi", "phi_axial", "alignment"}) {
      if (!table.has_column(measure) || !table.has_column(measure + "_err")) continue;
      for (const bool triangles : {true, false})
        if (auto range = range_of(measure, triangles)) result.phi_ranges.push_back(std::move(*range));
    }
  }
  return result;
}

std::string comparison_markdown(const PublishedComparison& c) {
  std::ostringstream md;
  md << "## This run against the published study\n\n";
  if (!c.problem.empty()) {
    md << c.problem << ".\n\n";
    return md.str();
  }
  std::size_t agree = 0, measured = 0;
  std::size_t not_judged = 0;
  for (const Comparison& row : c.rows)
    if (row.value && !row.sigmas) {
      ++not_judged;
    } else if (row.value) {
      ++measured;
      if (row.agrees) ++agree;
    }
  md << agree << " of " << measured << " published values agree with this run within " << agreement_sigmas
     << " combined standard errors; the others differ.";
  if (not_judged > 0)
    md << " " << not_judged << (not_judged == 1 ? " value is" : " values are")
       << " not judged: neither this run (one seed) nor the study gives an error for them.";
  md << " A published value without an error carries half a unit of "
        "its last digit (its rounding). σ: the difference (run − published) in combined standard errors. The "
        "errors of this run are statistical only: they do not contain the finite size or the protocol, whose "
        "effect the tables in `results/` show.\n\n"
     << "| quantity | system | this run | published | σ | verdict | how measured |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const Comparison& row : c.rows) {
    md << "| " << quantity_name(row.quantity) << " | " << row.system << " | ";
    if (!row.value) {
      md << "— | " << published_text(row) << " | | not measured | " << row.note << " |\n";
      continue;
    }
    md << with_error(*row.value, row.error) << " | " << published_text(row) << " | ";
    if (row.sigmas)
      md << fixed(*row.sigmas, 1) << " | " << verdict(row.agrees);
    else
      md << " | not judged";
    md << " | " << row.note << " |\n";
  }
  md << "\n";
  if (!c.trends.empty()) {
    md << "Trends with friction (a trend agrees when no step rises by more than " << agreement_sigmas
       << " combined errors and the last value lies below the first by more than that):\n\n"
       << "| quantity | published | this run (μ: value) | verdict |\n|---|---|---|---|\n";
    for (const TrendCheck& t : c.trends)
      md << "| " << t.quantity << " | " << t.published << " | " << t.run << " | "
         << (!t.measured ? "not measured" : !t.judged ? "not judged (values without errors: one seed)" : verdict(t.agrees))
         << " |\n";
    md << "\n";
  }
  if (c.slopes) {
    const SlopeConsistency& s = *c.slopes;
    md << "\"Roughly the same rate in all the systems\": the " << s.systems << " slopes have the weighted mean "
       << with_error(s.weighted_mean, s.weighted_mean_error) << " (published −0.015 ± 0.001); their scatter about it "
       << "gives χ² = " << fixed(s.chi2, 1) << " for " << s.systems - 1 << " degrees of freedom, p = "
       << (s.p_value < 1e-4 ? std::string("< 1e-4") : fixed(s.p_value, 4)) << " ("
       << (s.p_value >= 0.01 ? "consistent with one rate" : "not one rate within the errors") << ").\n\n";
  }
  if (!c.phi_ranges.empty()) {
    md << "Φ depends on definitions the study leaves open (which polygon gives the cell's shape, which contacts its "
          "stress): over every definition (pooled cells, the robustness table). The rows after Φ's are other "
          "measures of the same angles (METHOD.md section 6), not the study's Φ: they show whether the published "
          "value belongs to the angles under another measure.\n\n"
       << "| measure | orders | over the definitions | definitions within " << agreement_sigmas
       << " errors of the published Φ |\n|---|---|---|---|\n";
    const std::map<std::string, std::string> measure_names{
        {"phi", "Φ"}, {"phi_axial", "axial correlation"}, {"alignment", "alignment ⟨cos 2Δθ⟩"}};
    for (const PhiDefinitionRange& r : c.phi_ranges) {
      std::string reaching;
      for (const auto& d : r.reaching) reaching += (reaching.empty() ? "" : ", ") + d;
      md << "| " << measure_names.at(r.measure) << " | " << r.orders << " | " << fixed(r.low, 3) << " to "
         << fixed(r.high, 3) << " | " << (reaching.empty() ? "none" : reaching) << " |\n";
    }
    md << "\n";
  }
  if (!c.k_ranges.empty()) {
    md << "k depends on an estimator the study does not name. The rows above use maximum likelihood of the "
          "continuous k-Gamma over every neighbour pair (ml_continuous); over every estimator stresscorr fits "
          "(its tables.md defines them)\n\n"
       << "| system | k over the estimators | published | estimators within " << agreement_sigmas
       << " errors of it |\n|---|---|---|---|\n";
    for (const KEstimatorRange& r : c.k_ranges) {
      std::string reaching;
      for (const auto& name : r.reaching) reaching += (reaching.empty() ? "" : ", ") + name;
      md << "| " << r.system << " | " << fixed(r.low, 2) << " to " << fixed(r.high, 2) << " | "
         << with_error(r.published, r.published_error) << " | " << (reaching.empty() ? "none" : reaching) << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

std::string studies_side_by_side_markdown(const std::vector<fs::path>& study_dirs) {
  struct Run {
    std::string folder;
    std::optional<std::int64_t> n_discs, seeds;
    std::string options;  // the compress options, space-separated ("" for none)
    PublishedComparison comparison;
  };
  std::vector<Run> runs;
  for (const fs::path& dir : study_dirs) {
    Run run;
    run.folder = dir.filename().string();
    const json settings = read_json(dir / "study.json");
    if (settings.is_object()) {
      if (settings.contains("n_discs") && settings["n_discs"].is_number_integer())
        run.n_discs = settings["n_discs"].get<std::int64_t>();
      if (settings.contains("seeds") && settings["seeds"].is_number_integer())
        run.seeds = settings["seeds"].get<std::int64_t>();
      if (settings.contains("compress_options") && settings["compress_options"].is_array())
        for (const json& option : settings["compress_options"])
          if (option.is_string()) run.options += (run.options.empty() ? "" : " ") + option.get<std::string>();
    }
    run.comparison = compare_with_published(dir / "stats");
    runs.push_back(std::move(run));
  }
  const auto differs = [&](auto field) {
    return std::any_of(runs.begin(), runs.end(), [&](const Run& run) { return field(run) != field(runs.front()); });
  };
  const bool by_n = differs([](const Run& run) { return run.n_discs; });
  const bool by_options = differs([](const Run& run) { return run.options; });
  // A column names what sets it apart (N, the compress options, or both), then its seeds.
  const auto column_name = [&](const Run& run) {
    std::string name;
    if (by_n || !by_options) name = run.n_discs ? "N = " + std::to_string(*run.n_discs) : run.folder;
    if (by_options) name += (name.empty() ? "" : ", ") + (run.options.empty() ? "defaults" : "`" + run.options + "`");
    if (run.seeds) name += ", " + std::to_string(*run.seeds) + (*run.seeds == 1 ? " seed" : " seeds");
    return name;
  };

  // Rows in the order of their first appearance, where some folder measured them (the values without a
  // published one in their place among the others).
  std::vector<std::pair<std::string, std::string>> keys;
  const auto add_key = [&keys](const std::string& quantity, const std::string& system) {
    if (std::find(keys.begin(), keys.end(), std::make_pair(quantity, system)) == keys.end())
      keys.emplace_back(quantity, system);
  };
  for (const Run& run : runs) {
    const auto& unpublished = run.comparison.unpublished;
    std::size_t next = 0;
    for (std::size_t k = 0; k <= run.comparison.rows.size(); ++k) {
      for (; next < unpublished.size() && unpublished[next].before_row == k; ++next)
        add_key(unpublished[next].quantity, unpublished[next].system);
      if (k < run.comparison.rows.size() && run.comparison.rows[k].value)
        add_key(run.comparison.rows[k].quantity, run.comparison.rows[k].system);
    }
  }

  std::ostringstream md;
  md << (by_n && !by_options   ? "# Finite size: the published quantities at each N\n\n"
         : by_options && !by_n ? "# Protocol: the published quantities under each compress option\n\n"
                               : "# The published quantities, study folder by study folder\n\n")
     << "Each cell: this run's value ± its statistical error, then (in brackets) its difference from the "
        "published value in combined standard errors; **bold** where it differs by more than "
     << agreement_sigmas
     << ". Where the study publishes no value (k between μ = 0.01 and 10) the row has none to differ from. "
        "Made by `study --compare` from the study folders";
  for (const Run& run : runs) md << " `" << run.folder << "`";
  md << " (their `study.json` gives N and the options handed to compress).\n\n| quantity | system | published |";
  for (const Run& run : runs) md << " " << column_name(run) << " |";
  md << "\n|---|---|---|";
  for (std::size_t k = 0; k < runs.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& [quantity, system] : keys) {
    const Comparison* first = nullptr;
    std::ostringstream cells;
    for (const Run& run : runs) {
      const Comparison* found = nullptr;
      for (const Comparison& row : run.comparison.rows)
        if (row.quantity == quantity && row.system == system) found = &row;
      if (!first) first = found;
      const UnpublishedValue* unpublished = nullptr;
      for (const UnpublishedValue& value : run.comparison.unpublished)
        if (value.quantity == quantity && value.system == system) unpublished = &value;
      if (unpublished) {
        cells << " " << with_error(unpublished->value, unpublished->error) << " |";
        continue;
      }
      if (!found || !found->value) {
        cells << " — |";
        continue;
      }
      cells << " " << with_error(*found->value, found->error);
      if (found->sigmas) {
        const std::string sigmas = "[" + fixed(*found->sigmas, 1) + "]";
        cells << " " << (found->agrees ? sigmas : "**" + sigmas + "**");
      }
      cells << " |";
    }
    md << "| " << quantity_name(quantity) << " | " << system << " | " << (first ? published_text(*first) : "none")
       << " |" << cells.str() << "\n";
  }
  for (const Run& run : runs) {
    if (!run.n_discs) md << "\n`" << run.folder << "`: no `study.json` with its N (not a finished study folder?).\n";
    if (!run.comparison.problem.empty()) md << "\n`" << run.folder << "`: " << run.comparison.problem << ".\n";
  }
  return md.str();
}

}  // namespace cellstress::study
