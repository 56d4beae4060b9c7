#pragma once
// The packing: what every stage exchanges. Plain data, no behaviour.
//
// Conventions (see data/FORMATS.md):
// - The box is the rectangle [0, lx) x [0, ly), periodic in both directions.
// - Disc centres are wrapped into the box.
// - A contact (i, j, image) joins disc i to the image of disc j displaced by
//   PeriodicBox(lx, ly).translation(image) = (sx * lx, sy * ly) for
//   image (sx, sy): its branch vector is
//       d = (x_j + sx * lx - x_i, y_j + sy * ly - y_i).
//   A disc touching its own image has i == j and image != (0, 0).
// - (fx, fy) is the total contact force (normal + tangential) exerted on
//   disc i by disc j. Compression makes it point from j towards i.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cellstress/mechanics/box.hpp"

namespace cellstress::io {

struct Disc {
  std::int64_t id = 0;  // user-visible, unique within a packing
  double x = 0, y = 0;  // centre, wrapped into the box
  double r = 0;         // radius, > 0
  double vx = 0, vy = 0, omega = 0;
  long line = 0;  // line of the input file that gave this disc (0: not from a file)
};

struct Contact {
  std::size_t i = 0, j = 0;  // indices into Packing::discs
  mechanics::Image image;    // periodic image of j
  double fx = 0, fy = 0;     // force on disc i from disc j
  bool has_point = false;    // whether (px, py) was given
  double px = 0, py = 0;     // contact point, unwrapped, next to disc i
  long line = 0;             // line of the input file that gave this contact (0: not from a file)
};

struct Packing {
  std::string source;  // file the packing was read from (for messages), "" if made in memory
  std::string contacts_source;  // file the contacts came from, when not `source`
  // XXH3-64 of the bytes of `source` and of `contacts_source` (io::content_hash),
  // set by read_packing_file: what tells one input from another.
  std::optional<std::uint64_t> source_hash, contacts_source_hash;
  double lx = 0, ly = 0;
  std::vector<Disc> discs;
  std::vector<Contact> contacts;
  bool has_velocities = false;
  bool has_forces = false;  // contacts carry measured forces (not derived from overlaps)
  // Free key/value records of how the packing was made: protocol, mu, seed,
  // program version, parameters. Order is kept as written.
  std::vector<std::pair<std::string, std::string>> metadata;
  // What a reader changed or noticed (discs wrapped into the box, ...),
  // for the user's summary.
  std::vector<std::string> notes;
};

// The metadata value for key, or nullptr.
const std::string* find_metadata(const Packing& packing, const std::string& key);

}  // namespace cellstress::io
