#include "cellstress/geometry/write_cell_tables.hpp"

#include <cmath>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "cellstress/version.hpp"

namespace cellstress::geometry {
namespace {

void fill_cells(const io::Packing& p, const CellDecomposition& d, std::size_t first, std::size_t last,
                std::vector<io::CellRow>& rows) {
  for (std::size_t c = first; c < last; ++c) {
    const CellMeasures& cell = d.measures.cells[c];
    const PrincipalStress discs = principal_stress(cell.stress_discs);
    const PrincipalStress boundary = principal_stress(cell.stress_boundary);
    const ChosenMeasures chosen = chosen_measures(cell, d.options, discs, boundary);
    const PrincipalStress& s = chosen.stress;
    io::CellRow& row = rows[c - first];
    row.cell = static_cast<std::int64_t>(c);
    row.order = static_cast<std::int64_t>(cell.order);
    row.kind = cell.kind;
    row.cx = cell.centre.x();
    row.cy = cell.centre.y();
    row.area = cell.area;
    row.aspect = chosen.shape.aspect;
    row.theta_c = chosen.shape.theta;
    row.sxx = s.tensor(0, 0);
    row.sxy = s.tensor(0, 1);
    row.syy = s.tensor(1, 1);
    row.s1 = s.s1;
    row.s2 = s.s2;
    row.p = s.p;
    row.q = s.q;
    row.h = s.h;
    row.theta_s = s.theta;
    row.dtheta = chosen.dtheta;
    row.tau_over_p = chosen.tau_over_p;
    row.simple = cell.simple;
    row.contractible = cell.contractible;
    row.theta_c_centres = cell.shape_centres.theta;
    row.aspect_centres = cell.shape_centres.aspect;
    row.theta_c_contacts = cell.shape_contacts.theta;
    row.aspect_contacts = cell.shape_contacts.aspect;
    row.theta_s_discs = discs.theta;
    row.h_discs = discs.h;
    row.theta_s_boundary = boundary.theta;
    row.h_boundary = boundary.h;
    // The discs of the walk; its wall vertices have no id.
    const std::size_t walk_begin = d.faces.face_start[c];
    const std::size_t order = d.faces.face_start[c + 1] - walk_begin;
    row.discs.resize(order);
    std::size_t n_discs = 0;
    for (std::size_t k = 0; k < order; ++k)
      if (const std::size_t v = d.embedding.source[d.faces.walk[walk_begin + k]]; !d.graph.is_wall_vertex(v))
        row.discs[n_discs++] = p.discs[v].id;
    if (n_discs < order) row.discs.resize(n_discs);
  }
}

void fill_discs(const io::Packing& p, const CellDecomposition& d, std::size_t first, std::size_t last,
                std::vector<io::DiscRow>& rows) {
  for (std::size_t g = first; g < last; ++g) {
    const io::Disc& disc = p.discs[g];
    const DiscMeasures& m = d.measures.discs[g];
    const Eigen::Matrix2d stress = m.stress();
    io::DiscRow& row = rows[g - first];
    row.disc = disc.id;
    row.x = disc.x;
    row.y = disc.y;
    row.r = disc.r;
    row.z = m.z;
    row.rattler = m.rattler;
    row.outline = m.outline;
    row.area = m.area;
    row.sxx = stress(0, 0);
    row.sxy = stress(0, 1);
    row.syx = stress(1, 0);
    row.syy = stress(1, 1);
  }
}

void fill_neighbours(const CellDecomposition& d, std::size_t first, std::size_t last,
                     std::vector<io::NeighbourRow>& rows) {
  for (std::size_t k = first; k < last; ++k) {
    const auto [a, b] = d.faces.cells_beside(k);
    rows[k - first] = {static_cast<std::int64_t>(a), static_cast<std::int64_t>(b)};
  }
}

const char* cell_shape_name(CellShape shape) {
  switch (shape) {
    case CellShape::centres: return "centres";
    case CellShape::contacts: return "contacts";
    case CellShape::conic: return "conic";
  }
  return "";
}

const char* wall_forces_name(WallForces forces) {
  switch (forces) {
    case WallForces::none: return "none";
    case WallForces::listed: return "listed";
    case WallForces::overlap: return "overlap";
    case WallForces::balance: return "balance";
  }
  return "";
}

io::StressComponents stress_components(const Eigen::Matrix2d& s) {
  return {s(0, 0), 0.5 * (s(0, 1) + s(1, 0)), s(1, 1)};
}

// A metadata value as a number when it reads as one, else as text.
template <class Number>
std::variant<Number, std::string> metadata_value(const std::string& text) {
  try {
    std::size_t used = 0;
    if constexpr (std::is_integral_v<Number>) {
      const long long v = std::stoll(text, &used);
      if (used == text.size()) return static_cast<Number>(v);
    } else {
      const double v = std::stod(text, &used);
      if (used == text.size() && std::isfinite(v)) return v;
    }
  } catch (const std::exception&) {
  }
  return text;
}

}  // namespace

io::CellSummary cell_summary(const io::Packing& p, const CellDecomposition& d) {
  const Measures& m = d.measures;
  const Invariants& inv = m.invariants;
  io::CellSummary s;
  s.program_version = cellstress::version;
  s.input = p.source;
  s.input_hash = p.source_hash;
  if (!p.contacts_source.empty()) {
    s.contacts_input = p.contacts_source;
    s.contacts_input_hash = p.contacts_source_hash;
  }
  if (const std::string* v = io::find_metadata(p, "protocol")) s.protocol = *v;
  if (const std::string* v = io::find_metadata(p, "mu")) s.mu = metadata_value<double>(*v);
  if (const std::string* v = io::find_metadata(p, "seed")) s.seed = metadata_value<std::int64_t>(*v);
  s.n_discs = p.discs.size();
  s.n_backbone = d.backbone.n_discs;
  s.n_rattlers = p.discs.size() - d.backbone.n_discs;
  s.n_contacts = d.network.edges.size();
  s.n_backbone_contacts = d.backbone.edges.size();
  s.n_cells = m.cells.size();
  s.z_mean = m.z_mean;
  s.z_std = m.z_std;
  s.euler = inv.euler;
  s.sum_order = inv.sum_order;
  s.twice_edges = inv.twice_edges;
  s.area_sum_residual = inv.area_sum_residual;
  s.stress_sum_residual = inv.stress_sum_residual;
  s.max_torque_residual = inv.max_torque_residual;
  s.max_net_force_ratio = inv.max_net_force_ratio;
  s.force_balance = d.force_balance == ForceBalance::balanced              ? "balanced"
                    : d.force_balance == ForceBalance::accepted_unbalanced ? "accepted_unbalanced"
                                                                           : "not_checked";
  s.system_stress = stress_components(m.system_stress);
  s.system_stress_backbone = stress_components(m.system_stress_backbone);
  s.lx = p.box.lx();
  s.ly = p.box.ly();
  s.xy = p.box.xy();
  s.periodic_x = p.box.periodic_x();
  s.periodic_y = p.box.periodic_y();
  s.euler_expected = inv.euler_expected;
  s.region_area = inv.region_area;
  s.virial_sum_residual = inv.virial_sum_residual;
  if (!p.walls.empty()) s.wall_forces = wall_forces_name(d.walls.forces);
  s.n_wall_contacts = d.graph.first_segment - d.graph.first_wall_edge;
  if (!p.body_forces.empty() || d.options.gravity)
    s.body_forces = p.body_forces.empty() ? "gravity" : d.options.gravity ? "listed+gravity" : "listed";
  s.n_open_cells = m.n_open_cells;
  s.n_wall_cells = m.n_wall_cells;
  s.n_outline_discs = m.n_outline_discs;
  s.cell_shape = cell_shape_name(d.options.cell_shape);
  s.cell_stress = d.options.cell_stress == CellStress::discs ? "discs" : "boundary";
  s.disc_weighting = d.options.disc_weighting == DiscWeighting::distinct ? "distinct" : "per_occurrence";
  s.contacts_from = d.network.from_overlaps ? "overlaps" : "listed";
  if (d.network.from_overlaps) {
    s.kn = d.network.kn;
    s.contact_law = d.options.contact_law == mechanics::OverlapLaw::hertz ? "hertz" : "linear";
  }
  else s.gap_tolerance = d.network.gap_tolerance;
  s.n_small_gaps = d.network.n_small_gaps;
  s.n_nonrepulsive_dropped = d.network.n_nonrepulsive_dropped + d.walls.n_nonrepulsive_dropped;
  s.rattler_threshold = d.options.rattler_threshold;
  for (const auto& [order, count] : m.order_histogram) s.order_histogram[static_cast<std::int64_t>(order)] = count;
  s.n_noncontractible_faces = inv.n_noncontractible_faces;
  s.n_nonsimple_cells = m.n_nonsimple_cells;
  s.n_cells_p_nonpositive = m.n_cells_p_nonpositive;
  if (d.options.cell_shape == CellShape::conic) s.n_cells_conic_fallback = m.n_cells_conic_fallback;
  s.notes = d.notes;
  return s;
}

io::CellTablesSource cell_tables_source(const io::Packing& packing, const CellDecomposition& d) {
  io::CellTablesSource source;
  source.n_cells = d.measures.cells.size();
  source.cells = [&packing, &d](std::size_t first, std::size_t last, std::vector<io::CellRow>& rows) {
    fill_cells(packing, d, first, last, rows);
  };
  source.n_discs = packing.discs.size();
  source.discs = [&packing, &d](std::size_t first, std::size_t last, std::vector<io::DiscRow>& rows) {
    fill_discs(packing, d, first, last, rows);
  };
  source.n_neighbours = d.embedding.edge_ids.size();
  source.neighbours = [&d](std::size_t first, std::size_t last, std::vector<io::NeighbourRow>& rows) {
    fill_neighbours(d, first, last, rows);
  };
  source.summary = cell_summary(packing, d);
  return source;
}

void write_cell_tables(const io::Packing& packing, const CellDecomposition& d, const std::string& folder) {
  io::write_cell_tables(folder, cell_tables_source(packing, d));
}

}  // namespace cellstress::geometry
