#pragma once
// write_svg: a picture of a decomposed packing as plain SVG: cells filled by
// order or by stress ratio h (with a legend), backbone contacts, discs
// (rattlers in grey). Cells, discs and contacts that cross the periodic
// boundary are drawn at every image that shows inside the box (a
// parallelogram when tilted), clipped to it.
//
// Inputs: packing, decomposition, output path, what the fill shows.
// The file is written atomically; std::runtime_error names the path on
// failure.

#include <string>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::geometry {

enum class SvgFill { order, h };

void write_svg(const io::Packing& packing, const CellDecomposition& decomposition, const std::string& path,
               SvgFill fill);

}  // namespace cellstress::geometry
