#include "cellstress/geometry/write_cell_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <future>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/number_text.hpp"
#include "cellstress/version.hpp"

namespace cellstress::geometry {
namespace {

// Text assembled in a growing buffer that is reused from block to block.
// Numbers take the shortest round-trip form (io::write_shortest, spelled as
// std::to_chars spells it): exact like %.17g, but shorter and many times
// faster than printf for the millions of numbers of a large packing.
class Row {
 public:
  // A number already in the current row: its value and where its text is.
  struct Field {
    double value = NAN;
    std::size_t begin = 0, end = 0;
  };

  Row& number(double x, Field* remember = nullptr) {
    char* at = field(io::number_text_room);
    const std::size_t begin = size_;
    size_ = static_cast<std::size_t>(io::write_shortest(at, x) - buffer_.data());
    if (remember) *remember = {x, begin, size_};
    return *this;
  }
  // x, copied from `earlier` when it holds the same double (bit for bit:
  // the same text), formatted otherwise.
  Row& number_or_copy(double x, const Field& earlier) {
    if (earlier.end == 0 || std::memcmp(&x, &earlier.value, sizeof x) != 0) return number(x);
    const std::size_t length = earlier.end - earlier.begin;
    field(length);
    std::memcpy(buffer_.data() + size_, buffer_.data() + earlier.begin, length);
    size_ += length;
    return *this;
  }
  Row& integer(long long x) {
    char* at = field(io::number_text_room);
    size_ = static_cast<std::size_t>(io::write_integer(at, x) - buffer_.data());
    return *this;
  }
  Row& flag(bool b) { return integer(b ? 1 : 0); }
  // Space-separated integers in one field.
  Row& begin_list() {
    field(0);
    first_in_list_ = true;
    return *this;
  }
  Row& list_item(long long x) {
    reserve(io::number_text_room + 1);
    if (!first_in_list_) buffer_[size_++] = ' ';
    first_in_list_ = false;
    size_ = static_cast<std::size_t>(io::write_integer(buffer_.data() + size_, x) - buffer_.data());
    return *this;
  }
  void end() {
    reserve(1);
    buffer_[size_++] = '\n';
    first_ = true;
  }
  void clear() { size_ = 0; }
  std::string_view text() const { return {buffer_.data(), size_}; }

 private:
  void reserve(std::size_t width) {
    if (size_ + width > buffer_.size()) buffer_.resize(std::max(2 * buffer_.size(), size_ + width));
  }
  // Room for a separator and `width` characters; returns where they go.
  char* field(std::size_t width) {
    reserve(width + 1);
    if (!first_) buffer_[size_++] = ',';
    first_ = false;
    return buffer_.data() + size_;
  }
  std::vector<char> buffer_ = std::vector<char>(1u << 16);
  std::size_t size_ = 0;
  bool first_ = true, first_in_list_ = true;
};

// Writes a table into file: the header, then the rows [0, n_rows), which
// format_rows(row, first, last) appends to a Row. Rounds of a few blocks of
// rows are formatted in parallel, then written in order, so the file is the
// same for any number of threads. (A round per few blocks rather than a hand
// over per block: threads that wait for a busy core cost less.)
template <typename FormatRows>
void write_table(io::AtomicFile& file, std::string_view header, std::size_t n_rows, const FormatRows& format_rows) {
  constexpr std::size_t rows_per_block = 1024, blocks_per_round = 8;
  file.write(header);
  std::vector<Row> blocks(blocks_per_round);
  for (std::size_t round = 0; round < n_rows; round += rows_per_block * blocks_per_round) {
    const std::size_t round_end = std::min(n_rows, round + rows_per_block * blocks_per_round);
    const auto n_blocks = static_cast<std::ptrdiff_t>((round_end - round + rows_per_block - 1) / rows_per_block);
#pragma omp parallel for schedule(static) if (n_blocks > 1)
    for (std::ptrdiff_t b = 0; b < n_blocks; ++b) {
      const std::size_t first = round + static_cast<std::size_t>(b) * rows_per_block;
      Row& row = blocks[static_cast<std::size_t>(b)];
      row.clear();
      format_rows(row, first, std::min(round_end, first + rows_per_block));
    }
    for (std::ptrdiff_t b = 0; b < n_blocks; ++b) file.write(blocks[static_cast<std::size_t>(b)].text());
  }
}

constexpr std::string_view cells_header =
    "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
    "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
    "theta_s_boundary,h_boundary,discs\n";

void format_cells(Row& row, const io::Packing& p, const CellDecomposition& d, std::size_t first, std::size_t last) {
  for (std::size_t c = first; c < last; ++c) {
    const CellMeasures& cell = d.measures.cells[c];
    const PrincipalStress discs = principal_stress(cell.stress_discs);
    const PrincipalStress boundary = principal_stress(cell.stress_boundary);
    const ChosenMeasures chosen = chosen_measures(cell, d.options, discs, boundary);
    const PrincipalStress& s = chosen.stress;
    // The chosen shape and stress repeat one of the variant columns:
    // their text is copied rather than formatted again.
    Row::Field aspect, theta_c, h, theta_s;
    row.integer(static_cast<long long>(c))
        .integer(static_cast<long long>(cell.order))
        .number(cell.centre.x())
        .number(cell.centre.y())
        .number(cell.area)
        .number(chosen.shape.aspect, &aspect)
        .number(chosen.shape.theta, &theta_c)
        .number(s.tensor(0, 0))
        .number(s.tensor(0, 1))
        .number(s.tensor(1, 1))
        .number(s.s1)
        .number(s.s2)
        .number(s.p)
        .number(s.q)
        .number(s.h, &h)
        .number(s.theta, &theta_s)
        .number(chosen.dtheta)
        .number(chosen.tau_over_p)
        .flag(cell.simple)
        .flag(cell.contractible)
        .number_or_copy(cell.shape_centres.theta, theta_c)
        .number_or_copy(cell.shape_centres.aspect, aspect)
        .number_or_copy(cell.shape_contacts.theta, theta_c)
        .number_or_copy(cell.shape_contacts.aspect, aspect)
        .number_or_copy(discs.theta, theta_s)
        .number_or_copy(discs.h, h)
        .number_or_copy(boundary.theta, theta_s)
        .number_or_copy(boundary.h, h)
        .begin_list();
    for (std::size_t w = d.faces.face_start[c]; w < d.faces.face_start[c + 1]; ++w)
      row.list_item(p.discs[d.embedding.source[d.faces.walk[w]]].id);
    row.end();
  }
}

constexpr std::string_view discs_header = "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy\n";

void format_discs(Row& row, const io::Packing& p, const CellDecomposition& d, std::size_t first, std::size_t last) {
  for (std::size_t g = first; g < last; ++g) {
    const io::Disc& disc = p.discs[g];
    const DiscMeasures& m = d.measures.discs[g];
    const Eigen::Matrix2d stress = m.stress();
    row.integer(disc.id)
        .number(disc.x)
        .number(disc.y)
        .number(disc.r)
        .integer(m.z)
        .flag(m.rattler)
        .number(m.area)
        .number(stress(0, 0))
        .number(stress(0, 1))
        .number(stress(1, 0))
        .number(stress(1, 1))
        .end();
  }
}

void format_neighbours(Row& row, const CellDecomposition& d, std::size_t first, std::size_t last) {
  for (std::size_t k = first; k < last; ++k) {
    const auto [a, b] = d.faces.cells_beside(k);
    row.integer(static_cast<long long>(a)).integer(static_cast<long long>(b)).end();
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

nlohmann::ordered_json stress_json(const Eigen::Matrix2d& s) {
  return {{"xx", s(0, 0)}, {"xy", 0.5 * (s(0, 1) + s(1, 0))}, {"yy", s(1, 1)}};
}

// A metadata value as a JSON number when it reads as one, else as text.
nlohmann::ordered_json metadata_value(const std::string& text, bool integer) {
  try {
    std::size_t used = 0;
    if (integer) {
      const long long v = std::stoll(text, &used);
      if (used == text.size()) return v;
    } else {
      const double v = std::stod(text, &used);
      if (used == text.size() && std::isfinite(v)) return v;
    }
  } catch (const std::exception&) {
  }
  return text;
}

}  // namespace

nlohmann::ordered_json cell_summary(const io::Packing& p, const CellDecomposition& d) {
  const Measures& m = d.measures;
  const Invariants& inv = m.invariants;
  nlohmann::ordered_json j;
  j["format"] = "cellstress-cells";
  j["format_version"] = 1;
  j["program_version"] = cellstress::version;
  j["input"] = p.source;
  if (const std::string* v = io::find_metadata(p, "protocol")) j["protocol"] = *v;
  if (const std::string* v = io::find_metadata(p, "mu")) j["mu"] = metadata_value(*v, false);
  if (const std::string* v = io::find_metadata(p, "seed")) j["seed"] = metadata_value(*v, true);
  j["n_discs"] = p.discs.size();
  j["n_backbone"] = d.backbone.n_discs;
  j["n_rattlers"] = p.discs.size() - d.backbone.n_discs;
  j["n_contacts"] = d.network.edges.size();
  j["n_backbone_contacts"] = d.backbone.edges.size();
  j["n_cells"] = m.cells.size();
  j["z_mean"] = m.z_mean;
  j["z_std"] = m.z_std;
  j["euler"] = inv.euler;
  j["sum_order"] = inv.sum_order;
  j["twice_edges"] = inv.twice_edges;
  j["area_sum_residual"] = inv.area_sum_residual;
  j["stress_sum_residual"] = inv.stress_sum_residual;
  j["max_torque_residual"] = inv.max_torque_residual;
  j["max_net_force_ratio"] = inv.max_net_force_ratio;
  j["system_stress"] = stress_json(m.system_stress);
  j["system_stress_backbone"] = stress_json(m.system_stress_backbone);
  j["lx"] = p.lx;
  j["ly"] = p.ly;
  j["cell_shape"] = cell_shape_name(d.options.cell_shape);
  j["cell_stress"] = d.options.cell_stress == CellStress::discs ? "discs" : "boundary";
  j["disc_weighting"] = d.options.disc_weighting == DiscWeighting::distinct ? "distinct" : "per_occurrence";
  j["contacts_from"] = d.network.from_overlaps ? "overlaps" : "listed";
  if (d.network.from_overlaps) j["kn"] = d.options.kn;
  else j["gap_tolerance"] = d.network.gap_tolerance;
  j["n_small_gaps"] = d.network.n_small_gaps;
  j["n_nonrepulsive_dropped"] = d.network.n_nonrepulsive_dropped;
  j["rattler_threshold"] = d.options.rattler_threshold;
  nlohmann::ordered_json histogram = nlohmann::ordered_json::object();
  for (const auto& [order, count] : m.order_histogram) histogram[std::to_string(order)] = count;
  j["order_histogram"] = histogram;
  j["n_noncontractible_faces"] = inv.n_noncontractible_faces;
  j["n_nonsimple_cells"] = m.n_nonsimple_cells;
  j["n_cells_p_nonpositive"] = m.n_cells_p_nonpositive;
  if (d.options.cell_shape == CellShape::conic) j["n_cells_conic_fallback"] = m.n_cells_conic_fallback;
  j["notes"] = d.notes;
  return j;
}

void write_cell_tables(const io::Packing& packing, const CellDecomposition& d, const std::string& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw std::runtime_error(folder + ": cannot create the output folder: " + error.message());
  const std::filesystem::path dir(folder);
  // Each table is committed (fsync, rename) in the background while the
  // next one is formatted; summary.json comes after all of them.
  io::AtomicFile cells((dir / "cells.csv").string());
  write_table(cells, cells_header, d.measures.cells.size(),
              [&](Row& row, std::size_t first, std::size_t last) { format_cells(row, packing, d, first, last); });
  std::future<void> cells_committed = std::async(std::launch::async, [&] { cells.commit(); });
  io::AtomicFile discs((dir / "discs.csv").string());
  write_table(discs, discs_header, packing.discs.size(),
              [&](Row& row, std::size_t first, std::size_t last) { format_discs(row, packing, d, first, last); });
  std::future<void> discs_committed = std::async(std::launch::async, [&] { discs.commit(); });
  io::AtomicFile neighbours((dir / "cell_neighbours.csv").string());
  write_table(neighbours, "cell_a,cell_b\n", d.embedding.edge_ids.size(),
              [&](Row& row, std::size_t first, std::size_t last) { format_neighbours(row, d, first, last); });
  neighbours.commit();
  cells_committed.get();
  discs_committed.get();
  io::AtomicFile summary((dir / "summary.json").string());
  summary.write(cell_summary(packing, d).dump(2) + "\n");
  summary.commit();
}

}  // namespace cellstress::geometry
