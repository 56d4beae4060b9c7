#include "cellstress/io/cell_tables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "input_error_matchers.hpp"

namespace {

using namespace cellstress::io;
namespace fs = std::filesystem;

const std::string cells_header =
    "cell,order,cx,cy,area,aspect,theta_c,sxx,sxy,syy,s1,s2,p,q,h,theta_s,dtheta,tau_over_p,simple,"
    "contractible,theta_c_centres,aspect_centres,theta_c_contacts,aspect_contacts,theta_s_discs,h_discs,"
    "theta_s_boundary,h_boundary,discs\n";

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
                      "0.1,1.25,0.15,1.5,0.2,0.5,0.3,1,12 40 7\n");
}

TEST(CellTables, RowsReadBackBitForBit) {
  const std::vector<CellRow> cells{cell_row(0), cell_row(1)};
  const auto read = parse_cells_csv(cells_csv_text(cells), "cells.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(cells_csv_text(read), cells_csv_text(cells));
  EXPECT_EQ(read[1].order, 4);
  EXPECT_FALSE(read[1].contractible);
  EXPECT_EQ(std::vector<std::int64_t>(read[0].discs.begin(), read[0].discs.end()), (std::vector<std::int64_t>{12, 40, 7}));
  EXPECT_EQ(read[0].*theta_c_field("contacts"), 0.15);
  EXPECT_EQ(read[0].*theta_s_field("boundary"), 0.3);
  EXPECT_TRUE(std::isnan(read[0].tau_over_p));

  DiscRow disc{7, 1.5, 2.5, 0.5, 3, false, 0.75, 1, 0.5, 0.25, 2};
  const auto discs = parse_discs_csv(discs_csv_text({disc}), "discs.csv");
  EXPECT_EQ(discs_csv_text(discs), "disc,x,y,r,z,rattler,area,sxx,sxy,syx,syy\n7,1.5,2.5,0.5,3,0,0.75,1,0.5,0.25,2\n");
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
  const std::string text = cell_summary_text(s);
  EXPECT_NE(text.find("\"format\": \"cellstress-cells\",\n  \"format_version\": 1,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"z_mean\": null"), std::string::npos);
  const CellSummary read = parse_cell_summary(text, "summary.json");
  EXPECT_EQ(cell_summary_text(read), text);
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

TEST(CellTables, BadSummariesNameTheKey) {
  const std::string head = "{\"format\": \"cellstress-cells\", \"format_version\": 1";
  const std::string stress = ", \"system_stress\": {\"xx\": 1, \"xy\": 0, \"yy\": 1}";
  expect_input_error([&] { parse_cell_summary("{", "s.json"); }, "s.json", 0, "not valid JSON");
  // A number beyond double's range is nlohmann's out_of_range, not a parse error (found by fuzz_cell_tables).
  expect_input_error([&] { parse_cell_summary("{\"format\": 5555555E5555555555554}", "s.json"); }, "s.json", 0,
                     "not valid JSON");
  expect_input_error([&] { parse_cell_summary("{\"format\": 1}", "s.json"); }, "s.json", 0, "not a cellify summary");
  expect_input_error([&] { parse_cell_summary("{\"format\": \"cellstress-cells\", \"format_version\": 2}", "s.json"); },
                     "s.json", 0, "unsupported format_version");
  expect_input_error([&] { parse_cell_summary(head + "}", "s.json"); }, "s.json", 0, "missing key 'system_stress'");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"n_cells\": -3}", "s.json"); }, "s.json", 0,
                     "key 'n_cells': not a non-negative integer");
  expect_input_error([&] { parse_cell_summary(head + stress + ", \"lx\": \"ten\"}", "s.json"); }, "s.json", 0,
                     "key 'lx': not a number");
  const CellSummary minimal = parse_cell_summary(head + stress + "}", "s.json");
  EXPECT_EQ(minimal.cell_shape, "centres");
  EXPECT_EQ(minimal.cell_stress, "discs");
  EXPECT_FALSE(minimal.protocol);
}

TEST(CellTables, FolderIsWrittenAndReadWhole) {
  const fs::path dir = fs::temp_directory_path() / ("cellstress_cell_tables_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  CellTablesSource source;
  source.n_cells = 3000;  // several blocks
  source.cells = [](std::size_t first, std::size_t last, std::vector<CellRow>& rows) {
    for (std::size_t c = first; c < last; ++c) rows[c - first] = cell_row(static_cast<std::int64_t>(c));
  };
  source.n_discs = 2;
  source.discs = [](std::size_t first, std::size_t last, std::vector<DiscRow>& rows) {
    for (std::size_t g = first; g < last; ++g) rows[g - first] = {static_cast<std::int64_t>(g), 0, 0, 1, 3, g == 1, 0, 0, 0, 0, 0};
  };
  source.n_neighbours = 1;
  source.neighbours = [](std::size_t, std::size_t, std::vector<NeighbourRow>& rows) { rows[0] = {2999, 0}; };
  source.summary.system_stress = {1, 0, 2};
  write_cell_tables(dir.string(), source);
  const CellTables tables = read_cell_tables(dir.string());
  ASSERT_EQ(tables.cells.size(), 3000u);
  EXPECT_EQ(tables.cells[2999].order, 3002);
  ASSERT_EQ(tables.discs.size(), 2u);
  EXPECT_TRUE(tables.discs[1].rattler);
  EXPECT_EQ(tables.neighbours[0].cell_a, 2999);
  EXPECT_EQ(tables.summary.system_stress.yy, 2);

  // Only the columns asked for (and cell, order) are read.
  CellTableColumns few;
  few.cells = {theta_c_column("contacts"), "h"};
  few.discs = {"z"};
  const CellTables some = read_cell_tables(dir.string(), few);
  EXPECT_EQ(some.cells[5].theta_c_contacts, 0.15);
  EXPECT_EQ(some.cells[5].h, 0.5);
  EXPECT_EQ(some.cells[5].order, 8);
  EXPECT_TRUE(std::isnan(some.cells[5].theta_c));
  EXPECT_TRUE(some.cells[5].discs.empty());
  EXPECT_EQ(some.discs[1].z, 3);
  EXPECT_FALSE(some.discs[1].rattler);
  few.cells = {"nothing"};
  EXPECT_THROW(read_cell_tables(dir.string(), few), std::invalid_argument);

  std::ofstream((dir / "cell_neighbours.csv").string()) << "cell_a,cell_b\n0,1\n3000,2\n";
  const std::string neighbours = (dir / "cell_neighbours.csv").string();
  expect_input_error([&] { read_cell_tables(dir.string()); }, neighbours, 3, "cell 3000 is not in cells.csv");
  std::ofstream((dir / "cell_neighbours.csv").string()) << "cell_a,cell_b\n0,1\n";
  fs::remove(dir / "discs.csv");
  expect_input_error([&] { read_cell_tables(dir.string()); }, (dir / "discs.csv").string(), 0, "missing file");
  expect_input_error([&] { read_cell_tables((dir / "none").string()); }, (dir / "none").string(), 0, "not a folder");
  fs::remove_all(dir);
}

}  // namespace
