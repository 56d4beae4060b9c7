#pragma once
// Walls and body forces of a packing, and the plane graph the cells are the
// faces of (METHOD.md section 8).
//
// body_forces: the force on each disc's centre besides its contacts: the
// packing's own (Packing::body_forces) plus m g for options.gravity, m the
// disc's mass or else options.density * pi r^2. Empty when there is none.
//
// find_wall_contacts: every disc touching a wall, at its touching point (the
// centre moved by r against the wall's inward normal), with the wall's force
// on it: listed (the packing lists them, Packing::has_wall_forces, and the
// disc contacts are listed too), from the overlap r - (distance of the
// centre from the wall) with the contact law of the disc contacts (contacts
// from overlaps; a wall is a disc of infinite radius, R = r), or from each
// wall-touching disc's balance (listed disc contacts without wall forces: the
// force that closes the disc's balance with its contacts and body force, at
// its touching point; a disc touching two walls gets the two normal forces
// that close it). A disc touches a wall when its gap to it is at most the gap
// tolerance. Throws io::InputError (file and line) for a wall on a periodic
// side or given twice, a listed wall contact naming a missing disc or wall,
// given twice, or on a disc farther from the wall than the tolerance, and
// for a disc touching three walls (a box narrower than the disc) by balance.
//
// find_backbone_with_walls: mechanics::find_backbone with each wall as one
// more vertex that is never removed: a wall contact counts as a contact of its
// disc (in z and for the rattler threshold), and discs joined through a wall
// are connected.
//
// plane_graph: the graph whose faces are the cells. Vertices: the discs,
// then one vertex per backbone wall contact at its touching point, and one
// per box corner where two walls meet. Edges: the contacts (as given), one
// edge from each disc to its touching point carrying the wall force, and
// along each wall the segments between consecutive vertices sorted along it
// (no force); along a periodic direction a wall's chain closes on itself
// through the next image. Walls that no backbone disc touches are left out
// (their corners too), so that the graph is connected.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "cellstress/geometry/contact_network.hpp"
#include "cellstress/geometry/options.hpp"
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"

namespace cellstress::geometry {

std::vector<Eigen::Vector2d> body_forces(const io::Packing& packing, const Options& options);

// Where the wall forces came from (summary.json "wall_forces").
enum class WallForces { none, listed, overlap, balance };

struct WallContactEdge {
  std::size_t disc = 0, wall = 0;  // indices into Packing::discs and Packing::walls
  Eigen::Vector2d point{0, 0};     // the touching point
  Eigen::Vector2d force{0, 0};     // of the wall on the disc
  double overlap = 0;              // r - distance of the centre from the wall; negative for a small gap
  long line = 0;                   // input line of a listed wall contact, 0 otherwise
};

struct WallContacts {
  std::vector<WallContactEdge> contacts;
  WallForces forces = WallForces::none;
  std::size_t n_nonrepulsive_dropped = 0;  // listed or balancing wall forces that pull, left out
};

// The inward unit normal of a wall on `face` (its distance from a point:
// io::distance_inside).
Eigen::Vector2d inward_normal(io::BoxFace face);

WallContacts find_wall_contacts(const io::Packing& packing, const ContactNetwork& network,
                                const std::vector<Eigen::Vector2d>& body, const Options& options);

struct BackboneWithWalls {
  mechanics::Backbone backbone;         // discs and disc contacts only
  std::vector<std::size_t> wall_edges;  // indices of the wall contacts of backbone discs, ascending
};

BackboneWithWalls find_backbone_with_walls(const io::Packing& packing, const ContactNetwork& network,
                                           const WallContacts& walls, int min_contacts);

struct PlaneGraph {
  std::size_t n_discs = 0;
  std::vector<Eigen::Vector2d> wall_vertices;  // the position of vertex n_discs + k
  // The edges (edges()) when the graph has wall vertices: the contacts, then
  // the disc-to-wall edges (i the disc, j its touching point, force the
  // wall's on the disc), then the wall segments (force 0). Empty otherwise.
  std::vector<ContactEdge> edges_with_walls;
  std::size_t first_wall_edge = 0, first_segment = 0;
  std::vector<std::size_t> embedded;  // the edges to embed: backbone contacts, then every wall edge

  // The graph's edges, indexed as embedded and the Embedding index them:
  // without walls the network's own (network: the one plane_graph was given),
  // which a copy would only repeat, at 7 MB per 1e5 contacts.
  const std::vector<ContactEdge>& edges(const ContactNetwork& network) const {
    return wall_vertices.empty() ? network.edges : edges_with_walls;
  }
  bool is_wall_vertex(std::size_t v) const { return v >= n_discs; }
  bool is_segment(std::size_t edge) const { return edge >= first_segment; }
  bool is_wall_edge(std::size_t edge) const { return edge >= first_wall_edge && edge < first_segment; }
  // The embedded edges that the planarity check must test: all but the wall
  // segments. A wall segment lies on the box's boundary and every other edge
  // inside the box (disc centres are inside, the box is convex), meeting the
  // boundary only at a touching point, which is a vertex of the wall's
  // chain; consecutive vertices along one wall never overlap. Leaving them
  // out matters: one long segment (a wall few discs touch) would widen the
  // check's grid cells to its length and make the check quadratic.
  std::vector<std::size_t> edges_to_check() const;
};

// wall_edges: BackboneWithWalls::wall_edges (indices into walls.contacts).
PlaneGraph plane_graph(const io::Packing& packing, const ContactNetwork& network, const mechanics::Backbone& backbone,
                       const std::vector<std::size_t>& wall_edges, const WallContacts& walls);

}  // namespace cellstress::geometry
