// Moving obstacles are closed-form in time; the vehicle tracks its setpoints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/obstacle_motion.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo {

TEST(ObstacleMotion, PatrolGoesBackAndForthAtItsSpeed) {
  const ObstacleTrajectory t = makePatrol({Vec2(0, 0), Vec2(4, 0)}, 1.0, 0.0, 1.8, 0.0);  // instant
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
  const ObstacleTrajectory t({Vec2(0, 0), Vec2(0, 2)}, 0.5, false, 0.0, 1.8, 0.8);
  EXPECT_NEAR(t.position(10.0).y(), 2.0, 1e-12);
  EXPECT_EQ(t.velocity(10.0), Vec3::Zero());
}

// Turn rate 0 is the motion before turns in place: a corner patrol at 2 m/s, by hand.
TEST(ObstacleMotion, ZeroTurnRateTurnsInstantly) {
  const ObstacleTrajectory t = makePatrol({Vec2(0, 0), Vec2(3, 0), Vec2(3, 4)}, 2.0, 0.5, 1.8, 0.0);
  EXPECT_NEAR(t.period(), 7.0, 1e-12);  // 14 m at 2 m/s
  const struct {
    double t;
    Vec2 p, v;
  } expected[] = {{0.5, {2, 0}, {2, 0}},  {1.5, {3, 1}, {0, 2}},  {2.5, {3, 3}, {0, 2}},
                  {3.5, {3, 3}, {0, -2}}, {5.5, {2, 0}, {-2, 0}}, {7.5, {2, 0}, {2, 0}},
                  {-1.0, {1, 0}, {-2, 0}}};
  for (const auto& e : expected) {
    EXPECT_NEAR((t.position(e.t).head<2>() - e.p).norm(), 0.0, 1e-12) << e.t;
    EXPECT_NEAR((t.velocity(e.t).head<2>() - e.v).norm(), 0.0, 1e-12) << e.t;
  }
}

// A crossing (a patrol between two points) stops at each end and turns around in place.
TEST(ObstacleMotion, CrossingTurnsAroundInPlaceAtBothEnds) {
  const double rate = 0.8, pause = M_PI / rate;
  const ObstacleTrajectory t = makePatrol({Vec2(0, 0), Vec2(4, 0)}, 1.0, 0.0, 1.8, rate);
  EXPECT_NEAR(t.period(), 2 * 4.0 / 1.0 + 2 * pause, 1e-12);
  EXPECT_NEAR(t.position(2.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(t.velocity(2.0).x(), 1.0, 1e-12);
  for (const double s : {4.0 + 1e-6, 4.0 + 0.5 * pause, 4.0 + pause - 1e-6}) {  // at the far end
    EXPECT_NEAR((t.position(s) - Vec3(4, 0, 0.9)).norm(), 0.0, 1e-12) << s;
    EXPECT_EQ(t.velocity(s), Vec3::Zero()) << s;
  }
  EXPECT_NEAR(t.position(4.0 + pause + 1.0).x(), 3.0, 1e-12);  // walks back at 1 m/s
  EXPECT_NEAR(t.velocity(4.0 + pause + 1.0).x(), -1.0, 1e-12);
  const double home = 8.0 + pause;  // back at the start, where the path closes
  EXPECT_NEAR(t.position(home + 0.5 * pause).x(), 0.0, 1e-12);
  EXPECT_EQ(t.velocity(home + 0.5 * pause), Vec3::Zero());
  EXPECT_NEAR(t.position(t.period() + 1.0).x(), 1.0, 1e-12);
  EXPECT_NEAR(t.velocity(t.period() + 1.0).x(), 1.0, 1e-12);
}

TEST(ObstacleMotion, CornerPausesForItsAngle) {
  const double rate = 0.8, corner = 0.5 * M_PI / rate, reverse = M_PI / rate;
  const ObstacleTrajectory t =
      makePatrol({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2)}, 1.0, 0.0, 1.8, rate);
  EXPECT_NEAR(t.period(), 8.0 + 2 * corner + 2 * reverse, 1e-12);
  EXPECT_EQ(t.velocity(2.0 + 0.5 * corner), Vec3::Zero());
  EXPECT_NEAR((t.position(2.0 + 0.5 * corner) - Vec3(2, 0, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.position(2.0 + corner + 1.0) - Vec3(2, 1, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.velocity(2.0 + corner + 1.0) - Vec3(0, 1, 0)).norm(), 0.0, 1e-12);
  // Aperiodic (wander): the same pause at the corner, then it stops at its end for good.
  const ObstacleTrajectory w({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2)}, 1.0, false, 0.0, 1.8, rate);
  EXPECT_NEAR(w.period(), 4.0 + corner, 1e-12);
  EXPECT_EQ(w.velocity(2.0 + 0.5 * corner), Vec3::Zero());
  EXPECT_NEAR((w.position(2.0 + corner + 1.0) - Vec3(2, 1, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((w.position(100.0) - Vec3(2, 2, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_EQ(w.velocity(100.0), Vec3::Zero());
}

TEST(ObstacleMotion, PositionIsContinuousThroughTheTurns) {
  const double speed = 1.3;
  for (const double rate : {0.0, 0.8}) {
    const ObstacleTrajectory t =
        makePatrol({Vec2(0, 0), Vec2(3, 0), Vec2(1, 2), Vec2(1, -1)}, speed, 0.37, 1.8, rate);
    double worst = 0.0;
    Vec3 prev = t.position(0.0);
    for (int k = 1; k * 1e-3 <= 2 * t.period(); ++k) {
      const Vec3 p = t.position(k * 1e-3);
      worst = std::max(worst, (p - prev).norm());
      prev = p;
    }
    EXPECT_LE(worst, speed * 1e-3 + 1e-9) << rate;
  }
}

TEST(ObstacleMotion, RepeatedWaypointsTurnOnceAndStayFinite) {
  const double rate = 0.8, corner = 0.5 * M_PI / rate, reverse = M_PI / rate;
  const ObstacleTrajectory t =
      makePatrol({Vec2(0, 0), Vec2(0, 0), Vec2(2, 0), Vec2(2, 0), Vec2(2, 2)}, 1.0, 0.0, 1.8, rate);
  EXPECT_NEAR(t.period(), 8.0 + 2 * corner + 2 * reverse, 1e-12);  // as without the repeats
  for (double s = 0; s < 2 * t.period(); s += 0.01)
    EXPECT_TRUE(t.position(s).allFinite() && t.velocity(s).allFinite()) << s;
  const ObstacleTrajectory still = makePatrol({Vec2(1, 1), Vec2(1, 1)}, 1.0, 0.0, 1.8, rate);
  EXPECT_EQ(still.position(3.0), Vec3(1, 1, 0.9));
  EXPECT_EQ(still.velocity(3.0), Vec3::Zero());
}

// Whole-second legs as the authors' plugin timed them: max(1, floor(length / speed)) s each,
// walked at length / duration; exact legs keep length / speed.
TEST(ObstacleMotion, WholeSecondLegsLastWholeSeconds) {
  const std::vector<Vec2> pts = {Vec2(0, 0), Vec2(2, 1), Vec2(2, 3),
                                 Vec2(2.3, 3)};  // 2.236, 2, 0.3 m
  const ObstacleTrajectory whole(pts, 0.5, false, 0.0, 1.8, 0.0, LegTiming::WholeSeconds);
  EXPECT_DOUBLE_EQ(whole.legDuration(0), 4.0);  // 4.47 s rounded down
  EXPECT_DOUBLE_EQ(whole.legDuration(1), 4.0);  // exactly 4 s
  EXPECT_DOUBLE_EQ(whole.legDuration(2), 1.0);  // 0.6 s, but at least 1 s
  EXPECT_NEAR(whole.period(), 9.0, 1e-12);
  EXPECT_NEAR(whole.velocity(2.0).head<2>().norm(), std::sqrt(5.0) / 4.0, 1e-12);  // 0.559 m/s
  EXPECT_NEAR((whole.position(2.0).head<2>() - Vec2(1, 0.5)).norm(), 0.0,
              1e-12);  // half way at half time
  EXPECT_NEAR((whole.position(4.0).head<2>() - Vec2(2, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(whole.velocity(5.0).y(), 0.5, 1e-12);
  EXPECT_NEAR(whole.velocity(8.5).x(), 0.3, 1e-12);
  const ObstacleTrajectory exact(pts, 0.5, false, 0.0, 1.8, 0.0);
  EXPECT_NEAR(exact.legDuration(0), std::sqrt(5.0) / 0.5, 1e-12);
  EXPECT_NEAR(exact.legDuration(2), 0.6, 1e-12);
  EXPECT_NEAR(exact.velocity(2.0).head<2>().norm(), 0.5, 1e-12);
  // With turns in place the pauses come on top of the whole-second legs.
  const double rate = 0.8, reverse = M_PI / rate;
  const ObstacleTrajectory patrol =
      makePatrol({Vec2(0, 0), Vec2(2, 1)}, 0.5, 0.0, 1.8, rate, LegTiming::WholeSeconds);
  EXPECT_NEAR(patrol.period(), 2 * 4.0 + 2 * reverse, 1e-12);
  EXPECT_EQ(patrol.velocity(4.0 + 0.5 * reverse), Vec3::Zero());
  EXPECT_NEAR(patrol.velocity(4.0 + reverse + 1.0).head<2>().norm(), std::sqrt(5.0) / 4.0, 1e-12);
}

// A loop goes p0 .. pn and back to p0 the short way, turning in place at every corner,
// including p0 where it closes; it never walks back along itself.
TEST(ObstacleMotion, LoopClosesAndTurnsAtEveryWaypoint) {
  const double rate = 0.8, corner = 0.5 * M_PI / rate;
  const ObstacleTrajectory t =
      makeLoop({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)}, 0.5, 0.0, 1.8, rate);
  EXPECT_NEAR(t.period(), 4 * 4.0 + 4 * corner, 1e-12);  // 8 m at 0.5 m/s and 4 quarter turns
  EXPECT_EQ(t.points().size(), 5u);
  EXPECT_EQ(t.points().back(), Vec2(0, 0));
  EXPECT_NEAR((t.velocity(1.0) - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(t.velocity(4.0 + 0.5 * corner), Vec3::Zero());  // turning at (2, 0)
  EXPECT_NEAR((t.velocity(4.0 + corner + 1.0) - Vec3(0, 0.5, 0)).norm(), 0.0, 1e-12);
  const double back = 3 * (4.0 + corner) + 2.0;  // half way along the closing leg
  EXPECT_NEAR((t.position(back) - Vec3(0, 1, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.velocity(back) - Vec3(0, -0.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(t.velocity(t.period() - 0.5 * corner), Vec3::Zero());  // turning at p0
  EXPECT_NEAR((t.position(t.period() - 0.5 * corner) - Vec3(0, 0, 0.9)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((t.position(t.period() + 1.0) - t.position(1.0)).norm(), 0.0, 1e-12);
  // A loop given with its first point repeated at the end is the same loop.
  const ObstacleTrajectory closed =
      makeLoop({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2), Vec2(0, 0)}, 0.5, 0.0, 1.8, rate);
  EXPECT_NEAR(closed.period(), t.period(), 1e-12);
}

namespace {
EnvironmentSpec openEnvironment() {
  return parseEnvironment(
      parseConfigText("name: open\nbounds: {min: [-20, -20, 0], max: [20, 20, 5]}\nstart: [0, "
                      "0]\ngoals: [[5, 0]]\n",
                      "open.yaml"));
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
