#pragma once
// Checks and fixes shared by the packing readers (private to io).

#include <cstddef>
#include <string>
#include <tuple>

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

// A contact and its mirror (j, i, -s) are one contact: both get this key.
using ContactKey = std::tuple<std::size_t, std::size_t, int, int>;
ContactKey contact_key(const Contact& contact);

}  // namespace cellstress::io::detail
