// The periodic cell grid finds every pair within the reach, at every image.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include "cellstress/mechanics/cell_grid.hpp"

using namespace cellstress::mechanics;

namespace {

using Found = std::tuple<std::size_t, std::size_t, int, int>;

// Pairs (i <= j, image of j) closer than reach, with each self-pair once
// (the image after (0, 0)): by the grid, and by trying every image.
std::vector<Found> by_grid(const PeriodicBox& box, const std::vector<Vector2>& p, double reach) {
  const PeriodicCellGrid grid(box, reach, p.size(), [&](std::size_t k) { return p[k]; });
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

std::vector<Found> by_every_image(const PeriodicBox& box, const std::vector<Vector2>& p, double reach) {
  std::vector<Found> out;
  const int kx = static_cast<int>(reach / box.lx()) + 2, ky = static_cast<int>(reach / box.ly()) + 2;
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

std::vector<Vector2> random_points(const PeriodicBox& box, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vector2> p(n);
  for (Vector2& v : p) v = {box.lx() * u(rng), box.ly() * u(rng)};
  return p;
}

}  // namespace

TEST(PeriodicCellGrid, FindsTheSamePairsAsTryingEveryImage) {
  const PeriodicBox box(20.0, 13.0);
  const std::vector<Vector2> p = random_points(box, 300, 7);
  const std::vector<Found> found = by_grid(box, p, 1.7);
  EXPECT_EQ(found, by_every_image(box, p, 1.7));
  EXPECT_GT(found.size(), 100u);  // the case is not empty
}

// A box narrower than the reach: one cell a side, several images of each
// point within the reach, including a point's own images.
TEST(PeriodicCellGrid, FindsEveryImageInABoxSmallerThanTheReach) {
  const PeriodicBox box(1.5, 4.0);
  const std::vector<Vector2> p = random_points(box, 6, 3);
  const std::vector<Found> found = by_grid(box, p, 2.2);
  EXPECT_EQ(found, by_every_image(box, p, 2.2));
  EXPECT_TRUE(std::any_of(found.begin(), found.end(), [](const Found& f) { return std::get<0>(f) == std::get<1>(f); }));
}

// Points on the far edge of the box's last cell and at 0 land in cells.
TEST(PeriodicCellGrid, PointsOnTheEdgesOfTheBoxAreBinned) {
  const PeriodicBox box(10.0, 10.0);
  const std::vector<Vector2> p{{0.0, 0.0}, {std::nextafter(10.0, 0.0), std::nextafter(10.0, 0.0)}};
  const PeriodicCellGrid grid(box, 1.0, p.size(), [&](std::size_t k) { return p[k]; });
  EXPECT_EQ(grid.cell_count(), 100u);
  EXPECT_EQ(grid.cell_of(0), 0u);
  EXPECT_EQ(grid.cell_of(1), 99u);
  EXPECT_EQ(by_grid(box, p, 1.0), (std::vector<Found>{{0, 1, -1, -1}}));
}
