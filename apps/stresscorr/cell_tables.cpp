#include "cell_tables.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cellstress/io/csv.hpp"
#include "cellstress/io/input_error.hpp"

namespace stresscorr {
namespace fs = std::filesystem;
using cellstress::io::CsvTable;
using cellstress::io::InputError;

namespace {

std::string in_dir(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

CsvTable read_table(const std::string& dir, const std::string& name) {
  const std::string path = in_dir(dir, name);
  if (!fs::exists(path)) throw InputError(path, "missing file (is " + dir + " a cellify output folder?)");
  return CsvTable::read(path);
}

nlohmann::json read_summary(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, "missing file (is this a cellify output folder?)");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
}

double json_number(const nlohmann::json& object, const std::string& key, const std::string& path) {
  if (!object.contains(key) || !object[key].is_number()) throw InputError(path, "missing number '" + key + "'");
  return object[key].get<double>();
}

}  // namespace

std::string format_mu(double mu) {
  std::ostringstream out;
  out << mu;
  return out.str();
}

CellFolder read_cell_folder(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "not a folder");
  CellFolder folder;
  folder.dir = dir;

  const std::string summary_path = in_dir(dir, "summary.json");
  const nlohmann::json summary = read_summary(summary_path);
  if (!summary.is_object() || summary.value("format", "") != "cellstress-cells")
    throw InputError(summary_path, "not a cellify summary (\"format\" is not \"cellstress-cells\")");
  if (summary.value("format_version", 0) != 1)
    throw InputError(summary_path, "unsupported format_version (this stresscorr reads version 1)");
  if (summary.contains("protocol") && summary["protocol"].is_string()) folder.protocol = summary["protocol"].get<std::string>();
  if (summary.contains("mu") && summary["mu"].is_number()) folder.mu = summary["mu"].get<double>();
  if (summary.contains("seed") && summary["seed"].is_number_integer()) folder.seed = summary["seed"].get<std::int64_t>();
  folder.cell_shape = summary.value("cell_shape", "centres");
  folder.cell_stress = summary.value("cell_stress", "discs");
  if (!summary.contains("system_stress") || !summary["system_stress"].is_object())
    throw InputError(summary_path, "missing object 'system_stress'");
  const double sxx = json_number(summary["system_stress"], "xx", summary_path);
  const double syy = json_number(summary["system_stress"], "yy", summary_path);
  if (!(syy != 0)) throw InputError(summary_path, "system_stress yy is 0: no stress ratio");
  folder.stress_ratio = sxx / syy;

  const CsvTable cells = read_table(dir, "cells.csv");
  if (cells.rows() == 0) throw InputError(cells.source(), "no cells");
  const auto ids = cells.integers("cell");
  const auto order = cells.integers("order");
  const auto contractible = cells.integers("contractible");
  // Cell ids are 0..F-1; keep a map anyway so that row order does not matter.
  // Non-contractible faces keep their order here (for the id checks) but
  // are marked as skipped.
  std::vector<std::int64_t> order_of_id(cells.rows(), -1);
  std::vector<char> skipped_id(cells.rows(), 0);
  std::vector<std::size_t> kept;  // rows of contractible cells
  for (std::size_t r = 0; r < cells.rows(); ++r) {
    if (ids[r] < 0 || ids[r] >= static_cast<std::int64_t>(cells.rows()))
      throw InputError(cells.source(), cells.line_of_row(r),
                       "cell id " + std::to_string(ids[r]) + " outside 0.." + std::to_string(cells.rows() - 1));
    if (order_of_id[ids[r]] != -1)
      throw InputError(cells.source(), cells.line_of_row(r), "cell id " + std::to_string(ids[r]) + " repeated");
    if (order[r] < 1)
      throw InputError(cells.source(), cells.line_of_row(r), "column 'order': must be >= 1, got " + std::to_string(order[r]));
    if (contractible[r] != 0 && contractible[r] != 1)
      throw InputError(cells.source(), cells.line_of_row(r),
                       "column 'contractible': must be 0 or 1, got " + std::to_string(contractible[r]));
    order_of_id[ids[r]] = order[r];
    if (contractible[r] == 1) kept.push_back(r);
    else skipped_id[ids[r]] = 1;
  }
  folder.skipped_noncontractible = cells.rows() - kept.size();
  if (kept.empty()) throw InputError(cells.source(), "no contractible cells (every face has contractible 0)");
  const auto kept_rows = [&](const auto& column) {
    std::decay_t<decltype(column)> values;
    values.reserve(kept.size());
    for (std::size_t r : kept) values.push_back(column[r]);
    return values;
  };
  folder.order = kept_rows(order);
  folder.h = kept_rows(cells.numbers("h"));
  folder.theta_c = kept_rows(cells.numbers("theta_c"));
  folder.theta_s = kept_rows(cells.numbers("theta_s"));
  folder.dtheta = kept_rows(cells.numbers("dtheta"));
  folder.tau_over_p = kept_rows(cells.numbers("tau_over_p"));
  for (const auto& shape : shape_definitions) folder.theta_c_by_shape[shape] = kept_rows(cells.numbers("theta_c_" + shape));
  for (const auto& stress : stress_definitions)
    folder.theta_s_by_stress[stress] = kept_rows(cells.numbers("theta_s_" + stress));

  const CsvTable neighbours = read_table(dir, "cell_neighbours.csv");
  const auto a = neighbours.integers("cell_a"), b = neighbours.integers("cell_b");
  for (std::size_t r = 0; r < neighbours.rows(); ++r) {
    for (auto id : {a[r], b[r]})
      if (id < 0 || id >= static_cast<std::int64_t>(order_of_id.size()))
        throw InputError(neighbours.source(), neighbours.line_of_row(r),
                         "cell " + std::to_string(id) + " is not in cells.csv");
    if (skipped_id[a[r]] || skipped_id[b[r]]) continue;
    if (a[r] == b[r]) {
      ++folder.self_neighbour_edges;
      continue;
    }
    folder.neighbour_orders.emplace_back(order_of_id[a[r]], order_of_id[b[r]]);
  }

  const CsvTable discs = read_table(dir, "discs.csv");
  const auto z = discs.numbers("z");
  const auto rattler = discs.integers("rattler");
  for (std::size_t r = 0; r < discs.rows(); ++r)
    if (rattler[r] == 0) folder.backbone_z.push_back(z[r]);
  if (folder.backbone_z.empty()) throw InputError(discs.source(), "no backbone disc (every disc is a rattler)");
  return folder;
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
      throw InputError(in_dir(folder.dir, "summary.json"),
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
      throw InputError(in_dir(folder.dir, "summary.json"),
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

}  // namespace stresscorr
