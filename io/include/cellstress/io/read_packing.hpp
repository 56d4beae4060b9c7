#pragma once
// One entry point for every packing file a program accepts: a native
// packing or a LAMMPS atom dump (with, optionally, a local dump of contacts).

#include <string>
#include <vector>

#include "cellstress/io/lammps_dump.hpp"
#include "cellstress/io/packing.hpp"

namespace cellstress::io {

struct ReadOptions {
  std::string contacts_path;                              // LAMMPS local dump of contacts (only with a LAMMPS atom dump)
  std::string contact_columns = default_contact_columns;  // see parse_contact_columns
  ForceOn force_on = ForceOn::i;
  // Fix ids of `fix ID ... wall/gran ... contacts` whose per-atom wall
  // contacts a LAMMPS atom dump holds (see read_lammps_atom_dump).
  std::vector<std::string> wall_contact_fixes;
  FixedFaces fixed_faces = FixedFaces::walls;  // LAMMPS f faces: walls or open
};

// Opens `path` and recognises its format by the first line: native
// ("cellstress-packing VERSION") or a LAMMPS dump ("ITEM: ..."). Reads it,
// then the contacts file if options.contacts_path is set, and records each
// file's content hash (Packing::source_hash, contacts_source_hash). Throws
// InputError for unreadable files, unknown formats, bad contact columns
// (naming the contacts file) and every problem the readers find.
Packing read_packing_file(const std::string& path, const ReadOptions& options);

}  // namespace cellstress::io
