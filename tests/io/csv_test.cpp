#include "cellstress/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cellstress/io/input_error.hpp"

#include <unistd.h>

using cellstress::io::CsvTable;
using cellstress::io::InputError;
using cellstress::io::parse_number;

namespace {

// Runs f, expects an InputError, returns its what().
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

}  // namespace

TEST(Csv, LooksColumnsUpByNameWhateverTheirOrder) {
  auto t = CsvTable::parse("b,a,name\n2.5,1,x y\n-3e-2,4,z\n", "t.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.numbers("a"), (std::vector<double>{1, 4}));
  EXPECT_EQ(t.numbers("b"), (std::vector<double>{2.5, -0.03}));
  EXPECT_EQ(t.integers("a"), (std::vector<std::int64_t>{1, 4}));
  EXPECT_EQ(t.strings("name"), (std::vector<std::string>{"x y", "z"}));
  EXPECT_TRUE(t.has_column("name"));
  EXPECT_FALSE(t.has_column("c"));
}

TEST(Csv, ParsesNanInfAndFullPrecisionNumbers) {
  auto t = CsvTable::parse("h\nnan\n-nan\nNaN\ninf\n-inf\n0.10000000000000001\n 7 \r\n", "t.csv");
  auto h = t.numbers("h");
  ASSERT_EQ(h.size(), 7u);
  EXPECT_TRUE(std::isnan(h[0]) && std::isnan(h[1]) && std::isnan(h[2]));
  EXPECT_EQ(h[3], INFINITY);
  EXPECT_EQ(h[4], -INFINITY);
  EXPECT_EQ(h[5], 0.1);
  EXPECT_EQ(h[6], 7.0);
}

TEST(Csv, SkipsBlankLinesAndCountsThemInLineNumbers) {
  auto t = CsvTable::parse("a\n1\n\n2\n", "t.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.line_of_row(1), 4);
}

TEST(Csv, NotANumberNamesFileLineColumnAndText) {
  auto t = CsvTable::parse("g,h\n1,2\n3,abc\n", "cells.csv");
  EXPECT_EQ(error_of([&] { t.numbers("h"); }), "cells.csv:3: column 'h': not a number 'abc'");
  EXPECT_EQ(error_of([&] { CsvTable::parse("h\n1.5x\n", "c.csv").numbers("h"); }),
            "c.csv:2: column 'h': not a number '1.5x'");
  EXPECT_EQ(error_of([&] { CsvTable::parse("h\n\"1\"\n", "c.csv").numbers("h"); }),
            "c.csv:2: column 'h': not a number '\"1\"'");
  EXPECT_EQ(error_of([&] { CsvTable::parse("h\n--1\n", "c.csv").numbers("h"); }),
            "c.csv:2: column 'h': not a number '--1'");
  EXPECT_EQ(error_of([&] { CsvTable::parse("h,g\n,1\n", "c.csv").numbers("h"); }),
            "c.csv:2: column 'h': not a number ''");
}

TEST(Csv, IntegersRejectFractions) {
  auto t = CsvTable::parse("order\n3\n4.5\n", "cells.csv");
  EXPECT_EQ(error_of([&] { t.integers("order"); }), "cells.csv:3: column 'order': not an integer '4.5'");
}

TEST(Csv, MissingColumnIsReportedOnTheHeaderLine) {
  auto t = CsvTable::parse("a,b\n1,2\n", "cells.csv");
  EXPECT_EQ(error_of([&] { t.numbers("h"); }), "cells.csv:1: missing column 'h'");
}

TEST(Csv, RowWithWrongFieldCountIsAnError) {
  EXPECT_EQ(error_of([] { CsvTable::parse("a,b\n1,2\n1,2,3\n", "x.csv"); }), "x.csv:3: expected 2 fields, found 3");
  EXPECT_EQ(error_of([] { CsvTable::parse("a,b\n1\n", "x.csv"); }), "x.csv:2: expected 2 fields, found 1");
}

TEST(Csv, HeaderProblemsAreErrors) {
  EXPECT_EQ(error_of([] { CsvTable::parse("", "e.csv"); }), "e.csv: empty file: no header line");
  EXPECT_EQ(error_of([] { CsvTable::parse("a,a\n", "d.csv"); }), "d.csv:1: duplicate column 'a'");
  EXPECT_EQ(error_of([] { CsvTable::parse("a,,b\n", "d.csv"); }), "d.csv:1: empty column name in header");
}

TEST(Csv, ReadsAFileAndReportsAMissingOne) {
  const auto path = std::filesystem::temp_directory_path() / ("cellstress_csv_test_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(path);
    out << "x,y\n1,2\n";
  }
  auto t = CsvTable::read(path.string());
  EXPECT_EQ(t.numbers("y"), (std::vector<double>{2}));
  EXPECT_EQ(t.source(), path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(error_of([&] { CsvTable::read(path.string()); }), path.string() + ": cannot open file");
}

TEST(Csv, ParseNumberRejectsGarbage) {
  double v = 0;
  EXPECT_TRUE(parse_number("+1.25", v));
  EXPECT_EQ(v, 1.25);
  EXPECT_FALSE(parse_number("", v));
  EXPECT_FALSE(parse_number("1,5", v));
  EXPECT_FALSE(parse_number("0x10", v));
  EXPECT_FALSE(parse_number("nanx", v));
}
