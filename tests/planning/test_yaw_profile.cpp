// The yaw profile the planners command: rate-limited turns toward the heading, the EGO
// look-ahead heading, and sampling between the profile's points.
#include <gtest/gtest.h>

#include <cmath>

#include "planning/yaw_profile.h"

namespace vigo {
namespace {

// A straight trajectory from the origin along `dir` at constant speed (control points
// evenly spaced), or at rest when dir is zero.
BsplineTrajectory straightLine(const Vec3& dir, int points, double dt) {
  ControlPoints p(3, points);
  for (int i = 0; i < points; ++i) p.col(i) = dir * static_cast<double>(i);
  return BsplineTrajectory(p, dt);
}

TEST(YawProfile, TurnsTowardTheHeadingNoFasterThanTheRateLimit) {
  const double step = 0.02, rate = 1.5;
  const YawProfile profile(4.0, step, rate, 0.0, [](double) { return M_PI / 2.0; });
  const std::vector<double>& yaw = profile.samples();
  ASSERT_EQ(yaw.size(), 201u);
  EXPECT_EQ(yaw.front(), 0.0);
  for (std::size_t k = 1; k < yaw.size(); ++k) {
    EXPECT_LE(std::abs(wrapAngle(yaw[k] - yaw[k - 1])), rate * step + 1e-12) << k;
    EXPECT_GE(yaw[k], yaw[k - 1]) << k;  // always toward the heading, never past it
  }
  // pi/2 at 1.5 rad/s takes about 1.05 s; the profile then holds the heading.
  EXPECT_NEAR(profile.at(0.5), 0.75, 1e-9);
  EXPECT_NEAR(profile.last(), M_PI / 2.0, 1e-12);
}

TEST(YawProfile, KeepsTheYawWhenThereIsNoHeading) {
  const YawProfile profile(1.0, 0.1, 1.0, 0.3, [](double) { return std::optional<double>{}; });
  for (double y : profile.samples()) EXPECT_EQ(y, 0.3);
}

TEST(YawProfile, TurnsTheShortWayAcrossPi) {
  // From 3 rad toward -3 rad: 0.28 rad through pi, not 6 rad the other way.
  const YawProfile profile(1.0, 0.1, 1.0, 3.0, [](double) { return -3.0; });
  EXPECT_NEAR(profile.last(), -3.0, 1e-12);
  EXPECT_NEAR(profile.at(0.1), 3.1, 1e-12);
  EXPECT_NEAR(profile.at(0.2), 3.2 - 2.0 * M_PI, 1e-12);
}

TEST(YawProfile, HeadsTowardTheLookAheadPoint) {
  // Along +y: the look-ahead point is straight ahead, so the yaw turns from 0 to pi/2.
  const BsplineTrajectory along_y = straightLine(Vec3(0.0, 0.5, 0.0), 20, 0.2);
  const YawProfile::Heading heading = lookAheadHeading(along_y, 1.0, 0.1);
  ASSERT_TRUE(heading(1.0).has_value());
  EXPECT_NEAR(*heading(1.0), M_PI / 2.0, 1e-9);
  const YawProfile profile(along_y.duration(), 0.01, 1.5, 0.0, heading);
  EXPECT_NEAR(profile.last(), M_PI / 2.0, 1e-9);
  // At rest there is no point ahead: no heading.
  const BsplineTrajectory at_rest = straightLine(Vec3::Zero(), 10, 0.2);
  EXPECT_FALSE(lookAheadHeading(at_rest, 1.0, 0.1)(0.5).has_value());
  // Past the end the look-ahead point is the end itself: no heading either.
  EXPECT_FALSE(heading(along_y.duration() + 1.0).has_value());
}

TEST(YawProfile, SamplingInterpolatesBetweenSamples) {
  const double step = 0.1;
  const YawProfile profile(1.0, step, 1.0, 0.0, [](double) { return 1.0; });
  const std::vector<double>& yaw = profile.samples();
  EXPECT_EQ(profile.at(-1.0), yaw[0]);  // before the start: the first sample
  EXPECT_NEAR(profile.at(0.3 * step), 0.7 * yaw[0] + 0.3 * yaw[1], 1e-12);
  EXPECT_NEAR(profile.at(2.5 * step), 0.5 * (yaw[2] + yaw[3]), 1e-12);
  EXPECT_EQ(profile.at(100.0), yaw.back());  // after the end: the last sample
  // Interpolation across pi goes through pi, not through 0.
  const YawProfile across(0.1, step, 2.0, 3.0, [](double) { return -3.0; });
  ASSERT_EQ(across.samples().size(), 2u);
  EXPECT_NEAR(across.samples()[1], 3.2 - 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(across.at(0.5 * step), 3.1, 1e-12);
}

}  // namespace
}  // namespace vigo
