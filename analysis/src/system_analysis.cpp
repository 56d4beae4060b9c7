#include "cellstress/analysis/system_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>
#include <stdexcept>

#include "two_threads.hpp"

namespace cellstress::analysis {
namespace {

// The cells of several folders, concatenated.
struct PooledCells {
  std::vector<std::int64_t> order;
  std::vector<double> h, theta_c, theta_s, dtheta, tau_over_p;
  std::map<std::string, std::vector<double>> theta_c_by_shape, theta_s_by_stress;
  std::vector<std::pair<std::int64_t, std::int64_t>> neighbour_orders;
  std::vector<double> backbone_z, stress_ratios;
  std::size_t self_neighbour_edges = 0, skipped_noncontractible = 0, skipped_open = 0, skipped_wall = 0, kept_wall = 0;
  std::string chosen_shape, chosen_stress;
};

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

PooledCells pool(const std::vector<const CellFolder*>& folders) {
  PooledCells cells;
  for (const CellFolder* f : folders) {
    append(cells.order, f->order);
    append(cells.h, f->h);
    append(cells.theta_c, f->theta_c);
    append(cells.theta_s, f->theta_s);
    append(cells.dtheta, f->dtheta);
    append(cells.tau_over_p, f->tau_over_p);
    for (const auto& [shape, angles] : f->theta_c_by_shape) append(cells.theta_c_by_shape[shape], angles);
    for (const auto& [stress, angles] : f->theta_s_by_stress) append(cells.theta_s_by_stress[stress], angles);
    append(cells.neighbour_orders, f->neighbour_orders);
    append(cells.backbone_z, f->backbone_z);
    cells.stress_ratios.push_back(f->stress_ratio);
    cells.self_neighbour_edges += f->self_neighbour_edges;
    cells.skipped_noncontractible += f->skipped_noncontractible;
    cells.skipped_open += f->skipped_open;
    cells.skipped_wall += f->skipped_wall;
    cells.kept_wall += f->kept_wall;
    const std::string shape = cells.chosen_shape.empty() || cells.chosen_shape == f->cell_shape ? f->cell_shape : "mixed";
    const std::string stress = cells.chosen_stress.empty() || cells.chosen_stress == f->cell_stress ? f->cell_stress : "mixed";
    cells.chosen_shape = shape;
    cells.chosen_stress = stress;
  }
  return cells;
}

std::vector<double> select(const std::vector<double>& values, const std::vector<std::size_t>& rows) {
  std::vector<double> out(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) out[k] = values[rows[k]];
  return out;
}

AngleStatistics angle_statistics(const std::vector<double>& theta_c, const std::vector<double>& theta_s) {
  return {st::pearson_phi(theta_c, theta_s), st::axial_correlation(theta_c, theta_s), st::alignment(theta_c, theta_s)};
}

// Q(n | n') and the scaled orders x = (n-2)/mean(n-2 | n') of the classes n'
// with enough neighbours.
void neighbour_statistics(const PooledCells& cells, const Options& options, SystemResult& result) {
  std::map<std::int64_t, std::vector<std::int64_t>> neighbours_of;
  for (const auto& [a, b] : cells.neighbour_orders) {
    neighbours_of[a].push_back(b);
    neighbours_of[b].push_back(a);
  }
  std::size_t non_positive = 0;
  for (const auto& [n_prime, orders] : neighbours_of) {
    if (orders.size() < options.min_cells) {
      result.notes.push_back({NoteKind::neighbour_class_skipped, n_prime, orders.size()});
      continue;
    }
    const auto distribution = st::discrete_distribution(orders);
    const double mean_excess = distribution.mean() - 2;
    result.neighbour_order.emplace(n_prime, distribution);
    if (!(mean_excess > 0)) continue;
    st::ScaledIntegerCounts& excess = result.neighbour_excess.emplace_back();
    excess.scale = mean_excess;
    for (auto n : orders) {
      if (n <= 2) {
        ++non_positive;
        continue;
      }
      result.scaled_neighbour_order.push_back(static_cast<double>(n - 2) / mean_excess);
      ++excess.counts[n - 2];
    }
  }
  if (non_positive > 0) result.notes.push_back({NoteKind::kgamma_zero_neighbours_left_out, 0, non_positive});
  if (cells.self_neighbour_edges > 0)
    result.notes.push_back({NoteKind::self_neighbour_edges_left_out, 0, cells.self_neighbour_edges});
}

// The k of each estimator (KGammaEstimate) of `result`, with the collapse
// points of the classes of `sources` (the result itself, or every system for
// the pooled one); the headline k is ml_continuous.
void fit_kgamma(SystemResult& result, const std::vector<const SystemResult*>& sources) {
  result.kgamma_estimates.clear();
  try {
    result.kgamma = st::fit_kgamma(result.scaled_neighbour_order);
    result.kgamma_estimates.push_back({"ml_continuous", *result.kgamma});
  } catch (const std::exception& e) {
    result.kgamma.reset();
    result.notes.push_back({NoteKind::kgamma_fit_failed, 0, 0, e.what()});
    return;
  }
  const auto estimate = [&](const std::string& name, const auto& fit) {
    try {
      result.kgamma_estimates.push_back({name, fit()});
    } catch (const std::exception& e) {
      result.notes.push_back({NoteKind::kgamma_estimator_failed, 0, 0, name + ": " + e.what()});
    }
  };
  estimate("ml_discrete", [&] { return st::fit_discrete_kgamma(result.neighbour_excess); });
  estimate("ml_per_class", [&] {
    double weight_sum = 0, weighted_k = 0;
    std::size_t n = 0;
    for (const st::ScaledIntegerCounts& group : result.neighbour_excess) {
      std::vector<double> x;
      for (const auto& [e, count] : group.counts) x.insert(x.end(), count, static_cast<double>(e) / group.scale);
      if (x.size() < st::minimum_kgamma_sample) continue;
      const st::KGammaFit fit = st::fit_kgamma(x);
      const double weight = 1 / (fit.k_error * fit.k_error);
      weight_sum += weight;
      weighted_k += weight * fit.k;
      n += fit.n;
    }
    if (!(weight_sum > 0)) throw std::invalid_argument("no class with enough neighbours");
    st::KGammaFit mean;
    mean.k = weighted_k / weight_sum;
    mean.k_error = 1 / std::sqrt(weight_sum);
    mean.n = n;
    mean.log_likelihood = NAN;
    return mean;
  });
  estimate("collapse_lsq", [&] {
    std::vector<double> x, y, error;
    for (const SystemResult* source : sources)
      for (const auto& [n_prime, distribution] : source->neighbour_order) {
        const double excess = distribution.mean() - 2;
        if (!(excess > 0)) continue;
        for (const auto& [n, count] : distribution.counts) {
          if (n <= 2) continue;
          x.push_back(static_cast<double>(n - 2) / excess);
          y.push_back(distribution.probability(n) * excess);
          error.push_back(distribution.probability_error(n) * excess);
        }
      }
    return st::fit_kgamma_to_points(x, y, error);
  });
}

// The collapse: truncated-Weibull fits of h_hat per order and of all h_hat,
// the Rayleigh test and the empirical hazard.
void fit_collapse(const Options& options, SystemResult& result) {
  std::map<std::int64_t, std::vector<double>> by_order;
  std::vector<double> positive;
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < result.h_hat.size(); ++i) {
    if (!(result.h_hat[i] > 0)) {
      ++zeros;
      continue;
    }
    by_order[result.h_hat_order[i]].push_back(result.h_hat[i]);
    positive.push_back(result.h_hat[i]);
  }
  if (zeros > 0) result.notes.push_back({NoteKind::weibull_zero_h_left_out, 0, zeros});
  for (auto& c : result.classes) {
    c.weibull.reset();
    const auto& sample = by_order[c.n];
    if (sample.size() < std::max(options.min_cells, st::minimum_weibull_sample)) continue;
    try {
      c.weibull = st::fit_truncated_weibull(sample, *std::max_element(sample.begin(), sample.end()));
    } catch (const std::exception& e) {
      result.notes.push_back({NoteKind::order_weibull_fit_failed, c.n, 0, e.what()});
    }
  }
  result.weibull.reset();
  result.rayleigh.reset();
  result.hazard.clear();
  if (positive.size() < std::max(options.min_cells, st::minimum_weibull_sample)) {
    result.notes.push_back({NoteKind::collapse_weibull_too_few_cells, 0, positive.size()});
    return;
  }
  const double hmax = *std::max_element(positive.begin(), positive.end());
  try {
    result.weibull = st::fit_truncated_weibull(positive, hmax);
    result.rayleigh = st::weibull_shape_test(positive, hmax, 2.0);
  } catch (const std::exception& e) {
    result.notes.push_back({NoteKind::collapse_weibull_fit_failed, 0, 0, e.what()});
  }
  const st::Histogram binning = options.bins > 0 ? st::histogram(positive, 0, hmax, options.bins)
                                                 : st::histogram_auto(positive, 60);
  std::vector<double> edges = binning.edges;
  edges.front() = 0;
  result.hazard = st::empirical_hazard(positive, edges);
}

}  // namespace

std::string angle_key(const std::string& shape, const std::string& stress) { return shape + "/" + stress; }

namespace {

// With fit_distributions false, the k-Gamma and collapse fits are left to the caller.
SystemResult analyse_cells(const PooledCells& cells, const Options& options, bool fit_distributions) {
  SystemResult result;
  result.n_cells = cells.order.size();
  if (cells.skipped_noncontractible > 0)
    result.notes.push_back({NoteKind::noncontractible_faces_left_out, 0, cells.skipped_noncontractible});
  if (cells.skipped_open > 0) result.notes.push_back({NoteKind::open_cells_left_out, 0, cells.skipped_open});
  if (cells.skipped_wall > 0) result.notes.push_back({NoteKind::wall_cells_left_out, 0, cells.skipped_wall});
  if (cells.kept_wall > 0) result.notes.push_back({NoteKind::wall_cells_kept, 0, cells.kept_wall});
  result.chosen_shape = cells.chosen_shape;
  result.chosen_stress = cells.chosen_stress;
  result.z = st::mean_with_error(cells.backbone_z);
  result.stress_ratio = st::mean_with_error(cells.stress_ratios);
  result.order = st::discrete_distribution(cells.order);
  neighbour_statistics(cells, options, result);
  if (fit_distributions) fit_kgamma(result, {&result});

  std::map<std::int64_t, std::vector<std::size_t>> rows_of_order;
  for (std::size_t i = 0; i < cells.order.size(); ++i) rows_of_order[cells.order[i]].push_back(i);
  std::size_t no_h = 0;
  for (double h : cells.h) {
    if (std::isfinite(h))
      result.h.push_back(h);
    else
      ++no_h;
  }
  if (no_h > 0) result.notes.push_back({NoteKind::undefined_h_left_out, 0, no_h});

  std::vector<double> hbar_x, hbar_y, hbar_sigma;
  std::vector<std::vector<double>> h_of_class;
  for (const auto& [n, rows] : rows_of_order) {
    OrderClass c;
    c.n = n;
    c.cells = rows.size();
    std::vector<double> h_values;
    for (auto r : rows)
      if (std::isfinite(cells.h[r])) h_values.push_back(cells.h[r]);
    if (h_values.size() < std::max<std::size_t>(options.min_cells, 2)) {
      result.notes.push_back({NoteKind::order_class_skipped, n, h_values.size()});
      continue;
    }
    c.h = st::mean_with_error(h_values);
    c.angles[""] = angle_statistics(select(cells.theta_c, rows), select(cells.theta_s, rows));
    for (const auto& [shape, theta_c] : cells.theta_c_by_shape)
      for (const auto& [stress, theta_s] : cells.theta_s_by_stress)
        c.angles[angle_key(shape, stress)] = angle_statistics(select(theta_c, rows), select(theta_s, rows));
    if (n >= 3 && n <= 6) {
      // About ten cells per bin of the grid on average, between 3 and 12 bins per angle.
      const auto pairs = static_cast<double>(c.angles[""].phi.n);
      const std::size_t bins = options.angle_bins > 0 ? options.angle_bins
                                                      : static_cast<std::size_t>(std::clamp(std::floor(std::sqrt(pairs / 10)), 3.0, 12.0));
      c.joint = st::normalised_joint_density(select(cells.theta_c, rows), select(cells.theta_s, rows), bins);
    }
    if (c.h.mean > 0) {
      for (double h : h_values) {
        result.h_hat.push_back(h / c.h.mean);
        result.h_hat_order.push_back(n);
      }
    }
    if (c.h.error > 0) {
      hbar_x.push_back(static_cast<double>(n));
      hbar_y.push_back(c.h.mean);
      hbar_sigma.push_back(c.h.error);
      h_of_class.push_back(std::move(h_values));
    }
    result.classes.push_back(std::move(c));
  }

  if (hbar_x.size() < 2) {
    result.notes.push_back({NoteKind::hbar_slope_too_few_classes});
  } else try {
    result.hbar_slope = st::weighted_linear_fit(hbar_x, hbar_y, hbar_sigma);
    // Cells resampled within each order class; a resample without spread
    // keeps its class's own error.
    std::vector<double> means(hbar_x.size()), errors(hbar_x.size());
    const auto resampled_slope = [&](const std::vector<st::MeanWithError>& classes) {
      for (std::size_t k = 0; k < classes.size(); ++k) {
        means[k] = classes[k].mean;
        errors[k] = classes[k].error > 0 ? classes[k].error : hbar_sigma[k];
      }
      return st::weighted_linear_fit(hbar_x, means, errors).slope;
    };
    result.hbar_slope_bootstrap_error =
        st::stratified_bootstrap_error(h_of_class, resampled_slope, options.bootstrap_resamples, options.seed);
  } catch (const std::exception& e) {
    result.hbar_slope.reset();
    result.hbar_slope_bootstrap_error = 0;
    result.notes.push_back({NoteKind::hbar_slope_fit_failed, 0, 0, e.what()});
  }
  if (fit_distributions) fit_collapse(options, result);

  std::vector<std::size_t> scatter_rows;
  for (std::size_t i = 0; i < cells.dtheta.size(); ++i)
    if (std::isfinite(cells.dtheta[i]) && std::isfinite(cells.tau_over_p[i])) scatter_rows.push_back(i);
  std::mt19937_64 rng(options.seed);
  std::shuffle(scatter_rows.begin(), scatter_rows.end(), rng);
  scatter_rows.resize(std::min(scatter_rows.size(), options.scatter_points));
  for (auto r : scatter_rows) result.scatter.emplace_back(cells.dtheta[r], cells.tau_over_p[r]);
  return result;
}

}  // namespace

SystemResult analyse_system(const System& system, const Options& options) {
  SystemResult result = analyse_cells(pool(system.folders), options, true);
  result.label = system.label;
  result.protocol = system.protocol;
  result.mu = system.mu;
  result.folders = system.folders.size();
  return result;
}

SystemResult analyse_pooled_cells(const std::vector<System>& systems, const Options& options) {
  std::vector<const CellFolder*> folders;
  for (const auto& s : systems) append(folders, s.folders);
  SystemResult pooled = analyse_cells(pool(folders), options, false);
  pooled.label = "pooled";
  pooled.folders = folders.size();
  pooled.protocol = systems.empty() ? "" : systems.front().protocol;
  pooled.mu = systems.empty() ? std::nullopt : systems.front().mu;
  for (const auto& s : systems) {
    if (s.protocol != pooled.protocol) pooled.protocol = "mixed";
    if (s.mu != pooled.mu) pooled.mu.reset();
  }
  return pooled;
}

StudyResults analyse_study(const std::vector<System>& systems, const Options& options,
                           const std::function<void(std::size_t)>& on_done) {
  StudyResults study;
  study.systems.resize(systems.size());
  std::mutex reporting;
  std::size_t done = 0;
  run_on_two_threads(systems.size() + 1, [&](std::size_t task) {
    if (task == 0)
      study.pooled = analyse_pooled_cells(systems, options);
    else
      study.systems[task - 1] = analyse_system(systems[task - 1], options);
    const std::lock_guard<std::mutex> lock(reporting);
    ++done;
    if (on_done) on_done(done);
  });
  add_pooled_collapse(study.pooled, study.systems, options);
  return study;
}

void add_pooled_collapse(SystemResult& pooled, const std::vector<SystemResult>& results, const Options& options) {
  pooled.h_hat.clear();
  pooled.h_hat_order.clear();
  pooled.scaled_neighbour_order.clear();
  pooled.neighbour_excess.clear();
  for (const auto& r : results) {
    append(pooled.h_hat, r.h_hat);
    append(pooled.h_hat_order, r.h_hat_order);
    append(pooled.scaled_neighbour_order, r.scaled_neighbour_order);
    append(pooled.neighbour_excess, r.neighbour_excess);
  }
  // The per-system notes on x = 0 neighbours apply; the all-cells ones do not.
  pooled.notes.erase(std::remove_if(pooled.notes.begin(), pooled.notes.end(),
                                    [](const Note& note) { return note.kind == NoteKind::kgamma_zero_neighbours_left_out; }),
                     pooled.notes.end());
  std::vector<const SystemResult*> sources;
  for (const auto& r : results) sources.push_back(&r);
  fit_kgamma(pooled, sources);
  fit_collapse(options, pooled);
}

}  // namespace cellstress::analysis
