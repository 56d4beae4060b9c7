#pragma once
// Wrapping disc centres into the periodic box (private to io).

#include <string>

#include "cellstress/io/packing.hpp"

namespace cellstress::io::detail {

// A centre may lie at most this many box lengths outside the box; farther
// is treated as corrupt input rather than wrapped.
constexpr double max_wrap_box_lengths = 1e6;

// Wraps every disc centre of `packing` into [0, lx) x [0, ly). Contacts
// already present keep their branch vectors: the image shift and the
// contact point of each are adjusted to the moved discs. Adds a note with
// the number of discs moved. Throws InputError(file, disc line) for a centre
// farther than max_wrap_box_lengths from the box.
void wrap_discs_into_box(Packing& packing, const std::string& file);

}  // namespace cellstress::io::detail
