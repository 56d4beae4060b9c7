#pragma once
// analyse_packing: the whole geometry layer in one call.
//
// Input: a packing and the options.
// Output: the contact network, backbone, embedding, faces and all measures.
// Stages: build_contact_network, mechanics::find_backbone, check_planarity,
// build_embedding + trace_faces, measure_cells.
// Throws io::InputError for bad input (a bad listed contact, crossing
// contacts, an empty backbone), naming the file and, where one applies, the
// line.

#include <string>
#include <vector>

#include "cellstress/geometry/contact_network.hpp"
#include "cellstress/geometry/embedding.hpp"
#include "cellstress/geometry/measure_cells.hpp"
#include "cellstress/geometry/options.hpp"
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"

namespace cellstress::geometry {

struct CellDecomposition {
  Options options;
  ContactNetwork network;
  mechanics::Backbone backbone;
  Embedding embedding;
  Faces faces;
  Measures measures;
  std::vector<std::string> notes;  // the packing's notes and what this analysis adds
};

CellDecomposition analyse_packing(const io::Packing& packing, const Options& options);

// The indices of the discs on cell's boundary walk, in walk order.
std::vector<std::size_t> boundary_discs(const CellDecomposition& decomposition, std::size_t cell);

}  // namespace cellstress::geometry
