#include "cellstress/analysis/cell_folders.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <string_view>
#include <variant>

#include "cellstress/io/cell_tables.hpp"
#include "cellstress/io/input_error.hpp"
#include "two_threads.hpp"

namespace cellstress::analysis {
namespace fs = std::filesystem;
using io::InputError;

namespace {

std::string in_dir(const std::string& dir, std::string_view name) { return (fs::path(dir) / name).string(); }

}  // namespace

std::string format_mu(double mu) {
  std::ostringstream out;
  out << mu;
  return out.str();
}

CellFolder read_cell_folder(const std::string& dir, const FolderOptions& options) {
  // Only the columns used below: the others are not parsed.
  io::CellTableColumns columns;
  // area: checked (> 0) for contractible cells.
  columns.cells = {"contractible", "kind", "area", "h", "theta_c", "theta_s", "dtheta", "tau_over_p"};
  for (const auto& shape : shape_definitions) columns.cells.push_back(io::theta_c_column(shape));
  for (const auto& stress : stress_definitions) columns.cells.push_back(io::theta_s_column(stress));
  columns.discs = {"z", "rattler"};
  return cell_folder_from_tables(io::read_cell_tables(dir, columns), dir, options);
}

CellFolder cell_folder_from_tables(const io::CellTables& tables, const std::string& dir, const FolderOptions& options) {
  const io::CellSummary& summary = tables.summary;
  CellFolder folder;
  folder.dir = dir;
  folder.input_hash = summary.input_hash;
  folder.contacts_input_hash = summary.contacts_input_hash;
  folder.notes = tables.notes;
  folder.protocol = summary.protocol;
  if (summary.mu && std::holds_alternative<double>(*summary.mu)) folder.mu = std::get<double>(*summary.mu);
  if (summary.seed && std::holds_alternative<std::int64_t>(*summary.seed))
    folder.seed = std::get<std::int64_t>(*summary.seed);
  folder.cell_shape = summary.cell_shape;
  folder.cell_stress = summary.cell_stress;
  if (!(summary.system_stress.yy != 0))
    throw InputError(in_dir(dir, io::cell_summary_file), "system_stress yy is 0: no stress ratio");
  folder.stress_ratio = summary.system_stress.xx / summary.system_stress.yy;

  // Faces left out keep their order here (for the neighbour edges) but are
  // marked as skipped.
  std::vector<std::int64_t> order_of_id(tables.cells.size());
  std::vector<char> skipped_id(tables.cells.size(), 0);
  // Each column copied: from which field of the rows, into which vector.
  std::vector<std::pair<double io::CellRow::*, std::vector<double>*>> copies{
      {&io::CellRow::h, &folder.h},
      {&io::CellRow::theta_c, &folder.theta_c},
      {&io::CellRow::theta_s, &folder.theta_s},
      {&io::CellRow::dtheta, &folder.dtheta},
      {&io::CellRow::tau_over_p, &folder.tau_over_p}};
  for (const auto& shape : shape_definitions)
    copies.emplace_back(io::theta_c_field(shape), &folder.theta_c_by_shape[shape]);
  for (const auto& stress : stress_definitions)
    copies.emplace_back(io::theta_s_field(stress), &folder.theta_s_by_stress[stress]);
  for (auto& [field, values] : copies) values->reserve(tables.cells.size());
  folder.order.reserve(tables.cells.size());
  for (const io::CellRow& cell : tables.cells) {
    const auto id = static_cast<std::size_t>(cell.cell);
    order_of_id[id] = cell.order;
    std::size_t* skipped = nullptr;
    if (cell.kind == io::CellKind::open)
      skipped = &folder.skipped_open;
    else if (!cell.contractible)
      skipped = &folder.skipped_noncontractible;
    else if (cell.kind == io::CellKind::wall && !options.keep_wall_cells)
      skipped = &folder.skipped_wall;
    if (skipped) {
      skipped_id[id] = 1;
      ++*skipped;
      continue;
    }
    if (cell.kind == io::CellKind::wall) ++folder.kept_wall;
    folder.order.push_back(cell.order);
    for (auto& [field, values] : copies) values->push_back(cell.*field);
  }
  if (folder.order.empty())
    throw InputError(in_dir(dir, io::cells_file),
                     folder.skipped_wall > 0 ? "no interior cells (every closed face is a wall cell; --keep-wall-cells "
                                               "takes them)"
                                             : "no contractible cells (every face has contractible 0 or is open)");
  if (std::none_of(folder.h.begin(), folder.h.end(), [](double h) { return std::isfinite(h); }))
    throw InputError(in_dir(dir, io::cells_file),
                     "h is nan (undefined: p <= 0) for every contractible cell: no stress ratio to analyse");

  for (const io::NeighbourRow& edge : tables.neighbours) {
    const auto a = static_cast<std::size_t>(edge.cell_a), b = static_cast<std::size_t>(edge.cell_b);
    if (skipped_id[a] || skipped_id[b]) continue;
    if (a == b) {
      ++folder.self_neighbour_edges;
      continue;
    }
    folder.neighbour_orders.emplace_back(order_of_id[a], order_of_id[b]);
  }

  for (const io::DiscRow& disc : tables.discs)
    if (!disc.rattler) folder.backbone_z.push_back(static_cast<double>(disc.z));
  if (folder.backbone_z.empty())
    throw InputError(in_dir(dir, io::discs_file), "no backbone disc (every disc is a rattler)");
  return folder;
}

std::vector<CellFolder> read_cell_folders(const std::vector<std::string>& dirs, const FolderOptions& options,
                                          const std::function<void(std::size_t)>& on_done) {
  std::vector<CellFolder> folders(dirs.size());
  std::mutex reporting;
  std::size_t done = 0;
  run_on_two_threads(dirs.size(), [&](std::size_t i) {
    folders[i] = read_cell_folder(dirs[i], options);
    const std::lock_guard<std::mutex> lock(reporting);
    ++done;
    if (on_done) on_done(done);
  });
  return folders;
}

void check_distinct_inputs(const std::vector<CellFolder>& folders) {
  std::map<fs::path, const CellFolder*> by_path;
  std::map<std::pair<std::uint64_t, std::optional<std::uint64_t>>, const CellFolder*> by_input;
  for (const CellFolder& folder : folders) {
    std::error_code error;
    fs::path path = fs::weakly_canonical(folder.dir, error);
    if (error) path = fs::path(folder.dir).lexically_normal();
    const auto [same_path, new_path] = by_path.try_emplace(path, &folder);
    if (!new_path)
      throw InputError(folder.dir, "given twice (as " + same_path->second->dir + " and " + folder.dir +
                                       "): its cells would be pooled twice; give --allow-same-input if that is intended");
    if (!folder.input_hash) continue;
    const auto [same_input, new_input] =
        by_input.try_emplace({*folder.input_hash, folder.contacts_input_hash}, &folder);
    if (!new_input)
      throw InputError(in_dir(folder.dir, io::cell_summary_file),
                       "the same input packing as " + in_dir(same_input->second->dir, io::cell_summary_file) +
                           " (equal input content hashes): pooled as two seeds it would count twice; give "
                           "--allow-same-input if that is intended");
  }
}

std::vector<System> group_systems(const std::vector<CellFolder>& folders, const Grouping& grouping) {
  std::map<std::string, System> by_key;
  for (const auto& folder : folders) {
    const auto protocol = folder.protocol ? folder.protocol : grouping.protocol;
    const auto mu = folder.mu ? folder.mu : grouping.mu;
    const auto labelled = grouping.labels.find(folder.dir);
    std::string label;
    if (labelled != grouping.labels.end()) {
      label = labelled->second;
    } else if (protocol && mu) {
      label = *protocol + " mu=" + format_mu(*mu);
    } else if (folders.size() == 1) {
      label = fs::path(folder.dir).filename().string();
    } else {
      throw InputError(in_dir(folder.dir, io::cell_summary_file),
                       std::string("no '") + (protocol ? "mu" : "protocol") +
                           "' key, so this folder cannot be grouped with the others: give --protocol/--mu or --label " +
                           folder.dir + "=LABEL");
    }
    auto [it, inserted] = by_key.try_emplace(label);
    System& system = it->second;
    if (inserted) {
      system.label = label;
      system.protocol = protocol.value_or("");
      system.mu = mu;
    } else if (system.protocol != protocol.value_or("") || system.mu.has_value() != mu.has_value() ||
               (mu && *system.mu != *mu)) {
      throw InputError(in_dir(folder.dir, io::cell_summary_file),
                       "label '" + label + "' joins folders of different protocol or mu (" +
                           system.folders.front()->dir + " and " + folder.dir + ")");
    }
    system.folders.push_back(&folder);
  }
  std::vector<System> systems;
  for (auto& [key, system] : by_key) systems.push_back(std::move(system));
  std::sort(systems.begin(), systems.end(), [](const System& x, const System& y) {
    const double mx = x.mu.value_or(INFINITY), my = y.mu.value_or(INFINITY);
    if (x.protocol != y.protocol) return x.protocol < y.protocol;
    if (mx != my) return mx < my;
    return x.label < y.label;
  });
  return systems;
}

}  // namespace cellstress::analysis
