#include "cellstress/geometry/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <tuple>

#include "cellstress/io/input_error.hpp"
#include "cellstress/mechanics/cell_grid.hpp"
#include "cellstress/mechanics/pair_geometry.hpp"

namespace cellstress::geometry {
namespace {

Eigen::Vector2d branch_vector(const io::Packing& p, const mechanics::Box& box, std::size_t i, std::size_t j,
                              mechanics::Image image) {
  const io::Disc& a = p.discs[i];
  const io::Disc& b = p.discs[j];
  const mechanics::Vector2 d = mechanics::branch_vector(box, {a.x, a.y}, {b.x, b.y}, image);
  return {d.x, d.y};
}

std::string disc_name(const io::Packing& p, std::size_t i) { return std::to_string(p.discs[i].id); }

// Listed contacts, validated. A contact (i, j, s) is the same as (j, i, -s).
ContactNetwork listed_contacts(const io::Packing& p, double gap_tolerance) {
  ContactNetwork net;
  net.gap_tolerance = gap_tolerance;
  const std::string& file = contacts_file(p);
  // The canonical key of a contact: (i, j, s) with i < j, or with s > 0 for
  // a self-contact.
  using Key = std::tuple<std::size_t, std::size_t, int, int>;
  const auto key_of = [&](std::size_t c) {
    const io::Contact& k = p.contacts[c];
    const bool flip = k.i > k.j || (k.i == k.j && k.image < mechanics::Image{});
    return flip ? Key{k.j, k.i, -k.image.x, -k.image.y} : Key{k.i, k.j, k.image.x, k.image.y};
  };
  for (const io::Contact& k : p.contacts) {
    if (k.i >= p.discs.size() || k.j >= p.discs.size())
      throw io::InputError(file, k.line, "contact names a disc that does not exist");
    if (k.i == k.j && k.image == mechanics::Image{})
      throw io::InputError(file, k.line, "contact of disc " + disc_name(p, k.i) + " with itself at the same image");
  }
  // Duplicates: bucket the contacts by the first disc of their key
  // (counting sort, linear), then sort each bucket's few entries by key.
  std::vector<std::size_t> start(p.discs.size() + 1, 0);
  for (const io::Contact& k : p.contacts) ++start[std::min(k.i, k.j) + 1];
  for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
  std::vector<std::size_t> bucketed(p.contacts.size());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < p.contacts.size(); ++c) bucketed[fill[std::min(p.contacts[c].i, p.contacts[c].j)]++] = c;
  }
  const auto by_key = [&](std::size_t a, std::size_t b) { return std::make_pair(key_of(a), a) < std::make_pair(key_of(b), b); };
  for (std::size_t d = 0; d + 1 < start.size(); ++d)
    std::sort(bucketed.begin() + static_cast<std::ptrdiff_t>(start[d]),
              bucketed.begin() + static_cast<std::ptrdiff_t>(start[d + 1]), by_key);
  for (std::size_t a = 1; a < bucketed.size(); ++a) {
    if (key_of(bucketed[a]) != key_of(bucketed[a - 1])) continue;
    const io::Contact& first = p.contacts[std::min(bucketed[a], bucketed[a - 1])];
    const io::Contact& second = p.contacts[std::max(bucketed[a], bucketed[a - 1])];
    throw io::InputError(file, second.line,
                         "contact between discs " + disc_name(p, second.i) + " and " + disc_name(p, second.j) +
                             " at this image is listed twice (first at line " + std::to_string(first.line) + ")");
  }
  const mechanics::Box& box = p.box;
  net.edges.reserve(p.contacts.size());
  for (const io::Contact& k : p.contacts) {
    ContactEdge e;
    e.i = k.i;
    e.j = k.j;
    e.image = k.image;
    e.branch = branch_vector(p, box, k.i, k.j, k.image);
    e.force = {k.fx, k.fy};
    e.line = k.line;
    const mechanics::PairGeometry g =
        mechanics::pair_geometry(e.branch.x(), e.branch.y(), p.discs[k.i].r, p.discs[k.j].r);
    if (!(g.distance > 0))
      throw io::InputError(file, k.line,
                           "discs " + disc_name(p, k.i) + " and " + disc_name(p, k.j) + " have the same centre");
    e.overlap = g.overlap;
    if (-e.overlap > gap_tolerance) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "listed contact between discs " << disc_name(p, k.i) << " and " << disc_name(p, k.j)
          << " (image " << k.image.x << " " << k.image.y << "), but they are " << -e.overlap
          << " apart, beyond the gap tolerance " << gap_tolerance;
      throw io::InputError(file, k.line, msg.str());
    }
    if (e.overlap < 0) ++net.n_small_gaps;
    // Repulsive: the force on i points away from j.
    if (!(e.force.dot(e.branch) < 0)) {
      ++net.n_nonrepulsive_dropped;
      continue;
    }
    net.edges.push_back(e);
  }
  return net;
}

// Every overlapping pair at every image, by a periodic cell grid whose cells
// are at least one maximal contact distance wide.
ContactNetwork overlap_contacts(const io::Packing& p, mechanics::OverlapLaw law, double kn) {
  ContactNetwork net;
  net.from_overlaps = true;
  const std::size_t n = p.discs.size();
  double r_max = 0;
  for (const io::Disc& d : p.discs) r_max = std::max(r_max, d.r);
  const mechanics::Box& box = p.box;
  const mechanics::CellGrid grid(box, 2 * r_max, n, [&](std::size_t d) {
    return mechanics::Vector2{p.discs[d].x, p.discs[d].y};
  });
  if (grid.expected_visits() > max_overlap_search_visits) {
    const auto largest = std::max_element(p.discs.begin(), p.discs.end(),
                                          [](const io::Disc& a, const io::Disc& b) { return a.r < b.r; });
    std::ostringstream what;
    what.precision(3);
    what << "finding the overlaps of " << n << " discs would test about " << grid.expected_visits()
         << " pairs, beyond the limit " << max_overlap_search_visits << ": the largest disc (" << largest->id
         << ", radius " << largest->r << ") makes the search cells " << 2 * r_max << " wide in a box of " << p.box.lx()
         << " x " << p.box.ly();
    throw io::InputError(p.source, largest->line, what.str());
  }
  net.edges.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    grid.for_each_neighbour(grid.cell_of(i), [&](std::size_t j, mechanics::Image image) {
      // Each contact once: i < j, or a self-contact with a positive image.
      if (j < i || (j == i && !(mechanics::Image{} < image))) return;
      const Eigen::Vector2d d = branch_vector(p, box, i, j, image);
      const double ri = p.discs[i].r, rj = p.discs[j].r;
      if (!mechanics::overlapping(d.x(), d.y(), ri, rj)) return;
      const mechanics::PairGeometry g = mechanics::pair_geometry(d.x(), d.y(), ri, rj);
      if (!(g.distance > 0))
        throw io::InputError(p.source, p.discs[j].line,
                             "discs " + disc_name(p, i) + " and " + disc_name(p, j) + " have the same centre");
      ContactEdge e;
      e.i = i;
      e.j = j;
      e.image = image;
      e.branch = d;
      e.overlap = g.overlap;
      e.force = -mechanics::overlap_normal_force(law, kn, e.overlap, ri, rj) / g.distance * d;
      net.edges.push_back(e);
    });
  }
  return net;
}

// The stiffness of the overlaps: the option, else the packing's own.
double overlap_stiffness(const io::Packing& packing, const Options& options) {
  if (options.kn) return *options.kn;
  if (const std::string* text = io::find_metadata(packing, "kn")) {
    char* end = nullptr;
    const double kn = std::strtod(text->c_str(), &end);
    if (end == text->c_str() + text->size() && kn > 0 && std::isfinite(kn)) return kn;
    throw io::InputError(packing.source, "meta kn '" + *text + "' is not a positive number");
  }
  throw io::InputError(packing.source,
                       "the packing has positions only (no contact forces) and states no stiffness (meta kn): give "
                       "it (cellify --kn K, with --contact-law linear|hertz) to take the forces from the overlaps");
}

}  // namespace

const std::string& contacts_file(const io::Packing& packing) {
  return packing.contacts_source.empty() ? packing.source : packing.contacts_source;
}

std::vector<mechanics::DiscPair> disc_pairs(const std::vector<ContactEdge>& edges) {
  std::vector<mechanics::DiscPair> pairs(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) pairs[k] = {edges[k].i, edges[k].j};
  return pairs;
}

ContactNetwork build_contact_network(const io::Packing& packing, const Options& options) {
  if (options.contacts_from_overlaps || !packing.has_forces) {
    const double kn = overlap_stiffness(packing, options);
    if (!(kn > 0) || !std::isfinite(kn)) throw std::invalid_argument("kn must be a positive finite number");
    ContactNetwork net = overlap_contacts(packing, options.contact_law, kn);
    net.kn = kn;
    return net;
  }
  return listed_contacts(packing, gap_tolerance(packing, options));
}

double gap_tolerance(const io::Packing& packing, const Options& options) {
  double mean_radius = 0;
  for (const io::Disc& d : packing.discs) mean_radius += d.r;
  if (!packing.discs.empty()) mean_radius /= static_cast<double>(packing.discs.size());
  const double tolerance = options.gap_tolerance ? *options.gap_tolerance : 1e-3 * mean_radius;
  if (!(tolerance >= 0)) throw std::invalid_argument("the gap tolerance must be >= 0");
  return tolerance;
}

}  // namespace cellstress::geometry
