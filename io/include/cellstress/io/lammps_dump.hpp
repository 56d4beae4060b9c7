#pragma once
// Readers for LAMMPS/LIGGGHTS text dumps (see data/FORMATS.md and
// data/lammps/README.md for a recipe that produces what they read):
// - an atom dump (`dump custom`) gives the discs and the box;
// - a local dump of contacts (`dump local`, with compute pair/local and
//   compute property/local patom1 patom2) gives the contacts and forces.

#include <istream>
#include <string>
#include <vector>

#include "cellstress/io/packing.hpp"

namespace cellstress::io {

// Which atom of a local-dump row the force columns act on.
enum class ForceOn { i, j };

// Mapping of ITEM: ENTRIES columns. i and j are column names (the two atom
// ids); fx, fy, dx, dy are signed sums of column names such as
// "c_pl[1]+c_pl[3]" or "-c_f[1]". dx, dy (optional, both or neither) are
// the branch vector from atom i to atom j; they pick the periodic image
// (needed only in boxes so small that a pair overlaps through several
// images). Empty when not mapped.
struct ContactColumns {
  std::string i, j, fx, fy, dx, dy;
};

// The mapping for the recipe of data/lammps/README.md: total force on i is
// the normal part (pair/local fx fy) plus the tangential part (p1 p2).
inline constexpr const char* default_contact_columns = "i=c_pa[1],j=c_pa[2],fx=c_pl[1]+c_pl[3],fy=c_pl[2]+c_pl[4]";

// Parses "i=COL,j=COL,fx=EXPR,fy=EXPR[,dx=EXPR,dy=EXPR]" (blanks around
// names allowed). Throws std::invalid_argument naming what is wrong.
ContactColumns parse_contact_columns(const std::string& spec);

// What a face with boundary flag f is: LAMMPS's f only fixes the box there
// (atoms crossing it are lost); the walls of a granular run sit on such
// faces (`fix wall/gran`), so a wall is the default. `open` reads a run
// whose f faces carry no wall (a free cluster in a fixed box).
enum class FixedFaces { walls, open };

// Reads the LAST snapshot of an atom dump (the state at the end of a run;
// earlier snapshots are checked, then dropped). Columns are matched by
// name on the ITEM: ATOMS line: id; x from x, xu, xs or xsu (the first
// present, scaled ones converted, x = xlo + xs lx + ys xy), y likewise;
// radius, or diameter/2; optional vx vy (velocities), omegaz (spin) and
// mass. The box keeps its boundary flags: pp periodic, f s m bounded, a
// wall on every f face (where `fix wall/gran` walls sit; none with
// FixedFaces::open), s and m faces open and moved out to the outermost centre if atoms lie beyond them. A
// triclinic box (ITEM: BOX BOUNDS xy xz yz ...) keeps its tilt xy, with
// xz = yz = 0. The box is shifted to start at the origin and every disc
// wrapped in along its periodic directions. For each fix ID of
// `wall_contact_fixes` (a `fix ID ... wall/gran ... contacts`, dumped as
// f_ID[1] to f_ID[8]) the atoms it flags in contact become wall contacts
// with their forces (has_wall_forces), on the wall their contact point
// lies on. Metadata gets lammps_timestep. No contacts, has_forces false.
// Throws InputError(name, line, message), also for a disc crossing a wall
// or outside the box along a bounded direction and a wall contact whose
// disc does not touch its wall.
Packing read_lammps_atom_dump(std::istream& in, const std::string& name,
                              const std::vector<std::string>& wall_contact_fixes = {},
                              FixedFaces fixed_faces = FixedFaces::walls);

// Reads the contacts of `packing` from a local dump. The snapshot used is
// the last one whose timestep equals the packing's lammps_timestep
// metadata (the last snapshot when the packing has none); its box must
// match the packing's (boundary flags, tilt, and lengths along periodic
// directions). Each row gives a contact between atoms i and j with
// force (fx, fy) on i from j, or on j from i when force_on is ForceOn::j
// (then negated). The periodic image (0 along a bounded direction) is the
// one whose branch vector is closest to (dx, dy) when those are mapped. Otherwise: for two atoms the
// minimum image (an error if they overlap through several images); for an
// atom paired with itself the one image it overlaps, on the side where the
// normal force is repulsive (an error if it overlaps several). Rows
// whose force is exactly zero (pairs within the cutoff, not touching) are
// skipped and counted in a note. Replaces packing.contacts, sets
// has_forces and contacts_source. Throws InputError(name, line, message),
// e.g. for unknown atom ids or a column of `columns` not in the dump.
void read_lammps_contact_dump(std::istream& in, const std::string& name, const ContactColumns& columns,
                              ForceOn force_on, Packing& packing);

}  // namespace cellstress::io
