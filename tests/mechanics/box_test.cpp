// The periodic box: translations of images and the one wrap.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cellstress/mechanics/box.hpp"

using namespace cellstress::mechanics;

TEST(PeriodicBox, TranslationOfAnImageIsWholeBoxLengths) {
  const PeriodicBox box(3.0, 5.0);
  const Vector2 t = box.translation(Image{2, -1});
  EXPECT_EQ(t.x, 6.0);
  EXPECT_EQ(t.y, -5.0);
  EXPECT_EQ(box.area(), 15.0);
}

TEST(PeriodicBox, WrapRemovesWholeLengthsAndCountsThem) {
  const PeriodicBox box(2.0, 4.0);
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
TEST(PeriodicBox, CoordinateThatRoundsOntoTheFarEdgeWrapsToZeroOfTheNextImage) {
  const PeriodicBox box(1.0, 1.0);
  ASSERT_EQ(1.0 - 1e-17, 1.0);
  const WrappedPoint w = box.wrap(-1e-17, 0.5);
  EXPECT_EQ(w.position.x, 0.0);
  EXPECT_EQ(w.image.x, 0);
  // The same through x / lx rounding onto an integer from below the edge:
  // -0.20000000000000004 / 0.1 = -2.0000000000000004, floor -3, and the
  // remainder rounds to 0.1.
  const PeriodicBox narrow(0.1, 1.0);
  const WrappedPoint v = narrow.wrap(-0.20000000000000004, 0.5);
  EXPECT_EQ(v.position.x, 0.0);
  EXPECT_EQ(v.image.x, -2);
  EXPECT_EQ(v.position.x + narrow.translation(v.image).x, -0.2);  // x to its last bit but one
}

// x / lx can also round up to the next integer: 3.4999999999999996 / 0.7
// gives 5.0 while x < 5 lx. The remainder is negative and takes one length
// back.
TEST(PeriodicBox, CoordinateWhoseQuotientRoundsUpStaysInItsImage) {
  const PeriodicBox box(0.7, 1.0);
  const WrappedPoint w = box.wrap(3.4999999999999996, 0.5);
  EXPECT_EQ(w.image.x, 4);
  EXPECT_GE(w.position.x, 0.0);
  EXPECT_LT(w.position.x, 0.7);
  EXPECT_NEAR(w.position.x + box.translation(w.image).x, 3.4999999999999996, 1e-15);
}

// The smallest negative double: the remainder rounds onto ly twice over
// (first below 0, then, a length added, onto ly).
TEST(PeriodicBox, SmallestNegativeCoordinateWrapsToZero) {
  const PeriodicBox box(1.0, 3.3);
  const WrappedPoint w = box.wrap(0.25, -std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(w.position.y, 0.0);
  EXPECT_EQ(w.image.y, 0);
}

TEST(PeriodicBox, EveryWrappedCoordinateIsInTheBoxAndMatchesItsImage) {
  const PeriodicBox box(0.1, 482.4);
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
