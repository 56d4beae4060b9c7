#pragma once
// The periodic box and its images (METHOD.md sections 1-3).
//
// Image: which periodic copy of a disc a contact or a walk reaches, in box
// periods along each box vector. PeriodicBox: the doubly periodic
// rectangle [0, lx) x [0, ly); translation(image) is the displacement of an
// image and wrap(x, y) brings a point into the box with the image it came
// from. Callers go through these two and never multiply by lx or ly
// themselves, so that the box can gain a tilt or open a direction without
// touching them.

#include <cmath>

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
  Vector2 position;  // in [0, lx) x [0, ly)
  Image image;       // the image the point lay in
};

class PeriodicBox {
 public:
  PeriodicBox() = default;
  PeriodicBox(double lx, double ly) : lx_(lx), ly_(ly) {}

  double lx() const { return lx_; }
  double ly() const { return ly_; }
  double area() const { return lx_ * ly_; }

  // Displacement from a point to its copy in `image`.
  Vector2 translation(Image image) const { return {image.x * lx_, image.y * ly_}; }

  // The point (x, y) in the box and the image it lay in. Wrapped
  // coordinates are in [0, l) and the image count matches them: when
  // removing whole lengths rounds onto the far edge (x just below a
  // multiple of l), the point is put at 0 of the next period, and the
  // count says so. Needs |x / lx| and |y / ly| below 2^31.
  WrappedPoint wrap(double x, double y) const {
    WrappedPoint out;
    out.position.x = wrap_coordinate(x, lx_, out.image.x);
    out.position.y = wrap_coordinate(y, ly_, out.image.y);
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

  double lx_ = 0, ly_ = 0;
};

}  // namespace cellstress::mechanics
