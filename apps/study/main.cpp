// study: the whole study in one command. Makes the packings (compress), cuts
// them into cells (cellify), computes the statistics (stresscorr) and writes
// OUTDIR/REPORT.md. Re-running the same command resumes; see job_runner.hpp.

#include <unistd.h>

#include <boost/algorithm/string/split.hpp>
#include <boost/program_options.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cellstress/cli/cli.hpp"
#include "job_runner.hpp"
#include "study_plan.hpp"
#include "cellstress/io/atomic_file.hpp"
#include "study_report.hpp"
#include "verdict.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace cellstress::study;
namespace cli = cellstress::cli;

namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  if (text.empty()) return items;
  boost::split(items, text, [](char c) { return c == ','; });
  return items;
}

std::string own_directory() {
  std::error_code error;
  fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? "." : self.parent_path().string();
}

int run(int argc, char** argv) {
  StudyConfig config;
  std::string protocols, mus, table;
  std::vector<std::string> compared;
  po::options_description options(
      "study [--preset tiny|quick|paper] [-N N] [--seeds K] [--jobs J] -o OUTDIR\n\n"
      "Runs the twelve systems ({iso, aniso} x mu {0.01, 0.1, 0.2, 0.5, 1, 10}) for K seeds,\n"
      "cellify on every packing, stresscorr on all of them, and writes OUTDIR/REPORT.md.\n"
      "Re-running the same command skips finished work and resumes killed packings;\n"
      "several study processes may share one OUTDIR.\n\nOptions");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  options.add_options()("help,h", "this help")
      ("preset", po::value(&config.preset)->default_value("quick"),
       "tiny: N=300, mu 0.01 and 10, 1 seed (a test run);\n"
       "quick: N=1000, all twelve systems, 2 seeds;\n"
       "paper: N=50000, all twelve systems, 1 seed")
      ("N,N", po::value(&config.n_discs)->default_value(0), "discs per packing (0: the preset's)")
      ("seeds", po::value(&config.seeds)->default_value(0), "seeds per system (0: the preset's)")
      ("first-seed", po::value(&config.first_seed)->default_value(1), "seeds run from this one up")
      ("protocols", po::value(&protocols), "comma-separated subset of iso,aniso (default both)")
      ("mu", po::value(&mus), "comma-separated friction values (default: the preset's)")
      ("jobs,j", po::value(&config.jobs)->default_value(static_cast<int>(cores)), "programs run at once")
      ("threads", po::value(&config.threads_per_job)->default_value(1), "threads of each compress")
      ("compress-option", po::value(&config.compress_options)->composing(),
       "an option handed to every compress, e.g. --compress-option=--kt-ratio=0.5 (repeatable)")
      ("bin-dir", po::value(&config.bin_dir)->default_value(own_directory()),
       "folder holding compress, cellify and stresscorr")
      ("out,o", po::value(&config.out_dir), "output folder (required)")
      ("compare", po::value(&compared)->multitoken(),
       "instead of running: the published quantities of these finished study folders side by side "
       "(e.g. N = 1,000, 5,000, 50,000, or one N under other --compress-option), written to --table")
      ("table", po::value(&table), "Markdown file of --compare");
  const po::variables_map vm = cli::parse_command_line(argc, argv, options);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return cli::exit_success;
  }
  if (!compared.empty()) {
    if (table.empty()) throw cli::UsageError("--compare needs --table FILE");
    const std::vector<fs::path> dirs(compared.begin(), compared.end());
    for (const fs::path& dir : dirs)
      if (!fs::is_directory(dir)) throw cli::UsageError("--compare: " + dir.string() + " is not a folder");
    const std::string markdown = studies_side_by_side_markdown(dirs);
    cellstress::io::write_file_atomically(table, [&](std::ostream& out) { out << markdown; });
    std::cerr << "[study] wrote " << table << "\n";
    return cli::exit_success;
  }
  if (config.out_dir.empty()) throw cli::UsageError("-o OUTDIR is required");
  config.protocols = split_list(protocols);
  config.mus = split_list(mus);
  try {
    config = resolve_preset(config);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  for (const char* program : {"compress", "cellify", "stresscorr"}) {
    const fs::path path = fs::path(config.bin_dir) / program;
    if (::access(path.c_str(), X_OK) != 0)
      throw cli::UsageError(path.string() + " is not an executable program (see --bin-dir)");
  }

  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);

  fs::create_directories(config.out_dir);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Job> jobs = plan_study(config);
  std::cerr << "[study] " << config.protocols.size() * config.mus.size() << " systems x " << config.seeds
            << " seeds, N = " << config.n_discs << ", " << jobs.size() << " jobs, " << config.jobs
            << " at once, into " << config.out_dir << "\n";
  const std::vector<JobResult> results = run_jobs(jobs, config.jobs, std::cerr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto checks = write_study_report(config, command_line, jobs, results, wall);

  int failed_jobs = 0, failed_checks = 0;
  for (const auto& r : results)
    if (r.status == JobStatus::failed || r.status == JobStatus::not_run) ++failed_jobs;
  for (const auto& c : checks)
    if (!c.passed) {
      ++failed_checks;
      std::cerr << "[study] invariants of " << c.packing << ": " << c.failures << "\n";
    }
  std::cerr << "[study] report: " << (fs::path(config.out_dir) / "REPORT.md").string() << "; "
            << failed_jobs << " jobs failed, " << failed_checks << " packings failed their invariant checks\n";
  return failed_jobs || failed_checks ? cli::exit_run_failure : cli::exit_success;
}

}  // namespace

int main(int argc, char** argv) { return cli::run_program("study", [&] { return run(argc, argv); }); }
