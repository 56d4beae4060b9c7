#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>

#include "cellstress/io/atomic_file.hpp"

namespace stresscorr {
namespace {

using cellstress::io::write_file_atomically;
using Json = nlohmann::ordered_json;

std::string number(double x) {
  if (!std::isfinite(x)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string fixed(double x, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

// p-values and likelihood differences: three significant digits.
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

std::string count_text(std::size_t n) { return std::to_string(n) + (n == 1 ? " cell" : " cells"); }

std::string note_text(const Note& note, const Options& options) {
  const std::string min_cells = std::to_string(options.min_cells);
  switch (note.kind) {
    case NoteKind::noncontractible_faces_left_out:
      return std::to_string(note.count) +
             " non-contractible faces (cells.csv contractible = 0: the walk wraps the torus) are left out of every "
             "statistic, with the contact edges they border";
    case NoteKind::open_cells_left_out:
      return count_text(note.count) +
             " of kind open (cells.csv kind: the outer face of a packing that is not periodic in both directions) "
             "have no area, shape or stress and are left out of every statistic, with the contact edges they border";
    case NoteKind::wall_cells_left_out:
      return count_text(note.count) +
             " of kind wall (closed by a wall segment) are left out of every statistic, with the contact edges they "
             "border; --keep-wall-cells takes them";
    case NoteKind::wall_cells_kept:
      return count_text(note.count) + " of kind wall (closed by a wall segment) are among the cells analysed (--keep-wall-cells)";
    case NoteKind::neighbour_class_skipped:
      return "Q(n | n'=" + std::to_string(note.order) + "): skipped, " + std::to_string(note.count) +
             " neighbour pairs < --min-cells " + min_cells;
    case NoteKind::self_neighbour_edges_left_out:
      return "Q(n | n'): " + std::to_string(note.count) +
             " contact edges with the same cell on both sides are not neighbour pairs";
    case NoteKind::kgamma_zero_neighbours_left_out:
      return "k-Gamma: " + std::to_string(note.count) + " neighbours of order <= 2 (x = 0) left out";
    case NoteKind::kgamma_fit_failed: return "k-Gamma fit skipped: " + note.reason;
    case NoteKind::kgamma_estimator_failed: return "k-Gamma estimator skipped: " + note.reason;
    case NoteKind::undefined_h_left_out: return "h undefined (p <= 0) for " + count_text(note.count) + "; left out";
    case NoteKind::order_class_skipped:
      return "order n=" + std::to_string(note.order) + ": skipped, " + count_text(note.count) +
             " with h < --min-cells " + min_cells;
    case NoteKind::hbar_slope_too_few_classes:
      return "slope d hbar/dn skipped: fewer than 2 order classes with --min-cells " + min_cells + " and a spread of h";
    case NoteKind::hbar_slope_fit_failed: return "slope d hbar/dn skipped: " + note.reason;
    case NoteKind::weibull_zero_h_left_out: return "Weibull fits: " + count_text(note.count) + " with h = 0 left out";
    case NoteKind::order_weibull_fit_failed:
      return "Weibull fit of n=" + std::to_string(note.order) + " skipped: " + note.reason;
    case NoteKind::collapse_weibull_too_few_cells: return "Weibull fit of h_hat skipped: " + count_text(note.count);
    case NoteKind::collapse_weibull_fit_failed: return "Weibull fit of h_hat skipped: " + note.reason;
  }
  return "";
}

std::string mu_text(const SystemResult& r) { return r.mu ? format_mu(*r.mu) : ""; }

std::vector<const SystemResult*> all_rows(const std::vector<SystemResult>& systems, const SystemResult& pooled) {
  std::vector<const SystemResult*> rows;
  for (const auto& s : systems) rows.push_back(&s);
  rows.push_back(&pooled);
  return rows;
}

std::set<std::int64_t> kept_orders(const std::vector<const SystemResult*>& rows) {
  std::set<std::int64_t> orders;
  for (const auto* r : rows)
    for (const auto& c : r->classes) orders.insert(c.n);
  return orders;
}

const OrderClass* find_class(const SystemResult& r, std::int64_t n) {
  for (const auto& c : r.classes)
    if (c.n == n) return &c;
  return nullptr;
}

Json correlation_json(const st::Correlation& c) { return Json{{"value", c.value}, {"err", c.error}, {"n", c.n}}; }

bool usable(const st::Correlation& c, std::size_t min_cells) {
  return c.n >= std::max<std::size_t>(min_cells, 3) && std::isfinite(c.value);
}

Json system_json(const SystemResult& r, std::size_t min_cells) {
  Json j;
  j["protocol"] = r.protocol.empty() ? Json() : Json(r.protocol);
  j["mu"] = r.mu ? Json(*r.mu) : Json();
  j["n_cells"] = r.n_cells;
  j["z_mean"] = r.z.mean;
  j["z_std"] = r.z.std_dev;
  j["stress_ratio"] = r.stress_ratio.mean;
  j["kgamma"] = r.kgamma ? Json{{"k", r.kgamma->k}, {"k_err", r.kgamma->k_error}} : Json();
  Json estimates = Json::object();
  for (const auto& e : r.kgamma_estimates) estimates[e.estimator] = Json{{"k", e.fit.k}, {"k_err", e.fit.k_error}, {"n", e.fit.n}};
  j["kgamma_estimates"] = estimates;
  j["hbar_slope"] = r.hbar_slope ? Json{{"value", r.hbar_slope->slope}, {"err", r.hbar_slope->slope_error}} : Json();
  if (r.weibull) {
    const auto& w = *r.weibull;
    j["weibull"] = Json{{"lambda", w.model.lambda}, {"lambda_err", w.lambda_error}, {"m", w.model.m},
                        {"m_err", w.m_error},       {"n", w.n},                   {"ks_p", w.ks_p}};
  } else {
    j["weibull"] = Json();
  }
  j["rayleigh"] = r.rayleigh ? Json{{"lnL_diff", r.rayleigh->lnL_diff}, {"p", r.rayleigh->p}} : Json();
  Json phi = Json::object(), axial = Json::object(), align = Json::object();
  for (const auto& c : r.classes) {
    const auto& a = c.angles.at("");
    const std::string key = std::to_string(c.n);
    // Orders with fewer than --min-cells cells with both angles are left out, as in the tables.
    if (usable(a.phi, min_cells)) phi[key] = correlation_json(a.phi);
    if (usable(a.axial, min_cells)) axial[key] = correlation_json(a.axial);
    if (usable(a.alignment, min_cells)) align[key] = correlation_json(a.alignment);
  }
  j["phi"] = phi;
  j["phi_axial"] = axial;
  j["alignment"] = align;
  return j;
}

template <class Fill>
void write(const std::string& outdir, const std::string& name, Fill fill) {
  write_file_atomically((std::filesystem::path(outdir) / name).string(), fill);
}

}  // namespace

std::string format_with_error(double value, double error) {
  if (!std::isfinite(value)) return "n/a";
  if (!(error > 0) || !std::isfinite(error)) {
    // No error (a single seed, or every value alike): six significant digits.
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
  }
  const int digits = std::max(0, 1 - static_cast<int>(std::floor(std::log10(error))));
  if (digits > 8 || std::abs(value) >= 1e8) {
    // Tiny errors (lattices: every cell alike) or huge values: significant digits.
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.6g ± %.2g", value, error);
    return buffer;
  }
  return fixed(value, digits) + " ± " + fixed(error, digits);
}

void write_fits_json(const std::string& path, const std::vector<SystemResult>& systems, const SystemResult& pooled,
                     const Options& options) {
  Json root;
  root["systems"] = Json::object();
  for (const auto& s : systems) root["systems"][s.label] = system_json(s, options.min_cells);
  root["pooled"] = system_json(pooled, options.min_cells);
  write_file_atomically(path, [&](std::ostream& out) { out << root.dump(2) << "\n"; });
}

void write_tables(const std::string& outdir, const std::vector<SystemResult>& systems, const SystemResult& pooled,
                  const Options& options, const std::vector<std::string>& figures) {
  const auto rows = all_rows(systems, pooled);
  const auto orders = kept_orders(rows);
  std::ostringstream md;
  // Links to the figures whose name starts with `prefix`.
  auto figure_links = [&](const std::string& prefix, const std::string& caption) {
    std::string links;
    for (const auto& name : figures)
      if (name.rfind(prefix, 0) == 0) links += "![" + caption + "](figures/" + name + ".svg)\n";
    if (!links.empty()) md << "\n" << links;
  };
  md << "Every value comes with the count it rests on (in parentheses or its own column). "
        "Order classes with fewer than " << options.min_cells << " cells (--min-cells) are left out; see the notes.\n";

  // Coordination and stress ratio.
  write(outdir, "coordination.csv", [&](std::ostream& out) {
    out << "system,protocol,mu,folders,backbone_discs,z_mean,z_std,z_mean_err,stress_ratio,stress_ratio_err,cells\n";
    for (const auto* r : rows)
      out << r->label << "," << r->protocol << "," << mu_text(*r) << "," << r->folders << "," << r->z.n << ","
          << number(r->z.mean) << "," << number(r->z.std_dev) << "," << number(r->z.error) << ","
          << number(r->stress_ratio.mean) << "," << number(r->stress_ratio.error) << "," << r->n_cells << "\n";
  });
  md << "\n### Coordination and stress ratio\n\nz over backbone discs (mean ± standard error; std = standard "
        "deviation); Σxx/Σyy of the system stress, mean ± standard error over the folders (seeds).\n\n"
        "| system | protocol | μ | folders | backbone discs | z̄ | std z | Σxx/Σyy | cells |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto* r : rows)
    md << "| " << r->label << " | " << r->protocol << " | " << mu_text(*r) << " | " << r->folders << " | " << r->z.n
       << " | " << format_with_error(r->z.mean, r->z.error) << " | " << fixed(r->z.std_dev, 4) << " | "
       << format_with_error(r->stress_ratio.mean, r->stress_ratio.error) << " | " << r->n_cells << " |\n";

  figure_links("coordination", "z̄ and Σxx/Σyy against μ");

  // Q(n).
  std::set<std::int64_t> all_orders;
  for (const auto* r : rows)
    for (const auto& [n, count] : r->order.counts) all_orders.insert(n);
  write(outdir, "order_distribution.csv", [&](std::ostream& out) {
    out << "system,n,count,total,Q,Q_err\n";
    for (const auto* r : rows)
      for (const auto& [n, count] : r->order.counts)
        out << r->label << "," << n << "," << count << "," << r->order.total << "," << number(r->order.probability(n))
            << "," << number(r->order.probability_error(n)) << "\n";
  });
  md << "\n### Cell order distribution Q(n)\n\nQ(n) ± binomial error (cells of order n).\n\n| n |";
  for (const auto* r : rows) md << " " << r->label << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) md << "---|";
  md << "\n";
  for (auto n : all_orders) {
    md << "| " << n << " |";
    for (const auto* r : rows) {
      const auto it = r->order.counts.find(n);
      const std::size_t count = it == r->order.counts.end() ? 0 : it->second;
      md << " " << format_with_error(r->order.probability(n), r->order.probability_error(n)) << " (" << count << ") |";
    }
    md << "\n";
  }

  figure_links("order_distribution", "Q(n)");

  // Q(n | n') and k-Gamma.
  write(outdir, "neighbour_order.csv", [&](std::ostream& out) {
    out << "system,n_prime,n,count,total,Q,Q_err,mean_n\n";
    for (const auto* r : rows)
      for (const auto& [n_prime, d] : r->neighbour_order)
        for (const auto& [n, count] : d.counts)
          out << r->label << "," << n_prime << "," << n << "," << count << "," << d.total << ","
              << number(d.probability(n)) << "," << number(d.probability_error(n)) << "," << number(d.mean()) << "\n";
  });
  write(outdir, "kgamma.csv", [&](std::ostream& out) {
    out << "system,protocol,mu,estimator,k,k_err,n\n";
    for (const auto* r : rows)
      for (const auto& e : r->kgamma_estimates)
        out << r->label << "," << r->protocol << "," << mu_text(*r) << "," << e.estimator << "," << number(e.fit.k)
            << "," << number(e.fit.k_error) << "," << e.fit.n << "\n";
  });
  md << "\n### Neighbour orders: k-Gamma fit of Q(n | n') in x = (n-2)/mean(n-2)\n\nMaximum likelihood over "
        "every (cell, neighbour) pair of the classes n' kept, collapsed over n'; k ± error from the observed "
        "information.\n\n| system | k | pairs |\n|---|---|---|\n";
  for (const auto* r : rows) {
    if (r->kgamma)
      md << "| " << r->label << " | " << format_with_error(r->kgamma->k, r->kgamma->k_error) << " | " << r->kgamma->n
         << " |\n";
    else
      md << "| " << r->label << " | skipped (see notes) | " << r->scaled_neighbour_order.size() << " |\n";
  }
  md << "\nk by estimator (the study does not say which it used): ml_continuous is the k above; ml_discrete the "
        "k-Gamma on the integers n - 2 with each class's own scale; ml_per_class the weighted mean of the classes' "
        "own fits; collapse_lsq weighted least squares to the collapsed points of the figure below "
        "(docs/stresscorr.md).\n\n| system | ml_continuous | ml_discrete | ml_per_class | collapse_lsq |\n"
        "|---|---|---|---|---|\n";
  for (const auto* r : rows) {
    md << "| " << r->label;
    for (const char* name : {"ml_continuous", "ml_discrete", "ml_per_class", "collapse_lsq"}) {
      const auto e = std::find_if(r->kgamma_estimates.begin(), r->kgamma_estimates.end(),
                                  [&](const auto& estimate) { return estimate.estimator == name; });
      md << " | " << (e == r->kgamma_estimates.end() ? std::string("—") : format_with_error(e->fit.k, e->fit.k_error));
    }
    md << " |\n";
  }

  figure_links("neighbour_order_collapse", "Q(n | n') in the scaled order x, with the k-Gamma fit");
  figure_links("kgamma_k", "k against μ");

  // h_bar(n) and slope.
  write(outdir, "stress_ratio_by_order.csv", [&](std::ostream& out) {
    out << "system,n,cells,cells_with_h,hbar,hbar_err,h_std\n";
    for (const auto* r : rows)
      for (const auto& c : r->classes)
        out << r->label << "," << c.n << "," << c.cells << "," << c.h.n << "," << number(c.h.mean) << ","
            << number(c.h.error) << "," << number(c.h.std_dev) << "\n";
  });
  md << "\n### Mean stress ratio h̄(n)\n\nh̄ ± standard error (cells with h).\n\n| n |";
  for (const auto* r : rows) md << " " << r->label << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) md << "---|";
  md << "\n";
  for (auto n : orders) {
    md << "| " << n << " |";
    for (const auto* r : rows) {
      const OrderClass* c = find_class(*r, n);
      md << " " << (c ? format_with_error(c->h.mean, c->h.error) + " (" + std::to_string(c->h.n) + ")" : "—") << " |";
    }
    md << "\n";
  }
  figure_links("stress_ratio_pdf", "P(h)");
  figure_links("stress_ratio_given_order", "P(h | n)");
  figure_links("stress_ratio_by_order", "h̄(n) with the weighted linear fits");
  write(outdir, "hbar_slope.csv", [&](std::ostream& out) {
    out << "system,slope,slope_err,slope_err_bootstrap,intercept,intercept_err,chi2,dof,classes,cells\n";
    for (const auto* r : rows)
      if (r->hbar_slope) {
        const auto& f = *r->hbar_slope;
        std::size_t cells = 0;
        for (const auto& c : r->classes) cells += c.h.n;
        out << r->label << "," << number(f.slope) << "," << number(f.slope_error) << ","
            << number(r->hbar_slope_bootstrap_error) << "," << number(f.intercept) << "," << number(f.intercept_error)
            << "," << number(f.chi2) << "," << f.n - 2 << "," << f.n << "," << cells << "\n";
      }
  });
  md << "\n### Slope ∂h̄/∂n\n\nWeighted linear fit of h̄(n) (weights 1/err²); error from the fit, and from a "
        "stratified bootstrap of the cells (" << options.bootstrap_resamples << " resamples, --seed "
     << options.seed << ").\n\n| system | ∂h̄/∂n | bootstrap err | χ²/dof | classes | cells |\n|---|---|---|---|---|---|\n";
  for (const auto* r : rows) {
    if (!r->hbar_slope) {
      md << "| " << r->label << " | skipped (see notes) | | | " << r->classes.size() << " | |\n";
      continue;
    }
    const auto& f = *r->hbar_slope;
    std::size_t cells = 0;
    for (const auto& c : r->classes) cells += c.h.n;
    md << "| " << r->label << " | " << format_with_error(f.slope, f.slope_error) << " | "
       << short_number(r->hbar_slope_bootstrap_error) << " | "
       << (f.n > 2 ? fixed(f.chi2 / static_cast<double>(f.n - 2), 2) : std::string("—")) << " | " << f.n << " | "
       << cells << " |\n";
  }

  // Collapse: truncated Weibull.
  write(outdir, "weibull.csv", [&](std::ostream& out) {
    out << "system,n,count,hmax,lambda,lambda_err,m,m_err,cov_lambda_m,ks_statistic,ks_p,log_likelihood\n";
    auto line = [&](const std::string& label, const std::string& order, const st::WeibullFit& w) {
      out << label << "," << order << "," << w.n << "," << number(w.model.hmax) << "," << number(w.model.lambda) << ","
          << number(w.lambda_error) << "," << number(w.model.m) << "," << number(w.m_error) << ","
          << number(w.covariance) << "," << number(w.ks_statistic) << "," << number(w.ks_p) << ","
          << number(w.log_likelihood) << "\n";
    };
    for (const auto* r : rows) {
      if (r->weibull) line(r->label, "all", *r->weibull);
      for (const auto& c : r->classes)
        if (c.weibull) line(r->label, std::to_string(c.n), *c.weibull);
    }
  });
  md << "\n### Collapse: truncated Weibull fit of ĥ = h/h̄(n)\n\nMaximum likelihood, truncated at ĥmax = the "
        "largest ĥ; errors from the observed information; KS p-value against the fitted law (conservative: "
        "the parameters are fitted). Rayleigh test: likelihood ratio of the free fit against m = 2, χ²(1).\n\n"
        "| system | order | λ | m | ĥmax | KS p | Rayleigh ln L diff | Rayleigh p | cells |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto* r : rows) {
    if (r->weibull) {
      const auto& w = *r->weibull;
      md << "| " << r->label << " | all | " << format_with_error(w.model.lambda, w.lambda_error) << " | "
         << format_with_error(w.model.m, w.m_error) << " | " << fixed(w.model.hmax, 3) << " | " << short_number(w.ks_p)
         << " | " << (r->rayleigh ? short_number(r->rayleigh->lnL_diff) : "—") << " | "
         << (r->rayleigh ? short_number(r->rayleigh->p) : "—") << " | " << w.n << " |\n";
    } else {
      md << "| " << r->label << " | all | skipped (see notes) | | | | | | " << r->h_hat.size() << " |\n";
    }
    for (const auto& c : r->classes)
      if (c.weibull)
        md << "| " << r->label << " | " << c.n << " | " << format_with_error(c.weibull->model.lambda, c.weibull->lambda_error)
           << " | " << format_with_error(c.weibull->model.m, c.weibull->m_error) << " | "
           << fixed(c.weibull->model.hmax, 3) << " | " << short_number(c.weibull->ks_p) << " | | | " << c.weibull->n << " |\n";
  }

  figure_links("collapse", "P(ĥ | n) for all n and systems, with the truncated Weibull fit");
  figure_links("hazard", "transition rate g(ĥ) against the Weibull form");

  // Hazard.
  write(outdir, "hazard.csv", [&](std::ostream& out) {
    out << "system,lo,hi,events,at_risk,rate,rate_err,weibull_hazard,truncated_weibull_hazard\n";
    for (const auto* r : rows)
      for (const auto& p : r->hazard) {
        const double mid = 0.5 * (p.lo + p.hi);
        out << r->label << "," << number(p.lo) << "," << number(p.hi) << "," << p.events << "," << p.at_risk << ","
            << number(p.rate) << "," << number(p.error) << ","
            << (r->weibull ? number(r->weibull->model.weibull_hazard(mid)) : "") << ","
            << (r->weibull ? number(r->weibull->model.hazard(mid)) : "") << "\n";
      }
  });

  // Orientation with cellify's chosen definitions.
  write(outdir, "orientation.csv", [&](std::ostream& out) {
    out << "system,n,pairs,phi,phi_err,phi_axial,phi_axial_err,alignment,alignment_err\n";
    for (const auto* r : rows)
      for (const auto& c : r->classes) {
        const auto& a = c.angles.at("");
        if (!usable(a.phi, options.min_cells)) continue;
        out << r->label << "," << c.n << "," << a.phi.n << "," << number(a.phi.value) << "," << number(a.phi.error) << ","
            << number(a.axial.value) << "," << number(a.axial.error) << "," << number(a.alignment.value) << ","
            << number(a.alignment.error) << "\n";
      }
  });
  md << "\n### Orientation: Φ(n), axial correlation and alignment\n\nΦ(n): Pearson coefficient of θc and θσ in "
        "[0, π) (depends on where the range is cut); axial: Fisher–Lee circular correlation of 2θc and 2θσ "
        "(independent of the cut); alignment ⟨cos 2(θσ − θc)⟩. Errors: jackknife (Φ, axial), standard error "
        "(alignment). Cells with both angles defined.\n\n"
        "| system | n | Φ | axial | ⟨cos 2Δθ⟩ | pairs |\n|---|---|---|---|---|---|\n";
  for (const auto* r : rows)
    for (const auto& c : r->classes) {
      const auto& a = c.angles.at("");
      if (!usable(a.phi, options.min_cells)) continue;
      md << "| " << r->label << " | " << c.n << " | " << format_with_error(a.phi.value, a.phi.error) << " | "
         << format_with_error(a.axial.value, a.axial.error) << " | "
         << format_with_error(a.alignment.value, a.alignment.error) << " | " << a.phi.n << " |\n";
    }

  figure_links("orientation", "Φ(n), axial correlation and alignment");
  figure_links("joint_pdf_", "normalised joint PDF of θc and θσ, n = 3..6");
  figure_links("scatter", "cells in (Δθ, τ/p) over curves of constant h");

  // Robustness: every shape x stress definition.
  write(outdir, "robustness.csv", [&](std::ostream& out) {
    out << "system,shape,stress,n,pairs,phi,phi_err,phi_axial,phi_axial_err,alignment,alignment_err\n";
    for (const auto* r : rows)
      for (const auto& c : r->classes)
        for (const auto& shape : shape_definitions)
          for (const auto& stress : stress_definitions) {
            const auto& a = c.angles.at(angle_key(shape, stress));
            if (!usable(a.phi, options.min_cells)) continue;
            out << r->label << "," << shape << "," << stress << "," << c.n << "," << a.phi.n << ","
                << number(a.phi.value) << "," << number(a.phi.error) << "," << number(a.axial.value) << ","
                << number(a.axial.error) << "," << number(a.alignment.value) << "," << number(a.alignment.error)
                << "\n";
          }
  });
  md << "\n### Robustness: Φ(n) and alignment for every cell-shape × cell-stress definition\n\nEach cell: Φ ; "
        "⟨cos 2Δθ⟩ (pairs). Shape: centres = second moments of the disc-centre polygon, contacts = of the "
        "contact-point polygon; stress: discs = area-weighted disc stresses, boundary = the cell's own boundary "
        "contacts.\n\n| system | n |";
  for (const auto& shape : shape_definitions)
    for (const auto& stress : stress_definitions) md << " " << shape << " × " << stress << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < shape_definitions.size() * stress_definitions.size(); ++i) md << "---|";
  md << "\n";
  for (const auto* r : rows)
    for (const auto& c : r->classes) {
      md << "| " << r->label << " | " << c.n << " |";
      for (const auto& shape : shape_definitions)
        for (const auto& stress : stress_definitions) {
          const auto& a = c.angles.at(angle_key(shape, stress));
          if (!usable(a.phi, options.min_cells)) {
            md << " too few pairs (" << a.phi.n << ") |";
            continue;
          }
          md << " " << format_with_error(a.phi.value, a.phi.error) << " ; "
             << format_with_error(a.alignment.value, a.alignment.error) << " (" << a.phi.n << ") |";
        }
      md << "\n";
    }

  md << "\n### Notes\n\n";
  bool any = false;
  for (const auto* r : rows) {
    md << "- " << r->label << ": cells.csv angles theta_c/theta_s are the " << r->chosen_shape << " shape and the "
       << r->chosen_stress << " stress.\n";
    for (const auto& note : r->notes) {
      md << "- " << r->label << ": " << note_text(note, options) << "\n";
      any = true;
    }
  }
  if (!any) md << "- nothing was skipped.\n";
  write(outdir, "tables.md", [&](std::ostream& out) { out << md.str(); });
}

}  // namespace stresscorr
