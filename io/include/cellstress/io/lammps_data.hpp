#pragma once
// The LAMMPS data file of a packing (read_data, atom_style sphere,
// dimension 2): the start state that the inputs of examples/lammps/ read.
//
// In: a packing (discs with radii, positions, velocities and spins; its
// box) and the disc density as mass per unit area. Out: a data file with
// one atom type, the box [0, lx) x [0, ly) x [-0.5, 0.5), an Atoms section
// (id type diameter density x y z) and a Velocities section (id vx vy vz
// wx wy wz, spin about z), every real with 17 significant digits. LAMMPS's
// read_data takes the density as mass per volume of the sphere of that
// diameter, so the density written is the one that gives each disc the mass
// area_density * pi r^2; fix nve/sphere's `disc` keyword then gives it the
// moment of inertia of a disc, m r^2 / 2. Contacts and metadata are not
// written (the data format has no place for them); `title` becomes the
// file's first line.

#include <ostream>
#include <string>

#include "cellstress/io/packing.hpp"

namespace cellstress::io {

// Throws std::invalid_argument for a packing the format cannot carry here
// (no discs, a box that is tilted, bounded or has walls, a disc without a
// positive radius, a title with a line break, an area density that is not
// positive).
void write_lammps_data(const Packing& packing, double area_density, const std::string& title, std::ostream& out);

// write_lammps_data into `path`, atomically (see write_file_atomically).
void save_lammps_data(const Packing& packing, double area_density, const std::string& title,
                      const std::string& path);

}  // namespace cellstress::io
