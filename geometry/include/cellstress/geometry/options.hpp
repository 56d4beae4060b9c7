#pragma once
// Options: every choice METHOD.md leaves open, with its documented default.

#include <optional>

#include "cellstress/mechanics/box.hpp"
#include "cellstress/mechanics/overlap_force.hpp"

namespace cellstress::geometry {

// Which tensor is a cell's stress (METHOD.md section 4).
enum class CellStress {
  discs,     // area-weighted mean of the disc stresses around the cell (default)
  boundary,  // from the cell's own boundary contacts, divided by V^c
};

// How a disc met twice on a cell's boundary counts in the `discs` cell stress.
enum class DiscWeighting {
  distinct,       // once (default)
  per_occurrence  // once per occurrence on the boundary walk
};

// Which ellipse gives a cell's shape (METHOD.md section 5).
enum class CellShape {
  centres,   // second moments of the polygon through the boundary disc centres (default)
  contacts,  // second moments of the polygon through the boundary contact points
  conic,     // least-squares ellipse through the boundary contact points (conic_ellipse);
             // the centres ellipse where that fails (fewer than 5 points, not an ellipse)
};

struct Options {
  // Contacts from overlaps (the force of contact_law with stiffness kn along
  // the line of centres, mechanics/overlap_force.hpp) instead of the listed
  // contacts. Used as well whenever the packing carries no forces; kn is
  // then required (there is no stiffness to assume: the stresses scale with it).
  bool contacts_from_overlaps = false;
  std::optional<double> kn;
  mechanics::OverlapLaw contact_law = mechanics::OverlapLaw::linear;
  // A listed contact whose gap |d| - (ri + rj) exceeds this is an error;
  // smaller gaps are accepted and counted. Unset: 1e-3 * mean radius.
  std::optional<double> gap_tolerance;
  // A uniform field g on every disc (METHOD.md 8): the body force m g at its
  // centre, m the disc's mass or, where the packing gives none, density *
  // pi r^2 (required then). Added to the packing's own body forces.
  std::optional<mechanics::Vector2> gravity;
  std::optional<double> density;
  // Discs with fewer contacts are removed repeatedly (self-contact counts 2;
  // a wall contact counts 1).
  int rattler_threshold = 2;
  CellStress cell_stress = CellStress::discs;
  DiscWeighting disc_weighting = DiscWeighting::distinct;
  CellShape cell_shape = CellShape::centres;
  // Listed forces that leave a backbone disc unbalanced (max_net_force_ratio_limit,
  // analyse_packing.hpp) are an error unless this is set: a packing not in
  // static equilibrium on purpose, such as a snapshot of a flowing system.
  bool accept_unbalanced = false;
  // Print one progress line per stage to stderr.
  bool show_progress = false;
};

}  // namespace cellstress::geometry
