#pragma once
// A plain CSV of discs, as experiments give them (specified in
// data/FORMATS.md, "CSV of discs"):
//   # cellstress box XLO XHI YLO YHI      optional: the box (bounded)
//   # cellstress walls FACE...            optional: walls on its faces
//   id,x,y,r[,mass][,bx,by]               header, columns in any order
//   1,0.5,0.5,0.5                         one row per disc
// and, optionally, a second CSV of contacts, i,j,fx,fy (the force on disc
// i from disc j, or from the wall on face j).
//
// Inputs: the two streams and their names (for messages). Output: a
// Packing whose box is bounded in x and y; without a box line it is the
// bounding box of the discs, each side at the extreme disc edge, open (no
// walls). The box is shifted to start at the origin. Errors are
// InputError naming the file and line.

#include <istream>
#include <string>

#include "cellstress/io/lammps_dump.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::io {

// The contact mapping a CSV of contacts gets when none is given (the
// mapping of read_packing_file's options is the LAMMPS default).
inline constexpr const char* default_csv_contact_columns = "i=i,j=j,fx=fx,fy=fy";

// Reads the discs. Columns id, x, y, r are required; mass (> 0) and bx, by
// (a body force, both or neither) are optional; other columns are ignored
// and named in a note, but fx, fy are refused (a net force per disc is not
// a contact list: give the contacts in their own CSV).
Packing read_csv_discs(std::istream& in, const std::string& name);

// Reads the contacts of `packing` from a CSV whose columns `columns` maps
// (parse_contact_columns; dx, dy are refused: the box has no images).
// Each row is a contact of disc i with disc j, or, when the j field names
// a face (xlo, xhi, ylo, yhi) with a wall, a wall contact; the force is on
// i, or on j (disc or wall) when force_on is ForceOn::j (then negated). Sets has_forces and contacts_source, and has_wall_forces when a row
// names a wall (the file then lists every wall contact).
void read_csv_contacts(std::istream& in, const std::string& name, const ContactColumns& columns, ForceOn force_on,
                       Packing& packing);

}  // namespace cellstress::io
