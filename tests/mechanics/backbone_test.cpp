// find_backbone on hand-made contact lists.

#include <gtest/gtest.h>

#include <vector>

#include "cellstress/mechanics/backbone.hpp"

using namespace cellstress::mechanics;

namespace {
std::vector<int> members(const Backbone& b) {
  std::vector<int> out;
  for (std::size_t d = 0; d < b.member.size(); ++d)
    if (b.member[d]) out.push_back(static_cast<int>(d));
  return out;
}
}  // namespace

// A triangle 0-1-2 with a tail 2-3-4: removing 4 (one contact) leaves 3
// with one, which goes next; the triangle stays.
TEST(Backbone, RemovalRepeatsUntilNoDiscIsBelowTheThreshold) {
  const std::vector<DiscPair> contacts{{0, 1}, {1, 2}, {2, 0}, {2, 3}, {3, 4}};
  const Backbone b = find_backbone(5, contacts, 2);
  EXPECT_EQ(members(b), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(b.n_discs, 3u);
  EXPECT_EQ(b.edges, (std::vector<std::size_t>{0, 1, 2}));
  // Backbone discs count their backbone contacts, rattlers all of theirs.
  EXPECT_EQ(b.z, (std::vector<int>{2, 2, 2, 2, 1}));
  // At threshold 3 nothing survives.
  const Backbone none = find_backbone(5, contacts, 3);
  EXPECT_EQ(none.n_discs, 0u);
  EXPECT_TRUE(none.edges.empty());
  EXPECT_EQ(none.z, (std::vector<int>{2, 2, 3, 2, 1}));
}

// Disc 1 touches only its own image: that is two contact points, enough
// for threshold 2, but it is a component of one disc. Disc 0 touches its
// own image and disc 2, which touches nothing else.
TEST(Backbone, ASelfContactCountsTwo) {
  const std::vector<DiscPair> contacts{{1, 1}, {0, 0}, {0, 2}};
  const Backbone b = find_backbone(3, contacts, 2);
  EXPECT_EQ(b.z[1], 2);
  // 2 goes (one contact); 0 keeps its self-contact (2), as does 1: two
  // components of one disc, and the tie goes to disc 0's.
  EXPECT_EQ(members(b), (std::vector<int>{0}));
  EXPECT_EQ(b.edges, (std::vector<std::size_t>{1}));
  EXPECT_EQ(b.z, (std::vector<int>{2, 2, 1}));
  // At threshold 3 the self-contact alone is not enough.
  EXPECT_EQ(find_backbone(3, contacts, 3).n_discs, 0u);
}

// Two triangles of the same size: the one holding the lowest-index disc is
// the backbone, whatever order the contacts come in.
TEST(Backbone, TieGoesToTheComponentWithTheLowestIndexDisc) {
  const std::vector<DiscPair> first{{3, 4}, {4, 5}, {5, 3}, {2, 0}, {0, 1}, {1, 2}};
  EXPECT_EQ(members(find_backbone(6, first, 2)), (std::vector<int>{0, 1, 2}));
  const std::vector<DiscPair> interleaved{{5, 1}, {1, 4}, {4, 5}, {3, 2}, {2, 0}, {0, 3}};
  const Backbone b = find_backbone(6, interleaved, 2);
  EXPECT_EQ(members(b), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(b.edges, (std::vector<std::size_t>{3, 4, 5}));
  // A larger component wins over the lowest index.
  std::vector<DiscPair> larger = interleaved;
  larger.push_back({5, 6});
  larger.push_back({6, 1});
  EXPECT_EQ(members(find_backbone(7, larger, 2)), (std::vector<int>{1, 4, 5, 6}));
}

// Two discs touching through two images are two contacts: each disc has z 2.
TEST(Backbone, ContactsThroughTwoImagesCountSeparately) {
  const Backbone b = find_backbone(2, {{0, 1}, {0, 1}}, 2);
  EXPECT_EQ(b.n_discs, 2u);
  EXPECT_EQ(b.z, (std::vector<int>{2, 2}));
  EXPECT_EQ(b.edges.size(), 2u);
}

TEST(Backbone, RepeatedRemovalThenLargestComponent) {
  // Triangle 0-1-2 with a chain 2-3-4 hanging off it; square 5-6-7-8 with
  // a diagonal 5-7; disc 9 alone but touching its own image.
  const std::vector<DiscPair> contacts = {{0, 1}, {1, 2}, {2, 0}, {2, 3}, {3, 4}, {5, 6},
                                          {6, 7}, {7, 8}, {8, 5}, {5, 7}, {9, 9}};
  const Backbone b = find_backbone(10, contacts, 2);
  // 4 goes (1 contact), then 3; the square is larger than the triangle.
  EXPECT_EQ(members(b), (std::vector<int>{5, 6, 7, 8}));
  EXPECT_EQ(b.edges, (std::vector<std::size_t>{5, 6, 7, 8, 9}));
  EXPECT_EQ(b.z[5], 3);
  EXPECT_EQ(b.z[6], 2);
  EXPECT_EQ(b.z[9], 2);  // a self-contact counts 2; it survives threshold 2 but is a component of one
  EXPECT_EQ(b.z[4], 1);
  // Threshold 3: the square loses 6 and 8, then 5 and 7 are left with one
  // contact each; the self-touching disc goes too: nothing is left.
  EXPECT_EQ(find_backbone(10, contacts, 3).n_discs, 0u);
}

TEST(Backbone, NoDiscsNoContacts) {
  const Backbone b = find_backbone(0, {}, 2);
  EXPECT_EQ(b.n_discs, 0u);
  EXPECT_TRUE(b.member.empty());
  const Backbone lonely = find_backbone(3, {}, 2);
  EXPECT_EQ(lonely.n_discs, 0u);
  EXPECT_EQ(lonely.z, (std::vector<int>{0, 0, 0}));
}
