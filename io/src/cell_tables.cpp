#include "cellstress/io/cell_tables.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <future>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/content_hash.hpp"
#include "cellstress/io/csv.hpp"
#include "cellstress/io/input_error.hpp"
#include "text_input.hpp"
#include "cellstress/io/number_text.hpp"

namespace cellstress::io {
namespace {

namespace fs = std::filesystem;

// ---- The columns: name, type, and the row field, in file order. ----------

enum class Type { integer, number, flag, list, kind };

// The values a number column may hold besides nan (cell_tables.hpp).
enum class Domain { any, stress_ratio, axial_angle, angle_difference };

template <class Row>
struct Column {
  std::string_view name;
  Type type;
  std::int64_t Row::*integer = nullptr;
  double Row::*number = nullptr;
  bool Row::*flag = nullptr;
  Domain domain = Domain::any;
  // A variant column usually repeats the chosen one (same double): the
  // writer copies that column's text instead of formatting it again.
  double Row::*same_as = nullptr;
  // The format version that added the column: older folders lack it and
  // their rows keep the default.
  int since_version = 1;
};

template <class Row>
constexpr Column<Row> integer_column(std::string_view name, std::int64_t Row::*field) {
  return {name, Type::integer, field, nullptr, nullptr, Domain::any, nullptr};
}
template <class Row>
constexpr Column<Row> number_column(std::string_view name, double Row::*field, Domain domain = Domain::any,
                                    double Row::*same_as = nullptr) {
  return {name, Type::number, nullptr, field, nullptr, domain, same_as};
}
template <class Row>
constexpr Column<Row> flag_column(std::string_view name, bool Row::*field, int since_version = 1) {
  return {name, Type::flag, nullptr, nullptr, field, Domain::any, nullptr, since_version};
}

constexpr std::array<std::pair<CellKind, std::string_view>, 3> cell_kind_names{
    {{CellKind::interior, "interior"}, {CellKind::wall, "wall"}, {CellKind::open, "open"}}};

using C = CellRow;
constexpr Column<CellRow> cell_columns[] = {
    integer_column("cell", &C::cell),
    integer_column("order", &C::order),
    number_column("cx", &C::cx),
    number_column("cy", &C::cy),
    number_column("area", &C::area),
    number_column("aspect", &C::aspect),
    number_column("theta_c", &C::theta_c, Domain::axial_angle),
    number_column("sxx", &C::sxx),
    number_column("sxy", &C::sxy),
    number_column("syy", &C::syy),
    number_column("s1", &C::s1),
    number_column("s2", &C::s2),
    number_column("p", &C::p),
    number_column("q", &C::q),
    number_column("h", &C::h, Domain::stress_ratio),
    number_column("theta_s", &C::theta_s, Domain::axial_angle),
    number_column("dtheta", &C::dtheta, Domain::angle_difference),
    number_column("tau_over_p", &C::tau_over_p),
    flag_column("simple", &C::simple),
    flag_column("contractible", &C::contractible),
    number_column("theta_c_centres", &C::theta_c_centres, Domain::axial_angle, &C::theta_c),
    number_column("aspect_centres", &C::aspect_centres, Domain::any, &C::aspect),
    number_column("theta_c_contacts", &C::theta_c_contacts, Domain::axial_angle, &C::theta_c),
    number_column("aspect_contacts", &C::aspect_contacts, Domain::any, &C::aspect),
    number_column("theta_s_discs", &C::theta_s_discs, Domain::axial_angle, &C::theta_s),
    number_column("h_discs", &C::h_discs, Domain::stress_ratio, &C::h),
    number_column("theta_s_boundary", &C::theta_s_boundary, Domain::axial_angle, &C::theta_s),
    number_column("h_boundary", &C::h_boundary, Domain::stress_ratio, &C::h),
    {"discs", Type::list},
    {"kind", Type::kind, nullptr, nullptr, nullptr, Domain::any, nullptr, 3},
};

using D = DiscRow;
constexpr Column<DiscRow> disc_columns[] = {
    integer_column("disc", &D::disc), number_column("x", &D::x),     number_column("y", &D::y),
    number_column("r", &D::r),        integer_column("z", &D::z),    flag_column("rattler", &D::rattler),
    number_column("area", &D::area),  number_column("sxx", &D::sxx), number_column("sxy", &D::sxy),
    number_column("syx", &D::syx),    number_column("syy", &D::syy),    flag_column("outline", &D::outline, 3),
};

constexpr Column<NeighbourRow> neighbour_columns[] = {
    integer_column("cell_a", &NeighbourRow::cell_a),
    integer_column("cell_b", &NeighbourRow::cell_b),
};

template <class Row, std::size_t N>
std::string header_of(const Column<Row> (&columns)[N]) {
  std::string header;
  for (const auto& column : columns) {
    if (!header.empty()) header += ',';
    header += column.name;
  }
  return header + '\n';
}

// ---- Writing --------------------------------------------------------------

// Text assembled in a growing buffer that is reused from block to block.
// Its field calls are forced inline: they run once per number of the tables
// (about 1.5 million for 50,000 discs), and a call each costs more than the
// buffer check inside.
class RowText {
 public:
  [[gnu::always_inline]] void number(double x) {
    char* at = field(number_text_room);
    size_ = static_cast<std::size_t>(write_shortest(at, x) - buffer_.data());
  }
  // The text [begin, end) of an earlier field of this row, again.
  void copy(std::size_t begin, std::size_t end) {
    const std::size_t length = end - begin;
    field(length);
    std::memcpy(buffer_.data() + size_, buffer_.data() + begin, length);
    size_ += length;
  }
  [[gnu::always_inline]] void integer(std::int64_t x) {
    char* at = field(number_text_room);
    size_ = static_cast<std::size_t>(write_integer(at, x) - buffer_.data());
  }
  // Space-separated integers in one field.
  template <class Items>
  void list(const Items& items) {
    field(0);
    bool first = true;
    for (std::int64_t x : items) {
      reserve(number_text_room + 1);
      if (!first) buffer_[size_++] = ' ';
      first = false;
      size_ = static_cast<std::size_t>(write_integer(buffer_.data() + size_, x) - buffer_.data());
    }
  }
  void word(std::string_view text) {
    std::memcpy(field(text.size()), text.data(), text.size());
    size_ += text.size();
  }
  void end() {
    reserve(1);
    buffer_[size_++] = '\n';
    first_ = true;
  }
  std::size_t size() const { return size_; }
  void clear() { size_ = 0; }
  std::string_view text() const { return {buffer_.data(), size_}; }

 private:
  void reserve(std::size_t width) {
    if (size_ + width > buffer_.size()) grow(width);
  }
  [[gnu::noinline]] void grow(std::size_t width) { buffer_.resize(std::max(2 * buffer_.size(), size_ + width)); }
  // Room for a separator and `width` characters; returns where they go.
  char* field(std::size_t width) {
    reserve(width + 1);
    if (!first_) buffer_[size_++] = ',';
    first_ = false;
    return buffer_.data() + size_;
  }
  std::vector<char> buffer_ = std::vector<char>(1u << 16);
  std::size_t size_ = 0;
  bool first_ = true;
};

constexpr const auto& columns_of(const CellRow*) { return cell_columns; }
constexpr const auto& columns_of(const DiscRow*) { return disc_columns; }
constexpr const auto& columns_of(const NeighbourRow*) { return neighbour_columns; }
template <class Row>
constexpr const auto& columns_v = columns_of(static_cast<const Row*>(nullptr));

// The index of the column whose text column K copies when equal (its
// same_as), or the number of columns for none.
template <class Row, std::size_t K>
constexpr std::size_t copy_source() {
  constexpr const auto& columns = columns_v<Row>;
  if (columns[K].same_as == nullptr) return std::size(columns);
  for (std::size_t j = 0; j < K; ++j)
    if (columns[j].number == columns[K].same_as) return j;
  return std::size(columns);
}

// Column K of a row. The columns are known at compile time, so a row is
// formatted by straight-line code, as fast as writing each field by hand.
// begin and end: where each number's text of this row is, one per column.
template <class Row, std::size_t K>
void format_field(RowText& text, const Row& row, std::size_t* begin, std::size_t* end) {
  constexpr std::size_t N = std::size(columns_v<Row>);
  constexpr Column<Row> column = columns_v<Row>[K];
  if constexpr (column.type == Type::integer) {
    text.integer(row.*column.integer);
  } else if constexpr (column.type == Type::flag) {
    text.integer(row.*column.flag ? 1 : 0);
  } else if constexpr (column.type == Type::list) {
    text.list(row.discs);
  } else if constexpr (column.type == Type::kind) {
    text.word(cell_kind_name(row.kind));
  } else {
    const double x = row.*column.number;
    constexpr std::size_t source = copy_source<Row, K>();
    if constexpr (source < N) {
      constexpr double Row::*chosen_field = columns_v<Row>[source].number;
      const double chosen = row.*chosen_field;
      if (std::memcmp(&x, &chosen, sizeof x) == 0) {
        text.copy(begin[source], end[source]);
        return;
      }
    }
    const std::size_t before = text.size();
    text.number(x);
    begin[K] = before + (K > 0 ? 1 : 0);  // after the separator
    end[K] = text.size();
  }
}

template <class Row, std::size_t... K>
void format_fields(RowText& text, const Row& row, std::index_sequence<K...>) {
  // Where each number's text is in this row, for the copies.
  std::size_t begin[sizeof...(K)] = {}, end[sizeof...(K)] = {};
  (format_field<Row, K>(text, row, begin, end), ...);
  text.end();
}

template <class Row>
void format(RowText& text, const Row& row) {
  format_fields(text, row, std::make_index_sequence<std::size(columns_v<Row>)>());
}

// Writes a table: the header, then the rows [0, n_rows) from `source`.
// Rounds of a few blocks of rows are filled and formatted in parallel, then
// written in order, so the file is the same for any number of threads. (A
// round per few blocks rather than a hand over per block: threads that
// wait for a busy core cost less.) Returns the table's record: the bytes
// are hashed as they go to the file.
template <class Row>
TableRecord write_table(AtomicFile& file, std::string_view header, std::size_t n_rows, const RowSource<Row>& source) {
  constexpr std::size_t rows_per_block = 1024, blocks_per_round = 8;
  ContentHash hash;
  const auto write = [&](std::string_view bytes) {
    file.write(bytes);
    hash.add(bytes);
  };
  write(header);
  std::vector<RowText> texts(blocks_per_round);
  std::vector<std::vector<Row>> rows(blocks_per_round);
  for (std::size_t round = 0; round < n_rows; round += rows_per_block * blocks_per_round) {
    const std::size_t round_end = std::min(n_rows, round + rows_per_block * blocks_per_round);
    const auto n_blocks = static_cast<std::ptrdiff_t>((round_end - round + rows_per_block - 1) / rows_per_block);
#pragma omp parallel for schedule(static) if (n_blocks > 1)
    for (std::ptrdiff_t b = 0; b < n_blocks; ++b) {
      const std::size_t first = round + static_cast<std::size_t>(b) * rows_per_block;
      const std::size_t last = std::min(round_end, first + rows_per_block);
      std::vector<Row>& block = rows[static_cast<std::size_t>(b)];
      block.resize(last - first);
      source(first, last, block);
      RowText& text = texts[static_cast<std::size_t>(b)];
      text.clear();
      for (const Row& row : block) format(text, row);
    }
    for (std::ptrdiff_t b = 0; b < n_blocks; ++b) write(texts[static_cast<std::size_t>(b)].text());
  }
  return {n_rows, hash.value()};
}

template <class Row, std::size_t N>
std::string table_text(const std::vector<Row>& rows, const Column<Row> (&columns)[N]) {
  RowText text;
  for (const Row& row : rows) format(text, row);
  return header_of(columns) + std::string(text.text());
}

using Json = nlohmann::ordered_json;

Json stress_json(const StressComponents& s) { return {{"xx", s.xx}, {"xy", s.xy}, {"yy", s.yy}}; }

// The summary's keys of the hashes, and of a table's record.
constexpr const char* input_hash_key = "input_xxh3_64";
constexpr const char* contacts_input_hash_key = "contacts_input_xxh3_64";
constexpr const char* tables_key = "tables";
constexpr const char* rows_key = "rows";
constexpr const char* hash_key = "xxh3_64";

// The tables in the order the summary lists them.
constexpr std::array<std::pair<std::string_view, TableRecord TableRecords::*>, 3> table_records{{
    {cells_file, &TableRecords::cells},
    {discs_file, &TableRecords::discs},
    {cell_neighbours_file, &TableRecords::cell_neighbours},
}};

Json summary_json(const CellSummary& s) {
  Json j;
  j["format"] = "cellstress-cells";
  j["format_version"] = cell_tables_format_version;
  j["program_version"] = s.program_version;
  j["input"] = s.input;
  if (s.input_hash) j[input_hash_key] = hash_text(*s.input_hash);
  if (s.contacts_input) j["contacts_input"] = *s.contacts_input;
  if (s.contacts_input_hash) j[contacts_input_hash_key] = hash_text(*s.contacts_input_hash);
  if (s.tables) {
    Json& tables = j[tables_key];
    for (const auto& [file, member] : table_records) {
      const TableRecord& record = (*s.tables).*member;
      tables[std::string(file)] = {{rows_key, record.rows}, {hash_key, hash_text(record.hash)}};
    }
  }
  if (s.protocol) j["protocol"] = *s.protocol;
  if (s.mu) std::visit([&](const auto& v) { j["mu"] = v; }, *s.mu);
  if (s.seed) std::visit([&](const auto& v) { j["seed"] = v; }, *s.seed);
  j["n_discs"] = s.n_discs;
  j["n_backbone"] = s.n_backbone;
  j["n_rattlers"] = s.n_rattlers;
  j["n_contacts"] = s.n_contacts;
  j["n_backbone_contacts"] = s.n_backbone_contacts;
  j["n_cells"] = s.n_cells;
  j["z_mean"] = s.z_mean;
  j["z_std"] = s.z_std;
  j["euler"] = s.euler;
  j["sum_order"] = s.sum_order;
  j["twice_edges"] = s.twice_edges;
  j["area_sum_residual"] = s.area_sum_residual;
  j["stress_sum_residual"] = s.stress_sum_residual;
  j["max_torque_residual"] = s.max_torque_residual;
  j["max_net_force_ratio"] = s.max_net_force_ratio;
  j["force_balance"] = s.force_balance;
  j["system_stress"] = stress_json(s.system_stress);
  j["system_stress_backbone"] = stress_json(s.system_stress_backbone);
  j["lx"] = s.lx;
  j["ly"] = s.ly;
  j["xy"] = s.xy;
  j["periodic_x"] = s.periodic_x;
  j["periodic_y"] = s.periodic_y;
  j["euler_expected"] = s.euler_expected;
  j["region_area"] = s.region_area;
  j["virial_sum_residual"] = s.virial_sum_residual;
  if (s.wall_forces) j["wall_forces"] = *s.wall_forces;
  j["n_wall_contacts"] = s.n_wall_contacts;
  if (s.body_forces) j["body_forces"] = *s.body_forces;
  j["n_outline_discs"] = s.n_outline_discs;
  j["cell_shape"] = s.cell_shape;
  j["cell_stress"] = s.cell_stress;
  j["disc_weighting"] = s.disc_weighting;
  j["contacts_from"] = s.contacts_from;
  if (s.kn) j["kn"] = *s.kn;
  if (s.contact_law) j["contact_law"] = *s.contact_law;
  if (s.gap_tolerance) j["gap_tolerance"] = *s.gap_tolerance;
  j["n_small_gaps"] = s.n_small_gaps;
  j["n_nonrepulsive_dropped"] = s.n_nonrepulsive_dropped;
  j["rattler_threshold"] = s.rattler_threshold;
  Json histogram = Json::object();
  for (const auto& [order, count] : s.order_histogram) histogram[std::to_string(order)] = count;
  j["order_histogram"] = histogram;
  j["n_noncontractible_faces"] = s.n_noncontractible_faces;
  j["n_wall_cells"] = s.n_wall_cells;
  j["n_open_cells"] = s.n_open_cells;
  j["n_nonsimple_cells"] = s.n_nonsimple_cells;
  j["n_cells_p_nonpositive"] = s.n_cells_p_nonpositive;
  if (s.n_cells_conic_fallback) j["n_cells_conic_fallback"] = *s.n_cells_conic_fallback;
  j["notes"] = s.notes;
  return j;
}

// ---- Reading --------------------------------------------------------------

bool in_domain(double x, Domain domain) {
  if (std::isnan(x)) return true;  // undefined, as the writer spells it
  switch (domain) {
    case Domain::any: return true;
    case Domain::stress_ratio: return x >= 0 && x <= 1 + cell_h_round_off;
    case Domain::axial_angle: return x >= 0 && x < M_PI;
    case Domain::angle_difference: return x >= -M_PI / 2 && x < M_PI / 2;
  }
  return true;
}

const char* domain_text(Domain domain) {
  switch (domain) {
    case Domain::any: return "any number";
    case Domain::stress_ratio: return "[0, 1] (h = q/p, nan where p <= 0)";
    case Domain::axial_angle: return "[0, pi) (nan where isotropic)";
    case Domain::angle_difference: return "[-pi/2, pi/2) (nan where an angle is)";
  }
  return "";
}

std::string number_text(double x) {
  char text[number_text_room];
  return {text, write_shortest(text, x)};
}

// The columns named in `wanted` (all when it is empty, and always those in
// `always`) that a folder of `format_version` has.
template <class Row, std::size_t N>
std::vector<const Column<Row>*> selected(const Column<Row> (&columns)[N], const std::vector<std::string_view>& wanted,
                                         int format_version, std::initializer_list<std::string_view> always = {}) {
  for (const auto name : wanted)
    if (std::none_of(std::begin(columns), std::end(columns), [&](const Column<Row>& c) { return c.name == name; }))
      throw std::invalid_argument("read_cell_tables: no column '" + std::string(name) + "' in the format");
  std::vector<const Column<Row>*> chosen;
  for (const auto& column : columns) {
    const auto named = [&](std::initializer_list<std::string_view> names) {
      return std::find(names.begin(), names.end(), column.name) != names.end();
    };
    if (column.since_version > format_version) continue;
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), column.name) != wanted.end() || named(always))
      chosen.push_back(&column);
  }
  return chosen;
}

template <class Row>
std::vector<Row> rows_of(const CsvTable& table, const std::vector<const Column<Row>*>& columns) {
  std::vector<Row> rows(table.rows());
  for (const Column<Row>* selected_column : columns) {
    const Column<Row>& column = *selected_column;
    const std::string name(column.name);
    switch (column.type) {
      case Type::number: {
        const auto values = table.numbers(name);
        if (column.domain != Domain::any)
          for (std::size_t r = 0; r < rows.size(); ++r)
            if (!in_domain(values[r], column.domain))
              throw InputError(table.source(), table.line_of_row(r),
                               "column '" + name + "': " + number_text(values[r]) + " is outside " +
                                   domain_text(column.domain));
        for (std::size_t r = 0; r < rows.size(); ++r) rows[r].*column.number = values[r];
        break;
      }
      case Type::integer: {
        const auto values = table.integers(name);
        for (std::size_t r = 0; r < rows.size(); ++r) rows[r].*column.integer = values[r];
        break;
      }
      case Type::flag: {
        const auto values = table.integers(name);
        for (std::size_t r = 0; r < rows.size(); ++r) {
          if (values[r] != 0 && values[r] != 1)
            throw InputError(table.source(), table.line_of_row(r),
                             "column '" + name + "': must be 0 or 1, got " + std::to_string(values[r]));
          rows[r].*column.flag = values[r] == 1;
        }
        break;
      }
      case Type::kind:
        if constexpr (std::is_same_v<Row, CellRow>) {
          const auto names = table.strings(name);
          for (std::size_t r = 0; r < rows.size(); ++r) {
            const auto known = std::find_if(cell_kind_names.begin(), cell_kind_names.end(),
                                            [&](const auto& kind) { return kind.second == names[r]; });
            if (known == cell_kind_names.end())
              throw InputError(table.source(), table.line_of_row(r),
                               "column '" + name + "': '" + names[r] + "' is not interior, wall or open");
            rows[r].kind = known->first;
          }
        }
        break;
      case Type::list:
        if constexpr (std::is_same_v<Row, CellRow>) {
          const auto lists = table.strings(name);
          for (std::size_t r = 0; r < rows.size(); ++r) {
            const std::string& list = lists[r];
            const char* at = list.data();
            const char* end = at + list.size();
            while (at != end) {
              std::int64_t id = 0;
              const auto [next, error] = std::from_chars(at, end, id);
              if (error != std::errc() || (next != end && *next != ' '))
                throw InputError(table.source(), table.line_of_row(r),
                                 "column '" + name + "': not a list of integers '" + list + "'");
              rows[r].discs.push_back(id);
              at = next == end ? end : next + 1;
            }
          }
        }
        break;
    }
  }
  return rows;
}

std::string read_file(const std::string& path) {
  if (!fs::exists(path)) throw InputError(path, "missing file (is this a cellify output folder?)");
  return detail::read_whole_file(path);
}

// A table and the content hash of its bytes.
struct HashedTable {
  CsvTable table;
  std::uint64_t hash = 0;
};

HashedTable read_table(const std::string& path) {
  std::string text = read_file(path);
  const std::uint64_t hash = content_hash(text);
  return {CsvTable::parse(std::move(text), path), hash};
}

// A table of a folder whose summary records the tables must be the one it
// records: a table cut at a row boundary has other rows, one edited or
// copied from another run another hash.
void check_record(const HashedTable& read, const TableRecord& record, const std::string& summary_path) {
  const std::string& path = read.table.source();
  if (read.table.rows() != record.rows)
    throw InputError(path, std::to_string(read.table.rows()) + " rows, but " + summary_path + " records " +
                               std::to_string(record.rows) +
                               ": the table was cut short or changed, or is not from the cellify run of that summary");
  if (read.hash != record.hash)
    throw InputError(path, "content hash (XXH3-64) " + hash_text(read.hash) + ", but " + summary_path + " records " +
                               hash_text(record.hash) +
                               ": the table was changed, or is not from the cellify run of that summary");
}

// cellify writes a folder only for a non-empty backbone: there is a cell.
std::vector<CellRow> cells_of(const CsvTable& table, const std::vector<std::string_view>& wanted, int format_version) {
  if (table.rows() == 0) throw InputError(table.source(), "no cells");
  const auto columns = selected(cell_columns, wanted, format_version, {"cell", "order"});
  std::vector<CellRow> rows = rows_of(table, columns);
  const auto has = [&](std::string_view name) {
    return std::any_of(columns.begin(), columns.end(), [&](const Column<CellRow>* c) { return c->name == name; });
  };
  // cellify marks a face contractible only when its area is > 0 (an open
  // face has none).
  if (has("area") && has("contractible"))
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (rows[r].contractible && rows[r].kind != CellKind::open && !(rows[r].area > 0))
        throw InputError(table.source(), table.line_of_row(r),
                         "column 'area': " + number_text(rows[r].area) +
                             " for a contractible cell (contractible 1 needs area > 0)");
  std::vector<char> seen(rows.size(), 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::int64_t id = rows[r].cell;
    if (id < 0 || id >= static_cast<std::int64_t>(rows.size()))
      throw InputError(table.source(), table.line_of_row(r),
                       "cell id " + std::to_string(id) + " outside 0.." + std::to_string(rows.size() - 1));
    if (seen[static_cast<std::size_t>(id)])
      throw InputError(table.source(), table.line_of_row(r), "cell id " + std::to_string(id) + " repeated");
    seen[static_cast<std::size_t>(id)] = 1;
    if (rows[r].order < 1)
      throw InputError(table.source(), table.line_of_row(r),
                       "column 'order': must be >= 1, got " + std::to_string(rows[r].order));
  }
  return rows;
}

// Summary keys: read when present, of the right type, or an error.
class SummaryKeys {
 public:
  SummaryKeys(const Json& object, std::string source) : object_(object), source_(std::move(source)) {}

  const Json* find(const std::string& key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  const Json& require(const std::string& key) const {
    const Json* value = find(key);
    if (!value) throw InputError(source_, "missing key '" + key + "'");
    return *value;
  }
  void number(const std::string& key, double& to) const {
    if (const Json* v = find(key)) to = as_number(*v, key);
  }
  void number(const std::string& key, std::optional<double>& to) const {
    if (const Json* v = find(key)) to = as_number(*v, key);
  }
  template <class Integer>
  void integer(const std::string& key, Integer& to) const {
    if (const Json* v = find(key)) to = as_integer<Integer>(*v, key);
  }
  void flag(const std::string& key, bool& to) const {
    if (const Json* v = find(key)) {
      if (!v->is_boolean()) throw InputError(source_, "key '" + key + "': not true or false");
      to = v->get<bool>();
    }
  }
  void text(const std::string& key, std::string& to) const {
    if (const Json* v = find(key)) to = as_text(*v, key);
  }
  void stress(const std::string& key, StressComponents& to) const {
    if (const Json* v = find(key)) to = as_stress(*v, key);
  }
  double as_number(const Json& v, const std::string& key) const {
    if (v.is_null()) return NAN;  // how JSON writes a NaN
    if (!v.is_number()) throw InputError(source_, "key '" + key + "': not a number");
    return v.get<double>();
  }
  template <class Integer>
  Integer as_integer(const Json& v, const std::string& key) const {
    const bool fits = std::is_signed_v<Integer> ? v.is_number_integer() : v.is_number_unsigned();
    if (!fits) throw InputError(source_, "key '" + key + "': not a" + (std::is_signed_v<Integer> ? "n" : " non-negative") + " integer");
    return v.get<Integer>();
  }
  std::string as_text(const Json& v, const std::string& key) const {
    if (!v.is_string()) throw InputError(source_, "key '" + key + "': not a string");
    return v.get<std::string>();
  }
  std::uint64_t as_hash(const Json& v, const std::string& key) const {
    const std::optional<std::uint64_t> hash = v.is_string() ? parse_hash_text(v.get<std::string>()) : std::nullopt;
    if (!hash) throw InputError(source_, "key '" + key + "': not a hash (16 lowercase hex digits)");
    return *hash;
  }
  void hash(const std::string& key, std::optional<std::uint64_t>& to) const {
    if (const Json* v = find(key)) to = as_hash(*v, key);
  }
  StressComponents as_stress(const Json& v, const std::string& key) const {
    if (!v.is_object()) throw InputError(source_, "key '" + key + "': not an object {xx, xy, yy}");
    const SummaryKeys components(v, source_);
    StressComponents s;
    s.xx = as_number(components.require("xx"), key + ".xx");
    s.yy = as_number(components.require("yy"), key + ".yy");
    components.number("xy", s.xy);
    return s;
  }
  const std::string& source() const { return source_; }

 private:
  const Json& object_;
  std::string source_;
};

}  // namespace

std::string_view cell_kind_name(CellKind kind) {
  for (const auto& [known, name] : cell_kind_names)
    if (known == kind) return name;
  throw std::invalid_argument("cell_kind_name: not a cell kind");
}

double CellRow::*theta_c_field(std::string_view shape) {
  if (shape == cell_shape_variants[0]) return &CellRow::theta_c_centres;
  if (shape == cell_shape_variants[1]) return &CellRow::theta_c_contacts;
  throw std::invalid_argument("no cell shape variant '" + std::string(shape) + "'");
}

double CellRow::*theta_s_field(std::string_view stress) {
  if (stress == cell_stress_variants[0]) return &CellRow::theta_s_discs;
  if (stress == cell_stress_variants[1]) return &CellRow::theta_s_boundary;
  throw std::invalid_argument("no cell stress variant '" + std::string(stress) + "'");
}

namespace {

std::string_view name_of(double CellRow::*field) {
  for (const auto& column : cell_columns)
    if (column.number == field) return column.name;
  return {};
}

}  // namespace

std::string_view theta_c_column(std::string_view shape) { return name_of(theta_c_field(shape)); }
std::string_view theta_s_column(std::string_view stress) { return name_of(theta_s_field(stress)); }

void write_cell_tables(const std::string& folder, const CellTablesSource& source) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw std::runtime_error(folder + ": cannot create the output folder: " + error.message());
  const fs::path dir(folder);
  // Each table is committed (fsync, rename) in the background while the
  // next one is formatted; summary.json comes after all of them.
  TableRecords records;
  AtomicFile cells((dir / cells_file).string());
  records.cells = write_table(cells, header_of(cell_columns), source.n_cells, source.cells);
  std::future<void> cells_committed = std::async(std::launch::async, [&] { cells.commit(); });
  AtomicFile discs((dir / discs_file).string());
  records.discs = write_table(discs, header_of(disc_columns), source.n_discs, source.discs);
  std::future<void> discs_committed = std::async(std::launch::async, [&] { discs.commit(); });
  AtomicFile neighbours((dir / cell_neighbours_file).string());
  records.cell_neighbours = write_table(neighbours, header_of(neighbour_columns), source.n_neighbours, source.neighbours);
  neighbours.commit();
  cells_committed.get();
  discs_committed.get();
  CellSummary summary_with_records = source.summary;
  summary_with_records.tables = records;
  AtomicFile summary((dir / cell_summary_file).string());
  summary.write(cell_summary_text(summary_with_records));
  summary.commit();
}

std::string cells_csv_text(const std::vector<CellRow>& rows) { return table_text(rows, cell_columns); }
std::string discs_csv_text(const std::vector<DiscRow>& rows) { return table_text(rows, disc_columns); }
std::string cell_neighbours_csv_text(const std::vector<NeighbourRow>& rows) {
  return table_text(rows, neighbour_columns);
}
std::string cell_summary_text(const CellSummary& summary) { return summary_json(summary).dump(2) + "\n"; }

std::vector<CellRow> parse_cells_csv(std::string text, const std::string& source) {
  return cells_of(CsvTable::parse(std::move(text), source), {}, cell_tables_format_version);
}

std::vector<DiscRow> parse_discs_csv(std::string text, const std::string& source) {
  return rows_of(CsvTable::parse(std::move(text), source), selected(disc_columns, {}, cell_tables_format_version));
}

std::vector<NeighbourRow> parse_cell_neighbours_csv(std::string text, const std::string& source) {
  return rows_of(CsvTable::parse(std::move(text), source), selected(neighbour_columns, {}, cell_tables_format_version));
}

CellSummary parse_cell_summary(const std::string& text, const std::string& source) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond double's range.
    throw InputError(source, std::string("not valid JSON: ") + e.what());
  }
  if (!json.is_object() || !json.contains("format") || json["format"] != "cellstress-cells")
    throw InputError(source, "not a cellify summary (\"format\" is not \"cellstress-cells\")");
  const auto version = json.find("format_version");
  if (version == json.end() || !version->is_number_integer() || version->get<std::int64_t>() < 1 ||
      version->get<std::int64_t>() > cell_tables_format_version)
    throw InputError(source, "unsupported format_version (this reader reads versions 1 to " +
                                 std::to_string(cell_tables_format_version) + ")");
  const SummaryKeys keys(json, source);
  CellSummary s;
  s.format_version = version->get<int>();
  s.system_stress = keys.as_stress(keys.require("system_stress"), "system_stress");
  keys.text("program_version", s.program_version);
  keys.text("input", s.input);
  keys.hash(input_hash_key, s.input_hash);
  if (const Json* v = keys.find("contacts_input")) s.contacts_input = keys.as_text(*v, "contacts_input");
  keys.hash(contacts_input_hash_key, s.contacts_input_hash);
  if (const Json* tables = keys.find(tables_key)) {
    if (!tables->is_object()) throw InputError(source, std::string("key '") + tables_key + "': not an object");
    const SummaryKeys table_keys(*tables, source);
    TableRecords records;
    for (const auto& [file, member] : table_records) {
      const std::string key = std::string(tables_key) + "." + std::string(file);
      const Json& entry = table_keys.require(std::string(file));
      if (!entry.is_object()) throw InputError(source, "key '" + key + "': not an object {rows, xxh3_64}");
      const SummaryKeys record_keys(entry, source);
      TableRecord& record = records.*member;
      record.rows = keys.as_integer<std::size_t>(record_keys.require(rows_key), key + "." + rows_key);
      record.hash = keys.as_hash(record_keys.require(hash_key), key + "." + hash_key);
    }
    s.tables = records;
  }
  if (const Json* v = keys.find("protocol")) s.protocol = keys.as_text(*v, "protocol");
  if (const Json* v = keys.find("mu")) {
    if (v->is_string()) s.mu = v->get<std::string>();
    else s.mu = keys.as_number(*v, "mu");
  }
  if (const Json* v = keys.find("seed")) {
    if (v->is_string()) s.seed = v->get<std::string>();
    else s.seed = keys.as_integer<std::int64_t>(*v, "seed");
  }
  keys.integer("n_discs", s.n_discs);
  keys.integer("n_backbone", s.n_backbone);
  keys.integer("n_rattlers", s.n_rattlers);
  keys.integer("n_contacts", s.n_contacts);
  keys.integer("n_backbone_contacts", s.n_backbone_contacts);
  keys.integer("n_cells", s.n_cells);
  keys.number("z_mean", s.z_mean);
  keys.number("z_std", s.z_std);
  keys.integer("euler", s.euler);
  keys.integer("sum_order", s.sum_order);
  keys.integer("twice_edges", s.twice_edges);
  keys.number("area_sum_residual", s.area_sum_residual);
  keys.number("stress_sum_residual", s.stress_sum_residual);
  keys.number("max_torque_residual", s.max_torque_residual);
  keys.number("max_net_force_ratio", s.max_net_force_ratio);
  keys.text("force_balance", s.force_balance);
  keys.stress("system_stress_backbone", s.system_stress_backbone);
  keys.number("lx", s.lx);
  keys.number("ly", s.ly);
  keys.number("xy", s.xy);
  keys.flag("periodic_x", s.periodic_x);
  keys.flag("periodic_y", s.periodic_y);
  keys.integer("euler_expected", s.euler_expected);
  keys.number("region_area", s.region_area);
  keys.number("virial_sum_residual", s.virial_sum_residual);
  if (const Json* v = keys.find("wall_forces")) s.wall_forces = keys.as_text(*v, "wall_forces");
  keys.integer("n_wall_contacts", s.n_wall_contacts);
  if (const Json* v = keys.find("body_forces")) s.body_forces = keys.as_text(*v, "body_forces");
  keys.integer("n_outline_discs", s.n_outline_discs);
  keys.text("cell_shape", s.cell_shape);
  keys.text("cell_stress", s.cell_stress);
  keys.text("disc_weighting", s.disc_weighting);
  keys.text("contacts_from", s.contacts_from);
  keys.number("kn", s.kn);
  if (const Json* v = keys.find("contact_law")) s.contact_law = keys.as_text(*v, "contact_law");
  keys.number("gap_tolerance", s.gap_tolerance);
  keys.integer("n_small_gaps", s.n_small_gaps);
  keys.integer("n_nonrepulsive_dropped", s.n_nonrepulsive_dropped);
  keys.integer("rattler_threshold", s.rattler_threshold);
  if (const Json* histogram = keys.find("order_histogram")) {
    if (!histogram->is_object()) throw InputError(source, "key 'order_histogram': not an object");
    for (const auto& [order, count] : histogram->items()) {
      std::int64_t n = 0;
      const auto [end, error] = std::from_chars(order.data(), order.data() + order.size(), n);
      if (error != std::errc() || end != order.data() + order.size())
        throw InputError(source, "key 'order_histogram': order '" + order + "' is not an integer");
      s.order_histogram[n] = keys.as_integer<std::size_t>(count, "order_histogram." + order);
    }
  }
  keys.integer("n_noncontractible_faces", s.n_noncontractible_faces);
  keys.integer("n_wall_cells", s.n_wall_cells);
  keys.integer("n_open_cells", s.n_open_cells);
  keys.integer("n_nonsimple_cells", s.n_nonsimple_cells);
  keys.integer("n_cells_p_nonpositive", s.n_cells_p_nonpositive);
  if (const Json* v = keys.find("n_cells_conic_fallback"))
    s.n_cells_conic_fallback = keys.as_integer<std::size_t>(*v, "n_cells_conic_fallback");
  if (const Json* notes = keys.find("notes")) {
    if (!notes->is_array()) throw InputError(source, "key 'notes': not a list");
    for (const auto& note : *notes) s.notes.push_back(keys.as_text(note, "notes"));
  }
  return s;
}

CellTables read_cell_tables(const std::string& folder, const CellTableColumns& columns) {
  if (!fs::is_directory(folder)) throw InputError(folder, "not a folder");
  const fs::path dir(folder);
  CellTables tables;
  const std::string summary_path = (dir / cell_summary_file).string();
  tables.summary = parse_cell_summary(read_file(summary_path), summary_path);
  const std::optional<TableRecords>& records = tables.summary.tables;
  if (!records && tables.summary.format_version >= 2)
    throw InputError(summary_path, std::string("missing key '") + tables_key + "' (format_version " +
                                       std::to_string(tables.summary.format_version) +
                                       " records each table's rows and content hash)");
  if (!records)
    tables.notes.push_back(summary_path + ": format_version " + std::to_string(tables.summary.format_version) +
                           " records no row counts or content hashes: the tables were not checked against it");
  const auto check = [&](const HashedTable& table, TableRecord TableRecords::*member) {
    if (records) check_record(table, (*records).*member, summary_path);
  };

  const HashedTable cells = read_table((dir / cells_file).string());
  const int version = tables.summary.format_version;
  tables.cells = cells_of(cells.table, columns.cells, version);
  check(cells, &TableRecords::cells);
  const HashedTable neighbours = read_table((dir / cell_neighbours_file).string());
  tables.neighbours = rows_of(neighbours.table, selected(neighbour_columns, {}, version));
  check(neighbours, &TableRecords::cell_neighbours);
  for (std::size_t r = 0; r < tables.neighbours.size(); ++r)
    for (const std::int64_t id : {tables.neighbours[r].cell_a, tables.neighbours[r].cell_b})
      if (id < 0 || id >= static_cast<std::int64_t>(tables.cells.size()))
        throw InputError(neighbours.table.source(), neighbours.table.line_of_row(r),
                         "cell " + std::to_string(id) + " is not in cells.csv");
  const HashedTable discs = read_table((dir / discs_file).string());
  tables.discs = rows_of(discs.table, selected(disc_columns, columns.discs, version));
  check(discs, &TableRecords::discs);
  return tables;
}

}  // namespace cellstress::io
