// Fuzzes the cell-table readers (io/cell_tables.hpp): the input is read as
// summary.json when it starts with '{', else as the table its header's
// first column names (discs.csv, cell_neighbours.csv, or cells.csv). Any
// input must either parse or throw InputError; what parses must survive
// write -> read unchanged.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cellstress/io/cell_tables.hpp"
#include "cellstress/io/input_error.hpp"

using namespace cellstress::io;

namespace {

template <class Parse, class Text>
void round_trip(const std::string& input, Parse parse, Text text) {
  std::string first;
  try {
    first = text(parse(input));
  } catch (const InputError&) {
    return;
  }
  if (text(parse(first)) != first) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  if (input.rfind('{', 0) == 0) {
    round_trip(input, [](const std::string& t) { return parse_cell_summary(t, "summary.json"); },
               [](const CellSummary& s) { return cell_summary_text(s); });
  } else if (input.rfind("disc,", 0) == 0) {
    round_trip(input, [](const std::string& t) { return parse_discs_csv(t, "discs.csv"); },
               [](const std::vector<DiscRow>& rows) { return discs_csv_text(rows); });
  } else if (input.rfind("cell_a,", 0) == 0) {
    round_trip(input, [](const std::string& t) { return parse_cell_neighbours_csv(t, "cell_neighbours.csv"); },
               [](const std::vector<NeighbourRow>& rows) { return cell_neighbours_csv_text(rows); });
  } else {
    round_trip(input, [](const std::string& t) { return parse_cells_csv(t, "cells.csv"); },
               [](const std::vector<CellRow>& rows) { return cells_csv_text(rows); });
  }
  return 0;
}
