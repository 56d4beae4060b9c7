// Native format version 2: the boundary, the tilt, walls, wall contacts,
// masses and body forces; version 1 for everything else.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "cellstress/io/native_format.hpp"
#include "input_error_matchers.hpp"

using namespace cellstress::io;
using cellstress::mechanics::Box;

namespace {

Packing read_text(const std::string& text) {
  std::istringstream in(text);
  return read_native_packing(in, "p.txt");
}

void expect_error(const std::string& text, long line, const std::string& words) {
  expect_input_error([&] { read_text(text); }, "p.txt", line, words);
}

std::string write_text(const Packing& packing) {
  std::ostringstream out;
  write_native_packing(packing, out);
  return out.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Two discs between a floor and a ceiling (periodic in x), one pressing on
// each, under gravity.
Packing walled_packing() {
  Packing p;
  p.box = Box(4, 3, 0, true, false);
  p.walls = {{BoxFace::ylo, 0}, {BoxFace::yhi, 0}};
  p.discs = {{1, 1, 0.49, 0.5}, {2, 3, 2.55, 0.5}};
  p.discs[0].mass = 0.25;
  p.discs[1].mass = 1.0 / 3.0;
  p.body_forces = {{0, -0.25 * 9.81}, {0.1, -9.81 / 3.0}};
  p.has_forces = true;
  p.has_wall_forces = true;
  p.wall_contacts = {{0, 0, 0.001, 10.0 / 3.0, 0}, {1, 1, 0, -2.5, 0}};
  return p;
}

}  // namespace

TEST(NativeFormatV2, WritesTheDocumentedLayout) {
  EXPECT_EQ(write_text(walled_packing()),
            "cellstress-packing 2\n"
            "box 4 3\n"
            "boundary periodic bounded\n"
            "walls ylo yhi\n"
            "discs 2 id x y r mass bx by\n"
            "1 1 0.48999999999999999 0.5 0.25 0 -2.4525000000000001\n"
            "2 3 2.5499999999999998 0.5 0.33333333333333331 0.10000000000000001 -3.27\n"
            "contacts 0 i j sx sy fx fy\n"
            "wall-contacts 2 id face fx fy\n"
            "1 ylo 0.001 3.3333333333333335\n"
            "2 yhi 0 -2.5\n"
            "end\n");
}

TEST(NativeFormatV2, RoundTripIsBitExact) {
  Packing original = walled_packing();
  const Packing back = read_text(write_text(original));
  EXPECT_TRUE(back.box.periodic_x());
  EXPECT_FALSE(back.box.periodic_y());
  ASSERT_EQ(back.walls.size(), 2u);
  EXPECT_EQ(back.walls[0].face, BoxFace::ylo);
  EXPECT_EQ(back.walls[0].line, 4);
  EXPECT_EQ(back.walls[1].face, BoxFace::yhi);
  ASSERT_EQ(back.discs.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(same_bits(back.discs[k].mass, original.discs[k].mass));
    EXPECT_TRUE(same_bits(back.body_forces[k].x, original.body_forces[k].x));
    EXPECT_TRUE(same_bits(back.body_forces[k].y, original.body_forces[k].y));
  }
  EXPECT_TRUE(back.has_wall_forces);
  ASSERT_EQ(back.wall_contacts.size(), 2u);
  EXPECT_EQ(back.wall_contacts[1].disc, 1u);
  EXPECT_EQ(back.wall_contacts[1].wall, 1u);
  EXPECT_EQ(back.wall_contacts[1].fy, -2.5);
  EXPECT_EQ(back.wall_contacts[0].line, 10);
  EXPECT_EQ(write_text(back), write_text(original));
}

TEST(NativeFormatV2, TiltedBoxRoundTripsAndWrapsInTheShearedFrame) {
  Packing p;
  p.box = Box(10, 5, 2.5, true, true);
  p.discs = {{1, 11.5, 4, 0.5}};
  const std::string text = write_text(p);
  EXPECT_NE(text.find("cellstress-packing 2\nbox 10 5\nboundary periodic periodic\ntilt 2.5\ndiscs 1 id x y r\n"),
            std::string::npos)
      << text;
  const Packing back = read_text(text);
  EXPECT_EQ(back.box.xy(), 2.5);
  EXPECT_EQ(back.discs[0].x, 11.5);  // fractional x 11.5 - 4 * 0.5 = 9.5: inside
  // (0.5, 4) lies left of the sheared box: moved by lx.
  const Packing moved = read_text("cellstress-packing 2\nbox 10 5\ntilt 2.5\ndiscs 1 id x y r\n1 0.5 4 0.5\nend\n");
  EXPECT_EQ(moved.discs[0].x, 10.5);
}

TEST(NativeFormatV2, APlainPeriodicPackingIsWrittenAsVersion1) {
  Packing p;
  p.box = Box(4, 3);
  p.discs = {{1, 1, 1, 0.5}};
  EXPECT_EQ(write_text(p), "cellstress-packing 1\nbox 4 3\ndiscs 1 id x y r\n1 1 1 0.5\nend\n");
  // Version 2 with nothing new reads as the same packing.
  const Packing back = read_text("cellstress-packing 2\nbox 4 3\nboundary periodic periodic\ndiscs 1 id x y r\n1 1 1 0.5\nend\n");
  EXPECT_EQ(write_text(back), write_text(p));
}

TEST(NativeFormatV2, OpenBoxWithoutWalls) {
  const Packing p = read_text("cellstress-packing 2\nbox 4 3\nboundary bounded bounded\ndiscs 2 id x y r\n"
                              "1 0 0 0.5\n2 4 3 0.5\nend\n");
  EXPECT_FALSE(p.box.periodic_x());
  EXPECT_FALSE(p.box.periodic_y());
  EXPECT_TRUE(p.walls.empty());
  EXPECT_FALSE(p.has_wall_forces);
  EXPECT_EQ(p.discs[1].x, 4);  // on the face: inside, not wrapped
}

TEST(NativeFormatV2Errors, Version1KnowsNoneOfTheNewLines) {
  expect_error("cellstress-packing 1\nbox 4 3\nboundary periodic bounded\n", 3, "unexpected line starting 'boundary'");
  expect_error("cellstress-packing 1\nbox 4 3\ndiscs 0 id x y r mass\n", 3, "unknown column 'mass'");
  expect_error("cellstress-packing 1\nbox 4 3\ndiscs 0 id x y r\nwall-contacts 0 id face fx fy\nend\n", 4,
               "unexpected line starting 'wall-contacts'");
}

TEST(NativeFormatV2Errors, BoxLines) {
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic\n", 3, "'boundary X Y'");
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic walled\n", 3, "'walled' is neither periodic nor bounded");
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic bounded\ntilt 1\n", 4, "a tilted box must be periodic");
  expect_error("cellstress-packing 2\nbox 4 3\ntilt 4e7\n", 3, "tilt XY: '4e7' is beyond 1e6 box lengths");
  expect_error("cellstress-packing 2\nbox 4 3\ntilt 1\nboundary periodic periodic\n", 4,
               "unexpected line starting 'boundary'");
  expect_error("cellstress-packing 2\nbox 4 3\nboundary bounded bounded\nwalls\n", 4, "at least one face");
  expect_error("cellstress-packing 2\nbox 4 3\nboundary bounded bounded\nwalls top\n", 4, "'top' is not a face");
}

TEST(NativeFormatV2Errors, AWallOnAPeriodicDirection) {
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic bounded\nwalls ylo xhi\ndiscs 0 id x y r\nend\n", 4,
               "a wall at xhi, but the box is periodic in x");
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic bounded\nwalls ylo ylo\ndiscs 0 id x y r\nend\n", 4,
               "two walls at ylo");
}

TEST(NativeFormatV2Errors, ADiscOutsideABoundedBoxOrCrossingAWall) {
  const std::string head = "cellstress-packing 2\nbox 4 3\nboundary bounded bounded\nwalls ylo\ndiscs 2 id x y r\n";
  expect_error(head + "1 1 1 0.5\n2 4.5 1 0.5\nend\n", 7, "disc 2 lies outside the box: its centre (4.5) is beyond the bounded face xhi");
  expect_error(head + "1 1 1 0.5\n2 1 -0.01 0.5\nend\n", 7, "disc 2 crosses the wall at ylo");
  // Overlapping the wall by less than its radius is fine.
  EXPECT_NO_THROW(read_text(head + "1 1 1 0.5\n2 1 0.01 0.5\nend\n"));
}

TEST(NativeFormatV2Errors, WallContacts) {
  const std::string head =
      "cellstress-packing 2\nbox 4 3\nboundary periodic bounded\nwalls ylo\ndiscs 2 id x y r\n1 1 0.5 0.5\n2 3 1.5 0.5\n";
  expect_error(head + "wall-contacts 1 id face fx fy\n2 ylo 0 1\nend\n", 9,
               "wall contact of disc 2 with the wall at ylo: the disc does not touch that wall");
  expect_error(head + "wall-contacts 1 id face fx fy\n1 yhi 0 1\nend\n", 9, "face yhi, which has no wall");
  expect_error(head + "wall-contacts 1 id face fx fy\n5 ylo 0 1\nend\n", 9, "disc id 5, which is not among the discs");
  expect_error(head + "wall-contacts 2 id face fx fy\n1 ylo 0 1\n1 ylo 0 1\nend\n", 10, "listed twice (first at line 9)");
  expect_error(head + "wall-contacts 1 id face fx\n", 8, "required column 'fy' is missing");
  const Packing p = read_text(head + "wall-contacts 1 face id fy fx\nylo 1 1 0\nend\n");
  EXPECT_EQ(p.wall_contacts[0].fy, 1);
  EXPECT_EQ(p.wall_contacts[0].fx, 0);
}

TEST(NativeFormatV2Errors, AContactImageAlongABoundedDirection) {
  expect_error("cellstress-packing 2\nbox 4 3\nboundary periodic bounded\ndiscs 2 id x y r\n1 1 0.4 0.5\n2 1 2.6 0.5\n"
               "contacts 2 i j sx sy fx fy\n1 2 1 0 0 0\n1 2 0 -1 0 1\nend\n",
               9, "contact 1-2 image (0,-1) has an image along y, which is bounded");
}

TEST(NativeFormatV2Errors, MassesAndBodyForces) {
  const std::string head = "cellstress-packing 2\nbox 4 3\n";
  expect_error(head + "discs 1 id x y r mass\n1 1 1 0.5 0\nend\n", 4, "mass must be > 0");
  expect_error(head + "discs 1 id x y r bx\n", 3, "go together");
  Packing p;
  p.box = Box(4, 3);
  p.discs = {{1, 1, 1, 0.5}, {2, 3, 1, 0.5}};
  p.discs[0].mass = 1;
  EXPECT_THROW(write_text(p), std::invalid_argument);  // a mass for one disc only
  p.discs[1].mass = 1;
  p.body_forces = {{0, 1}};
  EXPECT_THROW(write_text(p), std::invalid_argument);  // a body force for one disc only
}

// The example of data/FORMATS.md.
TEST(NativeFormatV2, TheDocumentedExampleReads) {
  std::ifstream in(std::string(CELLSTRESS_DATA_DIR) + "/samples/floor_and_ceiling.packing");
  const Packing p = read_native_packing(in, "floor_and_ceiling.packing");
  EXPECT_FALSE(p.box.periodic_y());
  ASSERT_EQ(p.walls.size(), 2u);
  ASSERT_EQ(p.wall_contacts.size(), 2u);
  EXPECT_EQ(p.wall_contacts[0].fy, -p.body_forces[0].y);  // the floor carries disc 1's weight
  EXPECT_EQ(p.discs[1].mass, 1.0 / 3.0);
  EXPECT_EQ(p.discs[1].y + p.discs[1].r, p.box.ly());  // disc 2 just touches the ceiling
}
