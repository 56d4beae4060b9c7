#pragma once
// The comparison of one run with the study's published numbers (its text and
// Table 1): the first section of REPORT.md.
//
// compare_with_published(stats_dir) reads what stresscorr wrote there
// (fits.json, coordination.csv, robustness.csv) and returns one comparison a
// published quantity and system; comparison_markdown renders them, with the
// rules below stated in the text. Nothing is written by hand for one run.
//
// Rules:
// - A published value given without an error carries half a unit of its last
//   digit (its rounding) as a standard error.
// - difference in sigmas = (run - published) / sqrt(run_err^2 + pub_err^2);
//   the verdict is "agrees" within 2 combined standard errors, "differs"
//   beyond. A run value without an error (one seed) is judged on the
//   published error alone, and says so; when the study gives no error
//   either (only its rounding), there is nothing to weigh the difference
//   against and the value is not judged (a one-packing Sxx/Syy).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cellstress::study {

struct PublishedValue {
  std::string quantity;  // "z_mean", "z_std", "stress_ratio", "k", "hbar_slope", "lambda", "m", "phi_n3", "phi_n4plus"
  std::string protocol;  // "iso", "aniso", or "" (every system / pooled)
  std::optional<double> mu;
  double value = 0;
  double error = 0;       // a standard error (the rounding where the study gives none)
  bool rounding = false;  // error is the rounding: the study gives the value alone
};

// The study's published numbers, as in its text and Table 1.
const std::vector<PublishedValue>& published_values();

struct Comparison {
  std::string quantity;  // as in PublishedValue
  std::string system;    // stresscorr's label, "pooled", or a description
  std::optional<double> value, error;  // this run; no value: not measured
  double published = 0, published_error = 0;
  bool published_rounding = false;  // as PublishedValue::rounding
  std::optional<double> sigmas;  // difference in combined standard errors; none when not judged
  bool agrees = false;
  std::string note;  // how the value was measured, or why it is missing
};

struct TrendCheck {
  std::string quantity;  // "stress_ratio (aniso)", "k (iso)", ...
  std::string published;  // "falls with mu"
  std::string run;        // the values in mu order
  bool measured = false;  // at least two friction values: a trend to judge
  bool judged = false;    // every value has an error to weigh its steps against (not one seed)
  bool agrees = false;
};

struct SlopeConsistency {  // "roughly the same rate in all the systems"
  std::size_t systems = 0;
  double weighted_mean = 0, weighted_mean_error = 0, chi2 = 0, p_value = 0;
};

// Phi over every cell-shape x cell-stress definition (pooled cells), and the
// same for the other measures of the angle correlation stresscorr writes
// beside it (robustness.csv): the axial correlation and the alignment
// <cos 2 dtheta>. Those are not the study's Phi; they show whether the
// published value is a property of the angles under another measure.
struct PhiDefinitionRange {
  std::string measure;        // "phi" (the study's), "phi_axial" or "alignment"
  std::string orders;         // "n = 3" or "n >= 4"
  double low = 0, high = 0;   // range over definitions (and over the orders, for n >= 4)
  std::vector<std::string> reaching;  // definitions within 2 combined errors of the published value
};

struct KEstimatorRange {  // k over the estimators stresscorr fits (fits.json kgamma_estimates)
  std::string system;
  double low = 0, high = 0;
  double published = 0, published_error = 0;
  std::vector<std::string> reaching;  // estimators within 2 combined errors of the published value
};

// A quantity this run measured where the study publishes none (k at the
// friction values between 0.01 and 10): no verdict, but a row of the
// side-by-side tables, where the protocol's effect on it is the question.
struct UnpublishedValue {
  std::string quantity, system;
  double value = 0;
  std::optional<double> error;
  std::size_t before_row = 0;  // its place among PublishedComparison::rows (the system order)
};

struct PublishedComparison {
  std::vector<Comparison> rows;
  std::vector<UnpublishedValue> unpublished;
  std::vector<KEstimatorRange> k_ranges;
  std::vector<TrendCheck> trends;
  std::optional<SlopeConsistency> slopes;
  std::vector<PhiDefinitionRange> phi_ranges;
  std::string problem;  // non-empty when stresscorr's output could not be read
};

PublishedComparison compare_with_published(const std::filesystem::path& stats_dir);

std::string comparison_markdown(const PublishedComparison& comparison);

// Several finished study folders side by side: the published quantities of
// each, with its difference from the published value. For the finite-size
// question (folders at N = 1,000, 5,000 and 50,000) and the protocol one
// (one N, other compress options). Each folder's N and compress options are
// read from its study.json; a column is named by those of them that differ
// between the folders. Folders are shown in the order given; a quantity no
// folder measured is left out.
std::string studies_side_by_side_markdown(const std::vector<std::filesystem::path>& study_dirs);

}  // namespace cellstress::study
