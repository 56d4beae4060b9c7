// End-to-end tests of the stresscorr program on hand-made cellify folders
// (data/, made by data/make_data.py) and on synthetic folders with known
// statistics (synthetic_cell_folders).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cellstress/io/content_hash.hpp"
#include "cellstress/io/csv.hpp"
#include "cellstress/stats/fits.hpp"

namespace fs = std::filesystem;
using cellstress::io::CsvTable;

namespace {

const std::string data_dir = CELLSTRESS_STATS_DATA;
constexpr double pi = 3.14159265358979323846;

struct Outcome {
  int status = 0;
  std::string err;
  fs::path out;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs stresscorr with `arguments` (input folders relative to data/ are
// spelled out by the caller) into a fresh output folder.
Outcome stresscorr(const std::string& name, const std::string& arguments) {
  Outcome run;
  run.out = fs::temp_directory_path() / ("cellstress_stresscorr_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(run.out);
  const fs::path err = run.out.string() + ".err";
  const std::string command = std::string(STRESSCORR_EXE) + " " + arguments + " -o " + run.out.string() + " > /dev/null 2> " + err.string();
  const int status = std::system(command.c_str());
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = slurp(err);
  return run;
}

std::string in_data(const std::string& folder) { return data_dir + "/" + folder; }

nlohmann::json fits(const Outcome& run) { return nlohmann::json::parse(slurp(run.out / "fits.json")); }

std::set<std::string> keys(const nlohmann::json& object) {
  std::set<std::string> k;
  for (const auto& [key, value] : object.items()) k.insert(key);
  return k;
}

// The schema of issue 4, exactly: every system and the pooled entry.
void expect_fits_schema(const nlohmann::json& system) {
  EXPECT_EQ(keys(system), (std::set<std::string>{"protocol", "mu", "n_cells", "z_mean", "z_std", "stress_ratio",
                                                 "kgamma", "kgamma_estimates", "hbar_slope", "weibull", "rayleigh",
                                                 "phi", "phi_axial", "alignment"}));
  if (!system["kgamma"].is_null()) {
    EXPECT_EQ(keys(system["kgamma"]), (std::set<std::string>{"k", "k_err"}));
    // The estimators that could be fitted (a class too small for its own fit
    // leaves ml_per_class out); ml_continuous is the headline k.
    const std::set<std::string> estimators{"ml_continuous", "ml_discrete", "ml_per_class", "collapse_lsq"};
    for (const auto& name : keys(system["kgamma_estimates"])) EXPECT_TRUE(estimators.count(name)) << name;
    EXPECT_EQ(system["kgamma_estimates"]["ml_continuous"]["k"], system["kgamma"]["k"]);
    for (const auto& [name, estimate] : system["kgamma_estimates"].items()) {
      EXPECT_EQ(keys(estimate), (std::set<std::string>{"k", "k_err", "n"})) << name;
      EXPECT_GT(estimate["k_err"].get<double>(), 0) << name;
    }
  }
  if (!system["hbar_slope"].is_null()) {
    EXPECT_EQ(keys(system["hbar_slope"]), (std::set<std::string>{"value", "err"}));
  }
  if (!system["weibull"].is_null()) {
    EXPECT_EQ(keys(system["weibull"]), (std::set<std::string>{"lambda", "lambda_err", "m", "m_err", "n", "ks_p"}));
  }
  if (!system["rayleigh"].is_null()) {
    EXPECT_EQ(keys(system["rayleigh"]), (std::set<std::string>{"lnL_diff", "p"}));
  }
  for (const char* block : {"phi", "phi_axial", "alignment"})
    for (const auto& [order, entry] : system[block].items()) {
      EXPECT_EQ(keys(entry), (std::set<std::string>{"value", "err", "n"})) << block << " " << order;
      EXPECT_GT(std::stoi(order), 0);
    }
}

// Row of a CSV output where `column` == value.
std::size_t row_where(const CsvTable& table, const std::string& column, const std::string& value,
                      const std::string& column2 = "", const std::string& value2 = "") {
  const auto a = table.strings(column);
  const auto b = column2.empty() ? a : table.strings(column2);
  for (std::size_t r = 0; r < a.size(); ++r)
    if (a[r] == value && (column2.empty() || b[r] == value2)) return r;
  ADD_FAILURE() << "no row with " << column << " = " << value << " " << column2 << " " << value2;
  return 0;
}

}  // namespace

TEST(Stresscorr, HandMadeFolderGivesTheHandComputedTables) {
  const Outcome run = stresscorr("tiny", in_data("tiny_iso") + " --min-cells 5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = fits(run);
  ASSERT_TRUE(j["systems"].contains("iso mu=0.5"));
  const auto& s = j["systems"]["iso mu=0.5"];
  expect_fits_schema(s);
  expect_fits_schema(j["pooled"]);
  EXPECT_EQ(s["protocol"], "iso");
  EXPECT_EQ(s["mu"], 0.5);
  EXPECT_EQ(s["n_cells"], 12);
  // Backbone z 3, 4, 4, 5 (the two rattlers are left out).
  EXPECT_DOUBLE_EQ(s["z_mean"].get<double>(), 4.0);
  EXPECT_NEAR(s["z_std"].get<double>(), std::sqrt(2.0 / 3.0), 1e-14);
  EXPECT_DOUBLE_EQ(s["stress_ratio"].get<double>(), 0.5);
  // hbar(3) = 0.3, hbar(4) = 0.4, equal errors 0.1/sqrt(2): slope 0.1 +- 0.1.
  EXPECT_NEAR(s["hbar_slope"]["value"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(s["hbar_slope"]["err"].get<double>(), 0.1, 1e-12);
  // Triangles: stress axis = cell axis. Squares: perpendicular.
  EXPECT_NEAR(s["phi"]["3"]["value"].get<double>(), 1, 1e-12);
  EXPECT_EQ(s["phi"]["3"]["n"], 5);
  EXPECT_NEAR(s["alignment"]["3"]["value"].get<double>(), 1, 1e-12);
  EXPECT_NEAR(s["alignment"]["4"]["value"].get<double>(), -1, 1e-12);
  EXPECT_NEAR(s["phi_axial"]["4"]["value"].get<double>(), 1, 1e-12);
  EXPECT_FALSE(s["phi"].contains("5"));  // two pentagons < --min-cells 5

  const auto by_order = CsvTable::read((run.out / "stress_ratio_by_order.csv").string());
  const auto r3 = row_where(by_order, "n", "3");
  EXPECT_NEAR(by_order.numbers("hbar")[r3], 0.3, 1e-14);
  EXPECT_NEAR(by_order.numbers("hbar_err")[r3], std::sqrt(0.025 / 5), 1e-14);
  EXPECT_EQ(by_order.integers("cells")[r3], 5);
  EXPECT_EQ(by_order.rows(), 2u * 2u);  // orders 3 and 4, for the system and pooled

  const auto q = CsvTable::read((run.out / "order_distribution.csv").string());
  EXPECT_NEAR(q.numbers("Q")[row_where(q, "system", "iso mu=0.5", "n", "5")], 2.0 / 12.0, 1e-15);

  // Q(n | n'): triangles neighbour 10 squares and 2 pentagons; the square
  // touching itself is not a neighbour pair; n' = 5 has 2 pairs (skipped).
  const auto nq = CsvTable::read((run.out / "neighbour_order.csv").string());
  const auto r43 = row_where(nq, "n_prime", "3", "n", "4");
  EXPECT_EQ(nq.integers("count")[r43], 10);
  EXPECT_EQ(nq.integers("total")[r43], 12);
  EXPECT_EQ(nq.integers("count")[row_where(nq, "n_prime", "4", "n", "3")], 10);
  // k-Gamma on the hand-scaled x: n'=3: mean(n-2) = 26/12, n'=4: mean 1.
  std::vector<double> x(10, 2 / (26.0 / 12));
  x.insert(x.end(), 2, 3 / (26.0 / 12));
  x.insert(x.end(), 10, 1.0);
  EXPECT_NEAR(s["kgamma"]["k"].get<double>(), cellstress::stats::fit_kgamma(x).k, 1e-9);

  const std::string tables = slurp(run.out / "tables.md");
  EXPECT_NE(tables.find("order n=5: skipped, 2 cells with h < --min-cells 5"), std::string::npos);
  EXPECT_NE(tables.find("Q(n | n'=5): skipped, 2 neighbour pairs"), std::string::npos);
  EXPECT_NE(tables.find("1 contact edges with the same cell on both sides"), std::string::npos);
  EXPECT_EQ(tables.find("nan"), std::string::npos);
  EXPECT_EQ(tables.find("NaN"), std::string::npos);
}

TEST(Stresscorr, NonContractibleFacesAreSkippedAndCounted) {
  // tiny_iso with its last cell (a pentagon) marked as a face that wraps
  // the torus.
  const fs::path folder = fs::temp_directory_path() / ("cellstress_wrapping_face_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::copy(in_data("tiny_iso"), folder);
  std::stringstream cells(slurp(folder / "cells.csv"));
  std::string line, edited;
  std::getline(cells, line);
  edited = line + "\n";
  std::size_t contractible_column = 0;
  for (std::size_t at = 0, k = 0; at < line.size(); at = line.find(',', at) + 1, ++k) {
    if (line.compare(at, 13, "contractible,") == 0) contractible_column = k;
    if (line.find(',', at) == std::string::npos) break;
  }
  ASSERT_GT(contractible_column, 0u);
  std::vector<std::string> rows;
  while (std::getline(cells, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 12u);
  {
    std::string& last = rows.back();
    std::size_t at = 0;
    for (std::size_t k = 0; k < contractible_column; ++k) at = last.find(',', at) + 1;
    ASSERT_EQ(last.compare(at, 2, "1,"), 0);
    last[at] = '0';
  }
  for (const auto& row : rows) edited += row + "\n";
  std::ofstream(folder / "cells.csv") << edited;

  const Outcome run = stresscorr("wrapping", folder.string() + " --min-cells 5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = fits(run);
  const auto& s = j["systems"]["iso mu=0.5"];
  EXPECT_EQ(s["n_cells"], 11);
  const auto q = CsvTable::read((run.out / "order_distribution.csv").string());
  EXPECT_NEAR(q.numbers("Q")[row_where(q, "system", "iso mu=0.5", "n", "5")], 1.0 / 11.0, 1e-15);
  EXPECT_NE(slurp(run.out / "tables.md").find("1 non-contractible faces (cells.csv contractible = 0"), std::string::npos);
  fs::remove_all(folder);
}

TEST(Stresscorr, FoldersWithTheSameProtocolAndMuArePooledAsSeeds) {
  const Outcome run = stresscorr("seeds", in_data("tiny_iso") + " " + in_data("tiny_iso_seed2") + " --min-cells 5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = fits(run);
  ASSERT_EQ(j["systems"].size(), 1u);
  EXPECT_EQ(j["systems"]["iso mu=0.5"]["n_cells"], 24);
  EXPECT_EQ(j["pooled"]["n_cells"], 24);
  EXPECT_EQ(j["systems"]["iso mu=0.5"]["phi"]["3"]["n"], 10);
}

TEST(Stresscorr, UnlabelledFolderWithoutProtocolIsAnErrorUnlessLabelled) {
  const Outcome bad = stresscorr("mixed", in_data("tiny_iso") + " " + in_data("tiny_no_protocol"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("tiny_no_protocol/summary.json: no 'protocol' key"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("--label"), std::string::npos);
  EXPECT_FALSE(fs::exists(bad.out / "fits.json"));
  const Outcome labelled = stresscorr("labelled", in_data("tiny_iso") + " " + in_data("tiny_no_protocol") + " --label " +
                                                  in_data("tiny_no_protocol") + "=handmade --min-cells 5");
  ASSERT_EQ(labelled.status, 0) << labelled.err;
  const auto j = fits(labelled);
  EXPECT_TRUE(j["systems"].contains("handmade"));
  EXPECT_TRUE(j["systems"]["handmade"]["protocol"].is_null());
  EXPECT_EQ(j["pooled"]["n_cells"], 24);
  // --protocol and --mu fill in what summary.json lacks: then both are one system.
  const Outcome filled = stresscorr("filled", in_data("tiny_iso") + " " + in_data("tiny_no_protocol") + " --protocol iso --mu 0.5");
  ASSERT_EQ(filled.status, 0) << filled.err;
  EXPECT_EQ(fits(filled)["systems"]["iso mu=0.5"]["n_cells"], 24);
}

TEST(Stresscorr, BadInputNamesFileLineAndProblem) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"bad_missing_column", "bad_missing_column/cells.csv:1: missing column 'h'"},
      {"bad_number", "bad_number/cells.csv:4: column 'h': not a number 'abc'"},
      {"bad_no_cells", "bad_no_cells/cells.csv: no cells"},
      {"bad_missing_file", "bad_missing_file/cell_neighbours.csv: missing file"},
      {"bad_neighbour", "bad_neighbour/cell_neighbours.csv:15: cell 40 is not in cells.csv"},
      {"bad_empty_folder", "bad_empty_folder/summary.json: missing file"},
      {"does_not_exist", "does_not_exist: not a folder"},
  };
  for (const auto& [folder, message] : cases) {
    const Outcome run = stresscorr(folder, in_data(folder));
    EXPECT_EQ(run.status, 2) << folder;
    EXPECT_NE(run.err.find(message), std::string::npos) << folder << ": " << run.err;
    EXPECT_FALSE(fs::exists(run.out / "fits.json")) << folder;
  }
  const Outcome no_output = stresscorr("no_dirs", "");
  EXPECT_EQ(no_output.status, 2);
}

// Sets `column` of data rows `rows` (0 = the first after the header; all
// when empty) of the CSV file at `path` to `value`.
void set_field(const fs::path& path, const std::string& column, const std::string& value, std::set<std::size_t> rows = {}) {
  std::stringstream in(slurp(path));
  std::string header, line, out;
  std::getline(in, header);
  out = header + "\n";
  std::size_t index = 0;
  for (std::stringstream names(header); std::getline(names, line, ',') && line != column;) ++index;
  for (std::size_t row = 0; std::getline(in, line); ++row) {
    if (rows.empty() || rows.count(row)) {
      std::size_t at = 0;
      for (std::size_t k = 0; k < index; ++k) at = line.find(',', at) + 1;
      line.replace(at, line.find(',', at) - at, value);
    }
    out += line + "\n";
  }
  std::ofstream(path, std::ios::binary) << out;
}

// A copy of a folder of data/, to spoil.
fs::path copy_of(const std::string& folder, const std::string& name) {
  const fs::path copy = fs::temp_directory_path() / ("cellstress_spoilt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(copy);
  fs::create_directories(copy);
  fs::copy(in_data(folder), copy / folder);
  return copy / folder;
}

TEST(Stresscorr, ValuesOutsideTheirDomainNameFileAndLine) {
  const fs::path folder = copy_of("tiny_iso", "h_negative");
  set_field(folder / "cells.csv", "h", "-0.1", {2});
  const Outcome negative = stresscorr("h_negative", folder.string());
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find((folder / "cells.csv").string() + ":4: column 'h': -0.1 is outside [0, 1]"),
            std::string::npos)
      << negative.err;
  EXPECT_FALSE(fs::exists(negative.out / "fits.json"));
  set_field(folder / "cells.csv", "h", "0.1");
  set_field(folder / "cells.csv", "theta_s_boundary", "3.5", {11});
  const Outcome angle = stresscorr("angle", folder.string());
  EXPECT_EQ(angle.status, 2);
  EXPECT_NE(angle.err.find((folder / "cells.csv").string() + ":13: column 'theta_s_boundary': 3.5 is outside [0, pi)"),
            std::string::npos)
      << angle.err;
  set_field(folder / "cells.csv", "theta_s_boundary", "1");
  set_field(folder / "cells.csv", "area", "-1", {0});
  const Outcome area = stresscorr("area", folder.string());
  EXPECT_EQ(area.status, 2);
  EXPECT_NE(area.err.find((folder / "cells.csv").string() + ":2: column 'area': -1 for a contractible cell"),
            std::string::npos)
      << area.err;
  fs::remove_all(folder.parent_path());
}

TEST(Stresscorr, EveryHUndefinedNamesTheFile) {
  const fs::path folder = copy_of("tiny_iso", "h_undefined");
  set_field(folder / "cells.csv", "h", "nan");
  const Outcome run = stresscorr("h_undefined", folder.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find((folder / "cells.csv").string() + ": h is nan (undefined: p <= 0) for every contractible cell"),
            std::string::npos)
      << run.err;
  fs::remove_all(folder.parent_path());
}

TEST(Stresscorr, SameFolderTwiceIsRefusedNamingBothUnlessAllowed) {
  // Spelt the same, or reached through a symbolic link.
  const fs::path link = fs::temp_directory_path() / ("cellstress_link_" + std::to_string(::getpid()));
  fs::remove(link);
  fs::create_directory_symlink(in_data("tiny_iso"), link);
  for (const std::string& second : {in_data("tiny_iso"), link.string()}) {
    const std::string twice = in_data("tiny_iso") + " " + second;
    const Outcome refused = stresscorr("twice", twice + " --min-cells 5");
    EXPECT_EQ(refused.status, 2);
    EXPECT_NE(refused.err.find(second + ": given twice (as " + in_data("tiny_iso") + " and " + second + ")"),
              std::string::npos)
        << refused.err;
    EXPECT_NE(refused.err.find("--allow-same-input"), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(refused.out / "fits.json"));
    const Outcome allowed = stresscorr("twice_allowed", twice + " --min-cells 5 --allow-same-input");
    ASSERT_EQ(allowed.status, 0) << allowed.err;
    EXPECT_EQ(fits(allowed)["pooled"]["n_cells"], 24);
  }
  fs::remove(link);
}

TEST(Stresscorr, VersionOneFolderIsReadWithANote) {
  const Outcome run = stresscorr("version_1", in_data("tiny_iso") + " --min-cells 5");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("stresscorr: note: " + in_data("tiny_iso") +
                         "/summary.json: format_version 1 records no row counts or content hashes"),
            std::string::npos)
      << run.err;
}

// Real cellify folders (format version 2) of the hand-made packings: the
// checks that bind a folder's tables to its summary and to its input.
class StresscorrOnCellifyFolders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("cellstress_bound_folders_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const auto& [folder, args] : std::vector<std::pair<std::string, std::string>>{
             {"vacancy", "hexagonal_vacancy.packing"},
             {"loaded", "hexagonal_loaded.packing"},
             {"loaded_contacts", "hexagonal_loaded.packing --cell-shape contacts"},
             {"shifted", "hexagonal_shifted.packing"}}) {
      const std::string command = std::string(CELLIFY_EXE) + " " + HANDMADE_DIR + "/" + args + " -o " +
                                  (root_ / "made" / folder).string() + " > /dev/null 2>&1";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  // A fresh copy of a folder made above, to spoil.
  static fs::path copy(const std::string& folder) {
    const fs::path to = root_ / "copies" / folder;
    fs::remove_all(to);
    fs::create_directories(to.parent_path());
    fs::copy(root_ / "made" / folder, to);
    return to;
  }
  static std::string made(const std::string& folder) { return (root_ / "made" / folder).string(); }
  static Outcome run(const std::string& name, const std::string& folders) {
    return stresscorr(name, folders + " --protocol iso --mu 0.5 --min-cells 3 --gnuplot /nonexistent");
  }
  static fs::path root_;
};
fs::path StresscorrOnCellifyFolders::root_;

TEST_F(StresscorrOnCellifyFolders, RecordTheirInputAndTablesAndPassTheChecks) {
  const auto summary = nlohmann::json::parse(slurp(fs::path(made("vacancy")) / "summary.json"));
  EXPECT_EQ(summary["format_version"], 3);
  std::ifstream packing(std::string(HANDMADE_DIR) + "/hexagonal_vacancy.packing", std::ios::binary);
  EXPECT_EQ(summary["input_xxh3_64"],
            cellstress::io::hash_text(cellstress::io::content_hash(packing, "hexagonal_vacancy.packing")));
  EXPECT_EQ(summary["tables"]["cells.csv"]["rows"], 67);
  EXPECT_EQ(summary["tables"]["cells.csv"]["xxh3_64"],
            cellstress::io::hash_text(cellstress::io::content_hash(slurp(fs::path(made("vacancy")) / "cells.csv"))));
  const Outcome both = run("bound_ok", made("vacancy") + " " + made("loaded"));
  ASSERT_EQ(both.status, 0) << both.err;
  EXPECT_EQ(both.err.find("note:"), std::string::npos) << both.err;
}

TEST_F(StresscorrOnCellifyFolders, TableCutAtARowBoundaryIsRefusedNamingIt) {
  for (const char* table : {"discs.csv", "cell_neighbours.csv"}) {
    const fs::path folder = copy("vacancy");
    const std::string text = slurp(folder / table);
    std::ofstream(folder / table, std::ios::binary) << text.substr(0, text.rfind('\n', text.size() - 2) + 1);
    const Outcome cut = run("cut", folder.string());
    EXPECT_EQ(cut.status, 2) << table;
    const std::string rows = std::string(table) == "discs.csv" ? "34 rows, but " : "101 rows, but ";
    EXPECT_NE(cut.err.find((folder / table).string() + ": " + rows + (folder / "summary.json").string() + " records"),
              std::string::npos)
        << cut.err;
    EXPECT_FALSE(fs::exists(cut.out / "fits.json"));
  }
}

TEST_F(StresscorrOnCellifyFolders, CellsFromAnotherPackingAreRefusedNamingTheFile) {
  // hexagonal_shifted has the cells of hexagonal_loaded (48), at other places.
  const fs::path folder = copy("loaded");
  fs::copy_file(fs::path(made("shifted")) / "cells.csv", folder / "cells.csv", fs::copy_options::overwrite_existing);
  const Outcome run_same_rows = run("foreign_cells", folder.string());
  EXPECT_EQ(run_same_rows.status, 2);
  EXPECT_NE(run_same_rows.err.find((folder / "cells.csv").string() + ": content hash (XXH3-64) "), std::string::npos)
      << run_same_rows.err;
  fs::copy_file(fs::path(made("vacancy")) / "cells.csv", folder / "cells.csv", fs::copy_options::overwrite_existing);
  const Outcome run_other_rows = run("foreign_cells_rows", folder.string());
  EXPECT_EQ(run_other_rows.status, 2);
  EXPECT_NE(run_other_rows.err.find((folder / "cells.csv").string() + ": 67 rows, but "), std::string::npos)
      << run_other_rows.err;
}

TEST_F(StresscorrOnCellifyFolders, SameInputPackingTwiceIsRefusedNamingBothUnlessAllowed) {
  // One packing, cellified with two cell-shape definitions: not two seeds.
  const Outcome refused = run("same_input", made("loaded") + " " + made("loaded_contacts") + " " + made("vacancy"));
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find(made("loaded_contacts") + "/summary.json: the same input packing as " + made("loaded") +
                             "/summary.json"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(refused.out / "fits.json"));
  const Outcome allowed =
      run("same_input_allowed", made("loaded") + " " + made("loaded_contacts") + " --allow-same-input");
  ASSERT_EQ(allowed.status, 0) << allowed.err;
  EXPECT_EQ(fits(allowed)["pooled"]["n_cells"], 96);
}

TEST(Stresscorr, WithoutGnuplotTablesAreWrittenAndFiguresSkippedWithAWarning) {
  const std::string args = in_data("tiny_iso") + " --min-cells 5 --gnuplot /nonexistent/gnuplot";
  const Outcome run = stresscorr("nognuplot", args);
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("warning: gnuplot not found"), std::string::npos) << run.err;
  EXPECT_TRUE(fs::exists(run.out / "fits.json"));
  EXPECT_TRUE(fs::exists(run.out / "tables.md"));
  EXPECT_TRUE(fs::exists(run.out / "figures" / "collapse.gp"));
  EXPECT_FALSE(fs::exists(run.out / "figures" / "collapse.svg"));
  const Outcome required = stresscorr("nognuplot_required", args + " --require-figures");
  EXPECT_EQ(required.status, 1);
  EXPECT_NE(required.err.find("is not changed (--require-figures)"), std::string::npos) << required.err;
  EXPECT_FALSE(fs::exists(required.out));  // a failed run writes nothing
}

class StresscorrSynthetic : public ::testing::Test {
 protected:
  // Two seeds of one iso system and one aniso system, 20,000 cells each,
  // made once for all tests of this suite.
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test in its own process, maybe in parallel.
    root_ = fs::temp_directory_path() / ("cellstress_synthetic_folders_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    const std::string make = SYNTHETIC_EXE;
    for (const auto& args : {"iso_1 --cells 20000 --seed 1 --mu 0.1", "iso_2 --cells 20000 --seed 2 --mu 0.1",
                             "aniso_1 --cells 20000 --seed 3 --protocol aniso --mu 1"}) {
      const std::string command = make + " " + (root_ / "").string() + args;
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};
fs::path StresscorrSynthetic::root_;

TEST_F(StresscorrSynthetic, RecoversTheParametersTheFoldersWereMadeWith) {
  const Outcome run = stresscorr("synthetic", (root_ / "iso_1").string() + " " + (root_ / "iso_2").string() + " " +
                                              (root_ / "aniso_1").string() + " --seed 3");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err.find("note:"), std::string::npos) << run.err;  // version 2 folders, checked
  const auto j = fits(run);
  ASSERT_EQ(j["systems"].size(), 2u);
  const double noise = 0.3;
  for (const auto& [label, s] : j["systems"].items()) {
    expect_fits_schema(s);
    // The collapse is scale free: m is the generator's 2.2; lambda is the
    // generator's 1.1 divided by the mean of its truncated law.
    const auto& w = s["weibull"];
    EXPECT_NEAR(w["m"].get<double>(), 2.2, 4 * w["m_err"].get<double>()) << label;
    const cellstress::stats::TruncatedWeibull law{1.1, 2.2, 2.4};
    double mean = 0;
    for (int i = 0; i < 20000; ++i) {
      const double h = 2.4 * (i + 0.5) / 20000;
      mean += h * law.pdf(h) * 2.4 / 20000;
    }
    EXPECT_NEAR(w["lambda"].get<double>(), 1.1 / mean, 4 * w["lambda_err"].get<double>() + 0.002) << label;
    EXPECT_LT(s["rayleigh"]["p"].get<double>(), 1e-6) << label;  // m = 2.2 is not Rayleigh with 20,000+ cells
    // hbar(n) = E[h_hat] (0.15 + 0.02 n): slope 0.02 E[h_hat].
    EXPECT_NEAR(s["hbar_slope"]["value"].get<double>(), 0.02 * mean, 4 * s["hbar_slope"]["err"].get<double>()) << label;
    for (const auto& [order, a] : s["alignment"].items()) {
      EXPECT_NEAR(a["value"].get<double>(), std::exp(-2 * noise * noise), 4 * a["err"].get<double>()) << label << order;
      const auto& axial = s["phi_axial"][order];
      EXPECT_NEAR(axial["value"].get<double>(), std::exp(-4 * noise * noise), 4 * axial["err"].get<double>() + 0.01)
          << label << order;
    }
  }
  EXPECT_DOUBLE_EQ(j["systems"]["aniso mu=1"]["stress_ratio"].get<double>(), 0.7);
  EXPECT_EQ(j["systems"]["iso mu=0.1"]["n_cells"], 40000);
  EXPECT_EQ(j["pooled"]["n_cells"], 60000);
  EXPECT_EQ(j["pooled"]["protocol"], "mixed");
  EXPECT_TRUE(j["pooled"]["mu"].is_null());

  // Robustness: for triangles the contact-polygon axis is turned by pi/2, so
  // its alignment with the disc stress is the negative of the centres one.
  const auto robustness = CsvTable::read((run.out / "robustness.csv").string());
  const auto systems = robustness.strings("system");
  const auto shapes = robustness.strings("shape");
  const auto stresses = robustness.strings("stress");
  const auto orders = robustness.strings("n");
  const auto alignment = robustness.numbers("alignment");
  const auto error = robustness.numbers("alignment_err");
  std::size_t checked = 0;
  for (std::size_t r = 0; r < robustness.rows(); ++r) {
    if (systems[r] != "iso mu=0.1" || stresses[r] != "discs") continue;
    const double expected = (shapes[r] == "contacts" && orders[r] == "3" ? -1 : 1) * std::exp(-2 * noise * noise);
    EXPECT_NEAR(alignment[r], expected, 4 * error[r] + 0.02) << shapes[r] << " n=" << orders[r];
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}

TEST_F(StresscorrSynthetic, SameSeedSameOutputsOtherSeedOtherBootstrap) {
  const std::string input = (root_ / "iso_1").string() + " --gnuplot /nonexistent --seed ";
  const Outcome first = stresscorr("seed_a", input + "5");
  const Outcome again = stresscorr("seed_b", input + "5");
  const Outcome other = stresscorr("seed_c", input + "6");
  ASSERT_EQ(first.status, 0) << first.err;
  ASSERT_EQ(again.status, 0) << again.err;
  ASSERT_EQ(other.status, 0) << other.err;
  for (const char* file : {"fits.json", "tables.md", "hbar_slope.csv", "robustness.csv", "figures/scatter.dat"})
    EXPECT_EQ(slurp(first.out / file), slurp(again.out / file)) << file;
  // The seed drives the bootstrap and the scatter subsample only.
  EXPECT_EQ(slurp(first.out / "fits.json"), slurp(other.out / "fits.json"));
  const auto a = CsvTable::read((first.out / "hbar_slope.csv").string()).numbers("slope_err_bootstrap");
  const auto c = CsvTable::read((other.out / "hbar_slope.csv").string()).numbers("slope_err_bootstrap");
  EXPECT_NE(a[0], c[0]);
  EXPECT_NEAR(a[0], c[0], 0.2 * a[0]);  // two estimates of one error
  EXPECT_NE(slurp(first.out / "figures/scatter.dat"), slurp(other.out / "figures/scatter.dat"));
}

TEST_F(StresscorrSynthetic, FiguresAreDrawnAsSvgAndPngWhenGnuplotIsThere) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const Outcome run = stresscorr("figures", (root_ / "iso_1").string() + " " + (root_ / "aniso_1").string() + " --require-figures");
  ASSERT_EQ(run.status, 0) << run.err;
  for (const char* name : {"collapse", "coordination", "order_distribution", "neighbour_order_collapse", "stress_ratio_pdf",
                           "stress_ratio_by_order", "stress_ratio_given_order", "hazard", "orientation", "scatter",
                           "joint_pdf_iso_mu_0.1", "joint_pdf_pooled", "kgamma_k"}) {
    for (const char* ext : {".gp", ".dat", ".svg", ".png"}) {
      const fs::path file = run.out / "figures" / (std::string(name) + ext);
      // Images are never tiny; a data file has at least its header and one row.
      EXPECT_TRUE(fs::exists(file) && fs::file_size(file) > (std::string(ext) == ".dat" ? 40u : 1000u)) << file;
    }
  }
  EXPECT_EQ(slurp(run.out / "figures" / "gnuplot0.log"), "");
  EXPECT_EQ(slurp(run.out / "figures" / "gnuplot1.log"), "");
}

// The real cellify outputs of the hand-made packings (data/handmade): what
// stresscorr computes from the tables must agree with cellify's own summary.
TEST(StresscorrOnCellify, HandMadePackingsAgreeWithCellifysSummary) {
  const fs::path cells = fs::temp_directory_path() / ("cellstress_cellify_outputs_" + std::to_string(::getpid()));
  fs::remove_all(cells);
  const std::vector<std::string> packings{"hexagonal_loaded", "hexagonal_vacancy", "hexagonal_two_vacancies",
                                          "square_triangle", "centred_rectangular", "self_contact"};
  std::string inputs, labels;
  for (const auto& name : packings) {
    const std::string command = std::string(CELLIFY_EXE) + " " + HANDMADE_DIR + "/" + name + ".packing -o " +
                                (cells / name).string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    inputs += " " + (cells / name).string();
    labels += " --label " + (cells / name).string() + "=" + name;
  }
  const Outcome run = stresscorr("cellify", inputs + labels + " --min-cells 3 --protocol iso --mu 0.5");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = fits(run);
  ASSERT_EQ(j["systems"].size(), packings.size());
  std::size_t all_cells = 0;
  for (const auto& name : packings) {
    const auto summary = nlohmann::json::parse(slurp(cells / name / "summary.json"));
    const auto& s = j["systems"][name];
    expect_fits_schema(s);
    EXPECT_EQ(s["n_cells"], summary["n_cells"]) << name;
    all_cells += summary["n_cells"].get<std::size_t>();
    EXPECT_NEAR(s["z_mean"].get<double>(), summary["z_mean"].get<double>(), 1e-12) << name;
    const double ratio = summary["system_stress"]["xx"].get<double>() / summary["system_stress"]["yy"].get<double>();
    EXPECT_NEAR(s["stress_ratio"].get<double>(), ratio, 1e-12 * std::abs(ratio)) << name;
    // Q(n) counts are cellify's order histogram.
    const auto q = CsvTable::read((run.out / "order_distribution.csv").string());
    const auto system = q.strings("system");
    const auto n = q.strings("n");
    const auto count = q.integers("count");
    std::size_t rows = 0;
    for (std::size_t r = 0; r < q.rows(); ++r) {
      if (system[r] != name) continue;
      ++rows;
      EXPECT_EQ(count[r], summary["order_histogram"][n[r]].get<std::int64_t>()) << name << " n=" << n[r];
    }
    EXPECT_EQ(rows, summary["order_histogram"].size()) << name;
  }
  EXPECT_EQ(j["pooled"]["n_cells"], all_cells);
  const std::string tables = slurp(run.out / "tables.md");
  EXPECT_EQ(tables.find("nan"), std::string::npos);
  fs::remove_all(cells);
}
