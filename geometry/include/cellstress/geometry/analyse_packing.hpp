#pragma once
// analyse_packing: the whole geometry layer in one call.
//
// Input: a packing and the options.
// Output: the contact network, backbone, embedding, faces and all measures.
// Stages: build_contact_network, body_forces and find_wall_contacts,
// find_backbone_with_walls, plane_graph, check_planarity, build_embedding +
// trace_faces, measure_cells.
// Throws io::InputError for bad input (a bad listed contact, crossing
// contacts, an empty backbone, listed forces that do not balance), naming
// the file and, where one applies, the line.
//
// Force balance: with listed contacts, a backbone disc whose net contact
// force exceeds max_net_force_ratio_limit times the mean backbone contact
// force is an error naming the worst disc and the likely causes, unless
// options.accept_unbalanced (then a note). The limit is far above the
// round-off of forces written with 6 significant digits (about 1e-5) and
// far below what a wrong force mapping gives (of order 1). Forces from
// overlaps are not checked: one kn on the overlaps of given positions is a
// model, not a measured equilibrium.

#include <string>
#include <vector>

#include "cellstress/geometry/contact_network.hpp"
#include "cellstress/geometry/embedding.hpp"
#include "cellstress/geometry/measure_cells.hpp"
#include "cellstress/geometry/options.hpp"
#include "cellstress/geometry/walls.hpp"
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"

namespace cellstress::geometry {

inline constexpr double max_net_force_ratio_limit = 1e-3;

// What the force-balance check found (summary.json "force_balance").
enum class ForceBalance {
  balanced,             // listed forces, within the limit
  accepted_unbalanced,  // listed forces beyond the limit, accepted by options.accept_unbalanced
  not_checked,          // contacts from overlaps
};

struct CellDecomposition {
  Options options;
  ContactNetwork network;
  std::vector<Eigen::Vector2d> body;  // body force per disc (walls.hpp), empty: none
  WallContacts walls;
  mechanics::Backbone backbone;       // wall contacts count in z
  PlaneGraph graph;                   // what is embedded: contacts, and walls as vertices and edges
  Embedding embedding;
  Faces faces;
  Measures measures;
  ForceBalance force_balance = ForceBalance::not_checked;
  std::vector<std::string> notes;  // the packing's notes and what this analysis adds
};

CellDecomposition analyse_packing(const io::Packing& packing, const Options& options);

// The indices of the discs on cell's boundary walk, in walk order (wall
// vertices left out).
std::vector<std::size_t> boundary_discs(const CellDecomposition& decomposition, std::size_t cell);

}  // namespace cellstress::geometry
