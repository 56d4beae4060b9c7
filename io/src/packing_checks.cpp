#include "packing_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <vector>

#include "cellstress/io/check_packing.hpp"
#include "cellstress/io/input_error.hpp"

namespace cellstress::io::detail {
namespace {

// Whether a centre at x is close enough to the box to be wrapped.
bool within_wrap_range(double x, double length) { return std::fabs(std::floor(x / length)) <= max_wrap_box_lengths; }

}  // namespace

void wrap_discs_into_box(Packing& packing, const std::string& file) {
  const std::size_t n = packing.discs.size();
  const mechanics::Box& box = packing.box;
  std::vector<mechanics::Image> moved_by(n);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < n; ++k) {
    Disc& disc = packing.discs[k];
    // Along a in the sheared frame: the coordinate wrapping works on.
    const double along_a = box.fractional({disc.x, disc.y}).x;
    if (!within_wrap_range(along_a, box.lx()) || !within_wrap_range(disc.y, box.ly()))
      throw InputError(file, disc.line,
                       "disc " + std::to_string(disc.id) + " lies more than 1e6 box lengths outside the box");
    const mechanics::WrappedPoint wrapped = box.wrap(disc.x, disc.y);
    disc.x = wrapped.position.x;
    disc.y = wrapped.position.y;
    moved_by[k] = wrapped.image;
    if (wrapped.image != mechanics::Image{}) ++moved;
  }
  if (moved == 0) return;
  for (Contact& contact : packing.contacts) {
    // d = x_j + s L - x_i is kept: x_i and x_j moved by -k_i L and -k_j L.
    contact.image = contact.image + moved_by[contact.j] - moved_by[contact.i];
    if (contact.has_point) {
      const mechanics::Vector2 t = box.translation(moved_by[contact.i]);
      contact.px -= t.x;
      contact.py -= t.y;
    }
  }
  packing.notes.push_back(moved == 1 ? "1 disc lay outside the box and was wrapped into it"
                                     : std::to_string(moved) + " discs lay outside the box and were wrapped into it");
}

void check_disc_sizes(const Packing& packing, const std::string& file) {
  const mechanics::Box& box = packing.box;
  if (!box.periodic_x() && !box.periodic_y()) return;
  const double inf = std::numeric_limits<double>::infinity();
  const double side = std::min(box.periodic_x() ? box.width_x() : inf, box.periodic_y() ? box.width_y() : inf);
  for (const Disc& disc : packing.discs)
    if (!(disc.r < side)) {
      std::ostringstream what;
      what.precision(6);
      what << "disc " << disc.id << " has radius " << disc.r << ", not smaller than the box (" << box.lx() << " x "
           << box.ly() << "): a disc may overlap its first periodic images, not the next ones";
      throw InputError(file, disc.line, what.str());
    }
}

void check_radii_resolved(const Packing& packing, const std::string& file) {
  for (const Disc& disc : packing.discs)
    if (!(disc.x - disc.r < disc.x && disc.x < disc.x + disc.r && disc.y - disc.r < disc.y && disc.y < disc.y + disc.r)) {
      std::ostringstream what;
      what.precision(17);
      what << "disc " << disc.id << " has radius " << disc.r << ", below the precision of its coordinates (" << disc.x
           << ", " << disc.y << ")";
      throw InputError(file, disc.line, what.str());
    }
}

void check_discs_inside_bounded_box(const Packing& packing, const std::string& file) {
  const mechanics::Box& box = packing.box;
  auto has_wall = [&](BoxFace face) {
    return std::any_of(packing.walls.begin(), packing.walls.end(), [&](const Wall& wall) { return wall.face == face; });
  };
  auto refuse = [&](const Disc& disc, BoxFace face, double centre) {
    std::ostringstream what;
    what.precision(17);
    what << "disc " << disc.id;
    if (has_wall(face))
      what << " crosses the wall at " << face_name(face) << ": its centre (" << centre
           << ") lies beyond the wall (a disc may overlap a wall by less than its radius)";
    else
      what << " lies outside the box: its centre (" << centre << ") is beyond the bounded face " << face_name(face);
    throw InputError(file, disc.line, what.str());
  };
  for (const Disc& disc : packing.discs) {
    if (!box.periodic_x()) {
      if (!(disc.x >= 0)) refuse(disc, BoxFace::xlo, disc.x);
      if (!(disc.x <= box.lx())) refuse(disc, BoxFace::xhi, disc.x);
    }
    if (!box.periodic_y()) {
      if (!(disc.y >= 0)) refuse(disc, BoxFace::ylo, disc.y);
      if (!(disc.y <= box.ly())) refuse(disc, BoxFace::yhi, disc.y);
    }
  }
}

void check_walls(const Packing& packing, const std::string& file) {
  const mechanics::Box& box = packing.box;
  for (std::size_t k = 0; k < packing.walls.size(); ++k) {
    const Wall& wall = packing.walls[k];
    const bool along_x = wall.face == BoxFace::xlo || wall.face == BoxFace::xhi;
    if (along_x ? box.periodic_x() : box.periodic_y())
      throw InputError(file, wall.line,
                       std::string("a wall at ") + face_name(wall.face) + ", but the box is periodic in " +
                           (along_x ? "x" : "y") + ": walls go on the faces of bounded directions");
    for (std::size_t earlier = 0; earlier < k; ++earlier)
      if (packing.walls[earlier].face == wall.face)
        throw InputError(file, wall.line, std::string("two walls at ") + face_name(wall.face));
  }
  for (const WallContact& contact : packing.wall_contacts) {
    const Disc& disc = packing.discs[contact.disc];
    const BoxFace face = packing.walls[contact.wall].face;
    const double distance = std::fabs(distance_inside(box, face, disc.x, disc.y));
    if (!(distance <= disc.r * (1 + 1e-9))) {
      std::ostringstream what;
      what.precision(17);
      what << "wall contact of disc " << disc.id << " with the wall at " << face_name(face)
           << ": the disc does not touch that wall (its centre lies " << distance << " from it, its radius is " << disc.r
           << ")";
      throw InputError(file, contact.line, what.str());
    }
  }
}

void check_contact_images(const Packing& packing, const std::string& file) {
  for (const Contact& contact : packing.contacts) {
    const bool across_x = contact.image.x != 0 && !packing.box.periodic_x();
    const bool across_y = contact.image.y != 0 && !packing.box.periodic_y();
    if (across_x || across_y)
      throw InputError(file, contact.line,
                       describe_contact(packing, contact) + " has an image along " + (across_x ? "x" : "y") +
                           ", which is bounded: only image 0 exists there");
  }
}

std::optional<std::pair<std::size_t, std::size_t>> find_repeated_contact(const std::vector<Contact>& contacts) {
  // The canonical key: (i, j, s) with i < j, or s > 0 for a self-contact.
  using Key = std::tuple<std::size_t, std::size_t, int, int>;
  const auto key_of = [&](std::size_t k) {
    const Contact& c = contacts[k];
    const bool forward = c.i < c.j || (c.i == c.j && mechanics::Image{} < c.image);
    return forward ? Key{c.i, c.j, c.image.x, c.image.y} : Key{c.j, c.i, -c.image.x, -c.image.y};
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
         " image (" + std::to_string(contact.image.x) + "," + std::to_string(contact.image.y) + ")";
}

}  // namespace cellstress::io::detail

namespace cellstress::io {

void check_packing(const Packing& packing, const std::string& name) {
  if (!packing.body_forces.empty() && packing.body_forces.size() != packing.discs.size())
    throw InputError(name, std::to_string(packing.body_forces.size()) + " body forces for " +
                               std::to_string(packing.discs.size()) + " discs: give one per disc, or none");
  for (const WallContact& contact : packing.wall_contacts)
    if (contact.disc >= packing.discs.size() || contact.wall >= packing.walls.size())
      throw InputError(name, contact.line, "a wall contact names a disc or a wall that does not exist");
  for (const Contact& contact : packing.contacts)
    if (contact.i >= packing.discs.size() || contact.j >= packing.discs.size())
      throw InputError(name, contact.line, "a contact names a disc that does not exist");
  detail::check_walls(packing, name);
  detail::check_discs_inside_bounded_box(packing, name);
  detail::check_contact_images(packing, name);
  detail::check_radii_resolved(packing, name);
  detail::check_disc_sizes(packing, name);
}

}  // namespace cellstress::io
