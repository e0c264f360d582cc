// The two gates of the tracker and the filter that are ours (velocity consistency at turns,
// edge consistency of the box motion), on boxes fed straight to the tracker and the filter:
// no rendering, so fast and exact.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "perception/dynamic_obstacle_filter.h"
#include "perception/dynamic_obstacle_tracker.h"
#include "test_support.h"

namespace vigo {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A person-sized box at (x, y), its footprint quantised to the map's 0.1 m voxels as the
// fused boxes are.
Box3 quantisedPerson(double x, double y) {
  const auto q = [](double v) { return 0.1 * std::round(v / 0.1); };
  Box3 b = test::personBox(0.0, 0.0);
  b.center.x() = q(x - 0.25) + 0.25;
  b.center.y() = q(y - 0.25) + 0.25;
  return b;
}

// A person walks at 1 m/s along +y for 2 s, then reverses at once. Returns the first frame
// after the reversal from which the reported velocity stays within 0.3 m/s of the truth.
int framesToFollowReversal(int turn_window) {
  DynamicObstacleTrackerConfig tc;
  tc.turn_window = turn_window;
  DynamicObstacleTracker tracker(tc, DynamicObstacleFilterConfig{});
  const int reverse_at = 60;
  int settled = -1;
  for (int i = 0; i < 120; ++i) {
    const double y = i < reverse_at ? -1.0 + i * kDt : -1.0 + (2 * reverse_at - i) * kDt;
    tracker.update({quantisedPerson(3.0, y)}, i * kDt);
    EXPECT_EQ(tracker.tracks().size(), 1u);
    if (i < reverse_at) continue;
    const double err = (tracker.tracks().front().mean_velocity - Vec2(0.0, -1.0)).norm();
    if (err > 0.3)
      settled = -1;
    else if (settled < 0)
      settled = i - reverse_at;
  }
  return settled;
}

TEST(VelocityConsistency, ReversalIsFollowedWithinTenFrames) {
  const int gated = framesToFollowReversal(6);
  const int released = framesToFollowReversal(0);
  std::printf("velocity within 0.3 m/s of a reversal after %d frames (gate), %d (released)\n",
              gated, released);
  ASSERT_GE(gated, 0);
  EXPECT_LE(gated, 10);
  EXPECT_GT(released, gated);
}

// Steady walking never trips the gate: the velocity stays as the released tracker's.
TEST(VelocityConsistency, SteadyWalkingIsUnchanged) {
  DynamicObstacleTrackerConfig gated_cfg, released_cfg;
  gated_cfg.turn_window = 6;
  DynamicObstacleTracker gated(gated_cfg, DynamicObstacleFilterConfig{});
  DynamicObstacleTracker released(released_cfg, DynamicObstacleFilterConfig{});
  for (int i = 0; i < 60; ++i) {
    const Box3 b = quantisedPerson(3.0, -1.0 + i * kDt);
    gated.update({b}, i * kDt);
    released.update({b}, i * kDt);
    ASSERT_EQ(gated.tracks().size(), 1u);
    EXPECT_EQ(gated.tracks().front().mean_velocity, released.tracks().front().mean_velocity)
        << "frame " << i;
  }
}

TEST(VelocityConsistency, WindowOfOneIsRejected) {
  YAML::Node n;
  n["turn_window"] = 1;
  EXPECT_THROW(DynamicObstacleTrackerConfig::fromConfig(ConfigNode(n, "test.yaml", "")),
               ConfigError);
  n["turn_window"] = 0;
  EXPECT_EQ(DynamicObstacleTrackerConfig::fromConfig(ConfigNode(n, "test.yaml", "")).turn_window,
            0);
}

// The edge gate: a translating box shares the motion of both footprint edges; a box that
// grows at one side (a static object coming into view, the square footprint growing away
// from the camera) does not.
TEST(EdgeConsistency, TranslationPassesGrowthAtOneSideDoesNot) {
  DynamicObstacleFilterConfig fc;
  fc.edge_consistency_thresh = 0.5;
  const DynamicObstacleFilter filter(fc);
  std::deque<Box3> moving, growing;
  for (int i = 0; i <= fc.edge_consistency_frames; ++i) {
    moving.push_back(test::personBox(3.0, 0.04 * i));
    Box3 g = test::personBox(3.0, 0.0, Vec3(0.4 + 0.04 * i, 0.4 + 0.04 * i, 1.8));
    g.center.head<2>() += Vec2::Constant(0.02 * i);  // min corner fixed, max corner grows
    growing.push_back(g);
  }
  EXPECT_NEAR(filter.edgeConsistency(moving), 1.0, 1e-9);
  EXPECT_NEAR(filter.edgeConsistency(growing), 0.0, 1e-9);
  // A young track is judged over what it has; too short a history passes.
  EXPECT_NEAR(filter.edgeConsistency(std::deque<Box3>(growing.begin(), growing.begin() + 5)), 0.0,
              1e-9);
  EXPECT_EQ(filter.edgeConsistency(std::deque<Box3>(growing.begin(), growing.begin() + 3)), 1.0);
}

// A person-shaped box growing steadily at one side moves its centre at 0.6 m/s along the
// diagonal for a second: with the shipped filter it is confirmed dynamic without the gate,
// with it never.
TEST(EdgeConsistency, OneSidedGrowthIsNeverConfirmedDynamic) {
  const PerceptionConfig shipped = test::shippedPerceptionStruct();
  ASSERT_GT(shipped.dynamic_filter.edge_consistency_thresh, 0.0);
  for (const double thresh : {0.0, shipped.dynamic_filter.edge_consistency_thresh}) {
    DynamicObstacleFilterConfig fc = shipped.dynamic_filter;
    fc.edge_consistency_thresh = thresh;
    DynamicObstacleTracker tracker(shipped.tracker, fc);
    int dynamic_frames = 0;
    for (int i = 0; i < 60; ++i) {
      const double w = std::min(1.1, 0.3 + 0.6 * std::sqrt(2.0) * i * kDt);
      Box3 b = test::personBox(3.0, 0.0, Vec3(w, w, 1.8));
      b.center.head<2>() += Vec2::Constant(0.5 * w);  // the min corner stays at (3, 0)
      tracker.update({b}, i * kDt);
      dynamic_frames += tracker.dynamicObstacles().empty() ? 0 : 1;
    }
    if (thresh > 0.0)
      EXPECT_EQ(dynamic_frames, 0);
    else
      EXPECT_GT(dynamic_frames, 0);
  }
}

}  // namespace
}  // namespace vigo

namespace vigo {
namespace {

// The reported position of a confirmed obstacle is the filtered centre, predicted ahead by
// latency_compensation_s at the reported velocity and moved away from the camera by
// surface_offset_m; association and the filtered box itself are not corrected.
TEST(ReportedPosition, CorrectsLatencyAndSurfaceBias) {
  const PerceptionConfig shipped = test::shippedPerceptionStruct();
  DynamicObstacleTrackerConfig tc = shipped.tracker;
  tc.latency_compensation_s = 0.05;
  tc.surface_offset_m = 0.04;
  DynamicObstacleTracker tracker(tc, shipped.dynamic_filter);
  const Vec3 camera(0.0, 1.0, 1.0);
  bool confirmed = false;
  for (int i = 0; i < 60; ++i) {
    tracker.update({test::personBox(3.0, -1.0 + i * kDt)}, i * kDt, camera);
    const std::vector<DynamicObstacle> out = tracker.dynamicObstacles();
    if (out.empty()) continue;
    confirmed = true;
    ASSERT_EQ(out.size(), 1u);
    const Track& t = tracker.tracks().front();
    const Vec2 ahead = t.box.center.head<2>() + 0.05 * t.mean_velocity;
    const Vec2 expected = ahead + 0.04 * (ahead - camera.head<2>()).normalized();
    EXPECT_NEAR((out.front().position.head<2>() - expected).norm(), 0.0, 1e-12);
    EXPECT_GT((out.front().position.head<2>() - t.box.center.head<2>()).norm(), 0.03);
  }
  EXPECT_TRUE(confirmed);
  // Released values (0, 0): the reported position is the filtered centre.
  DynamicObstacleTracker released(DynamicObstacleTrackerConfig{}, shipped.dynamic_filter);
  for (int i = 0; i < 60; ++i) released.update({test::personBox(3.0, -1.0 + i * kDt)}, i * kDt, camera);
  ASSERT_FALSE(released.dynamicObstacles().empty());
  EXPECT_EQ(released.dynamicObstacles().front().position.head<2>(),
            released.tracks().front().box.center.head<2>());
}

}  // namespace
}  // namespace vigo

namespace vigo {
namespace {

// A person-shaped box walking at 1 m/s is confirmed dynamic; the same box with its proposal
// cut by the image's side (the flag the vision pipeline sets from image_border_px) never is.
TEST(ImageBorder, ABoxCutByTheViewIsNeverConfirmedDynamic) {
  const PerceptionConfig shipped = test::shippedPerceptionStruct();
  ASSERT_GT(shipped.dynamic_filter.image_border_px, 0);
  for (const bool cut : {false, true}) {
    DynamicObstacleTracker tracker(shipped.tracker, shipped.dynamic_filter);
    const std::vector<bool> flags{cut};
    int dynamic_frames = 0;
    for (int i = 0; i < 60; ++i) {
      tracker.update({test::personBox(3.0, -1.0 + i * kDt)}, i * kDt, Vec3::Zero(), &flags);
      dynamic_frames += tracker.dynamicObstacles().empty() ? 0 : 1;
    }
    if (cut)
      EXPECT_EQ(dynamic_frames, 0);
    else
      EXPECT_GT(dynamic_frames, 10);
  }
}

}  // namespace
}  // namespace vigo
