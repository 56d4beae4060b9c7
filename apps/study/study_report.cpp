#include "study_report.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellstress/io/atomic_file.hpp"
#include "read_text.hpp"
#include "verdict.hpp"
#include "cellstress/io/progress.hpp"
#include "cellstress/version.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace cellstress::study {
namespace {

// Tolerances of the invariant checks (METHOD.md section 3): integer identities
// exactly, sums to round-off.
constexpr double area_tolerance = 1e-9;    // |sum A^g - LxLy| / LxLy
constexpr double stress_tolerance = 1e-9;  // |sum A^g sigma^g - LxLy Sigma| / |LxLy Sigma|

// "key value" metadata lines of a native packing file ("meta KEY VALUE").
std::vector<std::pair<std::string, std::string>> packing_metadata(const fs::path& path) {
  std::vector<std::pair<std::string, std::string>> meta;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("meta ", 0) == 0) {
      std::istringstream words(line.substr(5));
      std::string key, value;
      words >> key;
      std::getline(words >> std::ws, value);
      meta.emplace_back(key, value);
    } else if (line.rfind("discs", 0) == 0) {
      break;
    }
  }
  return meta;
}

std::string number(const json& value, int digits = 4) {
  if (!value.is_number()) return "-";
  std::ostringstream s;
  s << std::setprecision(digits) << value.get<double>();
  return s.str();
}

InvariantCheck check_invariants(const std::string& label, const json& summary) {
  InvariantCheck check;
  check.packing = label;
  std::vector<std::string> failed;
  const long noncontractible = summary.value("n_noncontractible_faces", 0L);
  if (summary.value("euler", 1L) != 0 && noncontractible == 0) failed.push_back("Euler V-E+F=0");
  if (summary.value("sum_order", -1L) != summary.value("twice_edges", -2L)) failed.push_back("sum n = 2E");
  if (!(std::abs(summary.value("area_sum_residual", 1.0)) <= area_tolerance)) failed.push_back("disc areas tile the box");
  if (!(std::abs(summary.value("stress_sum_residual", 1.0)) <= stress_tolerance))
    failed.push_back("disc stresses add up to the system stress");
  if (noncontractible != 0) failed.push_back(std::to_string(noncontractible) + " non-contractible faces");
  check.passed = failed.empty();
  for (std::size_t k = 0; k < failed.size(); ++k) check.failures += (k ? "; " : "") + failed[k];
  return check;
}

// What the command line changed of the preset: ", with -N 5000 and --seeds 3" or "".
std::string preset_overrides(const StudyConfig& config) {
  StudyConfig preset;
  preset.preset = config.preset;
  preset = resolve_preset(preset);
  std::vector<std::string> changed;
  if (config.n_discs != preset.n_discs) changed.push_back("-N " + std::to_string(config.n_discs));
  if (config.seeds != preset.seeds) changed.push_back("--seeds " + std::to_string(config.seeds));
  if (config.first_seed != preset.first_seed) changed.push_back("--first-seed " + std::to_string(config.first_seed));
  if (config.protocols != preset.protocols) changed.push_back("--protocols");
  if (config.mus != preset.mus) changed.push_back("--mu");
  if (!config.compress_options.empty()) changed.push_back("--compress-option");
  std::string text;
  for (std::size_t k = 0; k < changed.size(); ++k)
    text += (k == 0 ? ", with " : k + 1 == changed.size() ? " and " : ", ") + changed[k];
  return text;
}

}  // namespace

std::vector<InvariantCheck> write_study_report(const StudyConfig& config, const std::string& command_line,
                                               const std::vector<Job>& jobs, const std::vector<JobResult>& results,
                                               double wall_seconds) {
  const fs::path out = config.out_dir;
  std::vector<InvariantCheck> checks;
  std::ostringstream md, csv;

  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  md << "# cellstress study report\n\n"
     << "- program version: " << cellstress::version << "\n"
     << "- made: " << date << "\n"
     << "- command: `" << command_line << "`\n"
     << "- preset: " << config.preset << preset_overrides(config) << "; N = " << config.n_discs << " discs; seeds " << config.first_seed << ".."
     << config.first_seed + config.seeds - 1 << "; protocols";
  for (const auto& p : config.protocols) md << " " << p;
  md << "; mu";
  for (const auto& mu : config.mus) md << " " << mu;
  double job_seconds = 0;
  for (const JobResult& result : results) job_seconds += result.seconds;
  md << "\n- wall time of this run: " << io::format_duration(wall_seconds) << " with " << config.jobs
     << (config.jobs == 1 ? " job" : " jobs") << " at once; the jobs' own wall times (each over the runs it was resumed from; per packing below) sum to "
     << io::format_duration(job_seconds) << "\n\n";
  md << comparison_markdown(compare_with_published(out / "stats"));

  // Solver parameters, as the first packing records them.
  for (const Job& job : jobs) {
    if (job.stage != Stage::compress) continue;
    auto meta = packing_metadata(fs::path(job.dir) / "packing.txt");
    if (meta.empty()) continue;
    md << "## Solver parameters (as recorded in " << fs::relative(job.dir, out).string() << "/packing.txt)\n\n"
       << "| key | value |\n|---|---|\n";
    for (const auto& [key, value] : meta) md << "| " << key << " | " << value << " |\n";
    md << "\n";
    break;
  }

  md << "## Packings: run times and invariant checks\n\n"
     << "Invariants (METHOD.md section 3): Euler V - E + F = 0 on the torus, sum of cell orders = 2E, "
     << "disc areas tiling the box "
     << "(relative residual <= " << area_tolerance << "), area-weighted disc stresses adding up to the system "
     << "stress (relative residual <= " << stress_tolerance << "), every face contractible.\n\n"
     << "| packing | compress | cellify | discs | backbone | cells | z mean | z std | Sxx/Syy | euler | area resid. "
        "| stress resid. | torque resid. | net force ratio | invariants |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "packing,compress_seconds,cellify_seconds,n_discs,n_backbone,n_cells,z_mean,z_std,stress_ratio,euler,"
         "area_sum_residual,stress_sum_residual,max_torque_residual,max_net_force_ratio,invariants_pass\n";
  csv << std::setprecision(17);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].stage != Stage::cellify) continue;
    const Job& cells = jobs[k];
    const std::size_t pack = cells.dependencies.front();
    const std::string label = fs::path(cells.dir).filename().string();
    const json summary = read_json(fs::path(cells.dir) / "summary.json");
    md << "| " << label << " | " << io::format_duration(results[pack].seconds) << " ("
       << status_name(results[pack].status) << ") | ";
    if (summary.is_null() || results[k].status == JobStatus::failed || results[k].status == JobStatus::not_run) {
      md << status_name(results[k].status) << " | | | | | | | | | | | | |\n";
      checks.push_back({label, false, "not analysed"});
      continue;
    }
    const json& sigma = summary.value("system_stress", json::object());
    json ratio;
    if (sigma.contains("xx") && sigma.contains("yy") && sigma["yy"].get<double>() != 0)
      ratio = sigma["xx"].get<double>() / sigma["yy"].get<double>();
    InvariantCheck check = check_invariants(label, summary);
    checks.push_back(check);
    md << io::format_duration(results[k].seconds) << " | " << summary.value("n_discs", json()) << " | "
       << summary.value("n_backbone", json()) << " | " << summary.value("n_cells", json()) << " | "
       << number(summary.value("z_mean", json())) << " | " << number(summary.value("z_std", json())) << " | "
       << number(ratio) << " | " << summary.value("euler", json()) << " | "
       << number(summary.value("area_sum_residual", json()), 2) << " | "
       << number(summary.value("stress_sum_residual", json()), 2) << " | "
       << number(summary.value("max_torque_residual", json()), 2) << " | "
       << number(summary.value("max_net_force_ratio", json()), 2) << " | "
       << (check.passed ? "pass" : "FAIL: " + check.failures) << " |\n";
    auto value = [&](const char* key) {
      const json v = summary.value(key, json());
      return v.is_number() ? v.dump() : std::string();
    };
    csv << label << "," << results[pack].seconds << "," << results[k].seconds << "," << value("n_discs") << ","
        << value("n_backbone") << "," << value("n_cells") << "," << value("z_mean") << "," << value("z_std") << ","
        << (ratio.is_number() ? ratio.dump() : "") << "," << value("euler") << "," << value("area_sum_residual")
        << "," << value("stress_sum_residual") << "," << value("max_torque_residual") << ","
        << value("max_net_force_ratio") << "," << (check.passed ? 1 : 0) << "\n";
  }
  md << "\n";

  const fs::path stats = out / "stats";
  const std::string tables = read_text(stats / "tables.md");
  md << "## Results\n\n";
  if (tables.empty()) {
    md << "No statistics: stresscorr did not finish (see stats/job.log).\n\n";
  } else {
    // stresscorr's tables refer to its figures relative to its own folder.
    std::string shifted;
    std::istringstream lines(tables);
    std::string line;
    while (std::getline(lines, line)) {
      for (std::size_t at = line.find("](", 0); at != std::string::npos; at = line.find("](", at + 2))
        if (line.compare(at + 2, 4, "http") != 0) line.insert(at + 2, "stats/");
      shifted += line + "\n";
    }
    md << shifted << "\n";
  }
  md << "## Files\n\n"
     << "- `packings/LABEL/packing.txt`: the packings (native format, data/FORMATS.md)\n"
     << "- `cells/LABEL/`: cellify's tables for each packing (docs/cell-tables.md)\n"
     << "- `stats/`: stresscorr's tables, figures and `fits.json`\n"
     << "- `packings.csv`: the table of packings above, for scripts\n"
     << "- `study.json`: what made this folder (N, seeds, systems, compress options, command)\n";

  // What made this folder, for `study --compare` and other scripts.
  const json study = {{"format", 1},
                      {"program_version", cellstress::version},
                      {"command", command_line},
                      {"preset", config.preset},
                      {"n_discs", config.n_discs},
                      {"first_seed", config.first_seed},
                      {"seeds", config.seeds},
                      {"protocols", config.protocols},
                      {"mu", config.mus},
                      {"compress_options", config.compress_options}};
  io::write_file_atomically((out / "study.json").string(), [&](std::ostream& o) { o << study.dump(2) << "\n"; });
  io::write_file_atomically((out / "packings.csv").string(), [&](std::ostream& o) { o << csv.str(); });
  io::write_file_atomically((out / "REPORT.md").string(), [&](std::ostream& o) { o << md.str(); });
  return checks;
}

}  // namespace cellstress::study
