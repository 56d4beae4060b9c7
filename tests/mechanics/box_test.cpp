// The box: translations of images and the one wrap, rectangular, tilted
// and bounded.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cellstress/mechanics/box.hpp"

using namespace cellstress::mechanics;

TEST(Box, TranslationOfAnImageIsWholeBoxLengths) {
  const Box box(3.0, 5.0);
  const Vector2 t = box.translation(Image{2, -1});
  EXPECT_EQ(t.x, 6.0);
  EXPECT_EQ(t.y, -5.0);
  EXPECT_EQ(box.area(), 15.0);
}

TEST(Box, WrapRemovesWholeLengthsAndCountsThem) {
  const Box box(2.0, 4.0);
  const WrappedPoint w = box.wrap(5.5, -1.0);
  EXPECT_EQ(w.position.x, 1.5);
  EXPECT_EQ(w.position.y, 3.0);
  EXPECT_EQ(w.image, (Image{2, -1}));
  const WrappedPoint inside = box.wrap(0.0, 3.75);
  EXPECT_EQ(inside.position.x, 0.0);
  EXPECT_EQ(inside.position.y, 3.75);
  EXPECT_EQ(inside.image, Image{});
}

// -1e-17 lies in the image -1, at 1 - 1e-17, which rounds to 1 = lx: the
// wrapped coordinate would sit on the far edge. It becomes 0 of the image 0,
// and the count follows the position (counting -1 with the position 0 would
// put the disc one box off its contacts).
TEST(Box, CoordinateThatRoundsOntoTheFarEdgeWrapsToZeroOfTheNextImage) {
  const Box box(1.0, 1.0);
  ASSERT_EQ(1.0 - 1e-17, 1.0);
  const WrappedPoint w = box.wrap(-1e-17, 0.5);
  EXPECT_EQ(w.position.x, 0.0);
  EXPECT_EQ(w.image.x, 0);
  // The same through x / lx rounding onto an integer from below the edge:
  // -0.20000000000000004 / 0.1 = -2.0000000000000004, floor -3, and the
  // remainder rounds to 0.1.
  const Box narrow(0.1, 1.0);
  const WrappedPoint v = narrow.wrap(-0.20000000000000004, 0.5);
  EXPECT_EQ(v.position.x, 0.0);
  EXPECT_EQ(v.image.x, -2);
  EXPECT_EQ(v.position.x + narrow.translation(v.image).x, -0.2);  // x to its last bit but one
}

// x / lx can also round up to the next integer: 3.4999999999999996 / 0.7
// gives 5.0 while x < 5 lx. The remainder is negative and takes one length
// back.
TEST(Box, CoordinateWhoseQuotientRoundsUpStaysInItsImage) {
  const Box box(0.7, 1.0);
  const WrappedPoint w = box.wrap(3.4999999999999996, 0.5);
  EXPECT_EQ(w.image.x, 4);
  EXPECT_GE(w.position.x, 0.0);
  EXPECT_LT(w.position.x, 0.7);
  EXPECT_NEAR(w.position.x + box.translation(w.image).x, 3.4999999999999996, 1e-15);
}

// The smallest negative double: the remainder rounds onto ly twice over
// (first below 0, then, a length added, onto ly).
TEST(Box, SmallestNegativeCoordinateWrapsToZero) {
  const Box box(1.0, 3.3);
  const WrappedPoint w = box.wrap(0.25, -std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(w.position.y, 0.0);
  EXPECT_EQ(w.image.y, 0);
}

TEST(Box, EveryWrappedCoordinateIsInTheBoxAndMatchesItsImage) {
  const Box box(0.1, 482.4);
  for (int n = -50; n <= 50; ++n) {
    for (double x : {n * 0.1, n * 482.4}) {
      double near = x;
      for (int step = 0; step < 20; ++step, near = std::nextafter(near, -INFINITY)) {
        const WrappedPoint w = box.wrap(near, near);
        ASSERT_GE(w.position.x, 0.0);
        ASSERT_LT(w.position.x, box.lx());
        ASSERT_GE(w.position.y, 0.0);
        ASSERT_LT(w.position.y, box.ly());
        // Back to the point, within the round-off of adding the box lengths.
        const double eps = std::numeric_limits<double>::epsilon();
        ASSERT_LE(std::fabs(w.position.x + box.translation(w.image).x - near), 2 * eps * (std::fabs(near) + box.lx()));
        ASSERT_LE(std::fabs(w.position.y + box.translation(w.image).y - near), 2 * eps * (std::fabs(near) + box.ly()));
      }
    }
  }
}

TEST(Image, ArithmeticAndOrder) {
  EXPECT_EQ((Image{1, -2} + Image{3, 4}), (Image{4, 2}));
  EXPECT_EQ((Image{1, -2} - Image{3, 4}), (Image{-2, -6}));
  EXPECT_EQ((-Image{1, -2}), (Image{-1, 2}));
  EXPECT_TRUE((Image{0, 1} < Image{1, -5}));
  EXPECT_TRUE((Image{0, -1} < Image{0, 0}));
  EXPECT_FALSE((Image{0, 0} < Image{0, 0}));
  EXPECT_NE((Image{0, 1}), Image{});
}

TEST(Box, TiltedTranslationIsAnIntegerCombinationOfTheBoxVectors) {
  const Box box(3.0, 5.0, 1.25, true, true);
  const Vector2 t = box.translation(Image{2, -1});
  EXPECT_EQ(t.x, 2 * 3.0 - 1.25);
  EXPECT_EQ(t.y, -5.0);
  EXPECT_EQ(box.area(), 15.0);
  EXPECT_DOUBLE_EQ(box.width_x(), 15.0 / std::hypot(1.25, 5.0));
  EXPECT_EQ(box.width_y(), 5.0);
}

// A tilted wrap lands in the parallelogram (fractional x in [0, lx), y in
// [0, ly)) and the image it reports translates the wrapped point back.
TEST(Box, TiltedWrapLandsInTheParallelogramAndMatchesItsImage) {
  const Box box(2.0, 3.0, -0.7, true, true);
  for (double x = -9.3; x < 9.3; x += 0.37)
    for (double y = -8.1; y < 8.1; y += 0.41) {
      const WrappedPoint w = box.wrap(x, y);
      const Vector2 s = box.fractional(w.position);
      ASSERT_GE(s.x, 0.0);
      ASSERT_LT(s.x, 2.0);
      ASSERT_GE(s.y, 0.0);
      ASSERT_LT(s.y, 3.0);
      const Vector2 t = box.translation(w.image);
      ASSERT_NEAR(w.position.x + t.x, x, 1e-13);
      ASSERT_NEAR(w.position.y + t.y, y, 1e-13);
    }
}

TEST(Box, FractionalCoordinatesOfARectangularBoxAreThePointItself) {
  const Box box(2.0, 3.0);
  const Vector2 s = box.fractional({1.75, -0.0});
  EXPECT_EQ(s.x, 1.75);
  EXPECT_EQ(s.y, 0.0);
}

TEST(Box, BoundedDirectionIsNeverWrapped) {
  const Box box(2.0, 3.0, 0.0, true, false);
  const WrappedPoint w = box.wrap(5.5, 7.0);
  EXPECT_EQ(w.position.x, 1.5);
  EXPECT_EQ(w.position.y, 7.0);
  EXPECT_EQ(w.image, (Image{2, 0}));
  EXPECT_TRUE(box.periodic_x());
  EXPECT_FALSE(box.periodic_y());
  EXPECT_FALSE(box.fully_periodic());
}

TEST(Box, TiltNeedsBothDirectionsPeriodic) {
  EXPECT_THROW(Box(2.0, 3.0, 0.5, true, false), std::invalid_argument);
  EXPECT_NO_THROW(Box(2.0, 3.0, 0.0, false, false));
}
