// Planarity of the backbone on the torus: a grid for the candidate pairs,
// CGAL's exact predicates to decide them.
#include "cellstress/geometry/check_planarity.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "cellstress/io/input_error.hpp"
#include "direction_order.hpp"

namespace cellstress::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Box {
  double lo[2], hi[2];
  bool overlaps(const Box& o) const {
    return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1];
  }
};

struct Vertex {
  std::size_t disc;
  mechanics::Image image;
  // Field by field: the pair loop then stops at the first difference
  // (through Image's == the compiler tests both image components, 1.3 %
  // more instructions in cellify at N = 5e4).
  bool operator==(const Vertex& o) const { return disc == o.disc && image.x == o.image.x && image.y == o.image.y; }
};

// One periodic image of one backbone segment.
struct SegmentCopy {
  std::size_t edge;        // index into edges
  mechanics::Image image;  // image of the segment's start (disc i)
};

class PlanarityCheck {
 public:
  PlanarityCheck(const io::Packing& p, const std::vector<ContactEdge>& edges,
                 const std::vector<Eigen::Vector2d>& wall_vertices)
      : p_(p), box_(p.box), edges_(edges), wall_vertices_(wall_vertices) {}

  void add_copies(std::size_t k) {
    const ContactEdge& e = edges_[k];
    const Eigen::Vector2d from = position(e.i);
    const double x0 = from.x(), y0 = from.y();
    const double xmin = std::min(x0, x0 + e.branch.x()), xmax = std::max(x0, x0 + e.branch.x());
    const double ymin = std::min(y0, y0 + e.branch.y()), ymax = std::max(y0, y0 + e.branch.y());
    // Every image whose copy may meet the closed box: in fractional
    // coordinates (Box::fractional, linear) the box is [0, lx] x [0, ly]
    // and an image moves a point by whole lx and ly, so the images are those
    // whose fractional bounding box meets it. Each point of the torus lies in
    // the box, so every crossing shows there. A bounded direction has image 0 only.
    const mechanics::Vector2 f0 = box_.fractional({x0, y0});
    const mechanics::Vector2 f1 = box_.fractional({x0 + e.branch.x(), y0 + e.branch.y()});
    const double lx = box_.lx(), ly = box_.ly();
    int ox_lo = 0, ox_hi = 0, oy_lo = 0, oy_hi = 0;
    if (box_.periodic_x()) {
      ox_lo = static_cast<int>(std::ceil(-std::max(f0.x, f1.x) / lx));
      ox_hi = static_cast<int>(std::floor((lx - std::min(f0.x, f1.x)) / lx));
    }
    if (box_.periodic_y()) {
      oy_lo = static_cast<int>(std::ceil(-std::max(f0.y, f1.y) / ly));
      oy_hi = static_cast<int>(std::floor((ly - std::min(f0.y, f1.y)) / ly));
    }
    for (int ox = ox_lo; ox <= ox_hi; ++ox)
      for (int oy = oy_lo; oy <= oy_hi; ++oy) {
        const mechanics::Image image{ox, oy};
        const mechanics::Vector2 t = box_.translation(image);
        boxes_.push_back(Box{{xmin + t.x, ymin + t.y}, {xmax + t.x, ymax + t.y}});
        copies_.push_back({k, image});
        extent_ = std::max({extent_, xmax - xmin, ymax - ymin});
      }
  }

  // Candidate pairs from a grid of cells at least as wide as any bounding
  // box: two boxes that overlap have their lower corners in the same or in
  // neighbouring cells. Linear in the number of segments.
  void run() {
    if (boxes_.empty()) return;
    double lo[2] = {boxes_[0].lo[0], boxes_[0].lo[1]}, hi[2] = {lo[0], lo[1]};
    for (const Box& b : boxes_)
      for (int a = 0; a < 2; ++a) {
        lo[a] = std::min(lo[a], b.lo[a]);
        hi[a] = std::max(hi[a], b.lo[a]);
      }
    // At most 4096 cells a side: wider cells only add candidate pairs.
    double width[2];
    long count[2];
    for (int a = 0; a < 2; ++a) {
      width[a] = std::max({extent_, (hi[a] - lo[a]) / 4096, 1e-300});
      count[a] = static_cast<long>((hi[a] - lo[a]) / width[a]) + 1;
    }
    const auto cell_along = [&](double x, int a) {
      return std::min(count[a] - 1, static_cast<long>((x - lo[a]) / width[a]));
    };
    const std::size_t n_cells = static_cast<std::size_t>(count[0] * count[1]);
    std::vector<std::size_t> start(n_cells + 1, 0), cell_of(boxes_.size());
    for (std::size_t b = 0; b < boxes_.size(); ++b) {
      cell_of[b] = static_cast<std::size_t>(cell_along(boxes_[b].lo[1], 1) * count[0] + cell_along(boxes_[b].lo[0], 0));
      ++start[cell_of[b] + 1];
    }
    for (std::size_t c = 1; c <= n_cells; ++c) start[c] += start[c - 1];
    std::vector<std::size_t> members(boxes_.size());
    {
      std::vector<std::size_t> fill(start.begin(), start.end() - 1);
      for (std::size_t b = 0; b < boxes_.size(); ++b) members[fill[cell_of[b]]++] = b;
    }
    // The boxes are checked in parallel; of the failures, the one the
    // sequential order meets first is reported, so the message does not
    // depend on the number of threads.
    const auto n_boxes = static_cast<std::ptrdiff_t>(boxes_.size());
    std::ptrdiff_t first_failure = n_boxes;
    std::exception_ptr failure;
#pragma omp parallel if (n_boxes >= 4096)
    {
      std::ptrdiff_t my_failure = n_boxes;
      std::exception_ptr my_error;
#pragma omp for schedule(static)
      for (std::ptrdiff_t bi = 0; bi < n_boxes; ++bi) {
        if (my_failure < n_boxes) continue;
        const auto b = static_cast<std::size_t>(bi);
        const long cx = static_cast<long>(cell_of[b]) % count[0], cy = static_cast<long>(cell_of[b]) / count[0];
        try {
          // The up to three neighbouring cells of a row hold consecutive members.
          const long x_first = std::max(0L, cx - 1), x_last = std::min(count[0] - 1, cx + 1);
          for (long y = std::max(0L, cy - 1); y <= std::min(count[1] - 1, cy + 1); ++y) {
            const auto row = static_cast<std::size_t>(y * count[0]);
            const std::size_t m_end = start[row + static_cast<std::size_t>(x_last) + 1];
            for (std::size_t m = start[row + static_cast<std::size_t>(x_first)]; m < m_end; ++m) {
              const std::size_t other = members[m];
              if (other > b && boxes_[b].overlaps(boxes_[other])) check_pair(copies_[b], copies_[other]);
            }
          }
        } catch (...) {
          my_failure = bi;
          my_error = std::current_exception();
        }
      }
#pragma omp critical(planarity_failure)
      if (my_failure < first_failure) {
        first_failure = my_failure;
        failure = my_error;
      }
    }
    if (failure) std::rethrow_exception(failure);
  }

  void reserve(std::size_t n_segments) {
    // Most segments have one copy; those that cross the box's edges more.
    boxes_.reserve(n_segments + n_segments / 8);
    copies_.reserve(n_segments + n_segments / 8);
  }

 private:
  Vertex start(const SegmentCopy& c) const { return {edges_[c.edge].i, c.image}; }
  Vertex end(const SegmentCopy& c) const {
    const ContactEdge& e = edges_[c.edge];
    return {e.j, c.image + e.image};
  }
  // A disc's centre, or a wall vertex (walls.hpp): vertices from the number of discs on.
  Eigen::Vector2d position(std::size_t vertex) const {
    if (vertex >= p_.discs.size()) return wall_vertices_[vertex - p_.discs.size()];
    return {p_.discs[vertex].x, p_.discs[vertex].y};
  }
  Kernel::Segment_2 segment(const SegmentCopy& c) const {
    const ContactEdge& e = edges_[c.edge];
    const mechanics::Vector2 t = box_.translation(c.image);
    const Eigen::Vector2d from = position(e.i);
    const Kernel::Point_2 a(from.x() + t.x, from.y() + t.y);
    return {a, Kernel::Point_2(a.x() + e.branch.x(), a.y() + e.branch.y())};
  }
  // Direction in which copy c leaves its end v.
  Eigen::Vector2d leaving(const SegmentCopy& c, bool from_start) const {
    return from_start ? edges_[c.edge].branch : Eigen::Vector2d(-edges_[c.edge].branch);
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
      if (compare_directions(leaving(a, a_from_start), leaving(b, b_from_start)) == 0) fail(a, b, "overlap (collinear)");
      return;
    }
    if (CGAL::do_intersect(segment(a), segment(b))) fail(a, b, "cross");
  }

  std::string name(std::size_t vertex) const {
    return vertex < p_.discs.size() ? std::to_string(p_.discs[vertex].id) : std::string("wall");
  }
  std::string name(const ContactEdge& e) const {
    return name(e.i) + "-" + name(e.j) + (e.line > 0 ? " (line " + std::to_string(e.line) + ")" : "");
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
  const mechanics::Box box_;
  const std::vector<ContactEdge>& edges_;
  const std::vector<Eigen::Vector2d>& wall_vertices_;
  std::vector<Box> boxes_;
  std::vector<SegmentCopy> copies_;
  double extent_ = 0;  // largest side of any bounding box
};

}  // namespace

void check_planarity(const io::Packing& packing, const std::vector<ContactEdge>& edges,
                     const std::vector<std::size_t>& edge_ids, const std::vector<Eigen::Vector2d>& wall_vertices) {
  PlanarityCheck check(packing, edges, wall_vertices);
  check.reserve(edge_ids.size());
  for (std::size_t k : edge_ids) check.add_copies(k);
  check.run();
}

}  // namespace cellstress::geometry
