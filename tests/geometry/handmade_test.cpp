// The hand-made packings of data/handmade, read from their files, against
// the answers documented in data/handmade/README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cellstress/geometry/analyse_packing.hpp"
#include "cellstress/io/input_error.hpp"
#include "cellstress/io/native_format.hpp"

namespace cellstress::geometry {
namespace {

io::Packing read(const std::string& name) {
  const std::string path = std::string(CELLSTRESS_HANDMADE_DIR) + "/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return io::read_native_packing(in, path);
}

struct Expected {
  const char* file;
  std::map<std::size_t, std::size_t> orders;
  double z_mean;
  double net_force_ratio;  // largest net force on a disc / mean contact force
};

void PrintTo(const Expected& e, std::ostream* out) { *out << e.file; }

class HandmadeFile : public ::testing::TestWithParam<Expected> {};

TEST_P(HandmadeFile, OrdersCoordinationAndInvariants) {
  const Expected& expected = GetParam();
  const io::Packing p = read(expected.file);
  const CellDecomposition d = analyse_packing(p, Options{});
  EXPECT_EQ(d.measures.order_histogram, expected.orders);
  EXPECT_NEAR(d.measures.z_mean, expected.z_mean, 1e-12);
  const Invariants& inv = d.measures.invariants;
  EXPECT_EQ(inv.euler, 0);
  EXPECT_EQ(inv.sum_order, inv.twice_edges);
  EXPECT_LT(inv.area_sum_residual, 1e-12);
  EXPECT_LT(inv.stress_sum_residual, 1e-12);
  // All contacts of a lattice carry the same force; a disc next to a
  // vacancy, or with five contacts in the square-triangle tiling, is not
  // balanced.
  EXPECT_NEAR(inv.max_net_force_ratio, expected.net_force_ratio, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Lattices, HandmadeFile,
    ::testing::Values(Expected{"hexagonal.packing", {{3, 48}}, 6, 0}, Expected{"square.packing", {{4, 20}}, 4, 0},
                      Expected{"hexagonal_vacancy.packing", {{3, 66}, {6, 1}}, 2.0 * (3 * 36 - 6) / 35, 1},
                      Expected{"hexagonal_two_vacancies.packing", {{3, 118}, {8, 1}}, 2.0 * (3 * 64 - 11) / 62,
                               std::sqrt(3.0)},
                      Expected{"square_triangle.packing", {{3, 40}, {4, 20}}, 5, std::sqrt(3.0) - 1},
                      Expected{"centred_rectangular.packing", {{3, 48}}, 6, 0},
                      Expected{"hexagonal_shifted.packing", {{3, 48}}, 6, 0},
                      Expected{"self_contact.packing", {{4, 1}}, 4, 0},
                      Expected{"hexagonal_loaded.packing", {{3, 48}}, 6, 0}),
    [](const ::testing::TestParamInfo<Expected>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

// Listed forces 2, 1, 1 along the contacts at 0, 60 and 120 degrees
// (derivation in data/handmade/README.md).
TEST(HandmadeLoadedLattice, DiscAndCellStressesMatchTheHandDerivation) {
  const io::Packing p = read("hexagonal_loaded.packing");
  ASSERT_TRUE(p.has_forces);
  const CellDecomposition d = analyse_packing(p, Options{});
  EXPECT_FALSE(d.network.from_overlaps);
  const double a = 0.99, scale = 2 / (std::sqrt(3.0) * a);
  const double sxx = 2.5 * scale, syy = 1.5 * scale;
  for (const DiscMeasures& disc : d.measures.discs) {
    EXPECT_NEAR(disc.area, std::sqrt(3.0) / 2 * a * a, 1e-12);
    EXPECT_NEAR(disc.stress()(0, 0), sxx, 1e-12);
    EXPECT_NEAR(disc.stress()(1, 1), syy, 1e-12);
    EXPECT_NEAR(disc.stress()(0, 1), 0, 1e-12);
    EXPECT_NEAR(disc.stress()(1, 0), 0, 1e-12);
    EXPECT_LT(disc.torque_residual, 1e-12);
  }
  for (const CellMeasures& cell : d.measures.cells) {
    const ChosenMeasures chosen = chosen_measures(cell, d.options);
    EXPECT_NEAR(chosen.stress.s1, sxx, 1e-12);
    EXPECT_NEAR(chosen.stress.s2, syy, 1e-12);
    EXPECT_NEAR(chosen.stress.p, 2 * scale, 1e-12);
    EXPECT_NEAR(chosen.stress.h, 0.25, 1e-12);
    EXPECT_NEAR(std::sin(2 * chosen.stress.theta), 0, 1e-12);
    EXPECT_NEAR(std::cos(2 * chosen.stress.theta), 1, 1e-12);
    EXPECT_TRUE(std::isnan(chosen.shape.theta));  // equilateral
    EXPECT_TRUE(std::isnan(chosen.dtheta));
    EXPECT_NEAR(principal_stress(cell.stress_boundary).s1, 2 * sxx, 1e-12);
    EXPECT_NEAR(principal_stress(cell.stress_boundary).h, 0.25, 1e-12);
  }
  EXPECT_NEAR(d.measures.system_stress(0, 0), sxx, 1e-12);
  EXPECT_NEAR(d.measures.system_stress(1, 1), syy, 1e-12);
}

std::string error_of(const std::string& file, const Options& options = {}) {
  try {
    analyse_packing(read(file), options);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(HandmadeErrors, CrossingContactsNameTheDiscsAndLines) {
  const std::string what = error_of("crossing_contacts.packing");
  EXPECT_NE(what.find("crossing_contacts.packing:"), std::string::npos) << what;
  EXPECT_NE(what.find("not planar"), std::string::npos) << what;
  EXPECT_NE(what.find("1-3 (line 10)"), std::string::npos) << what;
  EXPECT_NE(what.find("2-4 (line 13)"), std::string::npos) << what;
}

TEST(HandmadeErrors, ListedContactBetweenApartDiscsNamesTheLine) {
  const std::string what = error_of("apart_contact.packing");
  EXPECT_NE(what.find("apart_contact.packing:101: "), std::string::npos) << what;
  EXPECT_NE(what.find("discs 0 and 14"), std::string::npos) << what;
  // A tolerance as large as the gap accepts it; then it crosses other contacts.
  Options lenient;
  lenient.gap_tolerance = 10.0;
  const std::string crossing = error_of("apart_contact.packing", lenient);
  EXPECT_NE(crossing.find("apart_contact.packing:101: the contact network is not planar"), std::string::npos)
      << crossing;
  EXPECT_NE(crossing.find("0-14 (line 101)"), std::string::npos) << crossing;
}

TEST(HandmadeErrors, AllRattlersIsAnEmptyBackbone) {
  const std::string what = error_of("all_rattlers.packing");
  EXPECT_NE(what.find("all_rattlers.packing: no load-bearing backbone: all 3 discs are rattlers"), std::string::npos)
      << what;
}

}  // namespace
}  // namespace cellstress::geometry
