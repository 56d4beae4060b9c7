// cellify FILE [options] -o OUTDIR: cuts a packing into cells and writes
// cells.csv, discs.csv, cell_neighbours.csv and summary.json
// (docs/cell-tables.md), replacing the folder as a whole. Exit codes: cellstress/cli/cli.hpp.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <boost/program_options.hpp>
#include <omp.h>

#include "cellstress/cli/cli.hpp"
#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/geometry/write_cell_tables.hpp"
#include "cellstress/geometry/write_svg.hpp"
#include "cellstress/io/output_folder.hpp"
#include "cellstress/io/read_packing.hpp"
#include "cellstress/version.hpp"

namespace po = boost::program_options;
using namespace cellstress;

namespace {

using cli::pick;
using cli::UsageError;

void print_summary(const io::Packing& p, const geometry::CellDecomposition& d, const std::string& folder) {
  const geometry::Measures& m = d.measures;
  const geometry::Invariants& inv = m.invariants;
  std::printf("cellify %s: %s\n", cellstress::version, p.source.c_str());
  std::printf("  box %.6g x %.6g", p.box.lx(), p.box.ly());
  if (p.box.tilted()) std::printf(" tilted by xy %.6g", p.box.xy());
  if (!p.box.periodic_x() || !p.box.periodic_y())
    std::printf(" (%s in x, %s in y)", p.box.periodic_x() ? "periodic" : "bounded",
                p.box.periodic_y() ? "periodic" : "bounded");
  std::printf(", %zu discs: %zu in the backbone, %zu rattlers\n", p.discs.size(), d.backbone.n_discs,
              p.discs.size() - d.backbone.n_discs);
  std::printf("  %zu contacts (%s), %zu in the backbone; z = %.4f +- %.4f over backbone discs\n",
              d.network.edges.size(), d.network.from_overlaps ? "from overlaps" : "listed", d.backbone.edges.size(),
              m.z_mean, m.z_std);
  if (!p.walls.empty())
    std::printf("  %zu walls, %zu wall contacts in the backbone (forces %s)\n", p.walls.size(),
                d.graph.first_segment - d.graph.first_wall_edge,
                d.walls.forces == geometry::WallForces::listed    ? "listed"
                : d.walls.forces == geometry::WallForces::overlap ? "from overlaps"
                                                                  : "from each disc's balance");
  std::printf("  %zu cells, orders:", m.cells.size());
  for (const auto& [order, count] : m.order_histogram) std::printf(" %zu:%zu", order, count);
  if (!p.box.fully_periodic())
    std::printf("\n  %zu interior, %zu wall and %zu open cells; %zu discs on the outline (no area)",
                m.cells.size() - m.n_wall_cells - m.n_open_cells, m.n_wall_cells, m.n_open_cells, m.n_outline_discs);
  std::printf("\n  invariants: Euler V-E+F = %ld, sum n = %zu vs 2E = %zu, area sum residual %.2e,\n"
              "              stress sum residual %.2e, max torque residual %.2e, max net force / mean force %.2e\n",
              inv.euler, inv.sum_order, inv.twice_edges, inv.area_sum_residual, inv.stress_sum_residual,
              inv.max_torque_residual, inv.max_net_force_ratio);
  if (!p.box.fully_periodic() || !d.body.empty())
    std::printf("              Euler expected %ld, virial sum residual %.2e (region area %.6g)\n", inv.euler_expected,
                inv.virial_sum_residual, inv.region_area);
  std::printf("  system stress (backbone): xx %.6g xy %.6g yy %.6g\n", m.system_stress_backbone(0, 0),
              0.5 * (m.system_stress_backbone(0, 1) + m.system_stress_backbone(1, 0)), m.system_stress_backbone(1, 1));
  if (d.options.cell_shape == geometry::CellShape::conic)
    std::printf("  cell shape: least-squares ellipse through the contact points; %zu of %zu cells (fewer than 5 "
                "contacts or no ellipse) have the centres ellipse instead\n",
                m.n_cells_conic_fallback, m.cells.size());
  for (const std::string& note : d.notes) std::printf("  note: %s\n", note.c_str());
  std::printf("  wrote %s/{cells.csv,discs.csv,cell_neighbours.csv,summary.json}\n", folder.c_str());
}

int run(int argc, char** argv) {
  std::string input, folder, contacts, contact_columns = io::default_contact_columns, force_on = "i";
  std::string contact_law = "linear", cell_stress = "discs", cell_shape = "centres", disc_weighting = "distinct", svg, svg_fill = "order";
  std::string gravity, wall_fixes, fixed_faces = "wall";
  double kn = 0, gap_tolerance = 0, density = 0;
  int rattler_threshold = 2;
  po::options_description visible(
      "cellify FILE [options] -o OUTDIR\n"
      "Cuts a packing (native file, LAMMPS atom dump or CSV of discs) into cells; writes cells.csv, discs.csv,\n"
      "cell_neighbours.csv and summary.json into OUTDIR.\nOptions");
  visible.add_options()
      ("help,h", "this help")
      ("output,o", po::value(&folder), "output folder (created if missing)")
      ("contacts", po::value(&contacts),
       "contacts of FILE: a LAMMPS local dump for a LAMMPS atom dump, a CSV of contacts for a CSV of discs")
      ("wall-fixes", po::value(&wall_fixes),
       "ID[,ID]: the fix wall/gran ids whose per-atom contacts (the fix's contacts keyword, f_ID[1..8]) the "
       "LAMMPS atom dump holds: their wall forces are used instead of closing each disc's balance")
      ("fixed-faces", po::value(&fixed_faces),
       "wall|open: a LAMMPS box face with boundary flag f carries a flat wall (default: where fix wall/gran "
       "walls sit) or is open (a run with no wall there)")
      ("contact-columns", po::value(&contact_columns),
       "i=COL,j=COL,fx=COL,fy=COL[,dx=COL,dy=COL]; a value may be a signed sum of columns")
      ("force-on", po::value(&force_on), "i|j: the atom the listed force acts on (default i)")
      ("kn", po::value(&kn),
       "contacts from overlaps with normal stiffness KN (required for a packing of positions only)")
      ("contact-law", po::value(&contact_law),
       "linear|hertz: the force of an overlap delta, KN delta or KN delta sqrt(delta R), R = ri rj/(ri + rj) "
       "(LAMMPS's gran/hertz/history at rest; default linear)")
      ("gravity", po::value(&gravity),
       "gx,gy: a uniform field; each disc carries the body force m g (its mass, or --density times pi r^2)")
      ("density", po::value(&density), "mass per area of discs whose mass the packing does not give (with --gravity)")
      ("rattler-threshold", po::value(&rattler_threshold),
       "discs with fewer contacts (a wall contact counts) are rattlers (default 2)")
      ("cell-stress", po::value(&cell_stress), "discs|boundary (default discs)")
      ("disc-weighting", po::value(&disc_weighting),
       "distinct|occurrence: a disc met twice around a cell counts once or twice (default distinct)")
      ("cell-shape", po::value(&cell_shape),
       "centres|contacts|conic: second moments of the centre or contact polygon, or the least-squares ellipse "
       "through the contact points (default centres)")
      ("gap-tolerance", po::value(&gap_tolerance),
       "largest gap accepted in a listed contact (default 1e-3 * mean radius)")
      ("accept-unbalanced",
       "accept listed forces that leave discs unbalanced (a packing out of equilibrium on purpose, e.g. a flowing "
       "snapshot); recorded in summary.json")
      ("svg", po::value(&svg), "also draw the packing and its cells into this SVG file")
      ("svg-fill", po::value(&svg_fill), "order|h: what the cell colours show (default order)");
  po::options_description all;
  all.add(visible).add_options()("input", po::value(&input));
  po::positional_options_description positional;
  positional.add("input", 1);
  const po::variables_map vm = cli::parse_command_line(argc, argv, all, positional);
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return cli::exit_success;
  }
  if (input.empty()) throw UsageError("no packing FILE given");
  if (folder.empty()) throw UsageError("no output folder given (-o OUTDIR)");
  cli::set_input(contacts.empty() ? input : input + " and " + contacts);

  geometry::Options options;
  options.show_progress = true;
  if (vm.count("kn")) {
    if (!(kn > 0)) throw UsageError("--kn must be positive");
    options.contacts_from_overlaps = true;
    options.kn = kn;
  }
  options.contact_law = pick<mechanics::OverlapLaw>(
      "contact-law", contact_law, {{"linear", mechanics::OverlapLaw::linear}, {"hertz", mechanics::OverlapLaw::hertz}});
  if (vm.count("contact-law") && !vm.count("kn")) throw UsageError("--contact-law needs --kn, its stiffness");
  if (vm.count("gap-tolerance")) {
    if (!(gap_tolerance >= 0)) throw UsageError("--gap-tolerance must be >= 0");
    options.gap_tolerance = gap_tolerance;
  }
  if (vm.count("gravity")) {
    mechanics::Vector2 g;
    char comma = 0, rest = 0;
    std::istringstream text(gravity);
    if (!(text >> g.x >> comma >> g.y) || comma != ',' || text >> rest || !std::isfinite(g.x) || !std::isfinite(g.y))
      throw UsageError("--gravity must be gx,gy (two numbers), not '" + gravity + "'");
    options.gravity = g;
  }
  if (vm.count("density")) {
    if (!(density > 0) || !std::isfinite(density)) throw UsageError("--density must be positive");
    if (!vm.count("gravity")) throw UsageError("--density gives masses for --gravity, which is not given");
    options.density = density;
  }
  if (rattler_threshold < 0) throw UsageError("--rattler-threshold must be >= 0");
  options.rattler_threshold = rattler_threshold;
  options.accept_unbalanced = vm.count("accept-unbalanced") > 0;
  options.cell_stress = pick<geometry::CellStress>(
      "cell-stress", cell_stress, {{"discs", geometry::CellStress::discs}, {"boundary", geometry::CellStress::boundary}});
  options.cell_shape = pick<geometry::CellShape>(
      "cell-shape", cell_shape, {{"centres", geometry::CellShape::centres},
                                    {"contacts", geometry::CellShape::contacts},
                                    {"conic", geometry::CellShape::conic}});
  options.disc_weighting = pick<geometry::DiscWeighting>(
      "disc-weighting", disc_weighting,
      {{"distinct", geometry::DiscWeighting::distinct}, {"occurrence", geometry::DiscWeighting::per_occurrence}});
  const geometry::SvgFill fill =
      pick<geometry::SvgFill>("svg-fill", svg_fill, {{"order", geometry::SvgFill::order}, {"h", geometry::SvgFill::h}});
  io::ReadOptions read_options;
  read_options.contacts_path = contacts;
  read_options.contact_columns = contact_columns;
  read_options.force_on = pick<io::ForceOn>("force-on", force_on, {{"i", io::ForceOn::i}, {"j", io::ForceOn::j}});
  read_options.fixed_faces =
      pick<io::FixedFaces>("fixed-faces", fixed_faces, {{"wall", io::FixedFaces::walls}, {"open", io::FixedFaces::open}});
  for (std::size_t start = 0; start < wall_fixes.size();) {
    const std::size_t comma = std::min(wall_fixes.find(',', start), wall_fixes.size());
    if (comma == start) throw UsageError("--wall-fixes must be ID[,ID...], not '" + wall_fixes + "'");
    read_options.wall_contact_fixes.push_back(wall_fixes.substr(start, comma - start));
    start = comma + 1;
  }

  const io::Packing packing = io::read_packing_file(input, read_options);
  const geometry::CellDecomposition decomposition = geometry::analyse_packing(packing, options);
  // The folder is one unit (docs/cell-tables.md): the tables, and an SVG
  // inside it, appear together or not at all. An SVG elsewhere is written
  // before the tables move in, so that its failure leaves the earlier tables.
  io::OutputFolder output(folder);
  geometry::write_cell_tables(packing, decomposition, output.path());
  if (!svg.empty()) {
    const std::filesystem::path svg_path = output.staged_path_of(svg);
    if (svg_path != svg) std::filesystem::create_directories(svg_path.parent_path());  // a sub-folder of OUTDIR
    geometry::write_svg(packing, decomposition, svg_path.string(), fill);
  }
  output.commit();
  print_summary(packing, decomposition, folder);
  return cli::exit_success;
}

}  // namespace

int main(int argc, char** argv) {
  // On a machine shared with other work, OpenMP threads that wait for a
  // busy core cost more than they save: unless the user decides
  // (OMP_DYNAMIC), the runtime fits the number of threads to the idle cores
  // (by the load average). The tables are the same for any number.
  if (!std::getenv("OMP_DYNAMIC")) omp_set_dynamic(1);
  return cli::run_program("cellify", [&] { return run(argc, argv); });
}
