// The rotation system: each disc's contacts in exact counterclockwise order,
// also where floating-point cross products cannot tell.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "cellstress/geometry/embedding.hpp"

namespace cellstress::geometry {
namespace {

// Disc 0 with one contact to each of the discs 1..k, along the given branch
// vectors (build_embedding looks at nothing else).
std::vector<ContactEdge> star(const std::vector<Eigen::Vector2d>& branches) {
  std::vector<ContactEdge> edges;
  for (std::size_t k = 0; k < branches.size(); ++k) {
    ContactEdge e;
    e.i = 0;
    e.j = k + 1;
    e.branch = branches[k];
    edges.push_back(e);
  }
  return edges;
}

std::vector<std::size_t> all(std::size_t n) {
  std::vector<std::size_t> ids(n);
  for (std::size_t k = 0; k < n; ++k) ids[k] = k;
  return ids;
}

// The edges of disc 0's ring, in ring order.
std::vector<std::size_t> ring_edges(const Embedding& em) {
  std::vector<std::size_t> order;
  for (std::size_t r = em.ring_start[0]; r < em.ring_start[1]; ++r) order.push_back(em.edge_ids[em.ring[r] / 2]);
  return order;
}

TEST(Embedding, RingStartsAtThePositiveXAxisAndTurnsCounterclockwise) {
  const std::vector<ContactEdge> edges = star({{0, -1}, {-1, 0}, {1, 0}, {0, 1}, {1, -1e-300}});
  const Embedding em = build_embedding(6, edges, all(edges.size()));
  EXPECT_EQ(ring_edges(em), (std::vector<std::size_t>{2, 3, 1, 0, 4}));
  // ccw_prev closes the ring.
  EXPECT_EQ(em.edge_ids[em.ccw_prev(em.ring[em.ring_start[0]]) / 2], 4u);
}

TEST(Embedding, NearlyParallelContactsAreOrderedExactly) {
  // b differs from a by one unit in the last place of its y: its angle is
  // larger by about 1e-17, below what the rounded cross product resolves
  // (|a x b| ~ 1e-18, rounding error bound ~ 6e-17).
  const Eigen::Vector2d a(0.1, 0.7), b(0.1, std::nextafter(0.7, 1.0));
  const Eigen::Vector2d c(-0.1, -0.7), d(-0.1, std::nextafter(-0.7, -1.0));  // the same pair turned by pi
  for (const auto& branches : {std::vector<Eigen::Vector2d>{a, b, c, d}, std::vector<Eigen::Vector2d>{d, c, b, a}}) {
    const Embedding em = build_embedding(5, star(branches), all(4));
    const std::vector<std::size_t> order = ring_edges(em);
    std::vector<Eigen::Vector2d> sorted;
    for (std::size_t k : order) sorted.push_back(branches[k]);
    EXPECT_EQ(sorted, (std::vector<Eigen::Vector2d>{a, b, c, d}));
  }
}

TEST(Embedding, DirectionsWhoseRoundedCrossProductIsZeroAreStillOrdered) {
  // Both coordinates one unit in the last place up: the rounded cross
  // product is exactly 0 (floating point would call them one direction),
  // the exact one 1.4e-18 for (0.1, 0.7) and -1.4e-18 for (0.1, 0.9).
  const auto up = [](double v) { return std::nextafter(v, 10.0); };
  const Eigen::Vector2d a(0.1, 0.7), b(up(0.1), up(0.7)), c(0.1, 0.9), d(up(0.1), up(0.9));
  const Embedding em = build_embedding(5, star({b, a, c, d}), all(4));
  EXPECT_EQ(ring_edges(em), (std::vector<std::size_t>{1, 0, 3, 2}));  // a, b, d, c
}

TEST(Embedding, TwoContactsInTheSameDirectionAreRefused) {
  // 2 * (0.1, 0.7) is exactly (0.2, 1.4): the same direction.
  EXPECT_THROW(build_embedding(3, star({{0.1, 0.7}, {0.2, 1.4}}), all(2)), std::invalid_argument);
  EXPECT_NO_THROW(build_embedding(3, star({{0.1, 0.7}, {0.2, std::nextafter(1.4, 2.0)}}), all(2)));
}

}  // namespace
}  // namespace cellstress::geometry
