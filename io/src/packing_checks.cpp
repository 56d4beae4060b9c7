#include "packing_checks.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "cellstress/io/input_error.hpp"

namespace cellstress::io::detail {
namespace {

// Moves x into [0, length) by a whole number of lengths and returns that
// number (x_new = x_old - shift * length), or false if it is too large.
bool wrap_coordinate(double& x, double length, int& shift) {
  double k = std::floor(x / length);
  if (!(std::fabs(k) <= max_wrap_box_lengths)) return false;
  x -= k * length;
  // Rounding can leave x just outside [0, length).
  if (x < 0) {
    x += length;
    k -= 1;
  }
  if (x >= length) {
    x -= length;
    k += 1;
  }
  shift = static_cast<int>(k);
  return true;
}

}  // namespace

void wrap_discs_into_box(Packing& packing, const std::string& file) {
  const std::size_t n = packing.discs.size();
  std::vector<int> shift_x(n, 0), shift_y(n, 0);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < n; ++k) {
    Disc& disc = packing.discs[k];
    if (!wrap_coordinate(disc.x, packing.lx, shift_x[k]) || !wrap_coordinate(disc.y, packing.ly, shift_y[k]))
      throw InputError(file, disc.line,
                       "disc " + std::to_string(disc.id) + " lies more than 1e6 box lengths outside the box");
    if (shift_x[k] != 0 || shift_y[k] != 0) ++moved;
  }
  if (moved == 0) return;
  for (Contact& contact : packing.contacts) {
    // d = x_j + s L - x_i is kept: x_i and x_j moved by -k_i L and -k_j L.
    contact.sx += shift_x[contact.j] - shift_x[contact.i];
    contact.sy += shift_y[contact.j] - shift_y[contact.i];
    if (contact.has_point) {
      contact.px -= shift_x[contact.i] * packing.lx;
      contact.py -= shift_y[contact.i] * packing.ly;
    }
  }
  packing.notes.push_back(moved == 1 ? "1 disc lay outside the box and was wrapped into it"
                                     : std::to_string(moved) + " discs lay outside the box and were wrapped into it");
}

std::optional<std::pair<std::size_t, std::size_t>> find_repeated_contact(const std::vector<Contact>& contacts) {
  // The canonical key: (i, j, s) with i < j, or s > 0 for a self-contact.
  using Key = std::tuple<std::size_t, std::size_t, int, int>;
  const auto key_of = [&](std::size_t k) {
    const Contact& c = contacts[k];
    const bool forward = c.i < c.j || (c.i == c.j && std::make_pair(c.sx, c.sy) > std::make_pair(0, 0));
    return forward ? Key{c.i, c.j, c.sx, c.sy} : Key{c.j, c.i, -c.sx, -c.sy};
  };
  // Bucket the contacts by the first disc of their key (counting sort), then
  // sort each bucket's few entries by key and list position.
  std::size_t n_buckets = 0;
  for (const Contact& c : contacts) n_buckets = std::max(n_buckets, std::min(c.i, c.j) + 1);
  std::vector<std::size_t> start(n_buckets + 1, 0);
  for (const Contact& c : contacts) ++start[std::min(c.i, c.j) + 1];
  for (std::size_t b = 1; b <= n_buckets; ++b) start[b] += start[b - 1];
  std::vector<std::size_t> order(contacts.size());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < contacts.size(); ++k) order[fill[std::min(contacts[k].i, contacts[k].j)]++] = k;
  }
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t b = 0; b < n_buckets; ++b) {
    const auto from = order.begin() + static_cast<std::ptrdiff_t>(start[b]);
    const auto to = order.begin() + static_cast<std::ptrdiff_t>(start[b + 1]);
    std::sort(from, to, [&](std::size_t x, std::size_t y) { return std::make_pair(key_of(x), x) < std::make_pair(key_of(y), y); });
    for (auto it = from; it != to && it + 1 != to; ++it)
      if (key_of(*it) == key_of(*(it + 1)) && (!first || *(it + 1) < first->second)) first = std::make_pair(*it, *(it + 1));
  }
  return first;
}

std::string describe_contact(const Packing& packing, const Contact& contact) {
  return "contact " + std::to_string(packing.discs[contact.i].id) + "-" + std::to_string(packing.discs[contact.j].id) +
         " image (" + std::to_string(contact.sx) + "," + std::to_string(contact.sy) + ")";
}

}  // namespace cellstress::io::detail
