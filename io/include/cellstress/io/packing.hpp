#pragma once
// The packing: what every stage exchanges. Plain data, no behaviour.
//
// Conventions (see data/FORMATS.md):
// - The box (mechanics::Box) is spanned by (lx, 0) and (xy, ly) from the
//   origin; each direction is periodic or bounded.
// - Disc centres are wrapped into the box along its periodic directions
//   and lie in [0, l] along its bounded ones.
// - A contact (i, j, image) joins disc i to the image of disc j displaced by
//   box.translation(image) = sx (lx, 0) + sy (xy, ly) for image (sx, sy):
//   its branch vector is
//       d = (x_j + sx * lx + sy * xy - x_i, y_j + sy * ly - y_i).
//   A disc touching its own image has i == j and image != (0, 0). Along a
//   bounded direction only image 0 exists.
// - (fx, fy) is the total contact force (normal + tangential) exerted on
//   disc i by disc j. Compression makes it point from j towards i.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellstress/mechanics/box.hpp"

namespace cellstress::io {

struct Disc {
  std::int64_t id = 0;  // user-visible, unique within a packing
  double x = 0, y = 0;  // centre, in the box
  double r = 0;         // radius, > 0
  double vx = 0, vy = 0, omega = 0;
  long line = 0;  // line of the input file that gave this disc (0: not from a file)
  double mass = 0;  // 0 where the input gives none (a body force from gravity then needs a density)
};

struct Contact {
  std::size_t i = 0, j = 0;  // indices into Packing::discs
  mechanics::Image image;    // periodic image of j
  double fx = 0, fy = 0;     // force on disc i from disc j
  bool has_point = false;    // whether (px, py) was given
  double px = 0, py = 0;     // contact point, unwrapped, next to disc i
  long line = 0;             // line of the input file that gave this contact (0: not from a file)
};

// A flat wall on a face of the box (METHOD.md section 8); the face must be
// along a bounded direction. Its line is the face's; its normal points
// into the box.
enum class BoxFace { xlo, xhi, ylo, yhi };

struct Wall {
  BoxFace face = BoxFace::ylo;
  long line = 0;  // line of the input file that gave this wall (0: implied by the box)
};

// A disc touching a wall, at its touching point (the centre moved by r
// against the wall's inward normal).
struct WallContact {
  std::size_t disc = 0;    // index into Packing::discs
  std::size_t wall = 0;    // index into Packing::walls
  double fx = 0, fy = 0;   // force of the wall on the disc
  long line = 0;           // line of the input file that gave this contact (0: not from a file)
};

struct Packing {
  std::string source;  // file the packing was read from (for messages), "" if made in memory
  std::string contacts_source;  // file the contacts came from, when not `source`
  // XXH3-64 of the bytes of `source` and of `contacts_source` (io::content_hash),
  // set by read_packing_file: what tells one input from another.
  std::optional<std::uint64_t> source_hash, contacts_source_hash;
  mechanics::Box box;
  std::vector<Disc> discs;
  std::vector<Contact> contacts;
  std::vector<Wall> walls;
  // Wall contacts with their forces, when the input lists them
  // (has_wall_forces); otherwise geometry finds them from overlaps or from
  // each wall-touching disc's balance.
  std::vector<WallContact> wall_contacts;
  bool has_wall_forces = false;
  // A force on each disc's centre besides its contacts (gravity m g, an
  // external field), one per disc; empty when there is none.
  std::vector<mechanics::Vector2> body_forces;
  bool has_velocities = false;
  bool has_forces = false;  // contacts carry measured forces (not derived from overlaps)
  // Free key/value records of how the packing was made: protocol, mu, seed,
  // program version, parameters. Order is kept as written.
  std::vector<std::pair<std::string, std::string>> metadata;
  // What a reader changed or noticed (discs wrapped into the box, ...),
  // for the user's summary.
  std::vector<std::string> notes;
};

// The signed distance of the point (x, y) from the line of `face` (x = 0,
// x = lx, y = 0 or y = ly), positive on the box's side: a wall's distance
// to a disc centre, for the readers' checks and for geometry's wall contacts.
double distance_inside(const mechanics::Box& box, BoxFace face, double x, double y);

// "xlo", "xhi", "ylo", "yhi": a face's name in every format and message.
const char* face_name(BoxFace face);
// The face of that name, or nullopt.
std::optional<BoxFace> face_named(std::string_view name);

// The metadata value for key, or nullptr.
const std::string* find_metadata(const Packing& packing, const std::string& key);

}  // namespace cellstress::io
