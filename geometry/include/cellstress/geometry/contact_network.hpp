#pragma once
// build_contact_network: the contacts of a packing as edges of a graph on
// the torus (METHOD.md section 2).
//
// Inputs: packing (discs wrapped into the box), options (contact source,
// kn, gap tolerance).
// Output: one ContactEdge per contact. With listed contacts (the packing has
// forces and options.contacts_from_overlaps is false) each listed contact is
// validated and kept when its normal force is repulsive; otherwise every
// overlapping pair, at every periodic image, is found with a cell grid in
// O(N) (mechanics::CellGrid) and gets the force of options.contact_law
// along the line of centres (mechanics/overlap_force.hpp), with the stiffness
// options.kn or else the packing's `meta kn`; a packing with neither is an
// io::InputError.
// Throws io::InputError (file and line of the contact) for a contact naming
// a missing disc, a disc in contact with itself at the same image, coincident
// centres, a contact listed twice, or a gap beyond the tolerance; and for
// contacts from overlaps whose search would test more than
// max_overlap_search_visits pairs (a disc far larger than the others makes
// the grid's cells wide: naming the largest disc and its line), instead of
// running for hours.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "cellstress/geometry/options.hpp"
#include "cellstress/io/packing.hpp"
#include "cellstress/mechanics/backbone.hpp"
#include "cellstress/mechanics/box.hpp"

namespace cellstress::geometry {

// About 100 s of search (1e9 visits a second). A jammed packing visits 10
// to 30 pairs per disc: only a disc far larger than the others comes near
// the limit (one disc 0.6 box lengths in radius among 65,000 others).
inline constexpr double max_overlap_search_visits = 1e11;

struct ContactEdge {
  std::size_t i = 0, j = 0;  // disc indices; i == j for a disc touching its own image
  mechanics::Image image;    // j's image: branch = x_j + box.translation(image) - x_i
  Eigen::Vector2d branch{0, 0};  // from the centre of i to the centre of j's image
  Eigen::Vector2d force{0, 0};   // on i from j (compression: along -branch)
  double overlap = 0;            // ri + rj - |branch|; negative for a small gap
  long line = 0;                 // input line of a listed contact, 0 otherwise
};

struct ContactNetwork {
  std::vector<ContactEdge> edges;
  bool from_overlaps = false;
  double kn = 0;                         // with from_overlaps: the stiffness used
  std::size_t n_small_gaps = 0;          // listed contacts accepted with a gap > 0
  std::size_t n_nonrepulsive_dropped = 0;  // listed contacts with fn <= 0, left out
  double gap_tolerance = 0;              // the tolerance applied
};

ContactNetwork build_contact_network(const io::Packing& packing, const Options& options);

// The largest gap accepted in a listed contact (disc or wall): the option,
// else 1e-3 times the mean radius.
double gap_tolerance(const io::Packing& packing, const Options& options);

// The discs of every edge, in edge order: the contacts find_backbone takes.
std::vector<mechanics::DiscPair> disc_pairs(const std::vector<ContactEdge>& edges);

// The file a contact came from, for messages.
const std::string& contacts_file(const io::Packing& packing);

}  // namespace cellstress::geometry
