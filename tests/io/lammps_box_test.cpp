// LAMMPS dumps in boxes that are bounded along a direction (boundary flags
// f, s, m), tilted (triclinic), with masses and with the per-atom wall
// contacts of fix wall/gran.
#include <gtest/gtest.h>

#include <sstream>

#include "cellstress/io/lammps_dump.hpp"
#include "cellstress/io/read_packing.hpp"
#include "input_error_matchers.hpp"

using namespace cellstress::io;

namespace {

const std::string data_dir = CELLSTRESS_DATA_DIR;

// One snapshot: flags, the three bounds lines (lines 6-8), columns (line
// 9), rows from line 10.
std::string snapshot(const std::string& flags, const std::string& bounds, const std::string& columns,
                     const std::string& rows, const std::string& count_item = "ATOMS") {
  std::size_t count = 0;
  for (char c : rows) count += c == '\n';
  const std::string body = count_item == "ATOMS" ? "ATOMS" : "ENTRIES";
  return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF " + count_item + "\n" + std::to_string(count) + "\nITEM: BOX BOUNDS " +
         flags + "\n" + bounds + "ITEM: " + body + " " + columns + "\n" + rows;
}

const std::string box_10_by_5 = "0 10\n0 5\n-0.5 0.5\n";

Packing read_atoms(const std::string& text, const std::vector<std::string>& wall_fixes = {}) {
  std::istringstream in(text);
  return read_lammps_atom_dump(in, "a.dump", wall_fixes);
}

void expect_atom_error(const std::string& text, long line, const std::string& words,
                       const std::vector<std::string>& wall_fixes = {}) {
  expect_input_error([&] { read_atoms(text, wall_fixes); }, "a.dump", line, words);
}

void read_contacts(const std::string& text, Packing& packing,
                   const std::string& spec = "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2]") {
  std::istringstream in(text);
  read_lammps_contact_dump(in, "c.dump", parse_contact_columns(spec), ForceOn::i, packing);
}

}  // namespace

TEST(LammpsBox, BoundaryFlagsGiveBoundedDirectionsAndWallsOnFixedFaces) {
  // boundary f fm p, as LAMMPS's examples/pour/in.pour.2d: walls at xlo,
  // xhi and ylo; yhi is shrink-wrapped, open.
  const Packing p = read_atoms(snapshot("ff fm pp", "-5 5\n0 20\n-0.5 0.5\n", "id x y radius", "1 -4 0.5 0.5\n2 3 19 1\n"));
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_DOUBLE_EQ(p.box.lx(), 10);
  EXPECT_DOUBLE_EQ(p.box.ly(), 20);
  ASSERT_EQ(p.walls.size(), 3u);
  EXPECT_EQ(p.walls[0].face, BoxFace::xlo);
  EXPECT_EQ(p.walls[1].face, BoxFace::xhi);
  EXPECT_EQ(p.walls[2].face, BoxFace::ylo);
  EXPECT_EQ(p.walls[0].line, 6);  // the x bounds line
  EXPECT_EQ(p.walls[2].line, 7);  // the y bounds line
  EXPECT_DOUBLE_EQ(p.discs[0].x, 1);  // shifted by xlo = -5
  EXPECT_DOUBLE_EQ(p.discs[1].y, 19);
  EXPECT_FALSE(p.has_wall_forces);
  EXPECT_TRUE(p.wall_contacts.empty());
}

TEST(LammpsBox, FixedFacesReadAsOpenCarryNoWall) {
  const std::string text = snapshot("ff fm pp", "-5 5\n0 20\n-0.5 0.5\n", "id x y radius", "1 -4 0.5 0.5\n2 3 19 1\n");
  std::istringstream in(text);
  const Packing p = read_lammps_atom_dump(in, "a.dump", {}, FixedFaces::open);
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_DOUBLE_EQ(p.box.lx(), 10);
  EXPECT_TRUE(p.walls.empty());
  // Beyond an open fixed face a disc lies outside the box.
  std::istringstream outside(snapshot("ff pp pp", box_10_by_5, "id x y radius", "1 10.5 1 0.5\n"));
  expect_input_error([&] { read_lammps_atom_dump(outside, "a.dump", {}, FixedFaces::open); }, "a.dump", 10,
                     "disc 1 lies outside the box: its centre (10.5) is beyond the bounded face xhi");
  std::istringstream with_fix(text);
  expect_input_error([&] { read_lammps_atom_dump(with_fix, "a.dump", {"walls"}, FixedFaces::open); }, "a.dump", 0,
                     "wall contacts of fix walls asked for, but the f faces are read as open");
}

TEST(LammpsBox, PeriodicInXBoundedInYWrapsOnlyAlongX) {
  const Packing p = read_atoms(snapshot("pp ss pp", box_10_by_5, "id x y radius", "1 12 4.5 0.5\n"));
  EXPECT_TRUE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_TRUE(p.walls.empty());  // shrink-wrapped faces are open
  EXPECT_DOUBLE_EQ(p.discs[0].x, 2);
  EXPECT_DOUBLE_EQ(p.discs[0].y, 4.5);
}

TEST(LammpsBox, ShrinkWrappedFacesAreMovedOutToTheAtoms) {
  // Atoms drift past a shrink-wrapped face between LAMMPS's box updates.
  const Packing p = read_atoms(snapshot("ss sm pp", box_10_by_5, "id x y radius", "1 -1 2 0.5\n2 4 6 0.5\n"));
  EXPECT_DOUBLE_EQ(p.box.lx(), 11);
  EXPECT_DOUBLE_EQ(p.box.ly(), 6);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 0);
  EXPECT_DOUBLE_EQ(p.discs[1].x, 5);
  EXPECT_DOUBLE_EQ(p.discs[1].y, 6);
  ASSERT_EQ(p.notes.size(), 2u);  // and the precision note
  EXPECT_NE(p.notes[0].find("shrink-wrapped faces"), std::string::npos) << p.notes[0];
}

TEST(LammpsBox, ADiscBeyondAFixedFaceCrossesItsWall) {
  expect_atom_error(snapshot("pp ff pp", box_10_by_5, "id x y radius", "1 1 1 0.5\n2 1 -0.25 0.5\n"), 11,
                    "disc 2 crosses the wall at ylo");
  expect_atom_error(snapshot("ff pp pp", box_10_by_5, "id x y radius", "1 10.5 1 0.5\n"), 10,
                    "disc 1 crosses the wall at xhi");
  // Overlapping a wall by less than the radius is a contact, not an error.
  EXPECT_NO_THROW(read_atoms(snapshot("pp ff pp", box_10_by_5, "id x y radius", "1 1 0.1 0.5\n")));
}

TEST(LammpsBox, TriclinicBoundsAreConvertedAndScaledCoordinatesSheared) {
  // Written by LAMMPS 29 Sep 2021 (region prism 0 10 0 5 -0.5 0.5 -3 0 0):
  // the x bounds line holds xlo_bound = xlo + min(0, xy), xhi_bound = xhi +
  // max(0, xy) and xy.
  const std::string bounds =
      "-3.0000000000000000e+00 1.0000000000000000e+01 -3.0000000000000000e+00\n"
      "0.0000000000000000e+00 5.0000000000000000e+00 0.0000000000000000e+00\n"
      "-5.0000000000000000e-01 5.0000000000000000e-01 0.0000000000000000e+00\n";
  const std::string rows = "1 6.0000000000000009 2.5 0.75000000000000011 0.5 0.5\n"
                           "2 0.49999999999999956 4 0.28999999999999992 0.80000000000000004 0.5\n";
  const Packing unscaled = read_atoms(snapshot("xy xz yz pp pp pp", bounds, "id x y xs ys radius", rows));
  EXPECT_DOUBLE_EQ(unscaled.box.lx(), 10);
  EXPECT_DOUBLE_EQ(unscaled.box.ly(), 5);
  EXPECT_DOUBLE_EQ(unscaled.box.xy(), -3);
  EXPECT_TRUE(unscaled.box.fully_periodic());
  EXPECT_DOUBLE_EQ(unscaled.discs[0].x, 6);
  EXPECT_NEAR(unscaled.discs[1].x, 0.5, 1e-15);  // inside the sheared box: 0.5 - 4 * (-3 / 5) = 2.9 >= 0
  // The same rows read from their scaled columns (x = xlo + xs lx + ys xy).
  const Packing scaled = read_atoms(snapshot("xy xz yz pp pp pp", bounds, "id other_x other_y xs ys radius", rows));
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(scaled.discs[k].x, unscaled.discs[k].x, 1e-14);
    EXPECT_NEAR(scaled.discs[k].y, unscaled.discs[k].y, 1e-14);
  }
}

TEST(LammpsBox, TriclinicPositionsAreWrappedInTheShearedFrame) {
  // xy = 2: the top edge runs from x = 2 to 12. (11.5, 4) is inside
  // (fractional 11.5 - 1.6 = 9.9); (0.5, 4) is not (-1.1) and moves by lx.
  const Packing p = read_atoms(snapshot("xy xz yz pp pp pp", "0 12 2\n0 5 0\n-0.5 0.5 0\n", "id x y radius",
                                        "1 11.5 4 0.5\n2 0.5 4 0.5\n"));
  EXPECT_DOUBLE_EQ(p.box.lx(), 10);
  EXPECT_DOUBLE_EQ(p.box.xy(), 2);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 11.5);
  EXPECT_DOUBLE_EQ(p.discs[1].x, 10.5);
}

TEST(LammpsBox, TriclinicErrors) {
  expect_atom_error(snapshot("xy xz yz pp pp pp", "0 12 2\n0 5 1\n-0.5 0.5 0\n", "id x y radius", "1 1 1 0.5\n"), 7,
                    "a 2D box has xz = 0");
  expect_atom_error(snapshot("xy xz yz pp pp pp", "0 12 2\n0 5 0\n-0.5 0.5 0.5\n", "id x y radius", "1 1 1 0.5\n"), 8,
                    "a 2D box has yz = 0");
  expect_atom_error(snapshot("xy xz yz pp ff pp", "0 12 2\n0 5 0\n-0.5 0.5 0\n", "id x y radius", "1 1 1 0.5\n"), 8,
                    "must be periodic in x and y");
  expect_atom_error(snapshot("xy pp pp pp", "0 12 2\n0 5 0\n-0.5 0.5 0\n", "id x y radius", "1 1 1 0.5\n"), 5,
                    "names its tilts 'xy xz yz'");
}

TEST(LammpsBox, MassColumnFillsTheDiscMass) {
  const Packing p = read_atoms(snapshot("pp pp pp", box_10_by_5, "id x y radius mass", "1 1 1 0.5 0.25\n"));
  EXPECT_DOUBLE_EQ(p.discs[0].mass, 0.25);
  EXPECT_EQ(read_atoms(snapshot("pp pp pp", box_10_by_5, "id x y radius", "1 1 1 0.5\n")).discs[0].mass, 0);
  expect_atom_error(snapshot("pp pp pp", box_10_by_5, "id x y radius mass", "1 1 1 0.5 0\n"), 10, "mass must be > 0");
}

// data/samples/wall_contacts.atoms: written by LAMMPS 29 Sep 2021 from
// data/samples/in.wall_contacts (fix walls ... wall/gran ... yplane 0 4
// contacts): disc 1 presses on the floor with overlap 0.05, disc 2 on the
// ceiling with overlap 0.1 (kn = 1000), disc 3 touches nothing.
TEST(LammpsBox, WallContactsOfFixWallGranAreRead) {
  ReadOptions options;
  options.wall_contact_fixes = {"walls"};
  const Packing p = read_packing_file(data_dir + "/samples/wall_contacts.atoms", options);
  EXPECT_TRUE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  ASSERT_EQ(p.walls.size(), 2u);
  EXPECT_TRUE(p.has_wall_forces);
  ASSERT_EQ(p.wall_contacts.size(), 2u);
  const WallContact& floor = p.wall_contacts[0];
  EXPECT_EQ(p.discs[floor.disc].id, 1);
  EXPECT_EQ(p.walls[floor.wall].face, BoxFace::ylo);
  EXPECT_DOUBLE_EQ(floor.fx, 0);
  EXPECT_DOUBLE_EQ(floor.fy, 49.999999999999993);  // pushes the disc up, into the box
  EXPECT_EQ(floor.line, 10);
  const WallContact& ceiling = p.wall_contacts[1];
  EXPECT_EQ(p.discs[ceiling.disc].id, 2);
  EXPECT_EQ(p.walls[ceiling.wall].face, BoxFace::yhi);
  EXPECT_DOUBLE_EQ(ceiling.fy, -100.00000000000009);
  EXPECT_DOUBLE_EQ(p.discs[0].mass, 0.52359877559829882);
  // Without the fix named, the same dump has walls but no wall forces.
  const Packing plain = read_packing_file(data_dir + "/samples/wall_contacts.atoms", ReadOptions{});
  EXPECT_EQ(plain.walls.size(), 2u);
  EXPECT_FALSE(plain.has_wall_forces);
  EXPECT_TRUE(plain.wall_contacts.empty());
}

TEST(LammpsBox, WallContactErrors) {
  const std::string columns = "id x y radius f_w[1] f_w[2] f_w[3] f_w[4] f_w[5] f_w[6] f_w[7] f_w[8]";
  // The disc is 1.5 from the floor its contact names.
  expect_atom_error(snapshot("pp ff pp", box_10_by_5, columns, "1 1 2 0.5 1 0 5 0 1 0 0 0.5\n"), 10,
                    "wall contact of disc 1 with the wall at ylo: the disc does not touch that wall", {"w"});
  // A contact point inside the box is on no wall.
  expect_atom_error(snapshot("pp ff pp", box_10_by_5, columns, "1 1 2 0.5 1 0 5 0 1 1.7 0 0.5\n"), 10,
                    "its contact point lies on no wall", {"w"});
  expect_atom_error(snapshot("pp ff pp", box_10_by_5, "id x y radius f_w[1] f_w[2]", "1 1 2 0.5 0 0\n"), 9,
                    "ITEM: ATOMS has no column f_w[3] of the wall contacts of fix w", {"w"});
}

TEST(LammpsBox, ContactImageInATiltedBox) {
  // xy = 4: disc 2 at (13.5, 4.8) touches disc 1 at (0.3, 0.3) through the
  // image (-1, -1), at (13.5 - 10 - 4, 4.8 - 5) = (-0.5, -0.2).
  Packing p = read_atoms(snapshot("xy xz yz pp pp pp", "0 14 4\n0 5 0\n-0.5 0.5 0\n", "id x y radius",
                                  "1 0.3 0.3 0.5\n2 13.5 4.8 0.5\n"));
  read_contacts(snapshot("xy xz yz pp pp pp", "0 14 4\n0 5 0\n-0.5 0.5 0\n", "c_p[1] c_p[2] c_f[1] c_f[2]",
                         "1 2 0.8 0.5\n", "ENTRIES"),
                p);
  ASSERT_EQ(p.contacts.size(), 1u);
  EXPECT_EQ(p.contacts[0].image, (cellstress::mechanics::Image{-1, -1}));
  // With the branch vector given, the same image.
  Packing q = read_atoms(snapshot("xy xz yz pp pp pp", "0 14 4\n0 5 0\n-0.5 0.5 0\n", "id x y radius",
                                  "1 0.3 0.3 0.5\n2 13.5 4.8 0.5\n"));
  read_contacts(snapshot("xy xz yz pp pp pp", "0 14 4\n0 5 0\n-0.5 0.5 0\n", "c_p[1] c_p[2] c_f[1] c_f[2] c_d[1] c_d[2]",
                         "1 2 0.8 0.5 -0.8 -0.5\n", "ENTRIES"),
                q, "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2],dx=c_d[1],dy=c_d[2]");
  EXPECT_EQ(q.contacts[0].image, (cellstress::mechanics::Image{-1, -1}));
  // The contact dump's box must have the atom dump's tilt.
  expect_input_error(
      [&] {
        read_contacts(snapshot("pp pp pp", "0 10\n0 5\n-0.5 0.5\n", "c_p[1] c_p[2] c_f[1] c_f[2]", "1 2 0.8 0.5\n", "ENTRIES"),
                      p);
      },
      "c.dump", 6, "differs from the atom dump's");
}

TEST(LammpsBox, ContactsAlongABoundedDirectionTakeImageZero) {
  // Bounded in y: discs at y = 0.2 and 4.8 are 4.6 apart, not neighbours
  // through y; the contact is taken without an image.
  Packing p = read_atoms(snapshot("pp ff pp", box_10_by_5, "id x y radius", "1 1 0.6 0.5\n2 1 4.4 0.5\n"));
  read_contacts(snapshot("pp ff pp", box_10_by_5, "c_p[1] c_p[2] c_f[1] c_f[2]", "1 2 0 -1\n", "ENTRIES"), p);
  EXPECT_EQ(p.contacts[0].image, (cellstress::mechanics::Image{0, 0}));
  // A branch vector through the bounded direction matches no image.
  Packing q = read_atoms(snapshot("pp ff pp", box_10_by_5, "id x y radius", "1 1 0.6 0.5\n2 1 4.4 0.5\n"));
  expect_input_error(
      [&] {
        read_contacts(snapshot("pp ff pp", box_10_by_5, "c_p[1] c_p[2] c_f[1] c_f[2] c_d[1] c_d[2]", "1 2 0 1 0 -1.2\n",
                               "ENTRIES"),
                      q, "i=c_p[1],j=c_p[2],fx=c_f[1],fy=c_f[2],dx=c_d[1],dy=c_d[2]");
      },
      "c.dump", 10, "along a bounded direction only image 0 exists");
  // A periodic contact dump for a bounded atom dump.
  expect_input_error(
      [&] { read_contacts(snapshot("pp pp pp", box_10_by_5, "c_p[1] c_p[2] c_f[1] c_f[2]", "1 2 0 -1\n", "ENTRIES"), q); },
      "c.dump", 6, "differs from the atom dump's");
}
