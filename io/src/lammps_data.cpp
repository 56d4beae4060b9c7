#include "cellstress/io/lammps_data.hpp"

#include <cmath>
#include <stdexcept>

#include "cellstress/io/atomic_file.hpp"

namespace cellstress::io {

void write_lammps_data(const Packing& packing, double area_density, const std::string& title, std::ostream& out) {
  if (packing.discs.empty()) throw std::invalid_argument("a LAMMPS data file needs at least one disc");
  if (!(area_density > 0)) throw std::invalid_argument("the disc density must be positive");
  if (!packing.box.fully_periodic() || packing.box.tilted() || !packing.walls.empty())
    throw std::invalid_argument("a LAMMPS data file of a start state needs a rectangular box periodic in x and y");
  if (title.find_first_of("\r\n") != std::string::npos)
    throw std::invalid_argument("the title of a LAMMPS data file must be one line");
  for (const Disc& d : packing.discs)
    if (!(d.r > 0)) throw std::invalid_argument("disc " + std::to_string(d.id) + " has no positive radius");
  out.precision(17);
  out << title << "\n\n"
      << packing.discs.size() << " atoms\n1 atom types\n\n"
      << "0 " << packing.box.lx() << " xlo xhi\n0 " << packing.box.ly() << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  // read_data: mass = density * (4/3) pi r^3; the disc's mass is area_density * pi r^2.
  for (const Disc& d : packing.discs)
    out << d.id << " 1 " << 2 * d.r << " " << 3 * area_density / (4 * d.r) << " " << d.x << " " << d.y << " 0\n";
  out << "\nVelocities\n\n";
  for (const Disc& d : packing.discs) out << d.id << " " << d.vx << " " << d.vy << " 0 0 0 " << d.omega << "\n";
}

void save_lammps_data(const Packing& packing, double area_density, const std::string& title,
                      const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_lammps_data(packing, area_density, title, out); });
}

}  // namespace cellstress::io
