// Moving obstacles are closed-form in time; the vehicle tracks its setpoints.
#include <gtest/gtest.h>

#include "sim/obstacle_motion.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo {

TEST(ObstacleMotion, PatrolGoesBackAndForthAtItsSpeed) {
  const ObstacleTrajectory t = makePatrol({Vec2(0, 0), Vec2(4, 0)}, 1.0, 0.0, 1.8);
  EXPECT_NEAR(t.period(), 8.0, 1e-12);
  EXPECT_NEAR(t.position(1.0).x(), 1.0, 1e-12);
  EXPECT_NEAR(t.position(5.0).x(), 3.0, 1e-12);
  EXPECT_NEAR(t.position(9.0).x(), 1.0, 1e-12);
  EXPECT_NEAR(t.position(0.0).z(), 0.9, 1e-12);
  EXPECT_NEAR(t.velocity(1.0).x(), 1.0, 1e-12);
  EXPECT_NEAR(t.velocity(5.0).x(), -1.0, 1e-12);
  // Velocity is the derivative of position.
  for (double s = 0.3; s < 16; s += 0.71) {  // avoids the turning points at multiples of 4 s
    const Vec3 fd = (t.position(s + 1e-6) - t.position(s - 1e-6)) / 2e-6;
    EXPECT_NEAR((fd - t.velocity(s)).norm(), 0.0, 1e-5) << s;
  }
}

TEST(ObstacleMotion, AperiodicPathStopsAtItsEnd) {
  const ObstacleTrajectory t({Vec2(0, 0), Vec2(0, 2)}, 0.5, false, 0.0, 1.8);
  EXPECT_NEAR(t.position(10.0).y(), 2.0, 1e-12);
  EXPECT_EQ(t.velocity(10.0), Vec3::Zero());
}

namespace {
EnvironmentSpec openEnvironment() {
  return parseEnvironment(parseConfigText(
      "name: open\nbounds: {min: [-20, -20, 0], max: [20, 20, 5]}\nstart: [0, 0]\ngoals: [[5, 0]]\n", "open.yaml"));
}
}  // namespace

TEST(Vehicle, HoversAndTracksASetpointStep) {
  const EnvironmentSpec env = openEnvironment();
  CameraSpec cam;
  EpisodeSpec ep;
  World world(env, {}, cam, ep, Vec3(0, 0, 1), 0.0);
  Setpoint sp;
  sp.position = Vec3(0, 0, 1);
  for (int i = 0; i < 500; ++i) world.step(sp);  // 1 s of hover
  EXPECT_LT((world.vehicleState().position - sp.position).norm(), 0.01);
  sp.position = Vec3(1.0, 0.5, 1.2);
  sp.yaw = 0.5;
  for (int i = 0; i < 2500; ++i) world.step(sp);  // 5 s to settle
  const VehicleState s = world.vehicleState();
  EXPECT_LT((s.position - sp.position).norm(), 0.02);
  EXPECT_LT(s.velocity.norm(), 0.02);
  EXPECT_NEAR(s.yaw(), 0.5, 0.02);
  EXPECT_FALSE(world.droneContact().has_value());
}

TEST(Vehicle, FollowsAMovingSetpointWithSmallLag) {
  const EnvironmentSpec env = openEnvironment();
  CameraSpec cam;
  EpisodeSpec ep;
  World world(env, {}, cam, ep, Vec3(0, 0, 1), 0.0);
  double worst = 0;
  for (int i = 0; i < 2500; ++i) {
    const double t = world.time();
    // A circle of radius 2 m at 1.5 m/s.
    const double w = 0.75;
    Setpoint sp;
    sp.position = Vec3(2 * std::sin(w * t), 2 - 2 * std::cos(w * t), 1);
    sp.velocity = Vec3(2 * w * std::cos(w * t), 2 * w * std::sin(w * t), 0);
    sp.acceleration = Vec3(-2 * w * w * std::sin(w * t), 2 * w * w * std::cos(w * t), 0);
    world.step(sp);
    if (t > 3.0) worst = std::max(worst, (world.vehicleState().position - sp.position).norm());
  }
  EXPECT_LT(worst, 0.05);
}

TEST(Vehicle, IdealModeFollowsExactly) {
  const EnvironmentSpec env = openEnvironment();
  CameraSpec cam;
  EpisodeSpec ep;
  ep.ideal_vehicle = true;
  World world(env, {}, cam, ep, Vec3(0, 0, 1), 0.0);
  Setpoint sp;
  sp.position = Vec3(0.3, -0.2, 1.1);
  sp.yaw = 1.0;
  world.step(sp);
  EXPECT_EQ(world.vehicleState().position, sp.position);
  EXPECT_NEAR(world.vehicleState().yaw(), 1.0, 1e-12);
}

TEST(Vehicle, TouchingTheFloorIsAContact) {
  const EnvironmentSpec env = openEnvironment();
  CameraSpec cam;
  EpisodeSpec ep;
  ep.ideal_vehicle = true;
  World world(env, {}, cam, ep, Vec3(0, 0, 1), 0.0);
  Setpoint sp;
  sp.position = Vec3(0, 0, 0.05);
  world.step(sp);
  ASSERT_TRUE(world.droneContact().has_value());
  EXPECT_EQ(*world.droneContact(), "floor");
}

}  // namespace vigo
