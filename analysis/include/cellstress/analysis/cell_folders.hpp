#pragma once
// cell_folders: reading cellify output folders (format: docs/cell-tables.md)
// into the columns the analysis uses, and grouping folders into systems.
//
// Input: a folder holding cells.csv, discs.csv, cell_neighbours.csv,
// summary.json. Output: a CellFolder (contractible interior cells, and
// wall cells when asked: FolderOptions). Every
// problem is an io::InputError naming the file (and line): those of
// io::read_cell_tables (tables that do not match their summary, values
// outside their domain), and a folder with nothing to analyse (no
// contractible cell, no backbone disc, no cell with a defined h).
// check_distinct_inputs refuses a list of folders that holds one folder,
// or one input packing, twice.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellstress/io/cell_tables.hpp"

namespace cellstress::analysis {

// The cell-angle and cell-stress definitions cellify writes side by side
// (io::cell_shape_variants, io::cell_stress_variants), as the keys below use them.
inline const std::vector<std::string> shape_definitions(io::cell_shape_variants.begin(), io::cell_shape_variants.end());
inline const std::vector<std::string> stress_definitions(io::cell_stress_variants.begin(), io::cell_stress_variants.end());

struct CellFolder {
  std::string dir;
  // The input packing's content hashes (summary.json, format version 2).
  std::optional<std::uint64_t> input_hash, contacts_input_hash;
  std::vector<std::string> notes;  // the reader's (io::CellTables::notes)
  std::optional<std::string> protocol;
  std::optional<double> mu;
  std::optional<std::int64_t> seed;
  std::string cell_shape, cell_stress;  // definitions behind theta_c and theta_s
  // Faces that are not topological discs (cells.csv `contractible` 0: the
  // walk wraps around the torus, or goes around the outside of a backbone
  // that does not wrap the box). Their geometry is not a cell's: they are
  // left out of every entry below, with the contact edges they border.
  std::size_t skipped_noncontractible = 0;
  // Cells of a packing that is not periodic in both directions (cells.csv
  // `kind`, METHOD.md section 8): open cells have no area, shape or stress
  // and are always left out, like non-contractible faces; wall cells are
  // left out unless FolderOptions::keep_wall_cells (then counted in
  // kept_wall).
  std::size_t skipped_open = 0, skipped_wall = 0, kept_wall = 0;
  // One entry per cell kept.
  std::vector<std::int64_t> order;
  std::vector<double> h, theta_c, theta_s, dtheta, tau_over_p;
  // theta_c_<shape> and theta_s_<stress> for every definition above.
  std::map<std::string, std::vector<double>> theta_c_by_shape, theta_s_by_stress;
  // One entry per contact edge between two different contractible cells:
  // their orders.
  std::vector<std::pair<std::int64_t, std::int64_t>> neighbour_orders;
  std::size_t self_neighbour_edges = 0;  // edges with the same cell on both sides
  // Contact numbers of the backbone discs (rattler == 0).
  std::vector<double> backbone_z;
  double stress_ratio = 0;  // system_stress xx / yy
};

// Which cells of a folder the statistics use besides the interior ones.
struct FolderOptions {
  bool keep_wall_cells = false;
};

CellFolder read_cell_folder(const std::string& dir, const FolderOptions& options = {});
// The same from tables already in memory; `dir` names them in the folder
// and in messages.
CellFolder cell_folder_from_tables(const io::CellTables& tables, const std::string& dir,
                                   const FolderOptions& options = {});
// Every folder, two at a time; after each, on_done(folders read so far)
// (from either thread, one call at a time). The first bad folder, in
// the order given, is thrown.
std::vector<CellFolder> read_cell_folders(const std::vector<std::string>& dirs, const FolderOptions& options = {},
                                          const std::function<void(std::size_t)>& on_done = {});

// Pooled as seeds, one packing given twice would count twice and shrink
// the errors by sqrt 2. Throws io::InputError naming both folders when
// two are the same folder (by path, after symbolic links), or record the
// same input (input_hash and contacts_input_hash equal; folders of format
// version 1 record none and are compared by path only).
void check_distinct_inputs(const std::vector<CellFolder>& folders);

// Folders of one system (same protocol and mu, or the same label): seeds pooled.
struct System {
  std::string label;
  std::string protocol;     // "" when unknown
  std::optional<double> mu;
  std::vector<const CellFolder*> folders;
};

struct Grouping {
  std::optional<std::string> protocol;  // used where summary.json has none
  std::optional<double> mu;
  std::map<std::string, std::string> labels;  // folder -> label
};

// Systems sorted by protocol, then mu, then label. Throws io::InputError
// when a folder cannot be placed (no protocol or mu, no label, and not the
// only folder) or one label joins folders of different protocols or mu.
std::vector<System> group_systems(const std::vector<CellFolder>& folders, const Grouping& grouping);

std::string format_mu(double mu);  // 0.1 -> "0.1", 10 -> "10"

}  // namespace cellstress::analysis
