#pragma once
// The checks a packing file's reader applies, for a packing made in memory
// (Python's Packing from arrays): input a packing whose centres already lie
// in the box along its periodic directions; output nothing, or an
// InputError naming `name` (and the line, for a packing read from a file):
// a contact or wall contact naming a disc or wall that does not exist,
// a wall on a periodic face or two on one face, a wall contact on a disc
// that does not touch its wall, a centre outside the box along a bounded
// direction, a contact image along a bounded direction, a radius lost in
// the rounding of its centre, a disc not smaller than a periodic box side,
// a body force missing for some discs.
#include <string>

#include "cellstress/io/packing.hpp"

namespace cellstress::io {

void check_packing(const Packing& packing, const std::string& name);

}  // namespace cellstress::io
