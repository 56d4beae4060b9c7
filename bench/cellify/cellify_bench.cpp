// cellify_bench [N ...] [--runs R] [--cpu] [--kn] [--box periodic|tilted|walled] [--dir DIR] [--keep]: times each stage of
// cellify on generated packings of N discs and prints a Markdown table of
// the medians over R runs (default N = 1e4 5e4 1e5 1e6, R = 5). Stage times
// are wall-clock seconds (the stages run on OMP_NUM_THREADS threads), or
// with --cpu CPU seconds of the process (all threads; on one thread the
// steadier figure on a shared machine); the last column gives the CPU
// seconds of the whole run.
//
// The packing: a triangular lattice of spacing 1 in a near-square box, each
// centre jittered uniformly by up to 0.06 and each radius drawn in
// [0.47, 0.57], so that about 4.5 contacts per disc overlap and cells of
// orders 3 to ~20 appear. It is written once as a native file with its
// contacts and forces (fn = overlap), as the solver writes packings; with
// --kn the file has positions only and contacts come from overlaps. --box
// puts the lattice in a tilted periodic box or between four walls
// (generate). The files land in DIR (default: the temporary folder) and are removed unless
// --keep is given.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/geometry/check_planarity.hpp"
#include "cellstress/geometry/write_cell_tables.hpp"
#include "cellstress/io/native_format.hpp"
#include "cellstress/io/read_packing.hpp"

using namespace cellstress;

namespace {

// The box of the generated packing.
enum class BoxKind { periodic, tilted, walled };

// The sites of the triangular lattice {i (1, 0) + j (1/2, row)} in a box
// spanned by a = (nx, 0) and b = ny (1/2, row) + m (1, 0), both lattice
// vectors: the sites i < nx, j < ny are one of each class, so the jittered
// packing is periodic in that box for any integer m. The rectangle has
// b = (0, ny row); tilted, b = (xy, ny row) with xy about 0.3 nx (below the
// half box length LAMMPS keeps). walled: the rectangle's discs in a box
// bounded by four walls, each 0.02 inside the extreme disc's edge so that
// the outermost discs press on it.
io::Packing generate(std::size_t n_target, std::uint64_t seed, BoxKind kind) {
  const double row = std::sqrt(3.0) / 2;
  // nx columns, ny (even) rows, nx ~ ny * row for a near-square box.
  const int ny = std::max(2, 2 * static_cast<int>(std::lround(std::sqrt(n_target * row) / 2)));
  const int nx = std::max(1, static_cast<int>(std::lround(static_cast<double>(n_target) / ny)));
  const double tilt = kind == BoxKind::tilted ? static_cast<double>(std::lround(0.3 * nx)) : 0.0;
  const mechanics::Box periodic(nx, ny * row, tilt, true, true);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.06, 0.06), radius(0.47, 0.57);
  io::Packing p;
  p.box = periodic;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      io::Disc d;
      d.id = static_cast<std::int64_t>(p.discs.size());
      const mechanics::WrappedPoint at = periodic.wrap(i + 0.5 * j + jitter(rng), j * row + jitter(rng));
      d.x = at.position.x;
      d.y = at.position.y;
      d.r = radius(rng);
      p.discs.push_back(d);
    }
  if (kind == BoxKind::walled) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (const io::Disc& d : p.discs) {
      lo[0] = std::min(lo[0], d.x - d.r), hi[0] = std::max(hi[0], d.x + d.r);
      lo[1] = std::min(lo[1], d.y - d.r), hi[1] = std::max(hi[1], d.y + d.r);
    }
    constexpr double press = 0.02;
    for (io::Disc& d : p.discs) d.x -= lo[0] + press, d.y -= lo[1] + press;
    p.box = mechanics::Box(hi[0] - lo[0] - 2 * press, hi[1] - lo[1] - 2 * press, 0.0, false, false);
    for (const io::BoxFace face : {io::BoxFace::xlo, io::BoxFace::xhi, io::BoxFace::ylo, io::BoxFace::yhi})
      p.walls.push_back(io::Wall{face});
  }
  return p;
}

void add_listed_contacts(io::Packing& p) {
  geometry::Options overlaps;
  overlaps.kn = 1.0;  // fn = overlap
  const geometry::ContactNetwork net = geometry::build_contact_network(p, overlaps);
  for (const geometry::ContactEdge& e : net.edges) {
    io::Contact c;
    c.i = e.i;
    c.j = e.j;
    c.image = e.image;
    c.fx = e.force.x();
    c.fy = e.force.y();
    p.contacts.push_back(c);
  }
  p.has_forces = true;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double seconds_of(const std::function<void()>& work, bool cpu) {
  const double start = cpu ? cpu_seconds() : wall_seconds();
  work();
  return (cpu ? cpu_seconds() : wall_seconds()) - start;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const std::vector<std::string> stages = {"read", "contacts", "rattlers", "planarity", "faces", "measures", "write"};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  int runs = 5;
  bool from_overlaps = false, keep = false, cpu = false;
  BoxKind box = BoxKind::periodic;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "cellify_bench";
  const char* usage = "usage: cellify_bench [N...] [--runs K] [--cpu] [--kn] [--box periodic|tilted|walled] [--dir DIR] [--keep]\n";
  try {
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--runs" && a + 1 < argc) runs = std::stoi(argv[++a]);
      else if (arg == "--kn") from_overlaps = true;
      else if (arg == "--box" && a + 1 < argc) {
        const std::string kind = argv[++a];
        if (kind == "periodic") box = BoxKind::periodic;
        else if (kind == "tilted") box = BoxKind::tilted;
        else if (kind == "walled") box = BoxKind::walled;
        else throw std::invalid_argument(kind);
      }
      else if (arg == "--cpu") cpu = true;
      else if (arg == "--dir" && a + 1 < argc) dir = argv[++a];
      else if (arg == "--keep") keep = true;
      else sizes.push_back(static_cast<std::size_t>(std::stod(arg)));
    }
  } catch (const std::exception&) {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  if (runs < 1) {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  if (sizes.empty()) sizes = {10000, 50000, 100000, 1000000};
  std::filesystem::create_directories(dir);

  std::printf("| N | contacts | cells | file MB |");
  for (const std::string& s : stages) std::printf(" %s |", s.c_str());
  std::printf(" total | total / read | CPU total |\n|---|---|---|---|");
  for (std::size_t k = 0; k <= stages.size() + 2; ++k) std::printf("---|");
  std::printf("\n");
  for (std::size_t n : sizes) {
    io::Packing generated = generate(n, 1, box);
    if (!from_overlaps) add_listed_contacts(generated);
    const std::string file = (dir / ("packing_" + std::to_string(n) + ".packing")).string();
    io::save_native_packing(generated, file);
    geometry::Options options;
    options.contacts_from_overlaps = from_overlaps;
    if (from_overlaps) options.kn = 1.0;
    std::map<std::string, std::vector<double>> times;
    std::vector<double> totals, cpus;
    std::size_t n_contacts = 0, n_cells = 0;
    for (int run = 0; run < runs; ++run) {
      io::Packing p;
      geometry::CellDecomposition d;
      d.options = options;
      std::map<std::string, double> t;
      const double cpu_start = cpu_seconds();
      t["read"] = seconds_of([&] { p = io::read_packing_file(file, io::ReadOptions{}); }, cpu);
      t["contacts"] = seconds_of([&] { d.network = geometry::build_contact_network(p, options); }, cpu);
      std::vector<std::size_t> backbone_wall_edges;
      t["rattlers"] = seconds_of([&] {
        d.body = geometry::body_forces(p, options);
        d.walls = geometry::find_wall_contacts(p, d.network, d.body, options);
        geometry::BackboneWithWalls b = geometry::find_backbone_with_walls(p, d.network, d.walls, options.rattler_threshold);
        d.backbone = std::move(b.backbone);
        backbone_wall_edges = std::move(b.wall_edges);
      }, cpu);
      t["planarity"] = seconds_of([&] {
        d.graph = geometry::plane_graph(p, d.network, d.backbone, backbone_wall_edges, d.walls);
        geometry::check_planarity(p, d.graph.edges(d.network), d.graph.edges_to_check(), d.graph.wall_vertices);
      }, cpu);
      t["faces"] = seconds_of([&] {
        d.embedding = geometry::build_embedding(p.discs.size() + d.graph.wall_vertices.size(), d.graph.edges(d.network), d.graph.embedded);
        d.faces = geometry::trace_faces(d.embedding, d.graph.edges(d.network));
      }, cpu);
      t["measures"] = seconds_of([&] {
        d.measures = geometry::measure_cells(p, d.network, d.graph, d.backbone, d.embedding, d.faces, d.body, options);
      }, cpu);
      t["write"] = seconds_of([&] { geometry::write_cell_tables(p, d, (dir / "out").string()); }, cpu);
      cpus.push_back(cpu_seconds() - cpu_start);
      double total = 0;
      for (const std::string& s : stages) {
        times[s].push_back(t[s]);
        total += t[s];
      }
      totals.push_back(total);
      n_contacts = d.network.edges.size();
      n_cells = d.measures.cells.size();
      const geometry::Invariants& inv = d.measures.invariants;
      if (inv.euler != inv.euler_expected || inv.area_sum_residual > 1e-10) {
        std::fprintf(stderr, "invariants fail at N = %zu\n", n);
        return 1;
      }
    }
    std::printf("| %zu | %zu | %zu | %.1f |", generated.discs.size(), n_contacts, n_cells,
                static_cast<double>(std::filesystem::file_size(file)) / 1e6);
    for (const std::string& s : stages) std::printf(" %.4f |", median(times[s]));
    std::printf(" %.4f | %.2f | %.4f |\n", median(totals), median(totals) / median(times["read"]), median(cpus));
    std::fflush(stdout);
    if (!keep) std::filesystem::remove(file);
  }
  std::filesystem::remove_all(dir / "out");
  return 0;
}
