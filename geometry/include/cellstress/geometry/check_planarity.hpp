#pragma once
// check_planarity: verifies that the backbone, drawn on the torus with
// straight segments along the branch vectors, is a plane graph
// (METHOD.md section 3).
//
// Inputs: packing (positions, box), the edges and the indices of the edges
// to check (the backbone contacts, and a bounded packing's wall edges).
// Every segment is placed at each periodic image that may meet the box
// (chosen from fractional coordinates, so a tilted box is no special case);
// candidate pairs (overlapping bounding boxes) come from a uniform grid, in
// linear time, and are decided with exact predicates
// (Exact_predicates_inexact_constructions_kernel). Two segments may
// meet only at a shared end (same disc at the same image), and there only if
// they leave it in different directions. Anything else, collinear overlap
// included, throws io::InputError naming the discs of both contacts.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "cellstress/geometry/contact_network.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::geometry {

// wall_vertices: the positions of the vertices numbered from the number of
// discs on (PlaneGraph::wall_vertices), for a bounded packing's wall edges.
void check_planarity(const io::Packing& packing, const std::vector<ContactEdge>& edges,
                     const std::vector<std::size_t>& edge_ids, const std::vector<Eigen::Vector2d>& wall_vertices = {});

}  // namespace cellstress::geometry
