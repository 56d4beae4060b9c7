// The LAMMPS data file of a packing: the exact text read_data takes, and
// what it refuses.

#include "cellstress/io/lammps_data.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

using namespace cellstress::io;

namespace {

Packing two_discs() {
  Packing p;
  p.box = cellstress::mechanics::Box(4, 2.5);
  p.discs.push_back(Disc{7, 1.0, 0.5, 0.75, 0.1, -0.2, 3.0});
  p.discs.push_back(Disc{9, 3.0, 2.0, 1.5});
  return p;
}

}  // namespace

TEST(LammpsData, WritesAtomsAndVelocitiesWithTheDensityThatGivesTheDiscsMass) {
  std::ostringstream out;
  write_lammps_data(two_discs(), 2.0, "two discs", out);
  // density 3 * 2 / (4 r): the sphere of diameter 2r then has the mass 2 pi r^2 of the disc
  EXPECT_EQ(out.str(),
            "two discs\n\n"
            "2 atoms\n1 atom types\n\n"
            "0 4 xlo xhi\n0 2.5 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
            "Atoms # sphere\n\n"
            "7 1 1.5 2 1 0.5 0\n"
            "9 1 3 1 3 2 0\n\n"
            "Velocities\n\n"
            "7 0.10000000000000001 -0.20000000000000001 0 0 0 3\n"
            "9 0 0 0 0 0 0\n");
}

TEST(LammpsData, RefusesWhatTheFormatCannotCarry) {
  std::ostringstream out;
  EXPECT_THROW(write_lammps_data(Packing{}, 1.0, "empty", out), std::invalid_argument);
  EXPECT_THROW(write_lammps_data(two_discs(), 0.0, "no mass", out), std::invalid_argument);
  EXPECT_THROW(write_lammps_data(two_discs(), 1.0, "two\nlines", out), std::invalid_argument);
  Packing tilted = two_discs();
  tilted.box = cellstress::mechanics::Box(4, 2.5, 0.5, true, true);
  EXPECT_THROW(write_lammps_data(tilted, 1.0, "tilted", out), std::invalid_argument);
  Packing bounded = two_discs();
  bounded.box = cellstress::mechanics::Box(4, 2.5, 0, true, false);
  EXPECT_THROW(write_lammps_data(bounded, 1.0, "bounded", out), std::invalid_argument);
  Packing flat = two_discs();
  flat.discs[1].r = 0;
  EXPECT_THROW(write_lammps_data(flat, 1.0, "flat", out), std::invalid_argument);
}
