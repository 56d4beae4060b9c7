// Contact network (listed and from overlaps) and rattler removal.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/input_error.hpp"
#include "lattices.hpp"

namespace cellstress::geometry {
namespace {

// Every overlapping pair at every image shift in [-2, 2]^2, by brute force.
std::set<std::tuple<std::size_t, std::size_t, int, int>> brute_force_contacts(const io::Packing& p) {
  std::set<std::tuple<std::size_t, std::size_t, int, int>> found;
  for (std::size_t i = 0; i < p.discs.size(); ++i)
    for (std::size_t j = i; j < p.discs.size(); ++j)
      for (int sx = -2; sx <= 2; ++sx)
        for (int sy = -2; sy <= 2; ++sy) {
          if (i == j && std::make_pair(sx, sy) <= std::make_pair(0, 0)) continue;
          const double dx = p.discs[j].x + sx * p.box.lx() - p.discs[i].x, dy = p.discs[j].y + sy * p.box.ly() - p.discs[i].y;
          const double reach = p.discs[i].r + p.discs[j].r;
          if (dx * dx + dy * dy < reach * reach) found.insert({i, j, sx, sy});
        }
  return found;
}

std::set<std::tuple<std::size_t, std::size_t, int, int>> as_set(const ContactNetwork& net) {
  std::set<std::tuple<std::size_t, std::size_t, int, int>> found;
  for (const ContactEdge& e : net.edges) found.insert({e.i, e.j, e.image.x, e.image.y});
  EXPECT_EQ(found.size(), net.edges.size()) << "a contact found twice";
  return found;
}

TEST(OverlapContacts, CellGridFindsExactlyTheOverlappingPairs) {
  for (const io::Packing& p : {testing::jittered_packing(12, 10, 0.06, 0.45, 0.6, 3),
                               testing::jittered_packing(3, 2, 0.1, 0.45, 0.6, 4),  // box of a few diameters
                               testing::jittered_packing(1, 2, 0.05, 0.5, 0.55, 5)}) {  // discs touch own images
    const ContactNetwork net = build_contact_network(p, Options{});
    EXPECT_TRUE(net.from_overlaps);
    EXPECT_EQ(as_set(net), brute_force_contacts(p));
    for (const ContactEdge& e : net.edges) {
      // fn = kn overlap along the line of centres, repulsive (kn = 1).
      EXPECT_NEAR(e.force.norm(), e.overlap, 1e-15);
      EXPECT_LT(e.force.dot(e.branch), 0);
    }
  }
}

io::Packing two_discs_listed(double gap, double fx) {
  io::Packing p;
  p.source = "pair.packing";
  p.box = mechanics::Box(10, 10);
  p.discs = {io::Disc{1, 2, 2, 0.5}, io::Disc{2, 3 + gap, 2, 0.5}};
  io::Contact c;
  c.i = 0;
  c.j = 1;
  c.fx = fx;
  c.line = 9;
  p.contacts = {c};
  p.has_forces = true;
  return p;
}

std::string error_of(const io::Packing& p, const Options& options = {}) {
  try {
    build_contact_network(p, options);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ListedContacts, SmallGapsAreAcceptedAndCounted) {
  // Default tolerance: 1e-3 of the mean radius 0.5.
  const ContactNetwork net = build_contact_network(two_discs_listed(4e-4, -1), Options{});
  ASSERT_EQ(net.edges.size(), 1u);
  EXPECT_EQ(net.n_small_gaps, 1u);
  EXPECT_DOUBLE_EQ(net.gap_tolerance, 5e-4);
  EXPECT_NEAR(net.edges[0].overlap, -4e-4, 1e-15);
  const std::string what = error_of(two_discs_listed(6e-4, -1));
  EXPECT_NE(what.find("pair.packing:9: listed contact between discs 1 and 2"), std::string::npos) << what;
  EXPECT_NE(what.find("gap tolerance"), std::string::npos) << what;
}

TEST(ListedContacts, NonRepulsiveContactsAreLeftOutAndCounted) {
  const ContactNetwork net = build_contact_network(two_discs_listed(-0.01, +1), Options{});
  EXPECT_TRUE(net.edges.empty());
  EXPECT_EQ(net.n_nonrepulsive_dropped, 1u);
}

TEST(ListedContacts, ContactWithItselfAtTheSameImageOrTwiceListedIsAnError) {
  io::Packing self = two_discs_listed(-0.01, -1);
  self.contacts[0].j = 0;
  EXPECT_NE(error_of(self).find("pair.packing:9: contact of disc 1 with itself"), std::string::npos);
  io::Packing twice = two_discs_listed(-0.01, -1);
  io::Contact mirror = twice.contacts[0];
  std::swap(mirror.i, mirror.j);
  mirror.fx = 1;
  mirror.line = 12;
  twice.contacts.push_back(mirror);
  EXPECT_NE(error_of(twice).find("pair.packing:12: contact between discs 2 and 1 at this image is listed twice (first at line 9)"),
            std::string::npos)
      << error_of(twice);
  io::Packing missing = two_discs_listed(-0.01, -1);
  missing.contacts[0].j = 5;
  EXPECT_NE(error_of(missing).find("pair.packing:9: contact names a disc that does not exist"), std::string::npos);
}

TEST(ListedContacts, OverlapsOptionIgnoresTheListedContacts) {
  Options options;
  options.contacts_from_overlaps = true;
  options.kn = 100;
  const ContactNetwork net = build_contact_network(two_discs_listed(-0.01, +1), options);
  ASSERT_EQ(net.edges.size(), 1u);
  EXPECT_TRUE(net.from_overlaps);
  EXPECT_NEAR(net.edges[0].force.x(), -1.0, 1e-12);  // kn * overlap = 100 * 0.01, pushing disc 1 left
}

TEST(OverlapContacts, HertzGivesKnDeltaSqrtDeltaRAlongTheLineOfCentres) {
  // Three discs in a row across a box 5.97 wide: r = 1, 1, 0.5 at x = 0, 1.99, 3.48. Overlaps: 0.01 (1-2),
  // 0.01 (2-3), and 3-1 through the box edge: 5.97 - 3.48 = 2.49 apart, overlap 1.5 - 2.49 < 0: none.
  io::Packing p;
  p.source = "ring.packing";
  p.box = mechanics::Box(5.97, 10);
  for (const auto& [x, r] : std::vector<std::pair<double, double>>{{0, 1}, {1.99, 1}, {3.48, 0.5}}) {
    io::Disc d;
    d.id = static_cast<std::int64_t>(p.discs.size()) + 1;
    d.x = x;
    d.y = 5;
    d.r = r;
    p.discs.push_back(d);
  }
  Options options;
  options.kn = 1e4;
  options.contact_law = mechanics::OverlapLaw::hertz;
  const ContactNetwork net = build_contact_network(p, options);
  ASSERT_EQ(net.edges.size(), 2u);
  for (const ContactEdge& e : net.edges) {
    const double ri = p.discs[e.i].r, rj = p.discs[e.j].r, delta = 0.01;
    EXPECT_NEAR(e.overlap, delta, 1e-12);
    // The force on i points from j to i (repulsion), |f| = kn delta sqrt(delta ri rj / (ri + rj)).
    EXPECT_NEAR(-e.force.x(), 1e4 * delta * std::sqrt(delta * ri * rj / (ri + rj)), 1e-9);
    EXPECT_EQ(e.force.y(), 0.0);
  }
}

TEST(OverlapContacts, PositionsOnlyWithoutAStiffnessAreRefusedNamingTheFile) {
  io::Packing p = testing::hexagonal_lattice(6, 4, 0.99, 0.5);
  p.source = "positions.packing";
  p.metadata.clear();  // no meta kn
  EXPECT_NE(error_of(p).find("positions.packing: the packing has positions only"), std::string::npos) << error_of(p);
  EXPECT_NE(error_of(p).find("--kn"), std::string::npos);
  p.metadata.emplace_back("kn", "stiff");
  EXPECT_NE(error_of(p).find("positions.packing: meta kn 'stiff' is not a positive number"), std::string::npos)
      << error_of(p);
}

TEST(ListedContacts, ForcesOnTheWrongDiscLeaveNoBackboneAndSaySo) {
  // The hexagonal lattice with its overlap forces listed, reversed: as if
  // the force acted on j, not i.
  io::Packing p = testing::hexagonal_lattice(6, 4, 0.99, 0.5);
  p.source = "reversed.packing";
  for (const ContactEdge& e : build_contact_network(p, Options{}).edges) {
    io::Contact c;
    c.i = e.i;
    c.j = e.j;
    c.image = e.image;
    c.fx = -e.force.x();
    c.fy = -e.force.y();
    p.contacts.push_back(c);
  }
  p.has_forces = true;
  try {
    analyse_packing(p, Options{});
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("reversed.packing: no load-bearing backbone"), std::string::npos) << what;
    EXPECT_NE(what.find("72 listed contacts were left out because their force is not repulsive"), std::string::npos)
        << what;
  }
}

TEST(Planarity, CrossingOverlapsNameTheDiscs) {
  // Square of side 1 with radius 0.75: the diagonals overlap too and cross.
  io::Packing p;
  p.source = "square4.packing";
  p.metadata.emplace_back("kn", "1");
  p.box = mechanics::Box(10, 10);
  p.discs = {io::Disc{10, 4, 4, 0.75}, io::Disc{11, 5, 4, 0.75}, io::Disc{12, 5, 5, 0.75}, io::Disc{13, 4, 5, 0.75}};
  try {
    analyse_packing(p, Options{});
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("square4.packing: the contact network is not planar"), std::string::npos) << what;
    EXPECT_NE(what.find("10-12"), std::string::npos) << what;
    EXPECT_NE(what.find("11-13"), std::string::npos) << what;
  }
}

TEST(Planarity, CollinearContactsAreAnError) {
  // Three discs on a line, the outer pair overlapping through the middle one.
  io::Packing p;
  p.source = "line.packing";
  p.metadata.emplace_back("kn", "1");
  p.box = mechanics::Box(20, 20);
  p.discs = {io::Disc{1, 5, 5, 1.6}, io::Disc{2, 6.5, 5, 1.6}, io::Disc{3, 8, 5, 1.6}, io::Disc{4, 6.5, 6.5, 1.6}};
  try {
    analyse_packing(p, Options{});
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
}

// A packing made in memory is held to the readers' rule: a radius below
// both box lengths.
TEST(DiscSizes, ADiscAsLargeAsTheBoxIsRefused) {
  io::Packing p;
  p.source = "huge.packing";
  p.box = mechanics::Box(4, 2);
  p.discs = {io::Disc{1, 1, 1, 0.5}, io::Disc{2, 3, 1, 2}};
  p.discs[1].line = 5;
  try {
    analyse_packing(p, Options{});
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "huge.packing");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.message().find("disc 2 has a radius not smaller than the box"), std::string::npos) << e.what();
  }
}

// One disc 0.6 box lengths in radius among 70,000 small ones makes the search
// cells as wide as the box: 70,001^2 * 25 = 1.2e11 pair tests, refused
// before any is made; 2,000 small ones (1e8 tests) are searched.
TEST(DiscSizes, AnOverlapSearchBeyondTheLimitIsRefusedNamingTheLargestDisc) {
  const auto packing_with_one_large_disc = [](std::size_t n_small) {
    io::Packing p;
    p.source = "one_large.packing";
    p.metadata.emplace_back("kn", "1");
    p.box = mechanics::Box(1000, 1000);
    const std::size_t side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n_small))));
    for (std::size_t k = 0; k < n_small; ++k)
      p.discs.push_back(io::Disc{static_cast<std::int64_t>(k), (static_cast<double>(k % side) + 0.5) * p.box.lx() / side,
                                 (static_cast<double>(k / side) + 0.5) * p.box.ly() / side, 0.01});
    p.discs.push_back(io::Disc{77, 500.3, 500.7, 600});
    p.discs.back().line = 70004;
    return p;
  };
  const io::Packing large = packing_with_one_large_disc(70000);
  try {
    build_contact_network(large, Options{});
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "one_large.packing");
    EXPECT_EQ(e.line(), 70004);
    EXPECT_NE(e.message().find("finding the overlaps of 70001 discs would test about 1.23e+11 pairs, beyond the limit "
                               "1e+11: the largest disc (77, radius 600)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(build_contact_network(packing_with_one_large_disc(2000), Options{}));
}

}  // namespace
}  // namespace cellstress::geometry
