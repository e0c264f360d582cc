// The box signed distance: outside, inside, on the surface, and turned about z.
#include <gtest/gtest.h>

#include <cmath>

#include "core/box.h"

namespace vigo {
namespace {

TEST(BoxSignedDistance, OutsideInsideAndOnTheSurface) {
  const Box3 box{Vec3(1.0, 2.0, 3.0), Vec3(2.0, 4.0, 6.0)};         // x 0..2, y 0..4, z 0..6
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(3.0, 2.0, 3.0)), 1.0);  // off a face
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(3.0, 5.0, 3.0)), std::sqrt(2.0));  // off an edge
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(2.0, 2.0, 3.0)), 0.0);
  EXPECT_DOUBLE_EQ(signedDistance(box, Vec3(1.5, 2.0, 3.0)), -0.5);  // nearest face x = 2
  EXPECT_DOUBLE_EQ(signedDistance(box, box.center), -1.0);
}

TEST(BoxSignedDistance, TurnedAboutZ) {
  const Box3 wall{Vec3::Zero(), Vec3(4.0, 0.2, 2.0)};  // long in x
  EXPECT_NEAR(signedDistance(wall, 0.0, Vec3(0.0, 1.0, 0.0)), 0.9, 1e-12);
  EXPECT_EQ(signedDistance(wall, 0.0, Vec3(0.3, 1.0, 0.2)),
            signedDistance(wall, Vec3(0.3, 1.0, 0.2)));
  // A quarter turn: long in y, so the point 1 m off in y is inside.
  EXPECT_NEAR(signedDistance(wall, M_PI / 2.0, Vec3(0.0, 1.0, 0.0)), -0.1, 1e-12);
  EXPECT_NEAR(signedDistance(wall, M_PI / 2.0, Vec3(1.0, 0.0, 0.0)), 0.9, 1e-12);
}

}  // namespace
}  // namespace vigo
