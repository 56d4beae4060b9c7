// Fuzzes read_lammps_atom_dump (with the wall contacts of a fix "w"
// dumped as f_w[1..8] when the input has them, and the f faces read as
// open when the input ends in a blank): any input must either
// parse or throw InputError, and what parses must be a valid packing:
// centres in the box (in the parallelogram when it is tilted, in [0, l]
// along a bounded direction), walls on bounded faces, wall contacts
// naming existing discs and walls.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "cellstress/io/input_error.hpp"
#include "cellstress/io/lammps_dump.hpp"

using namespace cellstress::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  try {
    const bool has_wall_columns = text.find("f_w[") != std::string::npos;
    const FixedFaces fixed_faces = !text.empty() && text.back() == ' ' ? FixedFaces::open : FixedFaces::walls;
    const Packing packing = read_lammps_atom_dump(
        in, "fuzz", has_wall_columns ? std::vector<std::string>{"w"} : std::vector<std::string>{}, fixed_faces);
    if (fixed_faces == FixedFaces::open && !packing.walls.empty()) std::abort();
    const cellstress::mechanics::Box& box = packing.box;
    if (!(box.lx() > 0 && box.ly() > 0) || !std::isfinite(box.lx()) || !std::isfinite(box.ly()) || !std::isfinite(box.xy()))
      std::abort();
    for (const Disc& disc : packing.discs) {
      const cellstress::mechanics::Vector2 f = box.fractional({disc.x, disc.y});
      const bool x_inside = box.periodic_x() ? f.x >= 0 && f.x < box.lx() : f.x >= 0 && f.x <= box.lx();
      const bool y_inside = box.periodic_y() ? f.y >= 0 && f.y < box.ly() : f.y >= 0 && f.y <= box.ly();
      if (!(x_inside && y_inside && disc.r > 0)) std::abort();
    }
    for (const Wall& wall : packing.walls) {
      const bool along_x = wall.face == BoxFace::xlo || wall.face == BoxFace::xhi;
      if (along_x ? box.periodic_x() : box.periodic_y()) std::abort();
    }
    for (const WallContact& contact : packing.wall_contacts)
      if (contact.disc >= packing.discs.size() || contact.wall >= packing.walls.size()) std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
