#include "cellstress/analysis/system_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using namespace cellstress::analysis;

// A folder of `cells_per_order[n]` cells of each order n whose h have mean
// exactly hbar(n) = 0.1 + 0.02 n and standard deviation exactly `spread`
// (normal draws, shifted and scaled); angles uniform; every cell a
// neighbour of the next.
CellFolder folder_with_orders(const std::map<std::int64_t, std::size_t>& cells_per_order, double spread,
                              std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> angle(0, M_PI);
  CellFolder folder;
  folder.dir = "synthetic";
  folder.protocol = "iso";
  folder.mu = 0.5;
  folder.cell_shape = "centres";
  folder.cell_stress = "discs";
  folder.stress_ratio = 1;
  for (const auto& [n, cells] : cells_per_order) {
    std::vector<double> h(cells);
    for (auto& v : h) v = normal(rng);
    const auto drawn = cellstress::stats::mean_with_error(h);
    for (auto& v : h) v = 0.1 + 0.02 * static_cast<double>(n) + spread * (v - drawn.mean) / drawn.std_dev;
    for (double v : h) {
      folder.order.push_back(n);
      folder.h.push_back(v);
      folder.theta_c.push_back(angle(rng));
      folder.theta_s.push_back(angle(rng));
      folder.dtheta.push_back(folder.theta_s.back() - folder.theta_c.back());
      folder.tau_over_p.push_back(0);
    }
  }
  folder.theta_c_by_shape["centres"] = folder.theta_c;
  folder.theta_s_by_stress["discs"] = folder.theta_s;
  for (std::size_t i = 0; i + 1 < folder.order.size(); ++i)
    folder.neighbour_orders.emplace_back(folder.order[i], folder.order[i + 1]);
  folder.backbone_z = {3, 4, 5};
  return folder;
}

System system_of(const std::vector<const CellFolder*>& folders, const std::string& label = "iso mu=0.5") {
  return {label, "iso", 0.5, folders};
}

bool has_note(const SystemResult& r, const Note& note) {
  return std::find(r.notes.begin(), r.notes.end(), note) != r.notes.end();
}

TEST(SystemAnalysis, SlopeOfHbarOnAnExactLine) {
  const CellFolder folder = folder_with_orders({{4, 200}, {5, 300}, {6, 400}, {7, 200}}, 0.05);
  const SystemResult r = analyse_system(system_of({&folder}), Options{});
  ASSERT_EQ(r.classes.size(), 4u);
  for (const auto& c : r.classes) {
    EXPECT_NEAR(c.h.mean, 0.1 + 0.02 * static_cast<double>(c.n), 1e-14);
    EXPECT_NEAR(c.h.error, 0.05 / std::sqrt(static_cast<double>(c.cells)), 1e-14);
  }
  ASSERT_TRUE(r.hbar_slope);
  EXPECT_NEAR(r.hbar_slope->slope, 0.02, 1e-13);
  EXPECT_NEAR(r.hbar_slope->intercept, 0.1, 1e-12);
  EXPECT_NEAR(r.hbar_slope->chi2, 0, 1e-20);
  EXPECT_EQ(r.n_cells, 1100u);
  EXPECT_TRUE(r.notes.empty());
}

TEST(SystemAnalysis, BootstrapErrorOfTheSlopeMatchesItsKnownVariance) {
  // Equal classes of m cells with spread s: the class means vary by
  // s^2 (m-1)/m / m over resamples, so the slope by that over
  // sum (n - nbar)^2 -- the fit's own error times sqrt((m-1)/m).
  const std::size_t m = 400;
  const CellFolder folder = folder_with_orders({{4, m}, {5, m}, {6, m}, {7, m}, {8, m}}, 0.1);
  Options options;
  options.bootstrap_resamples = 2000;
  const SystemResult r = analyse_system(system_of({&folder}), options);
  ASSERT_TRUE(r.hbar_slope);
  const double expected = 0.1 / std::sqrt(static_cast<double>(m) * 10) * std::sqrt((m - 1.0) / m);
  EXPECT_NEAR(r.hbar_slope->slope_error, 0.1 / std::sqrt(static_cast<double>(m) * 10), 1e-15);
  EXPECT_NEAR(r.hbar_slope_bootstrap_error, expected, 0.06 * expected);
  // Reproducible from the seed, and another seed draws other resamples.
  EXPECT_EQ(analyse_system(system_of({&folder}), options).hbar_slope_bootstrap_error, r.hbar_slope_bootstrap_error);
  options.seed = 2;
  EXPECT_NE(analyse_system(system_of({&folder}), options).hbar_slope_bootstrap_error, r.hbar_slope_bootstrap_error);
}

TEST(SystemAnalysis, ClassBelowMinCellsIsANoteNotAClass) {
  CellFolder folder = folder_with_orders({{4, 100}, {5, 100}, {9, 20}}, 0.05);
  folder.h[0] = NAN;  // one cell of order 4 without h
  Options options;
  options.min_cells = 50;
  const SystemResult r = analyse_system(system_of({&folder}), options);
  ASSERT_EQ(r.classes.size(), 2u);
  EXPECT_EQ(r.classes[0].n, 4);
  EXPECT_EQ(r.classes[0].h.n, 99u);
  EXPECT_EQ(r.classes[1].n, 5);
  EXPECT_TRUE(has_note(r, {NoteKind::undefined_h_left_out, 0, 1}));
  EXPECT_TRUE(has_note(r, {NoteKind::order_class_skipped, 9, 20}));
  // Order 9: 19 pairs (9, 9) seen from both ends and one (5, 9): 39 < 50.
  EXPECT_TRUE(has_note(r, {NoteKind::neighbour_class_skipped, 9, 39}));
  EXPECT_EQ(r.neighbour_order.count(9), 0u);
  EXPECT_EQ(r.neighbour_order.count(4), 1u);
  // Cells of the skipped class stay in the order distribution.
  EXPECT_EQ(r.order.counts.at(9), 20u);
}

TEST(SystemAnalysis, OneClassGivesNoSlopeAndSaysWhy) {
  const CellFolder folder = folder_with_orders({{5, 100}, {6, 10}}, 0.05);
  const SystemResult r = analyse_system(system_of({&folder}), Options{});
  EXPECT_FALSE(r.hbar_slope);
  EXPECT_EQ(r.hbar_slope_bootstrap_error, 0);
  EXPECT_TRUE(has_note(r, {NoteKind::hbar_slope_too_few_classes}));
  EXPECT_TRUE(has_note(r, {NoteKind::order_class_skipped, 6, 10}));
}

TEST(SystemAnalysis, TooFewCellsForTheCollapseFitIsANote) {
  // Two classes of 3 cells (min_cells 3): six h_hat, below the Weibull fit's minimum sample.
  const CellFolder folder = folder_with_orders({{4, 3}, {5, 3}}, 0.01);
  Options options;
  options.min_cells = 3;
  const SystemResult r = analyse_system(system_of({&folder}), options);
  EXPECT_EQ(r.h_hat.size(), 6u);
  EXPECT_FALSE(r.weibull);
  EXPECT_TRUE(has_note(r, {NoteKind::collapse_weibull_too_few_cells, 0, 6}));
}

TEST(SystemAnalysis, HHatIsHOverItsClassMean) {
  const CellFolder folder = folder_with_orders({{4, 60}, {6, 80}}, 0.02);
  const SystemResult r = analyse_system(system_of({&folder}), Options{});
  ASSERT_EQ(r.h_hat.size(), 140u);
  for (std::size_t i = 0; i < r.h_hat.size(); ++i)
    EXPECT_NEAR(r.h_hat[i], folder.h[i] / (0.1 + 0.02 * static_cast<double>(folder.order[i])), 1e-13);
  ASSERT_TRUE(r.weibull);
}

TEST(PooledAnalysis, PoolsTheCellsOfEverySystemAndTheirCollapses) {
  const CellFolder a = folder_with_orders({{4, 100}, {5, 100}}, 0.05, 1);
  CellFolder b = folder_with_orders({{4, 100}, {5, 100}, {6, 100}}, 0.05, 2);
  b.protocol = "aniso";
  const std::vector<System> systems{system_of({&a}, "iso mu=0.5"), {"aniso mu=0.5", "aniso", 0.5, {&b}}};
  const Options options;
  std::vector<SystemResult> results;
  for (const auto& s : systems) results.push_back(analyse_system(s, options));
  SystemResult pooled = analyse_pooled_cells(systems, options);
  EXPECT_EQ(pooled.label, "pooled");
  EXPECT_EQ(pooled.protocol, "mixed");
  ASSERT_TRUE(pooled.mu);
  EXPECT_EQ(*pooled.mu, 0.5);
  EXPECT_EQ(pooled.folders, 2u);
  EXPECT_EQ(pooled.n_cells, 500u);
  EXPECT_EQ(pooled.classes.size(), 3u);
  EXPECT_FALSE(pooled.weibull);  // fitted by add_pooled_collapse
  add_pooled_collapse(pooled, results, options);
  // Each system's h_hat, by its own hbar(n), side by side.
  EXPECT_EQ(pooled.h_hat.size(), results[0].h_hat.size() + results[1].h_hat.size());
  EXPECT_TRUE(std::equal(results[0].h_hat.begin(), results[0].h_hat.end(), pooled.h_hat.begin()));
  EXPECT_TRUE(pooled.weibull);
  EXPECT_EQ(pooled.scaled_neighbour_order.size(),
            results[0].scaled_neighbour_order.size() + results[1].scaled_neighbour_order.size());
}

TEST(SystemAnalysis, NonContractibleFacesAndSelfEdgesAreNoted) {
  CellFolder folder = folder_with_orders({{4, 60}, {5, 60}}, 0.05);
  folder.skipped_noncontractible = 2;
  folder.self_neighbour_edges = 3;
  const SystemResult r = analyse_system(system_of({&folder}), Options{});
  EXPECT_TRUE(has_note(r, {NoteKind::noncontractible_faces_left_out, 0, 2}));
  EXPECT_TRUE(has_note(r, {NoteKind::self_neighbour_edges_left_out, 0, 3}));
}

}  // namespace
