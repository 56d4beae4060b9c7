#include "cellstress/io/native_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "input_error_matchers.hpp"

#include <unistd.h>

using namespace cellstress::io;

namespace {

Packing read_text(const std::string& text, const std::string& name = "p.txt") {
  std::istringstream in(text);
  return read_native_packing(in, name);
}

void expect_error(const std::string& text, long line, const std::string& words) {
  expect_input_error([&] { read_text(text); }, "p.txt", line, words);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Packing awkward_packing() {
  Packing p;
  p.box = cellstress::mechanics::Box(10.0 / 3.0, std::nextafter(7.0, 8.0));
  p.metadata = {{"protocol", "iso"}, {"mu", "0.5"}, {"note", "two words  and spaces"}, {"empty", ""}};
  p.has_velocities = true;
  p.has_forces = true;
  const double tiny = std::numeric_limits<double>::denorm_min();
  p.discs = {{7, 0.1, 0.2, 1.0 / 3.0, -0.0, 1e-300, tiny},
             {-3, std::nextafter(10.0 / 3.0, 0.0), 0.0, 1.2345678901234567, 1e300, -2.5e-17, 3.0},
             {1000000000000, 1.5, 6.999999999999999, 0.667, 0, 0, 0}};
  Contact self;
  self.i = 0, self.j = 0, self.image.x = 1, self.image.y = 0, self.fx = -1e-7, self.fy = 0.1;
  self.has_point = true, self.px = 0.1 + 1.0 / 3.0, self.py = 0.2;
  Contact pair;
  pair.i = 1, pair.j = 2, pair.image.x = 0, pair.image.y = -1, pair.fx = 2.0 / 3.0, pair.fy = -tiny;
  pair.has_point = true, pair.px = 3.0, pair.py = -0.5;
  p.contacts = {self, pair};
  return p;
}

}  // namespace

TEST(NativeFormat, RoundTripIsBitExact) {
  const Packing original = awkward_packing();
  std::ostringstream first;
  write_native_packing(original, first);
  const Packing back = read_text(first.str());

  ASSERT_TRUE(same_bits(back.box.lx(), original.box.lx()));
  ASSERT_TRUE(same_bits(back.box.ly(), original.box.ly()));
  EXPECT_EQ(back.metadata, original.metadata);
  EXPECT_TRUE(back.has_velocities);
  EXPECT_TRUE(back.has_forces);
  EXPECT_TRUE(back.notes.empty());
  ASSERT_EQ(back.discs.size(), original.discs.size());
  for (std::size_t k = 0; k < original.discs.size(); ++k) {
    const Disc &a = original.discs[k], &b = back.discs[k];
    EXPECT_EQ(b.id, a.id);
    for (auto [u, v] : {std::pair{a.x, b.x}, {a.y, b.y}, {a.r, b.r}, {a.vx, b.vx}, {a.vy, b.vy}, {a.omega, b.omega}})
      EXPECT_TRUE(same_bits(u, v)) << "disc " << k << ": " << u << " vs " << v;
  }
  ASSERT_EQ(back.contacts.size(), original.contacts.size());
  for (std::size_t k = 0; k < original.contacts.size(); ++k) {
    const Contact &a = original.contacts[k], &b = back.contacts[k];
    EXPECT_EQ(std::tie(b.i, b.j, b.image.x, b.image.y, b.has_point), std::tie(a.i, a.j, a.image.x, a.image.y, a.has_point));
    for (auto [u, v] : {std::pair{a.fx, b.fx}, {a.fy, b.fy}, {a.px, b.px}, {a.py, b.py}})
      EXPECT_TRUE(same_bits(u, v)) << "contact " << k << ": " << u << " vs " << v;
  }
  std::ostringstream second;
  write_native_packing(back, second);
  EXPECT_EQ(second.str(), first.str());
}

TEST(NativeFormat, WritesTheDocumentedLayout) {
  Packing p;
  p.box = cellstress::mechanics::Box(4, 2.5);
  p.metadata = {{"seed", "42"}};
  p.discs = {{1, 1, 1, 0.5}, {2, 2, 1, 0.5}};
  p.has_forces = true;
  Contact c;
  c.i = 0, c.j = 1, c.fx = -0.25, c.fy = 0;
  p.contacts = {c};
  std::ostringstream out;
  write_native_packing(p, out);
  EXPECT_EQ(out.str(),
            "cellstress-packing 1\n"
            "meta seed 42\n"
            "box 4 2.5\n"
            "discs 2 id x y r\n"
            "1 1 1 0.5\n"
            "2 2 1 0.5\n"
            "contacts 1 i j sx sy fx fy\n"
            "1 2 0 0 -0.25 0\n"
            "end\n");
}

TEST(NativeFormat, PositionsOnlyPackingHasNoContactSection) {
  Packing p;
  p.box = cellstress::mechanics::Box(3, 3);
  p.discs = {{5, 1, 1, 1}};
  std::ostringstream out;
  write_native_packing(p, out);
  EXPECT_EQ(out.str().find("contacts"), std::string::npos);
  const Packing back = read_text(out.str());
  EXPECT_FALSE(back.has_forces);
  EXPECT_TRUE(back.contacts.empty());
}

TEST(NativeFormat, ReadsCommentsBlankLinesCrlfAndColumnsInAnyOrder) {
  const Packing p = read_text(
      "cellstress-packing 1\r\n"
      "# made by hand\r\n"
      "\r\n"
      "meta protocol aniso\r\n"
      "box 10 20\r\n"
      "discs 2 r x y id\r\n"
      "0.5 1 2 10\r\n"
      "  # a comment between rows\r\n"
      "0.75 3 2 11\r\n"
      "contacts 1 fx fy i j sx sy px py\r\n"
      "+1.5 -2 10 11 0 0 1.5 2\r\n"
      "end\r\n");
  EXPECT_EQ(p.source, "p.txt");
  ASSERT_EQ(p.discs.size(), 2u);
  EXPECT_EQ(p.discs[1].id, 11);
  EXPECT_EQ(p.discs[1].x, 3);
  EXPECT_EQ(p.discs[1].r, 0.75);
  EXPECT_EQ(p.discs[0].line, 7);
  EXPECT_EQ(p.discs[1].line, 9);
  EXPECT_FALSE(p.has_velocities);
  ASSERT_EQ(p.contacts.size(), 1u);
  EXPECT_EQ(p.contacts[0].i, 0u);
  EXPECT_EQ(p.contacts[0].j, 1u);
  EXPECT_EQ(p.contacts[0].fx, 1.5);
  EXPECT_EQ(p.contacts[0].fy, -2);
  EXPECT_TRUE(p.contacts[0].has_point);
  EXPECT_EQ(p.contacts[0].line, 11);
  ASSERT_NE(find_metadata(p, "protocol"), nullptr);
  EXPECT_EQ(*find_metadata(p, "protocol"), "aniso");
}

TEST(NativeFormat, WrapsOutsideDiscsAndKeepsContactBranchVectors) {
  // Disc 2 sits at x = 10.5 in a box of 10: it moves to 0.5, so the contact
  // 1-2 (branch vector +1 in x) must now go through the image sx = +1.
  const Packing p = read_text(
      "cellstress-packing 1\n"
      "box 10 10\n"
      "discs 3 id x y r\n"
      "1 9.5 5 0.6\n"
      "2 10.5 5 0.6\n"
      "3 -20.25 5 0.5\n"
      "contacts 1 i j sx sy fx fy px py\n"
      "2 1 0 0 1 0 10 5\n"
      "end\n");
  EXPECT_DOUBLE_EQ(p.discs[1].x, 0.5);
  EXPECT_DOUBLE_EQ(p.discs[2].x, 9.75);
  EXPECT_DOUBLE_EQ(p.discs[0].x, 9.5);
  const Contact& c = p.contacts[0];
  EXPECT_EQ(c.i, 1u);
  EXPECT_EQ(c.image.x, -1);
  EXPECT_EQ(c.image.y, 0);
  EXPECT_DOUBLE_EQ(p.discs[c.j].x + c.image.x * p.box.lx() - p.discs[c.i].x, -1.0);
  EXPECT_DOUBLE_EQ(c.px, 0.0);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_EQ(p.notes[0], "2 discs lay outside the box and were wrapped into it");
}

TEST(NativeFormat, WrappedCoordinatesStayInsideTheBoxDespiteRounding) {
  const Packing p = read_text("cellstress-packing 1\nbox 1 1\ndiscs 2 id x y r\n1 -1e-300 1 0.1\n2 0.5 -1e-17 0.1\nend\n");
  for (const Disc& d : p.discs) {
    EXPECT_GE(d.x, 0.0);
    EXPECT_LT(d.x, 1.0);
    EXPECT_GE(d.y, 0.0);
    EXPECT_LT(d.y, 1.0);
  }
}

TEST(NativeFormatErrors, EmptyFile) { expect_error("", 0, "empty file"); }

TEST(NativeFormatErrors, UnknownVersionSaysWhichVersionsAreKnown) {
  expect_error("cellstress-packing 2\nbox 1 1\n", 1, "version '2' is not supported; this reader knows version 1");
}

TEST(NativeFormatErrors, NotAPacking) { expect_error("hello\n", 1, "not a cellstress packing"); }

TEST(NativeFormatErrors, TruncatedInsideTheDiscs) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 3 id x y r\n1 0 0 0.5\n2 1 1 0.5\n", 5,
               "file ends after 2 of the 3 disc rows");
}

TEST(NativeFormatErrors, TruncatedBeforeTheEndLine) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 0.5\n", 4, "file ends before the 'end' line");
}

TEST(NativeFormatErrors, TruncatedInTheMiddleOfARow) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0", 4, "disc row has 3 fields");
}

TEST(NativeFormatErrors, FewerRowsThanTheCount) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 2 id x y r\n1 0 0 0.5\nend\n", 5,
               "the discs section has 1 rows, its header says 2");
}

TEST(NativeFormatErrors, MoreRowsThanTheCount) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 0.5\n2 1 1 0.5\nend\n", 5,
               "unexpected line starting '2'");
}

TEST(NativeFormatErrors, NotANumber) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 zero 0.5\nend\n", 4, "disc y: 'zero' is not a number");
}

TEST(NativeFormatErrors, NanAndInfinity) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 nan 0 0.5\nend\n", 4, "disc x: 'nan' is not finite");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 inf\nend\n", 4, "disc radius: 'inf' is not finite");
  expect_error("cellstress-packing 1\nbox 2 -infinity\n", 2, "is not finite");
}

TEST(NativeFormatErrors, HugeNumbersAreRejectedNotWrapped) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 1e999 0 0.5\nend\n", 4, "out of the range of a double");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n99999999999999999999 0 0 0.5\nend\n", 4, "too large");
  expect_error("cellstress-packing 1\nbox 1e-300 2\ndiscs 1 id x y r\n1 1e300 0 0.5\nend\n", 4,
               "disc 1 lies more than 1e6 box lengths outside the box");
}

TEST(NativeFormatErrors, NonPositiveRadius) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 2 id x y r\n1 0 0 0.5\n2 1 1 0\nend\n", 5, "disc 2: radius must be > 0");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 -1\nend\n", 4, "radius must be > 0");
}

// A disc may overlap its first images (a self-contact), not its second ones:
// its radius must be below both box lengths.
TEST(NativeFormatErrors, ADiscAsLargeAsTheBoxIsRefused) {
  expect_error("cellstress-packing 1\nbox 4 2\ndiscs 2 id x y r\n1 0 0 0.5\n2 1 1 2\nend\n", 5,
               "disc 2 has radius 2, not smaller than the box (4 x 2)");
  expect_error("cellstress-packing 1\nbox 1 1\ndiscs 2 id x y r\n1 0.2 0.2 0.3\n9 0.7 0.7 3000\nend\n", 5,
               "disc 9 has radius 3000, not smaller than the box (1 x 1)");
  EXPECT_NO_THROW(read_text("cellstress-packing 1\nbox 4 2\ndiscs 1 id x y r\n1 0 0 1.999\nend\n"));
}

TEST(NativeFormatErrors, NonPositiveBox) {
  expect_error("cellstress-packing 1\nbox 2 0\n", 2, "box lengths must be > 0");
  expect_error("cellstress-packing 1\nbox -2 1\n", 2, "box lengths must be > 0");
  expect_error("cellstress-packing 1\nbox 2\n", 2, "'box LX LY'");
}

TEST(NativeFormatErrors, DuplicateIdNamesBothLines) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 2 id x y r\n7 0 0 0.5\n7 1 1 0.5\nend\n", 5,
               "duplicate disc id 7 (first at line 4)");
}

TEST(NativeFormatErrors, ContactNamingAMissingDisc) {
  expect_error(
      "cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 0.5\ncontacts 1 i j sx sy fx fy\n1 9 0 0 1 1\nend\n", 6,
      "contact j names disc id 9, which is not among the discs");
}

TEST(NativeFormatErrors, SelfContactWithoutImageShift) {
  expect_error(
      "cellstress-packing 1\nbox 2 2\ndiscs 1 id x y r\n1 0 0 0.5\ncontacts 1 i j sx sy fx fy\n1 1 0 0 1 1\nend\n", 6,
      "joins a disc to itself without an image shift");
}

TEST(NativeFormatErrors, ContactListedTwiceAsItsMirror) {
  expect_error(
      "cellstress-packing 1\nbox 2 2\ndiscs 2 id x y r\n1 0 0 0.5\n2 1 0 0.5\n"
      "contacts 2 i j sx sy fx fy\n1 2 1 0 1 0\n2 1 -1 0 -1 0\nend\n",
      8, "is listed twice (first at line 7)");
}

TEST(NativeFormatErrors, TheFirstRepeatInListOrderIsReported) {
  // Line 10 repeats line 9 (as its mirror), line 11 repeats line 8 and line
  // 12 line 9 again: line 10 is the first repeat, whichever disc it sorts
  // under.
  expect_error(
      "cellstress-packing 1\nbox 4 4\ndiscs 3 id x y r\n1 0 0 0.5\n2 1 0 0.5\n3 2 0 0.5\n"
      "contacts 5 i j sx sy fx fy\n1 2 0 0 -1 0\n3 2 0 0 1 0\n2 3 0 0 -1 0\n2 1 0 0 1 0\n3 2 0 0 1 0\nend\n",
      10, "is listed twice (first at line 9)");
}

TEST(NativeFormatErrors, AHugeClaimedCountIsNotTrusted) {
  // A count far beyond what the file can hold is an error, found without
  // reserving memory for the claim.
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1000000000000 id x y r\n1 0 0 0.5\nend\n", 5,
               "the discs section has 1 rows, its header says 1000000000000");
}

TEST(NativeFormatErrors, UnknownSectionAndColumn) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 0 id x y r\nbonds 0\nend\n", 4, "unexpected line starting 'bonds'");
  expect_error("cellstress-packing 1\nmeta a b\nboxes 2 2\n", 3, "expected 'meta KEY VALUE' or 'box LX LY'");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 0 id x y r z\n", 3, "unknown column 'z'");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 0 id x y\n", 3, "required column 'r' is missing");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 0 id x y r vx\n", 3, "go together");
}

TEST(NativeFormatErrors, SectionsOutOfOrder) {
  expect_error("cellstress-packing 1\nbox 2 2\nmeta a b\n", 3, "unexpected line starting 'meta'");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 0 id x y r\nend\nend\n", 5, "content after the 'end' line");
}

TEST(NativeFormatErrors, DuplicateMetaKey) {
  expect_error("cellstress-packing 1\nmeta mu 0.5\nmeta mu 1\n", 3, "meta key 'mu' given twice (first at line 2)");
}

TEST(NativeFormatErrors, MetaWithAControlCharacter) {
  // A stray '\r' or NUL would not survive writing the packing and reading it back.
  expect_error(std::string("cellstress-packing 1\nmeta note a\rb\n"), 2, "control character");
  expect_error(std::string("cellstress-packing 1\nmeta no\0te ab\n", 35), 2, "control character");
}

TEST(NativeFormatErrors, HugeCountsDoNotAllocate) {
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1000000000000 id x y r\n1 0 0 0.5\n", 4,
               "file ends after 1 of the 1000000000000 disc rows");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs 1000000000000000 id x y r\n", 3, "exceeds the limit");
  expect_error("cellstress-packing 1\nbox 2 2\ndiscs -1 id x y r\n", 3, "is negative");
}

TEST(NativeFormatWriter, RejectsWhatTheFormatCannotHold) {
  Packing p;
  p.box = cellstress::mechanics::Box(1, 1);
  p.metadata = {{"two words", "x"}};
  std::ostringstream out;
  EXPECT_THROW(write_native_packing(p, out), std::invalid_argument);
  p.metadata = {};
  p.discs = {{1, std::nan(""), 0, 1}};
  EXPECT_THROW(write_native_packing(p, out), std::invalid_argument);
}

TEST(NativeFormatWriter, SaveWritesAFileThatReadsBack) {
  const auto path = (std::filesystem::temp_directory_path() / ("cellstress_io_save_test_" + std::to_string(::getpid()) + ".txt")).string();
  const Packing original = awkward_packing();
  save_native_packing(original, path);
  std::ifstream in(path);
  const Packing back = read_native_packing(in, path);
  EXPECT_EQ(back.discs.size(), original.discs.size());
  EXPECT_EQ(back.source, path);
  std::filesystem::remove(path);
}
