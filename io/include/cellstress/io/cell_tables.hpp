#pragma once
// cell_tables: the cellify output folder, format version 3
// (docs/cell-tables.md): cells.csv, discs.csv, cell_neighbours.csv and
// summary.json. The format's one owner: file names, column names, their
// domains and summary keys are defined here (and in cell_tables.cpp's
// column tables) and nowhere else.
//
// Writing: write_cell_tables(folder, source) takes the rows from the
// caller block by block (formatted on the OpenMP threads, written in order:
// the same bytes for any thread count) and the summary, to which it adds
// each table's row count and content hash (XXH3-64 of its bytes, taken as
// they are written). Each file is written atomically; summary.json comes
// last, so a folder with a summary.json is complete. Reals take the
// shortest form that reads back to the same double (io::write_shortest),
// NaN is `nan`, booleans 0/1. Throws std::runtime_error naming the path
// when a file cannot be written.
//
// Reading: read_cell_tables(folder), or parse_*(text, source) for one
// file's text. Every problem is an io::InputError naming the file, the line
// when one applies, and what is wrong (missing file or column, a field
// that is not a number, a flag that is not 0/1, a value outside its
// domain, a cell id repeated or out of range, a neighbour that is not a
// cell, a summary key of the wrong type, a table whose row count or
// content hash is not the one summary.json records). Columns are looked up
// by name, so columns added later are ignored. summary.json needs
// `format`, `format_version` (1 to 3) and `system_stress`; every other key
// is read when present (and checked), left at its default otherwise.
// A version 1 folder records no row counts or hashes: it is read without
// those checks, and CellTables::notes says so. Folders before version 3
// have no cell kinds or outline flags: every cell reads as interior and no
// disc as on the outline (they come from doubly periodic packings, where
// that holds).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <boost/container/small_vector.hpp>

namespace cellstress::io {

inline constexpr std::string_view cells_file = "cells.csv";
inline constexpr std::string_view discs_file = "discs.csv";
inline constexpr std::string_view cell_neighbours_file = "cell_neighbours.csv";
inline constexpr std::string_view cell_summary_file = "summary.json";
inline constexpr int cell_tables_format_version = 3;  // what the writer writes; 1 and 2 still read

// The variants written side by side in cells.csv: theta_c_<shape> and
// aspect_<shape>; theta_s_<stress> and h_<stress>.
inline constexpr std::array<std::string_view, 2> cell_shape_variants{"centres", "contacts"};
inline constexpr std::array<std::string_view, 2> cell_stress_variants{"discs", "boundary"};

// What bounds a cell (METHOD.md section 8): disc-disc contacts only
// (interior), a wall segment between two wall contacts (wall), or nothing
// on some side (open: the outer face of a packing that is not periodic in
// both directions, and any face not closed). Written as the names below.
enum class CellKind : std::uint8_t { interior, wall, open };
std::string_view cell_kind_name(CellKind kind);

// One row of cells.csv; the unsuffixed columns hold the chosen variants.
struct CellRow {
  std::int64_t cell = 0, order = 0;
  CellKind kind = CellKind::interior;
  double cx = NAN, cy = NAN, area = NAN, aspect = NAN, theta_c = NAN;
  double sxx = NAN, sxy = NAN, syy = NAN, s1 = NAN, s2 = NAN, p = NAN, q = NAN, h = NAN;
  double theta_s = NAN, dtheta = NAN, tau_over_p = NAN;
  bool simple = false, contractible = false;
  double theta_c_centres = NAN, aspect_centres = NAN, theta_c_contacts = NAN, aspect_contacts = NAN;
  double theta_s_discs = NAN, h_discs = NAN, theta_s_boundary = NAN, h_boundary = NAN;
  // Boundary discs' ids, in walk order. Held in the row up to order 12 (nearly
  // every cell): a heap block per row cost the writer 2 % of cellify's work.
  boost::container::small_vector<std::int64_t, 12> discs;
};

// The fields and column names of theta_c_<shape> and theta_s_<stress>, by
// variant name (one of the arrays above), e.g. row.*theta_c_field("contacts");
// they throw std::invalid_argument for another name.
double CellRow::*theta_c_field(std::string_view shape);
double CellRow::*theta_s_field(std::string_view stress);
std::string_view theta_c_column(std::string_view shape);
std::string_view theta_s_column(std::string_view stress);

// One row of discs.csv.
struct DiscRow {
  std::int64_t disc = 0;
  double x = NAN, y = NAN, r = NAN;
  std::int64_t z = 0;
  bool rattler = false;
  double area = NAN, sxx = NAN, sxy = NAN, syx = NAN, syy = NAN;
  bool outline = false;  // on an open face: no enclosed area
};

// One row of cell_neighbours.csv: the cells on the two sides of a contact edge.
struct NeighbourRow {
  std::int64_t cell_a = 0, cell_b = 0;
};

// A table's row count (the header not counted) and content hash, as
// summary.json records them for a folder of version 2.
struct TableRecord {
  std::size_t rows = 0;
  std::uint64_t hash = 0;  // io::content_hash of the file's bytes
  bool operator==(const TableRecord& other) const { return rows == other.rows && hash == other.hash; }
};

struct TableRecords {
  TableRecord cells, discs, cell_neighbours;
};

struct StressComponents {
  double xx = NAN, xy = NAN, yy = NAN;
};

// summary.json, in the order its keys are written. Packing metadata that
// does not read as a number stays text.
struct CellSummary {
  int format_version = cell_tables_format_version;  // as read; the writer writes cell_tables_format_version
  std::string program_version, input;
  // Content hashes of the packing file `input` and of the contacts dump it
  // was read with (LAMMPS input only): what tells one input from another.
  std::optional<std::uint64_t> input_hash;
  std::optional<std::string> contacts_input;
  std::optional<std::uint64_t> contacts_input_hash;
  // The tables' records: set by write_cell_tables (whatever the caller
  // put here is replaced); absent in a version 1 summary.
  std::optional<TableRecords> tables;
  std::optional<std::string> protocol;
  std::optional<std::variant<double, std::string>> mu;
  std::optional<std::variant<std::int64_t, std::string>> seed;
  std::size_t n_discs = 0, n_backbone = 0, n_rattlers = 0, n_contacts = 0, n_backbone_contacts = 0, n_cells = 0;
  double z_mean = NAN, z_std = NAN;
  std::int64_t euler = 0;
  std::size_t sum_order = 0, twice_edges = 0;
  double area_sum_residual = NAN, stress_sum_residual = NAN, max_torque_residual = NAN, max_net_force_ratio = NAN;
  std::string force_balance;  // "balanced", "accepted_unbalanced" (listed forces), "not_checked" (overlaps)
  StressComponents system_stress, system_stress_backbone;
  double lx = NAN, ly = NAN;
  // The box (METHOD.md 8): tilt xy (a length) and which directions are periodic.
  double xy = 0;
  bool periodic_x = true, periodic_y = true;
  // Euler's V - E + F as it must be (0 on the torus, 2 on the plane or a
  // cylinder); the region the disc areas tile (lx ly on the torus); the
  // virial sum rule's residual (0 for a balanced packing).
  std::int64_t euler_expected = 0;
  double region_area = NAN, virial_sum_residual = NAN;
  // Where the wall forces came from (listed, overlap, balance; absent without
  // walls), and the body forces (listed, gravity, listed+gravity; absent
  // without any).
  std::optional<std::string> wall_forces, body_forces;
  std::size_t n_wall_contacts = 0, n_outline_discs = 0;
  std::string cell_shape = "centres", cell_stress = "discs";
  std::string disc_weighting, contacts_from;
  std::optional<double> kn, gap_tolerance;  // kn with contacts from overlaps, gap_tolerance otherwise
  std::optional<std::string> contact_law;   // with contacts from overlaps: linear or hertz
  std::size_t n_small_gaps = 0, n_nonrepulsive_dropped = 0;
  std::int64_t rattler_threshold = 0;
  std::map<std::int64_t, std::size_t> order_histogram;
  std::size_t n_noncontractible_faces = 0, n_nonsimple_cells = 0, n_cells_p_nonpositive = 0;
  std::size_t n_wall_cells = 0, n_open_cells = 0;  // of n_cells; the rest are interior
  std::optional<std::size_t> n_cells_conic_fallback;  // with cell_shape conic
  std::vector<std::string> notes;
};

// Rows [first, last) of a table: fill(first, last, rows) sets rows[k] to
// row first + k (rows has last - first entries and is reused from block to
// block, so its vectors keep their capacity). Called from several threads
// at once, on disjoint ranges.
template <class Row>
using RowSource = std::function<void(std::size_t first, std::size_t last, std::vector<Row>& rows)>;

struct CellTablesSource {
  std::size_t n_cells = 0;
  RowSource<CellRow> cells;
  std::size_t n_discs = 0;
  RowSource<DiscRow> discs;
  std::size_t n_neighbours = 0;
  RowSource<NeighbourRow> neighbours;
  CellSummary summary;
};

void write_cell_tables(const std::string& folder, const CellTablesSource& source);

// A file's text as write_cell_tables writes it.
std::string cells_csv_text(const std::vector<CellRow>& rows);
std::string discs_csv_text(const std::vector<DiscRow>& rows);
std::string cell_neighbours_csv_text(const std::vector<NeighbourRow>& rows);
std::string cell_summary_text(const CellSummary& summary);

struct CellTables {
  CellSummary summary;
  std::vector<CellRow> cells;
  std::vector<DiscRow> discs;
  std::vector<NeighbourRow> neighbours;
  std::vector<std::string> notes;  // what the reader could not check (a version 1 folder)
};

// Which columns of cells.csv and discs.csv to read: all (an empty list, the
// default) or only those named; the others keep the rows' defaults and may
// be missing from the files. cells.csv's `cell` and `order` are always read
// (the checks need them). A name that is not a column of the format throws
// std::invalid_argument.
struct CellTableColumns {
  std::vector<std::string_view> cells, discs;
};

// Reads summary.json, cells.csv, cell_neighbours.csv and discs.csv (in that
// order), checks that every neighbour is a cell of cells.csv and, for a
// version 2 folder, that each table has the row count and content hash
// summary.json records (a table cut short, edited, or taken from another
// run is refused, naming it).
CellTables read_cell_tables(const std::string& folder, const CellTableColumns& columns = {});

// One file's text, as if read from `source` (for messages). parse_cells_csv
// checks that there is a cell, and that cell ids are distinct, in
// 0..rows-1, of order >= 1. Every reader of cells.csv checks the domains
// of the columns it reads (each value may also be nan, "undefined"):
//   h, h_<stress>                  in [0, 1 + cell_h_round_off]
//   theta_c*, theta_s*             in [0, pi)
//   dtheta                         in [-pi/2, pi/2)
//   area                           > 0 where contractible is 1 and the cell is
//                                  not open (with those read)
//   kind                           interior, wall or open
// A value outside is an InputError naming the file, the line and the column.
// h = q/p is at most 1 (sigma_2 >= 0) for a cell whose stress has no
// tensile principal part; where sigma_2 is 0 in exact arithmetic the
// eigenvalues' rounding can leave h a few ulps above 1. A larger h means a
// tensile principal stress: not a cell of a repulsive packing.
inline constexpr double cell_h_round_off = 1e-12;

std::vector<CellRow> parse_cells_csv(std::string text, const std::string& source);
std::vector<DiscRow> parse_discs_csv(std::string text, const std::string& source);
std::vector<NeighbourRow> parse_cell_neighbours_csv(std::string text, const std::string& source);
CellSummary parse_cell_summary(const std::string& text, const std::string& source);

}  // namespace cellstress::io
