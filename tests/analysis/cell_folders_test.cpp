// Which cells of a folder the statistics take: interior cells; wall cells
// only when asked; open and non-contractible faces never.

#include "cellstress/analysis/cell_folders.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "cellstress/analysis/system_analysis.hpp"
#include "cellstress/io/input_error.hpp"

namespace {

using namespace cellstress;
using analysis::CellFolder;
using io::CellKind;

// Five cells: interior (order 3), interior (order 4), wall (order 5),
// open (order 9), interior but non-contractible (order 6). Each is a
// neighbour of the next; one backbone disc and one rattler.
io::CellTables bounded_tables() {
  io::CellTables tables;
  tables.summary.system_stress = {2, 0, 1};
  const std::vector<std::pair<CellKind, std::int64_t>> cells{
      {CellKind::interior, 3}, {CellKind::interior, 4}, {CellKind::wall, 5}, {CellKind::open, 9}, {CellKind::interior, 6}};
  for (std::size_t k = 0; k < cells.size(); ++k) {
    io::CellRow row;
    row.cell = static_cast<std::int64_t>(k);
    row.kind = cells[k].first;
    row.order = cells[k].second;
    row.contractible = k != 4;
    row.h = 0.1 * static_cast<double>(k + 1);
    tables.cells.push_back(row);
    if (k > 0) tables.neighbours.push_back({static_cast<std::int64_t>(k - 1), static_cast<std::int64_t>(k)});
  }
  io::DiscRow disc;
  disc.z = 4;
  tables.discs.push_back(disc);
  disc.rattler = true;
  tables.discs.push_back(disc);
  return tables;
}

TEST(CellFolders, WallAndOpenCellsAreLeftOutByDefault) {
  const CellFolder folder = analysis::cell_folder_from_tables(bounded_tables(), "bounded");
  EXPECT_EQ(folder.order, (std::vector<std::int64_t>{3, 4}));
  EXPECT_EQ(folder.h, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(folder.skipped_wall, 1u);
  EXPECT_EQ(folder.skipped_open, 1u);
  EXPECT_EQ(folder.skipped_noncontractible, 1u);
  EXPECT_EQ(folder.kept_wall, 0u);
  // Only the edge between the two interior cells is a neighbour pair.
  EXPECT_EQ(folder.neighbour_orders, (std::vector<std::pair<std::int64_t, std::int64_t>>{{3, 4}}));
  EXPECT_EQ(folder.backbone_z, (std::vector<double>{4}));
}

TEST(CellFolders, WallCellsAreKeptWhenAsked) {
  analysis::FolderOptions options;
  options.keep_wall_cells = true;
  const CellFolder folder = analysis::cell_folder_from_tables(bounded_tables(), "bounded", options);
  EXPECT_EQ(folder.order, (std::vector<std::int64_t>{3, 4, 5}));
  EXPECT_EQ(folder.skipped_wall, 0u);
  EXPECT_EQ(folder.kept_wall, 1u);
  EXPECT_EQ(folder.skipped_open, 1u);
  EXPECT_EQ(folder.neighbour_orders, (std::vector<std::pair<std::int64_t, std::int64_t>>{{3, 4}, {4, 5}}));
}

// The counts reach the system's notes.
TEST(CellFolders, LeftOutAndKeptWallCellsAreNoted) {
  CellFolder folder = analysis::cell_folder_from_tables(bounded_tables(), "bounded");
  analysis::System system{"bounded", "", std::nullopt, {&folder}};
  const analysis::SystemResult result = analysis::analyse_system(system, analysis::Options{});
  const auto has = [&](analysis::NoteKind kind, std::size_t count) {
    return std::find(result.notes.begin(), result.notes.end(), analysis::Note{kind, 0, count}) != result.notes.end();
  };
  EXPECT_TRUE(has(analysis::NoteKind::wall_cells_left_out, 1));
  EXPECT_TRUE(has(analysis::NoteKind::open_cells_left_out, 1));
}

// A folder whose only closed cells are wall cells says how to take them.
TEST(CellFolders, OnlyWallCellsIsAnErrorThatNamesTheOption) {
  io::CellTables tables = bounded_tables();
  for (io::CellRow& row : tables.cells)
    if (row.kind == CellKind::interior) row.kind = CellKind::wall;
  try {
    analysis::cell_folder_from_tables(tables, "bounded");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--keep-wall-cells"), std::string::npos) << e.what();
  }
}

}  // namespace
