#pragma once
// The backbone embedded on the torus as a half-edge structure, and its faces
// (METHOD.md section 3).
//
// build_embedding: inputs are the number of discs, the contact edges and the
// ids of the edges to embed (the backbone). The k-th embedded edge gives
// half-edge 2k (i -> j) and 2k+1 (j -> i). Each disc's outgoing half-edges
// are sorted counterclockwise by the direction of their branch vectors
// (the reverse half-edge carries exactly the negated vector, so the rotation
// system is consistent). The order is decided exactly: a floating-point
// filter with a proven error bound decides almost every comparison, CGAL's
// exact Direction_2 comparison the rest. Throws std::invalid_argument when
// two half-edges leave a disc in the same direction (check_planarity
// reports that case first, with disc names).
//
// trace_faces: the faces of the rotation system (edges: the contact edges
// the embedding was built from). The successor of half-edge
// u -> v is the half-edge that precedes its twin v -> u in v's
// counterclockwise order, so every face lies to the left of its walk and an
// ordinary cell is walked counterclockwise (positive area). The image offset
// of the walk's current disc is accumulated along the way; a non-zero net
// offset marks a face that wraps around the torus (measure_cells also
// flags the clockwise walk around a backbone that does not wrap the box).

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cellstress/geometry/contact_network.hpp"

namespace cellstress::geometry {

struct Embedding {
  std::size_t n_discs = 0;
  std::vector<std::size_t> edge_ids;  // network edge of half-edges 2k and 2k+1
  std::vector<std::size_t> source;    // per half-edge
  // Rotation system, compressed by disc: the outgoing half-edges of disc g
  // are ring[ring_start[g] .. ring_start[g+1]), counterclockwise.
  std::vector<std::size_t> ring_start;
  std::vector<std::size_t> ring;
  std::vector<std::size_t> ccw_prev_of;  // per half-edge: ccw_prev

  std::size_t n_half_edges() const { return source.size(); }
  static std::size_t twin(std::size_t h) { return h ^ 1u; }
  std::size_t target(std::size_t h) const { return source[twin(h)]; }
  // The half-edge before h in the counterclockwise order around its source.
  std::size_t ccw_prev(std::size_t h) const { return ccw_prev_of[h]; }
  // The contact edge of half-edge h, and whether h runs from its j to its i.
  const ContactEdge& edge(const std::vector<ContactEdge>& edges, std::size_t h) const { return edges[edge_ids[h / 2]]; }
  static bool reversed(std::size_t h) { return (h & 1u) != 0; }
  // The target's image relative to the source.
  mechanics::Image shift(const std::vector<ContactEdge>& edges, std::size_t h) const {
    const ContactEdge& e = edge(edges, h);
    return reversed(h) ? -e.image : e.image;
  }
  // From the source centre to the target image centre.
  Eigen::Vector2d branch(const std::vector<ContactEdge>& edges, std::size_t h) const {
    const Eigen::Vector2d& b = edge(edges, h).branch;
    return reversed(h) ? Eigen::Vector2d(-b) : b;
  }
};

Embedding build_embedding(std::size_t n_discs, const std::vector<ContactEdge>& edges,
                          const std::vector<std::size_t>& edge_ids);

struct Faces {
  // Face f's boundary walk is walk[face_start[f] .. face_start[f+1]).
  std::vector<std::size_t> face_start;
  std::vector<std::size_t> walk;          // half-edges, face on the left
  std::vector<mechanics::Image> net_image;           // per face: accumulated offset, {0,0} if contractible
  std::vector<std::size_t> face_of;       // per half-edge
  // Per half-edge: the image of its source disc in the frame of its face's
  // walk (the walk starts at image {0,0}).
  std::vector<mechanics::Image> source_image;

  std::size_t n_faces() const { return net_image.size(); }
  // The cells on the two sides of embedded edge k (left of half-edges 2k
  // and 2k+1): the rows of cell_neighbours.csv.
  std::pair<std::size_t, std::size_t> cells_beside(std::size_t k) const { return {face_of[2 * k], face_of[2 * k + 1]}; }
};

Faces trace_faces(const Embedding& embedding, const std::vector<ContactEdge>& edges);

}  // namespace cellstress::geometry
