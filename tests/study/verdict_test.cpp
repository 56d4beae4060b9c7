// The comparison with the published numbers, on a stresscorr folder written
// by hand with values whose differences are known.

#include "verdict.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace cellstress::study;
namespace fs = std::filesystem;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("verdict_test_" + name + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void put(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// Two systems, aniso mu 0.01 and mu 10, and the pooled cells.
fs::path write_stats_folder() {
  const fs::path dir = fresh_folder("stats");
  put(dir / "fits.json", R"({
  "systems": {
    "aniso mu=0.01": {"protocol": "aniso", "mu": 0.01, "z_mean": 3.99, "z_std": 0.85, "stress_ratio": 0.950,
                      "kgamma": {"k": 4.0, "k_err": 0.3}, "hbar_slope": {"value": -0.016, "err": 0.0005}},
    "aniso mu=10": {"protocol": "aniso", "mu": 10, "z_mean": 3.20, "z_std": 0.82, "stress_ratio": 0.90,
                    "kgamma": {"k": 3.5, "k_err": 0.1}, "hbar_slope": {"value": -0.010, "err": 0.0005},
                    "kgamma_estimates": {"ml_continuous": {"k": 3.5, "k_err": 0.1, "n": 500},
                                         "ml_discrete": {"k": 4.0, "k_err": 0.1, "n": 500},
                                         "collapse_lsq": {"k": 3.0, "k_err": 0.2, "n": 40}}}
  },
  "pooled": {"weibull": {"lambda": 1.130, "lambda_err": 0.002, "m": 2.20, "m_err": 0.01},
             "phi": {"3": {"value": 0.56, "err": 0.01, "n": 900}, "4": {"value": 0.70, "err": 0.02, "n": 800}}}
})");
  put(dir / "coordination.csv",
      "system,protocol,mu,folders,backbone_discs,z_mean,z_std,z_mean_err,stress_ratio,stress_ratio_err,cells\n"
      "aniso mu=0.01,aniso,0.01,2,1000,3.99,0.85,0.005,0.950,0.001,500\n"
      "aniso mu=10,aniso,10,2,1000,3.20,0.82,0.005,0.90,0.001,500\n");
  put(dir / "hbar_slope.csv",
      "system,slope,slope_err,slope_err_bootstrap,intercept,intercept_err,chi2,dof,classes,cells\n"
      "aniso mu=0.01,-0.016,0.0005,0.001,0.5,0.01,1,2,4,500\n"
      "aniso mu=10,-0.010,0.0005,0.0002,0.5,0.01,1,2,4,500\n");
  put(dir / "robustness.csv",
      "system,shape,stress,n,pairs,phi,phi_err,phi_axial,phi_axial_err,alignment,alignment_err\n"
      "pooled,centres,discs,3,900,0.56,0.01,0.5,0.01,0.5,0.01\n"
      "pooled,contacts,discs,3,900,0.20,0.01,0.5,0.01,0.5,0.01\n"
      "pooled,centres,discs,4,800,0.70,0.02,0.5,0.01,0.72,0.01\n"
      "pooled,contacts,discs,4,800,0.40,0.02,0.5,0.01,0.5,0.01\n"
      "aniso mu=10,contacts,discs,4,800,0.73,0.02,0.5,0.01,0.5,0.01\n");
  return dir;
}

const Comparison& row(const PublishedComparison& c, const std::string& quantity, const std::string& system) {
  for (const Comparison& r : c.rows)
    if (r.quantity == quantity && r.system == system) return r;
  ADD_FAILURE() << "no row " << quantity << " / " << system;
  static const Comparison none;
  return none;
}

}  // namespace

TEST(Verdict, DifferencesAreInCombinedStandardErrors) {
  const PublishedComparison c = compare_with_published(write_stats_folder());
  ASSERT_TRUE(c.problem.empty()) << c.problem;
  // z: (3.99 - 3.98) / hypot(0.005, 0.005) = 1.41: agrees; (3.20 - 3.07) / 0.00707 = 18.4: differs.
  EXPECT_NEAR(*row(c, "z_mean", "aniso mu=0.01").sigmas, 0.01 / std::hypot(0.005, 0.005), 1e-9);
  EXPECT_TRUE(row(c, "z_mean", "aniso mu=0.01").agrees);
  EXPECT_FALSE(row(c, "z_mean", "aniso mu=10").agrees);
  // std z: error s / sqrt(2 (n - 1)) with n = 1000 backbone discs.
  EXPECT_NEAR(*row(c, "z_std", "aniso mu=0.01").error, 0.85 / std::sqrt(2.0 * 999), 1e-12);
  // The slope's error is the larger of the fit's and the bootstrap's.
  EXPECT_DOUBLE_EQ(*row(c, "hbar_slope", "aniso mu=0.01").error, 0.001);
  EXPECT_DOUBLE_EQ(*row(c, "hbar_slope", "aniso mu=10").error, 0.0005);
  EXPECT_NEAR(*row(c, "hbar_slope", "aniso mu=10").sigmas, 0.005 / std::hypot(0.0005, 0.001), 1e-9);
  // Pooled collapse: lambda agrees (0.002 / 0.0063), m differs (0.11 / 0.018).
  EXPECT_TRUE(row(c, "lambda", "pooled").agrees);
  EXPECT_FALSE(row(c, "m", "pooled").agrees);
  EXPECT_TRUE(row(c, "phi_n3", "pooled, n = 3").agrees);
  EXPECT_TRUE(row(c, "phi_n4plus", "pooled, n = 4").agrees);
}

TEST(Verdict, TrendsSlopeConsistencyAndDefinitionRanges) {
  const PublishedComparison c = compare_with_published(write_stats_folder());
  // Sxx/Syy falls from 0.950 to 0.90 (errors 0.001): agrees with "falls". k falls by 0.5 with errors 0.3 and 0.1:
  // less than 2 combined errors (0.63), so no fall is shown.
  ASSERT_EQ(c.trends.size(), 3u);
  EXPECT_TRUE(c.trends[0].agrees) << c.trends[0].run;
  EXPECT_FALSE(c.trends[2].agrees) << c.trends[2].run;
  EXPECT_TRUE(c.trends[2].measured);
  // No iso system: the iso trend of k is not measured, which is not a disagreement.
  EXPECT_FALSE(c.trends[1].measured);
  EXPECT_TRUE(c.trends[0].judged && c.trends[2].judged);
  EXPECT_NE(comparison_markdown(c).find("| fewer than two friction values measured | not measured |"),
            std::string::npos);
  // Slopes -0.016 +- 0.001 and -0.010 +- 0.0005: weighted mean -0.0112, chi2 = 28.8 for 1 dof.
  ASSERT_TRUE(c.slopes);
  EXPECT_NEAR(c.slopes->weighted_mean, (-0.016 * 1e6 + -0.010 * 4e6) / 5e6, 1e-12);
  EXPECT_NEAR(c.slopes->chi2, std::pow(0.0048 / 0.001, 2) + std::pow(0.0012 / 0.0005, 2), 1e-6);
  EXPECT_LT(c.slopes->p_value, 1e-4);
  // Phi over definitions, pooled rows only: n = 3 from 0.20 to 0.56, reached by centres x discs only.
  // Then the axial correlation and the alignment, each for n = 3 and n >= 4.
  ASSERT_EQ(c.phi_ranges.size(), 6u);
  EXPECT_EQ(c.phi_ranges[0].measure, "phi");
  // The alignment at n = 4: 0.72 +- 0.01 (centres x discs) is within 2 x hypot(0.01, 0.03) of 0.73; 0.5 is not.
  EXPECT_EQ(c.phi_ranges[5].measure, "alignment");
  EXPECT_EQ(c.phi_ranges[5].orders, "n ≥ 4");
  EXPECT_DOUBLE_EQ(c.phi_ranges[5].low, 0.5);
  EXPECT_DOUBLE_EQ(c.phi_ranges[5].high, 0.72);
  EXPECT_EQ(c.phi_ranges[5].reaching, std::vector<std::string>{"centres × discs"});
  EXPECT_TRUE(c.phi_ranges[3].reaching.empty());
  EXPECT_DOUBLE_EQ(c.phi_ranges[0].low, 0.20);
  EXPECT_DOUBLE_EQ(c.phi_ranges[0].high, 0.56);
  EXPECT_EQ(c.phi_ranges[0].reaching, std::vector<std::string>{"centres × discs"});
  EXPECT_DOUBLE_EQ(c.phi_ranges[1].high, 0.70);
  const std::string text = comparison_markdown(c);
  EXPECT_NE(text.find("## This run against the published study"), std::string::npos);
  EXPECT_NE(text.find("**differs**"), std::string::npos);
}

TEST(Verdict, KOverTheEstimatorsSaysWhichReachThePublishedValue) {
  const PublishedComparison c = compare_with_published(write_stats_folder());
  // Only aniso mu=10 has estimates. Published 2.9 +- 0.3: 3.5 +- 0.1 is 0.6 off within 2 x 0.316, 3.0 +- 0.2 is
  // 0.1 off, 4.0 +- 0.1 is 1.1 off (beyond).
  ASSERT_EQ(c.k_ranges.size(), 1u);
  const KEstimatorRange& r = c.k_ranges[0];
  EXPECT_EQ(r.system, "aniso mu=10");
  EXPECT_DOUBLE_EQ(r.low, 3.0);
  EXPECT_DOUBLE_EQ(r.high, 4.0);
  EXPECT_EQ(r.reaching, (std::vector<std::string>{"collapse_lsq", "ml_continuous"}));
  const std::string text = comparison_markdown(c);
  EXPECT_NE(text.find("| aniso mu=10 | 3.00 to 4.00 | 2.90 ± 0.30 | collapse_lsq, ml_continuous |"), std::string::npos)
      << text;
}

TEST(Verdict, AMissingStatisticsFolderIsSaidNotHidden) {
  const PublishedComparison c = compare_with_published(fresh_folder("empty"));
  EXPECT_FALSE(c.problem.empty());
  EXPECT_NE(comparison_markdown(c).find("fits.json"), std::string::npos);
}

TEST(Verdict, FiniteSizeTablePutsTheRunsSideBySide) {
  const fs::path small = fresh_folder("n1000"), large = fresh_folder("n5000");
  for (const auto& [dir, n] : {std::pair{small, 1000}, std::pair{large, 5000}}) {
    fs::copy(write_stats_folder(), dir / "stats");
    put(dir / "study.json", R"({"n_discs": )" + std::to_string(n) + R"(, "seeds": 2, "compress_options": []})");
  }
  const std::string table = studies_side_by_side_markdown({small, large});
  EXPECT_NE(table.find("# Finite size"), std::string::npos) << table;
  EXPECT_NE(table.find("| quantity | system | published | N = 1000, 2 seeds | N = 5000, 2 seeds |"), std::string::npos)
      << table;
  // z of aniso mu = 10 differs by 18.4 combined errors in both runs.
  EXPECT_NE(table.find("| z̄ (backbone) | aniso mu=10 | 3.07 | 3.2000 ± 0.0050 **[18.4]** | 3.2000 ± 0.0050 **[18.4]** |"),
            std::string::npos)
      << table;
}

TEST(Verdict, ProtocolTableNamesEachColumnByItsCompressOptions) {
  const fs::path base = fresh_folder("base"), fast = fresh_folder("fast");
  for (const auto& [dir, options] : {std::pair{base, std::string("[]")},
                                     std::pair{fast, std::string(R"(["--inertial-number=1e-2"])")}}) {
    fs::copy(write_stats_folder(), dir / "stats");
    put(dir / "study.json", R"({"n_discs": 5000, "compress_options": )" + options + "}");
  }
  const std::string table = studies_side_by_side_markdown({base, fast});
  EXPECT_NE(table.find("# Protocol"), std::string::npos) << table;
  EXPECT_NE(table.find("| quantity | system | published | defaults | `--inertial-number=1e-2` |"), std::string::npos)
      << table;
  // Systems the folders did not run (no value anywhere) are left out rather than shown as dashes.
  EXPECT_EQ(table.find("| — | — |"), std::string::npos) << table;
}

TEST(Verdict, AFolderWithoutItsSettingsIsNamedAndSaidSo) {
  const fs::path bare = fresh_folder("bare");
  fs::copy(write_stats_folder(), bare / "stats");
  const std::string table = studies_side_by_side_markdown({bare});
  const std::string name = bare.filename().string();
  EXPECT_NE(table.find("| published | " + name + " |"), std::string::npos) << table;
  EXPECT_NE(table.find("`" + name + "`: no `study.json`"), std::string::npos) << table;
}

TEST(Verdict, AKWithoutAPublishedValueIsARowOfTheSideBySideTablesButNoVerdict) {
  const fs::path study = fresh_folder("unpublished_k");
  fs::copy(write_stats_folder(), study / "stats");
  put(study / "study.json", R"({"n_discs": 5000, "seeds": 3, "compress_options": []})");
  nlohmann::json fits = nlohmann::json::parse(std::ifstream(study / "stats" / "fits.json"));
  fits["systems"]["iso mu=0.5"] = {{"protocol", "iso"}, {"mu", 0.5}, {"kgamma", {{"k", 3.6}, {"k_err", 0.03}}}};
  put(study / "stats" / "fits.json", fits.dump());
  const PublishedComparison c = compare_with_published(study / "stats");
  for (const Comparison& r : c.rows) EXPECT_FALSE(r.quantity == "k" && r.system == "iso mu=0.5");
  ASSERT_EQ(c.unpublished.size(), 1u);
  EXPECT_EQ(c.unpublished[0].system, "iso mu=0.5");
  const std::string table = studies_side_by_side_markdown({study});
  EXPECT_NE(table.find("| k (k-Gamma of Q(n | n')) | iso mu=0.5 | none | 3.600 ± 0.030 |"), std::string::npos) << table;
  // In the system order: iso before aniso.
  EXPECT_LT(table.find("| iso mu=0.5 | none"), table.find("| aniso mu=0.01 | 4.20"));
}

TEST(Verdict, AOneSeedValueWithoutAnyErrorIsNotJudged) {
  const fs::path dir = write_stats_folder();
  // aniso mu=0.01 from one packing: no error over seeds; the study gives Sxx/Syy = 0.948 without an error.
  put(dir / "coordination.csv",
      "system,protocol,mu,folders,backbone_discs,z_mean,z_std,z_mean_err,stress_ratio,stress_ratio_err,cells\n"
      "aniso mu=0.01,aniso,0.01,1,1000,3.99,0.85,0.005,0.950,0,500\n"
      "aniso mu=10,aniso,10,2,1000,3.20,0.82,0.005,0.90,0.001,500\n");
  const PublishedComparison c = compare_with_published(dir);
  const Comparison& one = row(c, "stress_ratio", "aniso mu=0.01");
  EXPECT_FALSE(one.sigmas.has_value());
  EXPECT_NE(one.note.find("not judged"), std::string::npos) << one.note;
  // Two seeds: judged as before, (0.90 - 0.815) / hypot(0.001, 0.0005).
  EXPECT_TRUE(row(c, "stress_ratio", "aniso mu=10").sigmas.has_value());
  const std::string text = comparison_markdown(c);
  EXPECT_NE(text.find("1 value is not judged"), std::string::npos) << text;
  EXPECT_NE(text.find("| Σxx/Σyy | aniso mu=0.01 | 0.9500 | 0.948 |  | not judged |"), std::string::npos) << text;
  // Its trend with friction has a value without an error: a step cannot be weighed, so it is not judged either.
  ASSERT_FALSE(c.trends.empty());
  EXPECT_EQ(c.trends[0].quantity.find("Σxx/Σyy"), 0u) << c.trends[0].quantity;
  EXPECT_TRUE(c.trends[0].measured);
  EXPECT_FALSE(c.trends[0].judged);
  EXPECT_NE(text.find("| not judged (values without errors: one seed) |"), std::string::npos) << text;
}
