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

// Wraps every disc centre of `packing` into the box along its periodic
// directions (mechanics::Box::wrap). Contacts
// already present keep their branch vectors: the image shift and the
// contact point of each are adjusted to the moved discs. Adds a note with
// the number of discs moved. Throws InputError(file, disc line) for a centre
// farther than max_wrap_box_lengths from the box.
void wrap_discs_into_box(Packing& packing, const std::string& file);

// Refuses a disc whose radius is not below the box's width along each
// periodic direction (InputError naming the file, the disc's line and id):
// it would overlap its own image twice along a side, two contacts on one
// line (no planar network), and the search for its overlaps would cover a
// number of box images that grows with its size. A disc may overlap its
// first images (self-contacts).
void check_disc_sizes(const Packing& packing, const std::string& file);

// Refuses (InputError at the disc's line) a disc whose radius is lost in
// the rounding of its coordinates (x + r == x or y + r == y): its overlaps,
// its cell and the box a CSV of discs takes from its extent would all be
// rounding noise. The CSV reader calls it before it takes the box from the
// discs' extent, the others once the discs are wrapped into their box.
void check_radii_resolved(const Packing& packing, const std::string& file);

// Along each bounded direction, refuses (InputError at the disc's line) a
// centre outside [0, l]: beyond a face with a wall the disc crosses the
// wall (it overlaps it by more than its radius), beyond a face without one
// it lies outside the box. Call before wrap_discs_into_box.
void check_discs_inside_bounded_box(const Packing& packing, const std::string& file);

// Refuses a wall on a face of a periodic direction (at the wall's line), a
// face given two walls, and a wall contact whose disc does not touch its
// wall (centre farther than r from the wall's line, up to a relative 1e-9),
// at the contact's line.
void check_walls(const Packing& packing, const std::string& file);

// Refuses a contact whose image is not 0 along a bounded direction, at
// the contact's line.
void check_contact_images(const Packing& packing, const std::string& file);

// The first contact of `contacts` (in list order) that repeats an earlier
// one, as (earlier index, later index); a contact and its mirror
// (j, i, -s) are the same contact. Buckets the contacts by disc: linear
// time but for sorting each disc's few contacts.
std::optional<std::pair<std::size_t, std::size_t>> find_repeated_contact(const std::vector<Contact>& contacts);

// "contact 3-7 image (1,0)", for messages.
std::string describe_contact(const Packing& packing, const Contact& contact);

}  // namespace cellstress::io::detail
