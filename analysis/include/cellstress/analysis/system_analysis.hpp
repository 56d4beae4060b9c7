#pragma once
// system_analysis: every statistic of the study for one system (several
// seeds pooled) and for all systems pooled, from the cell folders; see
// docs/stresscorr.md for the definitions and choices.
//
// Input: Systems (cell_folders.hpp) and Options. Output: a SystemResult per
// system and one pooled. What had to be left out (classes below min_cells,
// fits that failed, cells without h) is recorded as Notes in the result,
// never thrown; the report turns them into text.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellstress/analysis/cell_folders.hpp"
#include "cellstress/stats/angles.hpp"
#include "cellstress/stats/estimators.hpp"
#include "cellstress/stats/fits.hpp"
#include "cellstress/stats/histogram.hpp"

namespace cellstress::analysis {

namespace st = cellstress::stats;

struct Options {
  std::size_t min_cells = 50;   // per order class, for every per-order statistic
  std::size_t bins = 0;         // PDF bins; 0: Freedman-Diaconis
  std::size_t angle_bins = 0;   // per angle in the joint PDFs; 0: from the cell count
  std::size_t bootstrap_resamples = 200;
  std::uint64_t seed = 1;
  std::size_t scatter_points = 2000;  // cells drawn for the (dtheta, tau/p) scatter
};

struct AngleStatistics {
  st::Correlation phi, axial, alignment;
};

struct OrderClass {
  std::int64_t n = 0;
  std::size_t cells = 0;       // cells of this order
  st::MeanWithError h;         // over cells with finite h
  std::optional<st::WeibullFit> weibull;  // of h / hbar(n)
  std::map<std::string, AngleStatistics> angles;  // key "shape/stress"; "" = cellify's chosen pair
  std::optional<st::JointDensity> joint;          // for n = 3..6
};

// k of Q(n | n') by one estimator. The study does not say which it used;
// each is defined in docs/stresscorr.md:
//   ml_continuous: maximum likelihood of the continuous k-Gamma over every
//     neighbour pair of the kept classes (the headline k, SystemResult::kgamma);
//   ml_discrete: the k-Gamma on the integers n - 2, each class n' with its
//     own scale, maximum likelihood;
//   ml_per_class: ml_continuous in each class n' alone, the inverse-variance
//     weighted mean of the classes;
//   collapse_lsq: weighted least squares to the collapse of the figure, the
//     points (x, mean(n-2 | n') Q(n | n')) of every kept class, with the
//     binomial errors of Q.
struct KGammaEstimate {
  std::string estimator;
  st::KGammaFit fit;
};

// Something left out of a result, and why.
enum class NoteKind {
  noncontractible_faces_left_out,  // count: faces with contractible 0
  open_cells_left_out,             // count: cells of kind open (no area, shape or stress)
  wall_cells_left_out,             // count: cells of kind wall (keep_wall_cells takes them)
  wall_cells_kept,                 // count: cells of kind wall among those analysed
  neighbour_class_skipped,         // order: n'; count: its neighbour pairs, below min_cells
  self_neighbour_edges_left_out,   // count: edges with the same cell on both sides
  kgamma_zero_neighbours_left_out, // count: neighbours of order <= 2 (x = 0)
  kgamma_fit_failed,               // reason
  kgamma_estimator_failed,         // reason (the estimator's name first)
  undefined_h_left_out,            // count: cells with p <= 0
  order_class_skipped,             // order: n; count: its cells with h, below min_cells
  hbar_slope_too_few_classes,      // fewer than 2 classes with min_cells and a spread of h
  hbar_slope_fit_failed,           // reason
  weibull_zero_h_left_out,         // count: cells with h = 0
  order_weibull_fit_failed,        // order: n; reason
  collapse_weibull_too_few_cells,  // count: the positive h_hat, below the fit's minimum
  collapse_weibull_fit_failed,     // reason
};

struct Note {
  NoteKind kind;
  std::int64_t order;   // the order class (n, or n') it concerns; 0 for none
  std::size_t count;    // cells, pairs or edges
  std::string reason;   // a failed fit's own message

  Note(NoteKind kind, std::int64_t order = 0, std::size_t count = 0, std::string reason = {})
      : kind(kind), order(order), count(count), reason(std::move(reason)) {}

  bool operator==(const Note& other) const {
    return kind == other.kind && order == other.order && count == other.count && reason == other.reason;
  }
};

struct SystemResult {
  std::string label, protocol;
  std::optional<double> mu;
  std::size_t folders = 0, n_cells = 0;
  st::MeanWithError z;             // over backbone discs
  st::MeanWithError stress_ratio;  // over folders (seeds)
  st::DiscreteDistribution order;
  std::map<std::int64_t, st::DiscreteDistribution> neighbour_order;  // n' -> Q(n | n')
  std::vector<double> scaled_neighbour_order;  // x = (n-2)/mean(n-2 | n'), every neighbour pair
  std::optional<st::KGammaFit> kgamma;
  std::vector<st::ScaledIntegerCounts> neighbour_excess;  // per kept class n': counts of n - 2 >= 1, scale mean(n-2 | n')
  std::vector<KGammaEstimate> kgamma_estimates;            // every estimator that could be fitted, ml_continuous first
  std::vector<double> h;                       // finite h, all cells
  std::vector<OrderClass> classes;             // orders with at least min_cells cells
  std::vector<Note> notes;                     // what was left out, in the order found
  std::optional<st::LinearFit> hbar_slope;
  double hbar_slope_bootstrap_error = 0;
  std::vector<double> h_hat;                   // h / hbar(n), over the kept classes
  std::vector<std::int64_t> h_hat_order;
  std::optional<st::WeibullFit> weibull;       // of all h_hat together
  std::optional<st::LikelihoodRatioTest> rayleigh;
  std::vector<st::HazardPoint> hazard;
  std::vector<std::pair<double, double>> scatter;  // (dtheta, tau/p), a seeded subsample
  std::string chosen_shape, chosen_stress;
};

SystemResult analyse_system(const System& system, const Options& options);

// All systems pooled, in two steps so that the first can run beside
// analyse_system: analyse_pooled_cells gives the per-order statistics of all
// cells together; add_pooled_collapse then fits the collapse (h_hat) and the
// scaled neighbour orders of every system (each normalised by its own
// hbar(n) and means) together.
SystemResult analyse_pooled_cells(const std::vector<System>& systems, const Options& options);
void add_pooled_collapse(SystemResult& pooled, const std::vector<SystemResult>& results, const Options& options);

// Every system and all of them pooled, on two threads (the pooled cells
// first, the largest task), then the pooled collapse; after each of the
// systems.size() + 1 analyses, on_done(analyses done so far), one call at
// a time.
struct StudyResults {
  std::vector<SystemResult> systems;  // in the order of `systems`
  SystemResult pooled;
};
StudyResults analyse_study(const std::vector<System>& systems, const Options& options,
                           const std::function<void(std::size_t)>& on_done = {});

std::string angle_key(const std::string& shape, const std::string& stress);

}  // namespace cellstress::analysis
