#include "cellstress/geometry/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "cellstress/io/input_error.hpp"

namespace cellstress::geometry {
namespace {

Eigen::Vector2d branch_vector(const io::Packing& p, std::size_t i, std::size_t j, int sx, int sy) {
  const io::Disc& a = p.discs[i];
  const io::Disc& b = p.discs[j];
  return {b.x + sx * p.lx - a.x, b.y + sy * p.ly - a.y};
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
    const bool flip = k.i > k.j || (k.i == k.j && std::make_pair(k.sx, k.sy) < std::make_pair(0, 0));
    return flip ? Key{k.j, k.i, -k.sx, -k.sy} : Key{k.i, k.j, k.sx, k.sy};
  };
  for (const io::Contact& k : p.contacts) {
    if (k.i >= p.discs.size() || k.j >= p.discs.size())
      throw io::InputError(file, k.line, "contact names a disc that does not exist");
    if (k.i == k.j && k.sx == 0 && k.sy == 0)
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
  net.edges.reserve(p.contacts.size());
  for (const io::Contact& k : p.contacts) {
    ContactEdge e;
    e.i = k.i;
    e.j = k.j;
    e.sx = k.sx;
    e.sy = k.sy;
    e.branch = branch_vector(p, k.i, k.j, k.sx, k.sy);
    e.force = {k.fx, k.fy};
    e.line = k.line;
    const double distance = e.branch.norm();
    if (!(distance > 0))
      throw io::InputError(file, k.line,
                           "discs " + disc_name(p, k.i) + " and " + disc_name(p, k.j) + " have the same centre");
    e.overlap = p.discs[k.i].r + p.discs[k.j].r - distance;
    if (-e.overlap > gap_tolerance) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "listed contact between discs " << disc_name(p, k.i) << " and " << disc_name(p, k.j)
          << " (image " << k.sx << " " << k.sy << "), but they are " << -e.overlap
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
// are at least one maximal contact distance wide, so a contact joins discs in
// cells at most `reach` apart (reach is 1 unless the box is smaller than a
// diameter).
ContactNetwork overlap_contacts(const io::Packing& p, double kn) {
  ContactNetwork net;
  net.from_overlaps = true;
  const std::size_t n = p.discs.size();
  double r_max = 0;
  for (const io::Disc& d : p.discs) r_max = std::max(r_max, d.r);
  const double reach_distance = 2 * r_max;
  const auto cells_along = [&](double length) {
    const double count = std::floor(length / reach_distance);
    return static_cast<long>(std::clamp(count, 1.0, 2048.0));
  };
  const long nx = cells_along(p.lx), ny = cells_along(p.ly);
  const long reach_x = static_cast<long>(std::ceil(reach_distance / (p.lx / nx)));
  const long reach_y = static_cast<long>(std::ceil(reach_distance / (p.ly / ny)));
  const auto cell_index = [](double x, double length, long count) {
    return std::clamp(static_cast<long>(x / length * count), 0L, count - 1);
  };
  // Counting sort of the discs into cells.
  std::vector<std::size_t> start(static_cast<std::size_t>(nx * ny) + 1, 0);
  std::vector<long> cell_of(n);
  for (std::size_t d = 0; d < n; ++d) {
    cell_of[d] = cell_index(p.discs[d].y, p.ly, ny) * nx + cell_index(p.discs[d].x, p.lx, nx);
    ++start[static_cast<std::size_t>(cell_of[d]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::size_t> members(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t d = 0; d < n; ++d) members[fill[static_cast<std::size_t>(cell_of[d])]++] = d;
  }
  const auto floor_div = [](long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  net.edges.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = cell_of[i] % nx, cy = cell_of[i] / nx;
    for (long oy = -reach_y; oy <= reach_y; ++oy) {
      const long uy = cy + oy;
      const int sy = static_cast<int>(floor_div(uy, ny));
      const long wy = uy - sy * ny;
      for (long ox = -reach_x; ox <= reach_x; ++ox) {
        const long ux = cx + ox;
        const int sx = static_cast<int>(floor_div(ux, nx));
        const long wx = ux - sx * nx;
        const std::size_t cell = static_cast<std::size_t>(wy * nx + wx);
        for (std::size_t m = start[cell]; m < start[cell + 1]; ++m) {
          const std::size_t j = members[m];
          // Each contact once: i < j, or a self-contact with a positive image.
          if (j < i || (j == i && std::make_pair(sx, sy) <= std::make_pair(0, 0))) continue;
          const Eigen::Vector2d d = branch_vector(p, i, j, sx, sy);
          const double reach = p.discs[i].r + p.discs[j].r;
          const double dist2 = d.squaredNorm();
          if (dist2 >= reach * reach) continue;
          const double distance = std::sqrt(dist2);
          if (!(distance > 0))
            throw io::InputError(p.source, p.discs[j].line,
                                 "discs " + disc_name(p, i) + " and " + disc_name(p, j) + " have the same centre");
          ContactEdge e;
          e.i = i;
          e.j = j;
          e.sx = sx;
          e.sy = sy;
          e.branch = d;
          e.overlap = reach - distance;
          e.force = -kn * e.overlap / distance * d;
          net.edges.push_back(e);
        }
      }
    }
  }
  return net;
}

}  // namespace

const std::string& contacts_file(const io::Packing& packing) {
  return packing.contacts_source.empty() ? packing.source : packing.contacts_source;
}

double contact_arm(const io::Packing& packing, const ContactEdge& edge, bool at_j) {
  return packing.discs[at_j ? edge.j : edge.i].r - edge.overlap / 2;
}

ContactNetwork build_contact_network(const io::Packing& packing, const Options& options) {
  if (options.contacts_from_overlaps || !packing.has_forces) {
    if (!(options.kn > 0) || !std::isfinite(options.kn))
      throw std::invalid_argument("kn must be a positive finite number");
    return overlap_contacts(packing, options.kn);
  }
  double mean_radius = 0;
  for (const io::Disc& d : packing.discs) mean_radius += d.r;
  if (!packing.discs.empty()) mean_radius /= static_cast<double>(packing.discs.size());
  const double tolerance = options.gap_tolerance ? *options.gap_tolerance : 1e-3 * mean_radius;
  if (!(tolerance >= 0)) throw std::invalid_argument("the gap tolerance must be >= 0");
  return listed_contacts(packing, tolerance);
}

}  // namespace cellstress::geometry
