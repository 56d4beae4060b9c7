#pragma once
// write_cell_tables: the cellify output folder (format: docs/cell-tables.md,
// written by io::write_cell_tables): cells.csv, discs.csv,
// cell_neighbours.csv and summary.json from a packing and its decomposition.
//
// Inputs: the packing, its decomposition, the output folder (created when
// missing). This file turns the decomposition into the format's rows (the
// chosen shape and stress of each cell, the disc stresses, the cells beside
// each contact edge) and its summary; io writes them.
// Throws std::runtime_error naming the path when a file cannot be written.
// cell_tables_source gives the same rows and summary without writing them
// (the Python module fills its arrays from it).

#include <string>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/cell_tables.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::geometry {

void write_cell_tables(const io::Packing& packing, const CellDecomposition& decomposition,
                       const std::string& folder);

// The rows and summary write_cell_tables writes. The row sources refer to
// `packing` and `decomposition`, which must outlive them.
io::CellTablesSource cell_tables_source(const io::Packing& packing, const CellDecomposition& decomposition);

// The content of summary.json.
io::CellSummary cell_summary(const io::Packing& packing, const CellDecomposition& decomposition);

}  // namespace cellstress::geometry
