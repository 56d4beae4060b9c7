// The cell grid finds every pair within the reach, at every image, in
// rectangular, tilted and bounded boxes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "cellstress/mechanics/cell_grid.hpp"

using namespace cellstress::mechanics;

namespace {

using Found = std::tuple<std::size_t, std::size_t, int, int>;

// Pairs (i <= j, image of j) closer than reach, with each self-pair once
// (the image after (0, 0)): by the grid, and by trying every image.
std::vector<Found> by_grid(const Box& box, const std::vector<Vector2>& p, double reach) {
  const CellGrid grid(box, reach, p.size(), [&](std::size_t k) { return p[k]; });
  std::vector<Found> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    grid.for_each_neighbour(grid.cell_of(i), [&](std::size_t j, Image image) {
      if (j < i || (j == i && !(Image{} < image))) return;
      const Vector2 t = box.translation(image);
      const double dx = p[j].x + t.x - p[i].x, dy = p[j].y + t.y - p[i].y;
      if (dx * dx + dy * dy < reach * reach) out.emplace_back(i, j, image.x, image.y);
    });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Found> by_every_image(const Box& box, const std::vector<Vector2>& p, double reach) {
  std::vector<Found> out;
  // Enough images for a tilt up to lx in magnitude; none along a bounded direction.
  const int kx = box.periodic_x() ? static_cast<int>((reach + std::abs(box.xy())) / box.lx()) + 2 : 0;
  const int ky = box.periodic_y() ? static_cast<int>(reach / box.ly()) + 2 : 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i; j < p.size(); ++j)
      for (int sx = -kx; sx <= kx; ++sx)
        for (int sy = -ky; sy <= ky; ++sy) {
          const Image image{sx, sy};
          if (j == i && !(Image{} < image)) continue;
          const Vector2 t = box.translation(image);
          const double dx = p[j].x + t.x - p[i].x, dy = p[j].y + t.y - p[i].y;
          if (dx * dx + dy * dy < reach * reach) out.emplace_back(i, j, sx, sy);
        }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Vector2> random_points(const Box& box, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector2> p(n);
  for (Vector2& v : p) {
    const double y = box.ly() * u(rng);
    v = {box.lx() * u(rng) + y * (box.xy() / box.ly()), y};  // in the parallelogram of a tilted box
  }
  return p;
}

}  // namespace

TEST(CellGrid, FindsTheSamePairsAsTryingEveryImage) {
  const Box box(20.0, 13.0);
  const std::vector<Vector2> p = random_points(box, 300, 7);
  const std::vector<Found> found = by_grid(box, p, 1.7);
  EXPECT_EQ(found, by_every_image(box, p, 1.7));
  EXPECT_GT(found.size(), 100u);  // the case is not empty
}

// A box narrower than the reach: one cell a side, several images of each
// point within the reach, including a point's own images.
TEST(CellGrid, FindsEveryImageInABoxSmallerThanTheReach) {
  const Box box(1.5, 4.0);
  const std::vector<Vector2> p = random_points(box, 6, 3);
  const std::vector<Found> found = by_grid(box, p, 2.2);
  EXPECT_EQ(found, by_every_image(box, p, 2.2));
  EXPECT_TRUE(std::any_of(found.begin(), found.end(), [](const Found& f) { return std::get<0>(f) == std::get<1>(f); }));
}

// Points on the far edge of the box's last cell and at 0 land in cells.
TEST(CellGrid, PointsOnTheEdgesOfTheBoxAreBinned) {
  const Box box(10.0, 10.0);
  const std::vector<Vector2> p{{0.0, 0.0}, {std::nextafter(10.0, 0.0), std::nextafter(10.0, 0.0)}};
  const CellGrid grid(box, 1.0, p.size(), [&](std::size_t k) { return p[k]; });
  EXPECT_EQ(grid.cell_count(), 100u);
  EXPECT_EQ(grid.cell_of(0), 0u);
  EXPECT_EQ(grid.cell_of(1), 99u);
  EXPECT_EQ(by_grid(box, p, 1.0), (std::vector<Found>{{0, 1, -1, -1}}));
}

// A tilted box (box vectors (lx, 0) and (xy, ly)): the grid's cells are
// parallelograms and its images integer combinations of the two vectors.
// Tilts of both signs, one beyond half the box length.
TEST(CellGrid, FindsTheSamePairsAsTryingEveryImageInATiltedBox) {
  for (const double xy : {3.1, -6.5, 13.0}) {
    const Box box(20.0, 13.0, xy, true, true);
    const std::vector<Vector2> p = random_points(box, 300, 11);
    const std::vector<Found> found = by_grid(box, p, 1.7);
    EXPECT_EQ(found, by_every_image(box, p, 1.7)) << "xy " << xy;
    EXPECT_TRUE(std::any_of(found.begin(), found.end(), [](const Found& f) { return std::get<2>(f) != 0 && std::get<3>(f) != 0; }))
        << "no pair across the tilted corner";
  }
}

// A tilted box narrower than the reach, as in the untilted case.
TEST(CellGrid, FindsEveryImageInATiltedBoxSmallerThanTheReach) {
  const Box box(1.5, 4.0, 0.6, true, true);
  const std::vector<Vector2> p = random_points(box, 6, 5);
  EXPECT_EQ(by_grid(box, p, 2.2), by_every_image(box, p, 2.2));
}

// Bounded directions: no pair through the faces of the box, and every pair
// inside it.
TEST(CellGrid, FindsNoPairThroughABoundedFace) {
  for (const auto& [periodic_x, periodic_y] : {std::pair{false, false}, {true, false}, {false, true}}) {
    const Box box(20.0, 13.0, 0.0, periodic_x, periodic_y);
    const std::vector<Vector2> p = random_points(box, 300, 13);
    const std::vector<Found> found = by_grid(box, p, 1.7);
    EXPECT_EQ(found, by_every_image(box, p, 1.7)) << periodic_x << periodic_y;
    for (const Found& f : found) {
      if (!periodic_x) {
        EXPECT_EQ(std::get<2>(f), 0);
      }
      if (!periodic_y) {
        EXPECT_EQ(std::get<3>(f), 0);
      }
    }
  }
}
