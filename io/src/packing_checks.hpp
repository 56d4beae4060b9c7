#pragma once
// Checks and fixes shared by the packing readers (private to io).

#include <cstddef>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "cellstress/io/packing.hpp"

namespace cellstress::io::detail {

// A centre may lie at most this many box lengths outside the box; farther
// is treated as corrupt input rather than wrapped.
constexpr double max_wrap_box_lengths = 1e6;

// Wraps every disc centre of `packing` into [0, lx) x [0, ly)
// (mechanics::Box::wrap). Contacts
// already present keep their branch vectors: the image shift and the
// contact point of each are adjusted to the moved discs. Adds a note with
// the number of discs moved. Throws InputError(file, disc line) for a centre
// farther than max_wrap_box_lengths from the box.
void wrap_discs_into_box(Packing& packing, const std::string& file);

// Refuses a disc whose radius is not below both box lengths (InputError
// naming the file, the disc's line and id): it would overlap its own image
// twice along a side, two contacts on one line (no planar network), and the
// search for its overlaps would cover a number of box images that grows
// with its size. A disc may overlap its first images (self-contacts).
void check_disc_sizes(const Packing& packing, const std::string& file);

// The first contact of `contacts` (in list order) that repeats an earlier
// one, as (earlier index, later index); a contact and its mirror
// (j, i, -s) are the same contact. Buckets the contacts by disc: linear
// time but for sorting each disc's few contacts.
std::optional<std::pair<std::size_t, std::size_t>> find_repeated_contact(const std::vector<Contact>& contacts);

// "contact 3-7 image (1,0)", for messages.
std::string describe_contact(const Packing& packing, const Contact& contact);

}  // namespace cellstress::io::detail
