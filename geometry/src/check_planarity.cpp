// Planarity of the backbone on the torus: CGAL box intersection and exact
// segment predicates.
#include "cellstress/geometry/check_planarity.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include "cellstress/io/input_error.hpp"

namespace cellstress::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;

struct Vertex {
  std::size_t disc;
  int ix, iy;
  bool operator==(const Vertex& o) const { return disc == o.disc && ix == o.ix && iy == o.iy; }
};

// One periodic image of one backbone segment.
struct SegmentCopy {
  std::size_t edge;  // index into edges
  int ox, oy;        // image of the segment's start (disc i)
};

class PlanarityCheck {
 public:
  PlanarityCheck(const io::Packing& p, const std::vector<ContactEdge>& edges) : p_(p), edges_(edges) {}

  void add_copies(std::size_t k) {
    const ContactEdge& e = edges_[k];
    const double x0 = p_.discs[e.i].x, y0 = p_.discs[e.i].y;
    const double xmin = std::min(x0, x0 + e.branch.x()), xmax = std::max(x0, x0 + e.branch.x());
    const double ymin = std::min(y0, y0 + e.branch.y()), ymax = std::max(y0, y0 + e.branch.y());
    // Every image whose bounding box meets the closed box [0, lx] x [0, ly]:
    // each point of the torus lies in the box, so every crossing shows there.
    const int ox_lo = static_cast<int>(std::ceil(-xmax / p_.lx)), ox_hi = static_cast<int>(std::floor((p_.lx - xmin) / p_.lx));
    const int oy_lo = static_cast<int>(std::ceil(-ymax / p_.ly)), oy_hi = static_cast<int>(std::floor((p_.ly - ymin) / p_.ly));
    for (int ox = ox_lo; ox <= ox_hi; ++ox)
      for (int oy = oy_lo; oy <= oy_hi; ++oy) {
        const double dx = ox * p_.lx, dy = oy * p_.ly;
        double lo[2] = {xmin + dx, ymin + dy};
        double hi[2] = {xmax + dx, ymax + dy};
        boxes_.emplace_back(lo, hi, copies_.size());
        copies_.push_back({k, ox, oy});
      }
  }

  void run() {
    CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
        boxes_.begin(), boxes_.end(), [this](const Box& a, const Box& b) { check_pair(copies_[a.info()], copies_[b.info()]); });
  }

 private:
  Vertex start(const SegmentCopy& c) const { return {edges_[c.edge].i, c.ox, c.oy}; }
  Vertex end(const SegmentCopy& c) const {
    const ContactEdge& e = edges_[c.edge];
    return {e.j, c.ox + e.sx, c.oy + e.sy};
  }
  Kernel::Segment_2 segment(const SegmentCopy& c) const {
    const ContactEdge& e = edges_[c.edge];
    const Kernel::Point_2 a(p_.discs[e.i].x + c.ox * p_.lx, p_.discs[e.i].y + c.oy * p_.ly);
    return {a, Kernel::Point_2(a.x() + e.branch.x(), a.y() + e.branch.y())};
  }
  // Direction in which copy c leaves its end v.
  Kernel::Direction_2 leaving(const SegmentCopy& c, bool from_start) const {
    const Eigen::Vector2d d = from_start ? edges_[c.edge].branch : Eigen::Vector2d(-edges_[c.edge].branch);
    return {d.x(), d.y()};
  }

  void check_pair(const SegmentCopy& a, const SegmentCopy& b) const {
    const Vertex a0 = start(a), a1 = end(a), b0 = start(b), b1 = end(b);
    const int shared = (a0 == b0) + (a0 == b1) + (a1 == b0) + (a1 == b1);
    if (shared >= 2) fail(a, b, "join the same two discs at the same images");
    if (shared == 1) {
      // Two straight segments leaving one point meet only there unless they
      // leave it in the same direction.
      const bool a_from_start = a0 == b0 || a0 == b1;
      const bool b_from_start = b0 == a0 || b0 == a1;
      if (leaving(a, a_from_start) == leaving(b, b_from_start)) fail(a, b, "overlap (collinear)");
      return;
    }
    if (CGAL::do_intersect(segment(a), segment(b))) fail(a, b, "cross");
  }

  std::string name(const ContactEdge& e) const {
    return std::to_string(p_.discs[e.i].id) + "-" + std::to_string(p_.discs[e.j].id) +
           (e.line > 0 ? " (line " + std::to_string(e.line) + ")" : "");
  }

  [[noreturn]] void fail(const SegmentCopy& a, const SegmentCopy& b, const std::string& what) const {
    const ContactEdge& ea = edges_[a.edge];
    const ContactEdge& eb = edges_[b.edge];
    const std::string message = "the contact network is not planar: contacts between discs " + name(ea) + " and " +
                                name(eb) + " " + what;
    const long line = std::max(ea.line, eb.line);
    if (line > 0) throw io::InputError(contacts_file(p_), line, message);
    throw io::InputError(p_.source, message);
  }

  const io::Packing& p_;
  const std::vector<ContactEdge>& edges_;
  std::vector<Box> boxes_;
  std::vector<SegmentCopy> copies_;
};

}  // namespace

void check_planarity(const io::Packing& packing, const std::vector<ContactEdge>& edges,
                     const std::vector<std::size_t>& edge_ids) {
  PlanarityCheck check(packing, edges);
  for (std::size_t k : edge_ids) check.add_copies(k);
  check.run();
}

}  // namespace cellstress::geometry
