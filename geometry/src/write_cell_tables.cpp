#include "cellstress/geometry/write_cell_tables.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/version.hpp"

namespace cellstress::geometry {
namespace {

// CSV rows assembled in a fixed buffer, flushed to the stream when it fills.
// Numbers take std::to_chars's shortest round-trip form: exact like %.17g,
// but shorter and several times faster than printf for the millions of
// numbers of a large packing.
class Row {
 public:
  explicit Row(std::ostream& out) : out_(out), buffer_(capacity) {}
  ~Row() { flush(); }

  Row& number(double x) {
    char* at = field(32);
    if (std::isnan(x)) {
      std::memcpy(at, "nan", 3);
      size_ += 3;
    } else {
      size_ = static_cast<std::size_t>(std::to_chars(at, at + 32, x).ptr - buffer_.data());
    }
    return *this;
  }
  Row& integer(long long x) {
    char* at = field(24);
    size_ = static_cast<std::size_t>(std::to_chars(at, at + 24, x).ptr - buffer_.data());
    return *this;
  }
  Row& flag(bool b) { return integer(b ? 1 : 0); }
  Row& text(const std::string& s) {
    if (s.size() + 2 > capacity - size_) {
      flush();
      if (!first_) out_.put(',');
      first_ = false;
      out_.write(s.data(), static_cast<std::streamsize>(s.size()));
      return *this;
    }
    char* at = field(s.size());
    std::memcpy(at, s.data(), s.size());
    size_ += s.size();
    return *this;
  }
  void end() {
    if (size_ + 1 > capacity) flush();
    buffer_[size_++] = '\n';
    first_ = true;
  }
  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(size_));
    size_ = 0;
  }

 private:
  static constexpr std::size_t capacity = 1u << 16;
  // Room for a separator and `width` characters; returns where they go.
  char* field(std::size_t width) {
    if (size_ + width + 1 > capacity) flush();
    if (!first_) buffer_[size_++] = ',';
    first_ = false;
    return buffer_.data() + size_;
  }
  std::ostream& out_;
  std::vector<char> buffer_;
  std::size_t size_ = 0;
  bool first_ = true;
};

void write_cells(std::ostream& out, const io::Packing& p, const CellDecomposition& d) {
  out << "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
         "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
         "theta_s_boundary,h_boundary,discs\n";
  Row row(out);
  std::string ids;
  char buffer[24];
  for (std::size_t c = 0; c < d.measures.cells.size(); ++c) {
    const CellMeasures& cell = d.measures.cells[c];
    const PrincipalStress& s = cell.stress;
    ids.clear();
    for (std::size_t w = d.faces.face_start[c]; w < d.faces.face_start[c + 1]; ++w) {
      if (!ids.empty()) ids += ' ';
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, p.discs[d.embedding.source[d.faces.walk[w]]].id);
      ids.append(buffer, result.ptr);
    }
    row.integer(static_cast<long long>(c))
        .integer(static_cast<long long>(cell.order))
        .number(cell.centre.x())
        .number(cell.centre.y())
        .number(cell.area)
        .number(cell.shape.aspect)
        .number(cell.shape.theta)
        .number(s.tensor(0, 0))
        .number(s.tensor(0, 1))
        .number(s.tensor(1, 1))
        .number(s.s1)
        .number(s.s2)
        .number(s.p)
        .number(s.q)
        .number(s.h)
        .number(s.theta)
        .number(cell.dtheta)
        .number(cell.tau_over_p)
        .flag(cell.simple)
        .flag(cell.contractible)
        .number(cell.shape_centres.theta)
        .number(cell.shape_centres.aspect)
        .number(cell.shape_contacts.theta)
        .number(cell.shape_contacts.aspect)
        .number(cell.stress_discs.theta)
        .number(cell.stress_discs.h)
        .number(cell.stress_boundary.theta)
        .number(cell.stress_boundary.h)
        .text(ids)
        .end();
  }
}

void write_discs(std::ostream& out, const io::Packing& p, const CellDecomposition& d) {
  out << "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy\n";
  Row row(out);
  for (std::size_t g = 0; g < p.discs.size(); ++g) {
    const io::Disc& disc = p.discs[g];
    const DiscMeasures& m = d.measures.discs[g];
    row.integer(disc.id)
        .number(disc.x)
        .number(disc.y)
        .number(disc.r)
        .integer(m.z)
        .flag(m.rattler)
        .number(m.area)
        .number(m.stress(0, 0))
        .number(m.stress(0, 1))
        .number(m.stress(1, 0))
        .number(m.stress(1, 1))
        .end();
  }
}

void write_neighbours(std::ostream& out, const CellDecomposition& d) {
  out << "cell_a,cell_b\n";
  Row row(out);
  for (const auto& [a, b] : d.measures.cell_neighbours)
    row.integer(static_cast<long long>(a)).integer(static_cast<long long>(b)).end();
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
  j["cell_shape"] = d.options.cell_shape == CellShape::centres ? "centres" : "contacts";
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
  j["notes"] = d.notes;
  return j;
}

void write_cell_tables(const io::Packing& packing, const CellDecomposition& d, const std::string& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw std::runtime_error(folder + ": cannot create the output folder: " + error.message());
  const std::filesystem::path dir(folder);
  io::write_file_atomically((dir / "cells.csv").string(), [&](std::ostream& out) { write_cells(out, packing, d); });
  io::write_file_atomically((dir / "discs.csv").string(), [&](std::ostream& out) { write_discs(out, packing, d); });
  io::write_file_atomically((dir / "cell_neighbours.csv").string(),
                            [&](std::ostream& out) { write_neighbours(out, d); });
  const std::string summary = cell_summary(packing, d).dump(2) + "\n";
  io::write_file_atomically((dir / "summary.json").string(), [&](std::ostream& out) { out << summary; });
}

}  // namespace cellstress::geometry
