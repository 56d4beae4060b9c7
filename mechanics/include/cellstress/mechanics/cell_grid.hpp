#pragma once
// CellGrid: points of the box binned into a grid of cells, to find every
// pair closer than a reach in linear time.
//
// Inputs: the box, the reach, and the points (n of them, position(k) for
// k < n, wrapped into the box).
// The cells divide the box's fractional coordinates (Box::fractional), so
// that a tilted box is a grid of parallelograms; their widths between
// opposite sides are at least `reach` (a box narrower than the reach has
// one cell along that side; at most max_cells_per_side cells a side, which
// makes them narrower in a very large box), so two points closer than the
// reach lie in cells at most reach_cells() apart. for_each_neighbour(cell,
// visit) calls visit(point, image) for every point of every cell within
// that many cells of `cell`, with the image of the box the neighbour cell
// was reached through: rows (y) outer, columns (x) inner, from -reach to
// +reach, each cell's points in index order. A cell met through several
// images (a small box) is visited once per image; along a bounded
// direction the walk stops at the box's faces. for_each_neighbour_cell
// hands over each cell's points as one sorted range.
// expected_visits(): how many (point, neighbour) visits a for_each_neighbour
// over every point's cell makes when the points are spread evenly, n^2 /
// cells * (2 reach_x + 1) (2 reach_y + 1): what a caller weighs before the
// search (one large disc makes the cells wide and the search quadratic).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "cellstress/mechanics/box.hpp"

namespace cellstress::mechanics {

class CellGrid {
 public:
  static constexpr long max_cells_per_side = 2048;

  template <class PositionOf>
  CellGrid(const Box& box, double reach, std::size_t n, PositionOf position)
      : nx_(cells_along(box.width_x(), reach)),
        ny_(cells_along(box.width_y(), reach)),
        periodic_x_(box.periodic_x()),
        periodic_y_(box.periodic_y()) {
    reach_x_ = static_cast<long>(std::ceil(reach / (box.width_x() / static_cast<double>(nx_))));
    reach_y_ = static_cast<long>(std::ceil(reach / (box.width_y() / static_cast<double>(ny_))));
    cell_of_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vector2 at = box.fractional(position(k));
      cell_of_[k] = static_cast<std::size_t>(index_along(at.y, box.ly(), ny_) * nx_ + index_along(at.x, box.lx(), nx_));
    }
    sort_into_cells();
  }

  std::size_t cell_count() const { return start_.size() - 1; }
  double expected_visits() const {
    const double n = static_cast<double>(cell_of_.size());
    return n * n / static_cast<double>(cell_count()) * static_cast<double>(2 * reach_x_ + 1) *
           static_cast<double>(2 * reach_y_ + 1);
  }
  std::size_t cell_of(std::size_t point) const { return cell_of_[point]; }
  // The points sorted by cell (stable: by index within a cell).
  const std::vector<std::size_t>& points_in_cell_order() const { return members_; }

  template <class Visit>
  void for_each_neighbour(std::size_t cell, Visit visit) const {
    for_each_neighbour_cell(cell, [&](const std::size_t* first, const std::size_t* last, Image image) {
      for (const std::size_t* m = first; m != last; ++m) visit(*m, image);
    });
  }

  // The same walk a cell at a time: visit(first, last, image) with the
  // cell's points [first, last), in index order.
  template <class Visit>
  void for_each_neighbour_cell(std::size_t cell, Visit visit) const {
    const long cx = static_cast<long>(cell) % nx_, cy = static_cast<long>(cell) / nx_;
    for (long oy = -reach_y_; oy <= reach_y_; ++oy) {
      int image_y = 0;
      if (!periodic_y_ && (cy + oy < 0 || cy + oy >= ny_)) continue;
      const long wy = wrap_index(cy + oy, ny_, image_y);
      for (long ox = -reach_x_; ox <= reach_x_; ++ox) {
        int image_x = 0;
        if (!periodic_x_ && (cx + ox < 0 || cx + ox >= nx_)) continue;
        const long wx = wrap_index(cx + ox, nx_, image_x);
        const auto neighbour = static_cast<std::size_t>(wy * nx_ + wx);
        const std::size_t* members = members_.data();
        visit(members + start_[neighbour], members + start_[neighbour + 1], Image{image_x, image_y});
      }
    }
  }

 private:
  static long cells_along(double length, double reach) {
    return static_cast<long>(std::clamp(std::floor(length / reach), 1.0, static_cast<double>(max_cells_per_side)));
  }
  static long index_along(double x, double length, long count) {
    return std::clamp(static_cast<long>(x / length * static_cast<double>(count)), 0L, count - 1);
  }
  // u moved into [0, count) by whole periods, counted in image. (The
  // neighbour walk's offsets are a few cells at most: no division.)
  static long wrap_index(long u, long count, int& image) {
    for (; u < 0; u += count) --image;
    for (; u >= count; u -= count) ++image;
    return u;
  }
  void sort_into_cells();  // start_ and members_ from cell_of_ (counting sort, stable)

  long nx_, ny_;
  bool periodic_x_, periodic_y_;
  long reach_x_ = 1, reach_y_ = 1;
  std::vector<std::size_t> cell_of_;
  std::vector<std::size_t> start_;    // points of cell c: members_[start_[c] .. start_[c + 1])
  std::vector<std::size_t> members_;  // points in cell order
};

}  // namespace cellstress::mechanics
