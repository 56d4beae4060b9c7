#include "cellstress/io/cell_tables.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "cellstress/io/content_hash.hpp"
#include "input_error_matchers.hpp"

namespace {

using namespace cellstress::io;
namespace fs = std::filesystem;

const std::string cells_header =
    "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
    "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
    "theta_s_boundary,h_boundary,discs,kind\n";

CellRow cell_row(std::int64_t id) {
  CellRow row;
  row.cell = id;
  row.order = 3 + id;
  row.cx = 0.5;
  row.cy = 2.5e-05;
  row.area = 1e+05;
  row.aspect = 1.25;
  row.theta_c = 0.1;
  row.sxx = 1;
  row.sxy = -0.0;
  row.syy = 0.30000000000000004;
  row.s1 = 1.5;
  row.s2 = 0.5;
  row.p = 1;
  row.q = 0.5;
  row.h = 0.5;
  row.theta_s = 0.2;
  row.dtheta = 0.1;
  row.tau_over_p = NAN;
  row.simple = true;
  row.contractible = id != 1;
  row.kind = id == 1 ? CellKind::wall : CellKind::interior;
  row.theta_c_centres = 0.1;   // the chosen shape
  row.aspect_centres = 1.25;
  row.theta_c_contacts = 0.15;
  row.aspect_contacts = 1.5;
  row.theta_s_discs = 0.2;     // the chosen stress
  row.h_discs = 0.5;
  row.theta_s_boundary = 0.3;
  row.h_boundary = 1;
  row.discs = {12, 40, 7};
  return row;
}

TEST(CellTables, CellsTextIsTheDocumentedFormat) {
  const std::string text = cells_csv_text({cell_row(0)});
  EXPECT_EQ(text, cells_header +
                      "0,3,0.5,2.5e-05,1e+05,1.25,0.1,1,-0,0.30000000000000004,1.5,0.5,1,0.5,0.5,0.2,0.1,nan,1,1,"
                      "0.1,1.25,0.15,1.5,0.2,0.5,0.3,1,12 40 7,interior\n");
}

TEST(CellTables, RowsReadBackBitForBit) {
  const std::vector<CellRow> cells{cell_row(0), cell_row(1)};
  const auto read = parse_cells_csv(cells_csv_text(cells), "cells.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(cells_csv_text(read), cells_csv_text(cells));
  EXPECT_EQ(read[1].order, 4);
  EXPECT_FALSE(read[1].contractible);
  EXPECT_EQ(read[1].kind, CellKind::wall);
  EXPECT_EQ(read[0].kind, CellKind::interior);
  EXPECT_EQ(std::vector<std::int64_t>(read[0].discs.begin(), read[0].discs.end()), (std::vector<std::int64_t>{12, 40, 7}));
  EXPECT_EQ(read[0].*theta_c_field("contacts"), 0.15);
  EXPECT_EQ(read[0].*theta_s_field("boundary"), 0.3);
  EXPECT_TRUE(std::isnan(read[0].tau_over_p));

  DiscRow disc{7, 1.5, 2.5, 0.5, 3, false, NAN, 1, 0.5, 0.25, 2, true};
  const auto discs = parse_discs_csv(discs_csv_text({disc}), "discs.csv");
  EXPECT_EQ(discs_csv_text(discs),
            "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy,outline\n7,1.5,2.5,0.5,3,0,nan,1,0.5,0.25,2,1\n");
  EXPECT_TRUE(discs[0].outline);
  EXPECT_EQ(parse_cell_neighbours_csv(cell_neighbours_csv_text({{0, 1}, {1, 1}}), "n.csv")[1].cell_a, 1);
}

TEST(CellTables, SummaryReadsBackAndKeepsTextMetadata) {
  CellSummary s;
  s.program_version = "0.1.0";
  s.input = "a.packing";
  s.protocol = "iso";
  s.mu = std::string("high");
  s.seed = std::int64_t{11};
  s.n_cells = 4;
  s.euler = -2;
  s.system_stress = {2, 0, 1};
  s.z_mean = NAN;
  s.kn = 1e7;
  s.order_histogram = {{3, 1}, {12, 3}};
  s.n_cells_conic_fallback = 2;
  s.notes = {"a note"};
  s.input_hash = 0x0123456789abcdefu;
  s.contacts_input = "a.contacts";
  s.contacts_input_hash = 0xau;
  s.tables = TableRecords{{4, 0xfedcba9876543210u}, {2, 1}, {6, 2}};
  const std::string text = cell_summary_text(s);
  EXPECT_NE(text.find("\"format\": \"cellstress-cells\",\n  \"format_version\": 3,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"input_xxh3_64\": \"0123456789abcdef\",\n  \"contacts_input\": \"a.contacts\",\n"
                      "  \"contacts_input_xxh3_64\": \"000000000000000a\",\n  \"tables\": {\n    \"cells.csv\": {\n"
                      "      \"rows\": 4,\n      \"xxh3_64\": \"fedcba9876543210\"\n    },"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"z_mean\": null"), std::string::npos);
  const CellSummary read = parse_cell_summary(text, "summary.json");
  EXPECT_EQ(cell_summary_text(read), text);
  EXPECT_EQ(read.format_version, 3);
  EXPECT_EQ(read.input_hash, 0x0123456789abcdefu);
  ASSERT_TRUE(read.tables);
  EXPECT_EQ(read.tables->cells, (TableRecord{4, 0xfedcba9876543210u}));
  EXPECT_EQ(read.tables->cell_neighbours, (TableRecord{6, 2}));
  EXPECT_EQ(std::get<std::string>(*read.mu), "high");
  EXPECT_EQ(std::get<std::int64_t>(*read.seed), 11);
  EXPECT_EQ(read.order_histogram.at(12), 3u);
  EXPECT_FALSE(read.gap_tolerance);
}

TEST(CellTables, BadTablesNameFileLineAndProblem) {
  // Rows as written, then spoilt one field at a time.
  const auto row = [](std::int64_t id) {
    const std::string text = cells_csv_text({cell_row(id)});
    return text.substr(text.find('\n') + 1);
  };
  const auto spoilt = [&](const std::string& from, const std::string& to) {
    std::string text = row(0);
    text.replace(text.find(from), from.size(), to);
    return cells_header + text;
  };
  expect_input_error([&] { parse_cells_csv(cells_header, "c.csv"); }, "c.csv", 0, "no cells");
  expect_input_error([&] { parse_cells_csv(cells_header + row(0) + row(0), "c.csv"); }, "c.csv", 3,
                     "cell id 0 repeated");
  expect_input_error([&] { parse_cells_csv(cells_header + row(1), "c.csv"); }, "c.csv", 2, "cell id 1 outside 0..0");
  expect_input_error([&] { parse_cells_csv(spoilt("0,3,", "0,0,"), "c.csv"); }, "c.csv", 2,
                     "column 'order': must be >= 1, got 0");
  expect_input_error([&] { parse_cells_csv(spoilt(",nan,1,", ",nan,2,"), "c.csv"); }, "c.csv", 2,
                     "column 'simple': must be 0 or 1, got 2");
  expect_input_error([&] { parse_cells_csv(spoilt("12 40 7", "12 x 7"), "c.csv"); }, "c.csv", 2,
                     "column 'discs': not a list of integers '12 x 7'");
  expect_input_error([&] { parse_cells_csv(spoilt(",1.25,", ",abc,"), "c.csv"); }, "c.csv", 2,
                     "column 'aspect': not a number 'abc'");
  expect_input_error([&] { parse_discs_csv("disc,x,y\n1,2,3\n", "d.csv"); }, "d.csv", 1, "missing column 'r'");
  expect_input_error([&] { parse_cell_neighbours_csv("cell_a,cell_b\n1,2.5\n", "n.csv"); }, "n.csv", 2,
                     "column 'cell_b': not an integer '2.5'");
}

TEST(CellTables, ValuesOutsideTheirDomainNameFileLineAndColumn) {
  const auto with = [](void (*spoil)(CellRow&)) {
    CellRow bad = cell_row(1);
    spoil(bad);
    return cells_csv_text({cell_row(0), bad});
  };
  const auto outside = [&](void (*spoil)(CellRow&), const std::string& words) {
    expect_input_error([&] { parse_cells_csv(with(spoil), "c.csv"); }, "c.csv", 3, words);
  };
  outside([](CellRow& r) { r.h = -0.25; }, "column 'h': -0.25 is outside [0, 1] (h = q/p, nan where p <= 0)");
  outside([](CellRow& r) { r.h_boundary = 1.5; }, "column 'h_boundary': 1.5 is outside [0, 1]");
  outside([](CellRow& r) { r.h_discs = 1 + 1e-9; }, "column 'h_discs': 1.000000001 is outside [0, 1]");
  outside([](CellRow& r) { r.theta_c = M_PI; }, "column 'theta_c': 3.141592653589793 is outside [0, pi)");
  outside([](CellRow& r) { r.theta_s_boundary = -0.125; }, "column 'theta_s_boundary': -0.125 is outside [0, pi)");
  outside([](CellRow& r) { r.theta_c_contacts = INFINITY; }, "column 'theta_c_contacts': inf is outside [0, pi)");
  outside([](CellRow& r) { r.dtheta = M_PI / 2; }, "column 'dtheta': 1.5707963267948966 is outside [-pi/2, pi/2)");
  outside([](CellRow& r) { r.area = 0, r.contractible = true; },
          "column 'area': 0 for a contractible cell (contractible 1 needs area > 0)");
  // nan (undefined) is in every domain; the round-off above h = 1 is accepted;
  // a face that is not contractible may have any area.
  const auto parsed = parse_cells_csv(with([](CellRow& r) {
                                        r.h = r.h_discs = r.theta_c = r.theta_s = r.dtheta = NAN;
                                        r.h_boundary = 1 + 4e-16;
                                        r.theta_c_contacts = 0;
                                        r.theta_s_boundary = std::nextafter(M_PI, 0);
                                        r.dtheta = -M_PI / 2;
                                        r.area = -3;
                                      }),
                                      "c.csv");
  EXPECT_EQ(parsed[1].h_boundary, 1 + 4e-16);
  EXPECT_EQ(parsed[1].area, -3);
  EXPECT_FALSE(parsed[1].contractible);
}

TEST(CellTables, BadSummariesNameTheKey) {
  const std::string head = "{\"format\": \"cellstress-cells\", \"format_version\": 1";
  const std::string stress = ", \"system_stress\": {\"xx\": 1, \"xy\": 0, \"yy\": 1}";
  expect_input_error([&] { parse_cell_summary("{", "s.json"); }, "s.json", 0, "not valid JSON");
  // A number beyond double's range is nlohmann's out_of_range, not a parse error (found by fuzz_cell_tables).
  expect_input_error([&] { parse_cell_summary("{\"format\": 5555555E5555555555554}", "s.json"); }, "s.json", 0,
                     "not valid JSON");
  expect_input_error([&] { parse_cell_summary("{\"format\": 1}", "s.json"); }, "s.json", 0, "not a cellify summary");
  for (const char* version : {"4", "0", "1.5", "\"2\""})
    expect_input_error(
        [&] { parse_cell_summary(std::string("{\"format\": \"cellstress-cells\", \"format_version\": ") + version + "}", "s.json"); },
        "s.json", 0, "unsupported format_version (this reader reads versions 1 to 3)");
  expect_input_error([&] { parse_cell_summary(head + "}", "s.json"); }, "s.json", 0, "missing key 'system_stress'");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"n_cells\": -3}", "s.json"); }, "s.json", 0,
                     "key 'n_cells': not a non-negative integer");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"lx\": \"ten\"}", "s.json"); }, "s.json", 0,
                     "key 'lx': not a number");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"input_xxh3_64\": \"ABCDEF0123456789\"}", "s.json"); },
                     "s.json", 0, "key 'input_xxh3_64': not a hash (16 lowercase hex digits)");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"tables\": []}", "s.json"); }, "s.json", 0,
                     "key 'tables': not an object");
  const std::string record = "{\"rows\": 1, \"xxh3_64\": \"0000000000000001\"}";
  expect_input_error(
      [&] { parse_cell_summary(head + stress + ", \"tables\": {\"cells.csv\": " + record + ", \"discs.csv\": " + record + "}}", "s.json"); },
      "s.json", 0, "missing key 'cell_neighbours.csv'");
  expect_input_error(
      [&] {
        parse_cell_summary(head + stress + ", \"tables\": {\"cells.csv\": " + record + ", \"discs.csv\": {\"rows\": -1}, " +
                               "\"cell_neighbours.csv\": " + record + "}}",
                           "s.json");
      },
      "s.json", 0, "key 'tables.discs.csv.rows': not a non-negative integer");
  const CellSummary minimal = parse_cell_summary(head + stress + "}", "s.json");
  EXPECT_EQ(minimal.format_version, 1);
  EXPECT_FALSE(minimal.tables);
  EXPECT_FALSE(minimal.input_hash);
  EXPECT_EQ(minimal.cell_shape, "centres");
  EXPECT_EQ(minimal.cell_stress, "discs");
  EXPECT_FALSE(minimal.protocol);
}

// A folder of `n_cells` cells (rows as cell_row, their h shifted by
// `h_shift`), two discs and `neighbours`.
CellTablesSource folder_source(std::size_t n_cells, double h_shift = 0,
                               std::vector<NeighbourRow> neighbours = {{2999, 0}, {1, 2}}) {
  CellTablesSource source;
  source.n_cells = n_cells;
  source.cells = [h_shift](std::size_t first, std::size_t last, std::vector<CellRow>& rows) {
    for (std::size_t c = first; c < last; ++c) {
      rows[c - first] = cell_row(static_cast<std::int64_t>(c));
      rows[c - first].h += h_shift;
    }
  };
  source.n_discs = 2;
  source.discs = [](std::size_t first, std::size_t last, std::vector<DiscRow>& rows) {
    for (std::size_t g = first; g < last; ++g) rows[g - first] = {static_cast<std::int64_t>(g), 0, 0, 1, 3, g == 1, 0, 0, 0, 0, 0};
  };
  source.n_neighbours = neighbours.size();
  source.neighbours = [neighbours](std::size_t first, std::size_t last, std::vector<NeighbourRow>& rows) {
    for (std::size_t k = first; k < last; ++k) rows[k - first] = neighbours[k];
  };
  source.summary.system_stress = {1, 0, 2};
  return source;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void put(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The text without its last line.
std::string without_last_row(const std::string& text) {
  return text.substr(0, text.rfind('\n', text.size() - 2) + 1);
}

class CellTablesFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cellstress_cell_tables_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string folder(const std::string& name) const { return (dir_ / name).string(); }
  std::string file(const std::string& name, std::string_view table) const { return (dir_ / name / table).string(); }
  fs::path dir_;
};

TEST_F(CellTablesFolder, IsWrittenAndReadWhole) {
  write_cell_tables(folder("a"), folder_source(3000));  // several blocks
  const CellTables tables = read_cell_tables(folder("a"));
  ASSERT_EQ(tables.cells.size(), 3000u);
  EXPECT_EQ(tables.cells[2999].order, 3002);
  ASSERT_EQ(tables.discs.size(), 2u);
  EXPECT_TRUE(tables.discs[1].rattler);
  EXPECT_EQ(tables.neighbours[0].cell_a, 2999);
  EXPECT_EQ(tables.summary.system_stress.yy, 2);
  EXPECT_TRUE(tables.notes.empty());
  // The summary records each table's rows and the hash of its bytes.
  ASSERT_TRUE(tables.summary.tables);
  EXPECT_EQ(tables.summary.tables->cells, (TableRecord{3000, content_hash(slurp(file("a", cells_file)))}));
  EXPECT_EQ(tables.summary.tables->discs, (TableRecord{2, content_hash(slurp(file("a", discs_file)))}));
  EXPECT_EQ(tables.summary.tables->cell_neighbours,
            (TableRecord{2, content_hash(slurp(file("a", cell_neighbours_file)))}));

  // Only the columns asked for (and cell, order) are read.
  CellTableColumns few;
  few.cells = {theta_c_column("contacts"), "h"};
  few.discs = {"z"};
  const CellTables some = read_cell_tables(folder("a"), few);
  EXPECT_EQ(some.cells[5].theta_c_contacts, 0.15);
  EXPECT_EQ(some.cells[5].h, 0.5);
  EXPECT_EQ(some.cells[5].order, 8);
  EXPECT_TRUE(std::isnan(some.cells[5].theta_c));
  EXPECT_TRUE(some.cells[5].discs.empty());
  EXPECT_EQ(some.discs[1].z, 3);
  EXPECT_FALSE(some.discs[1].rattler);
  few.cells = {"nothing"};
  EXPECT_THROW(read_cell_tables(folder("a"), few), std::invalid_argument);

  write_cell_tables(folder("b"), folder_source(3000, 0, {{0, 1}, {3000, 2}}));
  expect_input_error([&] { read_cell_tables(folder("b")); }, file("b", cell_neighbours_file), 3,
                     "cell 3000 is not in cells.csv");
  fs::remove(file("a", discs_file));
  expect_input_error([&] { read_cell_tables(folder("a")); }, file("a", discs_file), 0, "missing file");
  expect_input_error([&] { read_cell_tables(folder("none")); }, folder("none"), 0, "not a folder");
}

TEST_F(CellTablesFolder, TableCutAtARowBoundaryIsRefusedNamingIt) {
  for (const std::string_view table : {discs_file, cell_neighbours_file, cells_file}) {
    write_cell_tables(folder("a"), folder_source(3000));
    put(file("a", table), without_last_row(slurp(file("a", table))));
    const std::string expected = std::string(table == cells_file ? "2999" : "1") + " rows, but " +
                                 file("a", cell_summary_file) + " records " + (table == cells_file ? "3000" : "2");
    expect_input_error([&] { read_cell_tables(folder("a")); }, file("a", table), 0, expected);
  }
}

TEST_F(CellTablesFolder, TableFromAnotherRunIsRefusedNamingIt) {
  write_cell_tables(folder("a"), folder_source(3000));
  write_cell_tables(folder("b"), folder_source(3000, 0.125));  // same rows, other h
  write_cell_tables(folder("c"), folder_source(2000));
  const std::string own = hash_text(content_hash(slurp(file("a", cells_file))));
  fs::copy_file(file("b", cells_file), file("a", cells_file), fs::copy_options::overwrite_existing);
  expect_input_error([&] { read_cell_tables(folder("a")); }, file("a", cells_file), 0,
                     "content hash (XXH3-64) " + hash_text(content_hash(slurp(file("b", cells_file)))) + ", but " +
                         file("a", cell_summary_file) + " records " + own);
  fs::copy_file(file("c", cells_file), file("a", cells_file), fs::copy_options::overwrite_existing);
  expect_input_error([&] { read_cell_tables(folder("a")); }, file("a", cells_file), 0, "2000 rows, but");
  // One digit changed is as foreign as another run's table.
  write_cell_tables(folder("a"), folder_source(3000));
  std::string text = slurp(file("a", discs_file));
  text[text.rfind(",3,") + 1] = '4';
  put(file("a", discs_file), text);
  expect_input_error([&] { read_cell_tables(folder("a")); }, file("a", discs_file), 0,
                     "the table was changed, or is not from the cellify run of that summary");
}

TEST_F(CellTablesFolder, VersionOneFolderReadsWithANoteThatNothingWasChecked) {
  write_cell_tables(folder("a"), folder_source(3000));
  const std::string summary = file("a", cell_summary_file);
  put(summary, "{\"format\": \"cellstress-cells\", \"format_version\": 1, \"system_stress\": {\"xx\": 1, \"yy\": 2}}");
  put(file("a", discs_file), without_last_row(slurp(file("a", discs_file))));  // nothing to check it against
  const CellTables tables = read_cell_tables(folder("a"));
  EXPECT_EQ(tables.summary.format_version, 1);
  EXPECT_EQ(tables.discs.size(), 1u);
  ASSERT_EQ(tables.notes.size(), 1u);
  EXPECT_EQ(tables.notes[0], summary + ": format_version 1 records no row counts or content hashes: the tables were "
                                       "not checked against it");
  // Version 2 must record them.
  put(summary, "{\"format\": \"cellstress-cells\", \"format_version\": 2, \"system_stress\": {\"xx\": 1, \"yy\": 2}}");
  expect_input_error([&] { read_cell_tables(folder("a")); }, summary, 0, "missing key 'tables'");
}

// An open cell has no area: contractible or not, its nan area is not an
// error; a kind the format does not know is.
TEST(CellTables, KindsReadBackAndAnUnknownKindIsAnError) {
  std::vector<CellRow> cells{cell_row(0), cell_row(1)};
  cells[1].contractible = true;
  cells[1].kind = CellKind::open;
  cells[1].area = NAN;
  const std::string text = cells_csv_text(cells);
  const auto read = parse_cells_csv(text, "cells.csv");
  EXPECT_EQ(read[1].kind, CellKind::open);
  std::string bad = text;
  bad.replace(bad.find(",open\n"), 6, ",outer\n");
  expect_input_error([&] { parse_cells_csv(bad, "cells.csv"); }, "cells.csv", 3,
                     "column 'kind': 'outer' is not interior, wall or open");
  cells[1].kind = CellKind::wall;
  expect_input_error([&] { parse_cells_csv(cells_csv_text(cells), "cells.csv"); }, "cells.csv", 3,
                     "column 'area': nan for a contractible cell");
}

// A folder before version 3 (doubly periodic packings) has no kind or
// outline columns: its cells read as interior, its discs as enclosed.
TEST_F(CellTablesFolder, FolderBeforeVersionThreeReadsAsInterior) {
  write_cell_tables(folder("a"), folder_source(30, 0, {{1, 2}}));
  // The columns of version 3 are the last of their tables.
  const auto drop_last_column = [](const std::string& text) {
    std::string out;
    for (std::size_t start = 0; start < text.size();) {
      const std::size_t end = text.find('\n', start);
      out += text.substr(start, text.rfind(',', end) - start) + "\n";
      start = end + 1;
    }
    return out;
  };
  const std::string without_kinds = drop_last_column(slurp(file("a", cells_file)));
  put(file("a", cells_file), without_kinds);
  put(file("a", discs_file), drop_last_column(slurp(file("a", discs_file))));
  const std::string summary = file("a", cell_summary_file);
  put(summary, "{\"format\": \"cellstress-cells\", \"format_version\": 1, \"system_stress\": {\"xx\": 1, \"yy\": 2}}");
  const CellTables tables = read_cell_tables(folder("a"));
  ASSERT_EQ(tables.cells.size(), 30u);
  EXPECT_TRUE(std::all_of(tables.cells.begin(), tables.cells.end(), [](const CellRow& c) { return c.kind == CellKind::interior; }));
  EXPECT_TRUE(std::none_of(tables.discs.begin(), tables.discs.end(), [](const DiscRow& d) { return d.outline; }));
  // Read as the current version, the table lacks a column.
  EXPECT_THROW(parse_cells_csv(without_kinds, "cells.csv"), InputError);
}

}  // namespace
