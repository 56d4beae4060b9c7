#pragma once
// write_cell_tables: the cellify output folder, format version 1
// (docs/cell-tables.md): cells.csv, discs.csv, cell_neighbours.csv and
// summary.json.
//
// Inputs: the packing, its decomposition, the output folder (created when
// missing). Each file is written atomically; summary.json comes last, so a
// folder with a summary.json is complete. Each number is written in the
// shortest form that reads back to the same double (at most 17 significant
// digits), NaN as `nan`, booleans as 0/1.
// Throws std::runtime_error naming the path when a file cannot be written.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::geometry {

void write_cell_tables(const io::Packing& packing, const CellDecomposition& decomposition,
                       const std::string& folder);

// The content of summary.json.
nlohmann::ordered_json cell_summary(const io::Packing& packing, const CellDecomposition& decomposition);

}  // namespace cellstress::geometry
