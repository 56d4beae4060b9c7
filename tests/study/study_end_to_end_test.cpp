// The whole study on its tiny preset, run by the real programs: the report's
// tables against the files they came from, every packing's invariants, and a
// run killed in the middle that, resumed, ends with the same packings.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cellstress/io/native_format.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path bin_dir = CELLSTRESS_BIN_DIR;
// Checkpoints every few hundred steps, so that a kill finds one to resume from.
const std::vector<std::string> tiny_study = {"--preset", "tiny", "--jobs", "2",
                                             "--compress-option=--checkpoint-interval=300"};

pid_t start_study(const fs::path& out, const fs::path& log) {
  std::vector<std::string> args = {(bin_dir / "study").string(), "-o", out.string()};
  args.insert(args.end(), tiny_study.begin(), tiny_study.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "a", stderr);
    std::freopen(log.c_str(), "a", stdout);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream s(row);
  std::string cell;
  std::getline(s, cell, '|');  // before the first bar
  while (std::getline(s, cell, '|')) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

std::vector<std::string> packing_labels(const fs::path& out) {
  std::vector<std::string> labels;
  for (const auto& e : fs::directory_iterator(out / "packings")) labels.push_back(e.path().filename().string());
  std::sort(labels.begin(), labels.end());
  return labels;
}

cellstress::io::Packing read_packing(const fs::path& p) {
  std::ifstream in(p);
  return cellstress::io::read_native_packing(in, p.string());
}

}  // namespace

// One test, because the killed run is compared with the whole one.
TEST(StudyEndToEnd, TinyStudyReportsItsFilesAndAKilledRunResumesToTheSamePackings) {
  const fs::path root = fs::temp_directory_path() / ("cellstress_study_e2e_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const int exit_code = wait_exit_code(start_study(root / "whole", root / "whole.log"));

  ASSERT_EQ(exit_code, 0) << slurp(root / "whole.log");
  const fs::path out = root / "whole";
  const auto labels = packing_labels(out);
  ASSERT_EQ(labels.size(), 4u) << "tiny: iso and aniso at two friction values, one seed";
  const std::string report = slurp(out / "REPORT.md");
  // The preset, and what the command line changed of it.
  EXPECT_NE(report.find("- preset: tiny, with --compress-option; N = 300 discs"), std::string::npos) << report;

  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream lines(report);
  std::string line;
  while (std::getline(lines, line)) {
    auto cells = cells_of(line);
    if (!cells.empty() && std::find(labels.begin(), labels.end(), cells[0]) != labels.end()) rows[cells[0]] = cells;
  }
  for (const auto& label : labels) {
    SCOPED_TRACE(label);
    ASSERT_TRUE(rows.count(label)) << "the report has no row for " << label;
    const auto& row = rows[label];
    const json summary = read_json(out / "cells" / label / "summary.json");
    // | packing | compress | cellify | discs | backbone | cells | z mean | z std | Sxx/Syy | euler | ...| invariants |
    EXPECT_EQ(row[3], std::to_string(summary["n_discs"].get<long>()));
    EXPECT_EQ(row[4], std::to_string(summary["n_backbone"].get<long>()));
    EXPECT_EQ(row[5], std::to_string(summary["n_cells"].get<long>()));
    EXPECT_NEAR(std::stod(row[6]), summary["z_mean"].get<double>(), 1e-3);
    EXPECT_EQ(row.back(), "pass");
    // The invariants themselves, from the analysis files.
    EXPECT_EQ(summary["euler"].get<long>(), 0);
    EXPECT_EQ(summary["sum_order"].get<long>(), summary["twice_edges"].get<long>());
    EXPECT_LT(std::abs(summary["area_sum_residual"].get<double>()), 1e-9);
    EXPECT_LT(std::abs(summary["stress_sum_residual"].get<double>()), 1e-9);
  }

  // fits.json pools the cells of each system: its counts come from the cell tables.
  const json fits = read_json(out / "stats" / "fits.json");
  ASSERT_EQ(fits["systems"].size(), 4u);
  long cells_in_fits = 0, cells_in_tables = 0;
  for (const auto& [name, system] : fits["systems"].items()) cells_in_fits += system["n_cells"].get<long>();
  for (const auto& label : labels) cells_in_tables += read_json(out / "cells" / label / "summary.json")["n_cells"].get<long>();
  EXPECT_EQ(cells_in_fits, cells_in_tables);

  // study.json says what made the folder, for `study --compare`.
  const json settings = read_json(out / "study.json");
  EXPECT_EQ(settings["n_discs"].get<long>(), read_json(out / "cells" / labels[0] / "summary.json")["n_discs"].get<long>());
  EXPECT_EQ(settings["protocols"].size(), 2u);
  EXPECT_TRUE(settings["compress_options"].is_array());

  // Killed in the middle, then run again.
  const fs::path killed = root / "killed";
  const fs::path log = root / "killed.log";
  const pid_t pid = start_study(killed, log);
  // Kill the study (and so its jobs) once a packing is under way with a checkpoint.
  bool killed_mid_packing = false;
  for (int tick = 0; tick < 6000 && !killed_mid_packing; ++tick) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(killed / "packings")) continue;
    for (const auto& e : fs::directory_iterator(killed / "packings"))
      if (fs::exists(e.path() / "checkpoint") && !fs::exists(e.path() / "job.done")) killed_mid_packing = true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "the study ended before it could be killed";
  }
  ASSERT_TRUE(killed_mid_packing) << "no checkpoint appeared";
  ::kill(pid, SIGKILL);
  wait_exit_code(pid);

  ASSERT_EQ(wait_exit_code(start_study(killed, log)), 0) << slurp(log);
  EXPECT_NE(slurp(log).find("resuming from its checkpoint"), std::string::npos) << slurp(log);

  for (const auto& label : packing_labels(root / "whole")) {
    SCOPED_TRACE(label);
    const auto a = read_packing(root / "whole" / "packings" / label / "packing.txt");
    const auto b = read_packing(killed / "packings" / label / "packing.txt");
    ASSERT_EQ(a.discs.size(), b.discs.size());
    for (std::size_t k = 0; k < a.discs.size(); ++k) {
      EXPECT_EQ(a.discs[k].x, b.discs[k].x);
      EXPECT_EQ(a.discs[k].y, b.discs[k].y);
    }
    ASSERT_EQ(a.contacts.size(), b.contacts.size());
    for (std::size_t k = 0; k < a.contacts.size(); ++k) EXPECT_EQ(a.contacts[k].fx, b.contacts[k].fx);
  }
  EXPECT_EQ(slurp(root / "whole" / "stats" / "fits.json"), slurp(killed / "stats" / "fits.json"));
  if (!HasFailure()) fs::remove_all(root);  // kept for inspection when the test fails
}
