#pragma once
// The native packing format "cellstress-packing 1" and "2" (specified in
// data/FORMATS.md): a versioned text file with metadata, the box, the discs
// and, optionally, the contacts with their forces. Version 2 adds the
// boundary (periodic or bounded per direction), the tilt, walls, wall
// contacts with their forces, and per-disc mass and body force.

#include <istream>
#include <ostream>
#include <string>

#include "cellstress/io/packing.hpp"

namespace cellstress::io {

// Parses a native packing from `in`; `name` (usually the path) is used in
// messages and stored as Packing::source. Discs outside the box are wrapped
// in along its periodic directions (contacts keep their branch vectors)
// and a note says how many. has_forces is true exactly when the file has a
// contacts section, has_wall_forces when it has a wall-contacts section.
// Throws InputError(name, line, message) on any malformed input.
Packing read_native_packing(std::istream& in, const std::string& name);

// Writes `packing` in the native format, every real with 17 significant
// digits, so that reading it back gives bit-identical numbers: version 1
// for the doubly periodic untilted box with no walls, wall contacts,
// masses or body forces (the files of such packings are as they always
// were), version 2 otherwise. The contacts
// section is written when has_forces is set or there are contacts; contact
// points (px, py) are written when every contact has one. Throws
// std::invalid_argument for a packing that the format cannot represent
// (metadata key with blanks, contact index out of range, a mass or body
// force for some discs only, ...).
void write_native_packing(const Packing& packing, std::ostream& out);

// write_native_packing into `path`, atomically (see write_file_atomically).
void save_native_packing(const Packing& packing, const std::string& path);

}  // namespace cellstress::io
