// stresscorr DIR... -o OUTDIR: every table and figure of the study from
// cellify output folders. See docs/stresscorr.md.

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cellstress/analysis/cell_folders.hpp"
#include "cellstress/analysis/system_analysis.hpp"
#include "cellstress/cli/cli.hpp"
#include "cellstress/io/output_folder.hpp"
#include "cellstress/io/progress.hpp"
#include "cellstress/version.hpp"
#include "figures.hpp"
#include "report.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;
namespace cli = cellstress::cli;
using namespace stresscorr;

namespace {

// The first `count` lines of a text file (a gnuplot log).
std::string first_lines(const std::string& path, int count) {
  std::ifstream in(path);
  std::string text, line;
  for (int k = 0; k < count && std::getline(in, line); ++k) text += line + "\n";
  return text;
}

std::string normalised(const std::string& dir) {
  std::string s = fs::path(dir).lexically_normal().string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

int run(int argc, char** argv) {
  std::vector<std::string> dirs, label_options;
  std::string outdir, protocol, gnuplot;
  double mu = NAN;
  Options options;
  bool require_figures = false, allow_same_input = false;
  FolderOptions folder_options;
  po::options_description visible("stresscorr DIR... -o OUTDIR [options]\n\n"
                                  "Tables (Markdown, CSV), fits.json and figures (SVG, PNG) of the cell-shape / "
                                  "cell-stress study from cellify output folders. Folders with the same protocol and "
                                  "mu (from summary.json) are seeds of one system and are pooled.\n\nOptions");
  visible.add_options()
      ("help,h", "this help")
      ("version", "print the version")
      ("output,o", po::value(&outdir), "output folder (created)")
      ("label", po::value(&label_options)->composing(), "DIR=LABEL: name the system of DIR (folders with one label are pooled)")
      ("protocol", po::value(&protocol), "protocol of the folders whose summary.json has none")
      ("mu", po::value(&mu), "friction coefficient of the folders whose summary.json has none")
      ("min-cells", po::value(&options.min_cells)->default_value(options.min_cells), "fewest cells of an order class to report it")
      ("bins", po::value(&options.bins)->default_value(0), "bins of the PDFs (0: Freedman-Diaconis)")
      ("angle-bins", po::value(&options.angle_bins)->default_value(options.angle_bins), "bins per angle of the joint PDFs (0: sqrt(cells/10), 3 to 12)")
      ("bootstrap", po::value(&options.bootstrap_resamples)->default_value(options.bootstrap_resamples), "bootstrap resamples for the slope error")
      ("seed", po::value(&options.seed)->default_value(options.seed), "seed of the bootstrap and of the scatter subsample")
      ("gnuplot", po::value(&gnuplot), "gnuplot executable (default: gnuplot from PATH)")
      ("require-figures", po::bool_switch(&require_figures), "fail when the figures cannot be made")
      ("keep-wall-cells", po::bool_switch(&folder_options.keep_wall_cells), "analyse the wall cells of bounded packings (cells.csv kind wall) with the interior ones (open cells are always left out)")
      ("allow-same-input", po::bool_switch(&allow_same_input), "accept one folder, or folders of one input packing, given more than once (pooled as if distinct seeds)");
  po::options_description hidden;
  hidden.add_options()("dir", po::value(&dirs)->composing());
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("dir", -1);
  const po::variables_map vm = cli::parse_command_line(argc, argv, all, positional);
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return cli::exit_success;
  }
  if (vm.count("version")) {
    std::cout << "stresscorr " << cellstress::version << "\n";
    return cli::exit_success;
  }
  if (dirs.empty() || outdir.empty()) throw cli::UsageError("give at least one cellify output folder and -o OUTDIR");
  cli::set_input(dirs.size() == 1 ? dirs[0] : dirs[0] + " and " + std::to_string(dirs.size() - 1) + " other folders");
  if (options.min_cells < 3 || options.bootstrap_resamples < 2)
    throw cli::UsageError("--min-cells must be >= 3 and --bootstrap >= 2");

  Grouping grouping;
  if (!protocol.empty()) grouping.protocol = protocol;
  if (std::isfinite(mu)) grouping.mu = mu;
  for (auto& d : dirs) d = normalised(d);
  for (const auto& option : label_options) {
    const auto eq = option.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == option.size())
      throw cli::UsageError("--label needs DIR=LABEL, got '" + option + "'");
    const std::string dir = normalised(option.substr(0, eq));
    if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end())
      throw cli::UsageError("--label " + option + ": " + dir + " is not one of the input folders");
    grouping.labels[dir] = option.substr(eq + 1);
  }

  cellstress::io::Progress reading("read", static_cast<double>(dirs.size()), "folders");
  const std::vector<CellFolder> folders =
      read_cell_folders(dirs, folder_options, [&](std::size_t done) { reading.update(static_cast<double>(done)); });
  reading.finish();
  for (const auto& folder : folders)
    for (const auto& note : folder.notes) std::cerr << "stresscorr: note: " << note << "\n";
  if (!allow_same_input) check_distinct_inputs(folders);
  const std::vector<System> systems = group_systems(folders, grouping);

  cellstress::io::Progress analysing("analyse", static_cast<double>(systems.size() + 1), "systems");
  const StudyResults study =
      analyse_study(systems, options, [&](std::size_t done) { analysing.update(static_cast<double>(done)); });
  analysing.finish();
  const std::vector<SystemResult>& results = study.systems;
  const SystemResult& pooled = study.pooled;

  // The output folder is one unit (docs/stresscorr.md): everything is
  // written into a staged folder that replaces OUTDIR only when complete.
  cellstress::io::OutputFolder output(outdir);
  write_fits_json((fs::path(output.path()) / "fits.json").string(), results, pooled, options);

  const std::string figdir = (fs::path(outdir) / "figures").string();
  const std::string staged_figdir = (fs::path(output.path()) / "figures").string();
  const auto scripts = write_figure_scripts(staged_figdir, results, pooled, options);
  const std::string executable = find_gnuplot(gnuplot);
  std::string problem;
  std::vector<std::string> drawn;
  if (executable.empty()) {
    problem = "gnuplot not found (" + (gnuplot.empty() ? std::string("not in PATH") : gnuplot) + ")";
    if (!require_figures) problem += ": figures skipped; their scripts and data are in " + figdir;
  } else {
    cellstress::io::Progress drawing("figures", static_cast<double>(scripts.size()), "figures");
    const std::string failed_log = run_gnuplot(executable, staged_figdir, scripts);
    if (failed_log.empty()) {
      drawing.finish();
      for (const auto& script : scripts) drawn.push_back(script.substr(0, script.size() - 3));
    } else if (require_figures) {
      // The staged folder and its log go away with the failed run: show the log here.
      problem = "gnuplot failed:\n" + first_lines((fs::path(staged_figdir) / failed_log).string(), 20);
    } else {
      problem = "gnuplot failed; see " + (fs::path(figdir) / failed_log).string();
    }
  }
  // A failed run leaves OUTDIR as it was.
  if (require_figures && !problem.empty())
    throw std::runtime_error(problem + "\n" + outdir + " is not changed (--require-figures)");
  write_tables(output.path(), results, pooled, options, drawn);
  output.commit();
  std::size_t skipped = 0, skipped_wall = 0, skipped_open = 0;
  for (const auto& folder : folders) {
    skipped += folder.skipped_noncontractible;
    skipped_wall += folder.skipped_wall;
    skipped_open += folder.skipped_open;
  }
  std::cout << "stresscorr: " << systems.size() << " systems, " << pooled.n_cells << " cells from " << folders.size()
            << " folders (" << skipped << " non-contractible faces skipped";
  if (skipped_wall + skipped_open > 0) std::cout << "; " << skipped_wall << " wall and " << skipped_open << " open cells";
  std::cout << ") -> " << outdir << "/tables.md, fits.json, " << scripts.size() << " figures\n";
  if (!problem.empty()) std::cerr << "stresscorr: warning: " << problem << "\n";
  return cli::exit_success;
}

}  // namespace

int main(int argc, char** argv) { return cli::run_program("stresscorr", [&] { return run(argc, argv); }); }
