#pragma once
// The box and its images (METHOD.md sections 1-3 and 8).
//
// Image: which periodic copy of a disc a contact or a walk reaches, in box
// periods along each box vector. Box: the cell spanned by the box vectors
// a = (lx, 0) and b = (xy, ly), anchored at the origin. Each direction is
// periodic or bounded; a tilt xy (a length, as LAMMPS's xy, not a factor of
// ly) needs both directions periodic. translation(image) is the displacement
// image.x * a + image.y * b, and wrap(x, y) brings a point into the box with
// the image it came from; a bounded direction is never wrapped and only
// image 0 exists along it. Callers go through these and fractional() and
// never multiply by lx, ly or xy themselves: the rectangular, tilted and
// bounded boxes are one code path.

#include <cmath>
#include <stdexcept>

namespace cellstress::mechanics {

struct Image {
  int x = 0, y = 0;  // periods along the box vectors
  friend bool operator==(Image a, Image b) { return a.x == b.x && a.y == b.y; }
  friend bool operator!=(Image a, Image b) { return !(a == b); }
  friend Image operator+(Image a, Image b) { return {a.x + b.x, a.y + b.y}; }
  friend Image operator-(Image a, Image b) { return {a.x - b.x, a.y - b.y}; }
  friend Image operator-(Image a) { return {-a.x, -a.y}; }
  // Lexicographic (x first): the order that makes a self-contact's
  // canonical image the one after (0, 0).
  friend bool operator<(Image a, Image b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }
};

// A point or a displacement in the plane.
struct Vector2 {
  double x = 0, y = 0;
};

// A point wrapped into the box: point = position + translation(image),
// as exactly as the doubles represent it.
struct WrappedPoint {
  Vector2 position;  // in the box
  Image image;       // the image the point lay in
};

class Box {
 public:
  Box() = default;
  // The doubly periodic rectangle [0, lx) x [0, ly).
  Box(double lx, double ly) : lx_(lx), ly_(ly) {}
  // Throws std::invalid_argument for a tilt in a box that is not periodic
  // in both directions.
  Box(double lx, double ly, double xy, bool periodic_x, bool periodic_y)
      : lx_(lx), ly_(ly), xy_(xy), periodic_x_(periodic_x), periodic_y_(periodic_y) {
    if (xy != 0 && !(periodic_x && periodic_y))
      throw std::invalid_argument("a tilted box must be periodic in x and y");
  }

  double lx() const { return lx_; }
  double ly() const { return ly_; }
  double xy() const { return xy_; }
  bool periodic_x() const { return periodic_x_; }
  bool periodic_y() const { return periodic_y_; }
  bool fully_periodic() const { return periodic_x_ && periodic_y_; }
  bool tilted() const { return xy_ != 0; }
  double area() const { return lx_ * ly_; }

  // The distances between the opposite faces: the widths a grid's cells
  // divide. The faces along b lie lx ly / |b| apart.
  double width_x() const { return tilted() ? lx_ * ly_ / std::hypot(xy_, ly_) : lx_; }
  double width_y() const { return ly_; }

  // Displacement from a point to its copy in `image`.
  Vector2 translation(Image image) const { return {image.x * lx_ + image.y * xy_, image.y * ly_}; }

  // The point's coordinates along a and b times lx and ly: (x - y xy / ly,
  // y), so (x, y) itself in a rectangular box (bit for bit).
  Vector2 fractional(Vector2 point) const { return {point.x - point.y * (xy_ / ly_), point.y}; }

  // The point (x, y) in the box and the image it lay in. Along a periodic
  // direction wrapped coordinates are in [0, l) and the image count matches
  // them: when removing whole lengths rounds onto the far edge (x just below
  // a multiple of l), the point is put at 0 of the next period, and the
  // count says so. In a tilted box y is wrapped first and x then in the
  // sheared frame, so the point lands in the parallelogram 0 <= fractional x
  // < lx. Needs |x / lx| and |y / ly| below 2^31.
  WrappedPoint wrap(double x, double y) const {
    WrappedPoint out;
    out.position.y = periodic_y_ ? wrap_coordinate(y, ly_, out.image.y) : y;
    if (out.image.y != 0 && tilted()) x -= out.image.y * xy_;
    if (!periodic_x_) {
      out.position.x = x;
    } else if (tilted()) {
      const double offset = out.position.y * (xy_ / ly_);
      out.position.x = wrap_coordinate(x - offset, lx_, out.image.x) + offset;
    } else {
      out.position.x = wrap_coordinate(x, lx_, out.image.x);
    }
    return out;
  }

 private:
  static double wrap_coordinate(double x, double length, int& periods) {
    double k = std::floor(x / length);
    double w = x - k * length;
    // x / length can round to the next integer (w slightly negative) or
    // below it (w at or past length): one more step puts w in [0, length),
    // moving k with it. w + length can round onto length, hence the second
    // test after the first.
    if (w < 0) {
      w += length;
      k -= 1;
    }
    if (w >= length) {
      w -= length;
      k += 1;
    }
    periods = static_cast<int>(k);
    return w;
  }

  double lx_ = 0, ly_ = 0, xy_ = 0;
  bool periodic_x_ = true, periodic_y_ = true;
};

}  // namespace cellstress::mechanics
