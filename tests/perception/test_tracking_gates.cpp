// The two gates of the tracker and the filter that are ours (velocity consistency at turns,
// edge consistency of the box motion), on boxes fed straight to the tracker and the filter:
// no rendering, so fast and exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <utility>
#include <vector>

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

// Centre noise of the footprint from depth points: a few millimetres, seeded (Box-Muller on
// mt19937, the same numbers on every platform).
class CentreNoise {
 public:
  CentreNoise(unsigned seed, double sigma) : rng_(seed), sigma_(sigma) {}
  Vec2 operator()() {
    const double u1 = (rng_() + 1.0) / 4294967297.0, u2 = rng_() / 4294967296.0;
    const double r = sigma_ * std::sqrt(-2.0 * std::log(u1));
    return Vec2(r * std::cos(2.0 * M_PI * u2), r * std::sin(2.0 * M_PI * u2));
  }

 private:
  std::mt19937 rng_;
  double sigma_;
};

struct Followed {
  int settled;   // first frame after the reversal from which the velocity stays within 0.3 m/s
  int restarts;  // velocity restarts of the track
};

// A person walks at `speed` along +y from y = -1 for 2 s, then reverses at once; `measure`
// gives the measured box of the true centre y.
template <class Measure>
Followed followReversal(const DynamicObstacleTrackerConfig& tc, double speed, Measure measure) {
  DynamicObstacleTracker tracker(tc, DynamicObstacleFilterConfig{});
  const int reverse_at = 60;
  int settled = -1;
  for (int i = 0; i < 120; ++i) {
    const double y =
        i < reverse_at ? -1.0 + speed * i * kDt : -1.0 + speed * (2 * reverse_at - i) * kDt;
    tracker.update({measure(y)}, i * kDt);
    EXPECT_EQ(tracker.tracks().size(), 1u);
    if (i < reverse_at) continue;
    const double err = (tracker.tracks().front().reported_velocity - Vec2(0.0, -speed)).norm();
    if (err > 0.3)
      settled = -1;
    else if (settled < 0)
      settled = i - reverse_at;
  }
  return {settled, tracker.tracks().front().restarts};
}

// At 1 m/s with the footprint quantised to voxels, with the gate of `turn_window` frames.
int framesToFollowReversal(int turn_window) {
  DynamicObstacleTrackerConfig tc;
  tc.turn_window = turn_window;
  return followReversal(tc, 1.0, [](double y) { return quantisedPerson(3.0, y); }).settled;
}

// At 1.2 m/s with 5 mm centre noise.
Followed followNoisyReversal(const DynamicObstacleTrackerConfig& tc) {
  CentreNoise noise(7, 0.005);
  return followReversal(tc, 1.2, [&noise](double y) {
    Box3 b = test::personBox(3.0, y);
    b.center.head<2>() += noise();
    return b;
  });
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
// diagonal for a second: with vigo_plus's filter it is confirmed dynamic without the gate,
// with it never.
TEST(EdgeConsistency, OneSidedGrowthIsNeverConfirmedDynamic) {
  const PerceptionConfig plus = test::plusPerceptionStruct();
  ASSERT_GT(plus.dynamic_filter.edge_consistency_thresh, 0.0);
  for (const double thresh : {0.0, plus.dynamic_filter.edge_consistency_thresh}) {
    DynamicObstacleFilterConfig fc = plus.dynamic_filter;
    fc.edge_consistency_thresh = thresh;
    DynamicObstacleTracker tracker(plus.tracker, fc);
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

// The reported position of a confirmed obstacle is the filtered centre predicted ahead by
// latency_compensation_s at the reported velocity; every measured centre is first moved away
// from the camera by surface_offset_m + surface_offset_per_m2 * d^2 at its distance d, so the
// filtered centre of a person walking towards the camera is the true one, and its velocity
// is not biased by the shrinking offset.
TEST(ReportedPosition, CorrectsLatencyAndSurfaceBias) {
  const PerceptionConfig plus = test::plusPerceptionStruct();
  DynamicObstacleTrackerConfig tc = plus.tracker;
  tc.latency_compensation_s = 0.05;
  tc.surface_offset_m = 0.03;
  tc.surface_offset_per_m2 = 0.02;  // four times vigo_plus's value: a clear test
  // The measured centre m of a person at distance x: m + offset(m) = x (the tracker measures
  // the offset at the distance it sees).
  const auto measured = [&](double x) {
    const double c = tc.surface_offset_per_m2;
    return (-1.0 + std::sqrt(1.0 - 4.0 * c * (tc.surface_offset_m - x))) / (2.0 * c);
  };
  // Confirmed tracks only: a provisional one moves at the slope of its centres instead.
  DynamicObstacleFilterConfig fc = plus.dynamic_filter;
  fc.provisional_votes = 0;
  DynamicObstacleTracker tracker(tc, fc);
  const Vec3 camera(0.0, 0.0, 1.0);
  // A person walks at 1 m/s straight towards the camera from 5 m; its footprint's centre is
  // measured too near by the offset, as the point footprint's is.
  bool confirmed = false;
  for (int i = 0; i < 90; ++i) {
    const double x = 5.0 - i * kDt;
    tracker.update({test::personBox(measured(x), 0.0)}, i * kDt, camera);
    const std::vector<DynamicObstacle> out = tracker.dynamicObstacles();
    if (out.empty()) continue;
    confirmed = true;
    ASSERT_EQ(out.size(), 1u);
    const Track& t = tracker.tracks().front();
    EXPECT_NEAR(
        (out.front().position.head<2>() - (t.box.center.head<2>() + 0.05 * t.reported_velocity))
            .norm(),
        0.0, 1e-12);
    if (i >= 60) {  // converged: the true position and velocity
      EXPECT_NEAR(t.box.center.x(), x, 0.005) << "frame " << i;
      EXPECT_NEAR(t.reported_velocity.x(), -1.0, 0.01) << "frame " << i;
    }
  }
  EXPECT_TRUE(confirmed);
  // Without the offset the same person is seen too near and, as the offset shrinks, too slow.
  DynamicObstacleTrackerConfig none = tc;
  none.surface_offset_m = none.surface_offset_per_m2 = 0.0;
  DynamicObstacleTracker biased(none, fc);
  for (int i = 0; i < 90; ++i) {
    const double x = 5.0 - i * kDt;
    biased.update({test::personBox(measured(x), 0.0)}, i * kDt, camera);
  }
  const double x = 5.0 - 89 * kDt;
  EXPECT_LT(biased.tracks().front().box.center.x(), x - 0.04);
  EXPECT_GT(biased.tracks().front().reported_velocity.x(), -0.95);
  // Released values: the reported position is the filtered centre.
  DynamicObstacleTracker released(DynamicObstacleTrackerConfig{}, fc);
  for (int i = 0; i < 60; ++i)
    released.update({test::personBox(3.0, -1.0 + i * kDt)}, i * kDt, camera);
  ASSERT_FALSE(released.dynamicObstacles().empty());
  EXPECT_EQ(released.dynamicObstacles().front().position.head<2>(),
            released.tracks().front().box.center.head<2>());
}

// A person-shaped box walking at 1 m/s is confirmed dynamic; the same box whose proposal lies
// within image_border_px of the image's side (cut by the view) never is.
// vigo_plus still reports it to the planner, provisionally (provisional_ignores_border).
TEST(ImageBorder, ABoxCutByTheViewIsNeverConfirmedDynamic) {
  const PerceptionConfig plus = test::plusPerceptionStruct();
  ASSERT_GT(plus.dynamic_filter.image_border_px, 0);
  ASSERT_TRUE(plus.dynamic_filter.provisional_ignores_border);
  for (const bool cut : {false, true}) {
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    std::vector<ViewCut> cuts(1);
    if (cut) cuts[0].left = 0;  // the proposal touches the image's left side
    int confirmed_frames = 0, reported_frames = 0;
    for (int i = 0; i < 60; ++i) {
      tracker.update({test::personBox(3.0, -1.0 + i * kDt)}, i * kDt, Vec3::Zero(), &cuts);
      confirmed_frames += tracker.tracks().front().vote.dynamic ? 1 : 0;
      reported_frames += tracker.dynamicObstacles().empty() ? 0 : 1;
    }
    if (cut)
      EXPECT_EQ(confirmed_frames, 0);
    else
      EXPECT_GT(confirmed_frames, 10);
    EXPECT_GT(reported_frames, 10) << (cut ? "cut" : "whole");
  }
}

// sideCutMovers (ours): a sliver of a person cut by the image's side, walking, fails the
// person-shape test and is never reported, but is listed as a side-cut mover once its track
// moves; the same sliver standing, or walking inside the view, is not; a whole person cut by
// the side is reported provisionally (the border gate's relief) and so not listed.
TEST(SideCutMovers, AWalkingSliverAtTheImagesSideIsListedNotReported) {
  const PerceptionConfig plus = test::plusPerceptionStruct();
  const auto run = [&](bool cut, double speed, double width, int* reported) {
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    std::vector<ViewCut> cuts(1);
    if (cut) cuts[0].left = 0;
    int listed = 0;
    *reported = 0;
    for (int i = 0; i < 45; ++i) {
      Box3 b = test::personBox(3.0, -1.0 + i * kDt * speed);
      b.size.x() = b.size.y() = width;
      tracker.update({b}, i * kDt, Vec3::Zero(), &cuts);
      const auto movers = tracker.sideCutMovers();
      listed += movers.empty() ? 0 : 1;
      *reported += tracker.dynamicObstacles().empty() ? 0 : 1;
      for (const DynamicObstacle& o : movers) EXPECT_GT(o.velocity.norm(), 0.4);
    }
    return listed;
  };
  int reported = 0;
  EXPECT_GT(run(true, 1.0, 0.15, &reported), 30);
  EXPECT_EQ(reported, 0);
  EXPECT_EQ(run(true, 0.0, 0.15, &reported), 0);
  EXPECT_EQ(run(false, 1.0, 0.15, &reported), 0);
  EXPECT_EQ(reported, 0);
  const int whole_listed = run(true, 1.0, 0.5, &reported);
  EXPECT_GT(reported, 30);
  EXPECT_LT(whole_listed, 45 - reported + 1);
}

// The change detector follows an instant reversal within 5 frames, sooner than the
// velocity-consistency gate alone, with one restart.
TEST(ChangeDetector, ReversalIsFollowedWithinFiveFrames) {
  const DynamicObstacleTrackerConfig plus = test::plusPerceptionStruct().tracker;
  ASSERT_GE(plus.change_frames, 2);
  DynamicObstacleTrackerConfig gate_only = plus;
  gate_only.change_frames = 0;
  const auto [detector, detector_restarts] = followNoisyReversal(plus);
  const auto [gate, gate_restarts] = followNoisyReversal(gate_only);
  std::printf("velocity within 0.3 m/s of a reversal after %d frames (detector), %d (gate only)\n",
              detector, gate);
  ASSERT_GE(detector, 0);
  EXPECT_LE(detector, 5);
  EXPECT_GT(gate, detector);
  EXPECT_EQ(detector_restarts, 1);
}

// A person reversing between two frames (0.6 of a frame after one): the detector places the
// change at that time, and the velocity it restarts from is the new one, not a blend.
TEST(ChangeDetector, RestartsFromTheNewVelocityAtAReversalBetweenFrames) {
  const DynamicObstacleTrackerConfig plus = test::plusPerceptionStruct().tracker;
  for (const double fraction : {0.1, 0.6, 0.9}) {
    DynamicObstacleTracker tracker(plus, DynamicObstacleFilterConfig{});
    const double speed = 1.2, turn = (60 + fraction) * kDt;
    int restart_frame = -1;
    for (int i = 0; i < 80 && restart_frame < 0; ++i) {
      const double t = i * kDt;
      const double y = t < turn ? speed * t : speed * (2.0 * turn - t);
      tracker.update({test::personBox(3.0, y)}, t);
      if (tracker.tracks().front().restarts > 0) {
        restart_frame = i;
        EXPECT_NEAR((tracker.tracks().front().mean_velocity - Vec2(0.0, -speed)).norm(), 0.0, 0.05)
            << "fraction " << fraction;
      }
    }
    EXPECT_GE(restart_frame, 61) << "fraction " << fraction;
    EXPECT_LE(restart_frame, 64) << "fraction " << fraction;
  }
}

// Ten seconds of steady walking with 1 cm centre noise never restart the velocity.
TEST(ChangeDetector, SteadyNoisyWalkingNeverRestarts) {
  DynamicObstacleTrackerConfig tc = test::plusPerceptionStruct().tracker;
  tc.surface_offset_m = tc.surface_offset_per_m2 = 0.0;  // unbiased centres
  DynamicObstacleTracker tracker(tc, DynamicObstacleFilterConfig{});
  CentreNoise noise(11, 0.01);
  for (int i = 0; i < 300; ++i) {
    Box3 b = test::personBox(3.0 + 0.6 * i * kDt, -2.0 + 0.8 * i * kDt);
    b.center.head<2>() += noise();
    tracker.update({b}, i * kDt);
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks().front().restarts, 0);
  EXPECT_NEAR((tracker.tracks().front().reported_velocity - Vec2(0.6, 0.8)).norm(), 0.0, 0.1);
}

// A person walking at 1 m/s along +y is hidden progressively from its leading side (its
// visible footprint shrinks from 0.5 to 0.2 m in y over 0.3 s, so the measured centre slows
// down), then stays half hidden. No restart, and the reported velocity holds the walking
// velocity while the size changes; with size_window 0 it follows the slowed centre.
TEST(SizeJump, ReportedVelocityHoldsWhileThePersonIsHidden) {
  const DynamicObstacleTrackerConfig plus = test::plusPerceptionStruct().tracker;
  ASSERT_GT(plus.size_window, 0);
  DynamicObstacleTrackerConfig off = plus;
  off.size_window = 0;
  double worst[2] = {0.0, 0.0};
  for (int c = 0; c < 2; ++c) {
    DynamicObstacleTracker tracker(c == 0 ? plus : off, DynamicObstacleFilterConfig{});
    for (int i = 0; i < 80; ++i) {
      const double y = -1.0 + i * kDt;  // true centre
      const double hidden = std::clamp((i - 50) / 10.0, 0.0, 1.0) * 0.3;
      Box3 b = test::personBox(3.0, y - 0.5 * hidden, Vec3(0.5, 0.5 - hidden, 1.8));
      tracker.update({b}, i * kDt);
      ASSERT_EQ(tracker.tracks().size(), 1u);
      if (i >= 50 && i < 60)
        worst[c] = std::max(worst[c],
                            (tracker.tracks().front().reported_velocity - Vec2(0.0, 1.0)).norm());
    }
    EXPECT_EQ(tracker.tracks().front().restarts, 0);
  }
  std::printf("worst reported velocity error while hidden: %.3f m/s (hold), %.3f m/s (off)\n",
              worst[0], worst[1]);
  EXPECT_LT(worst[0], 0.1);
  EXPECT_GT(worst[1], 2.0 * worst[0]);
}

TEST(ChangeDetector, BadKeysAreRejected) {
  const auto parse = [](const char* key, int value) {
    YAML::Node n;
    n[key] = value;
    return DynamicObstacleTrackerConfig::fromConfig(ConfigNode(n, "test.yaml", ""));
  };
  EXPECT_THROW(parse("change_frames", 1), ConfigError);
  EXPECT_THROW(parse("change_frames", 19), ConfigError);  // 12 + 19 > history_size 20
  EXPECT_THROW(parse("size_window", 20), ConfigError);    // needs size_window + 1 <= history_size
  EXPECT_THROW(parse("change_min_base_frames", 13), ConfigError);
  EXPECT_EQ(parse("change_frames", 0).change_frames, 0);
  YAML::Node n;
  n["change_time_min_frames"] = 0.5;
  n["change_time_max_frames"] = 0.2;
  EXPECT_THROW(DynamicObstacleTrackerConfig::fromConfig(ConfigNode(n, "test.yaml", "")),
               ConfigError);
}

// A person walking at 0.5 m/s (the authors' speed) passes behind a pillar for 1 s. With
// re-acquisition (reacquire_s) the first box after the gap resumes the moving track: the same
// id, reported to the planner at once, at its walking velocity. Without it the person comes
// back as a new track at rest, which is not reported for its first frames. A box that is not
// person-shaped, or that lies beyond the walking-speed gate, does not resume the track.
TEST(Reacquire, APersonBehindAPillarIsMovingAgainAtOnce) {
  const auto walk = [](DynamicObstacleTracker& tracker, int from, int to, double y_offset = 0.0,
                       const Vec3& size = Vec3(0.5, 0.5, 1.8)) {
    for (int i = from; i < to; ++i)
      tracker.update({test::personBox(3.0, -1.0 + 0.5 * i * kDt + y_offset, size)}, i * kDt,
                     Vec3::Zero());
  };
  const auto hide = [](DynamicObstacleTracker& tracker, int from, int to) {
    for (int i = from; i < to; ++i) tracker.update({}, i * kDt, Vec3::Zero());
  };
  PerceptionConfig plus = test::plusPerceptionStruct();
  for (const double reacquire : {0.0, 2.0}) {
    plus.tracker.reacquire_s = reacquire;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    walk(tracker, 0, 60);
    ASSERT_EQ(tracker.dynamicObstacles().size(), 1u);
    const int id = tracker.dynamicObstacles().front().id;
    hide(tracker, 60, 90);
    EXPECT_TRUE(tracker.dynamicObstacles().empty());
    walk(tracker, 90, 91);
    const std::vector<DynamicObstacle> back = tracker.dynamicObstacles();
    if (reacquire > 0.0) {
      ASSERT_EQ(back.size(), 1u);
      EXPECT_EQ(back.front().id, id);
      EXPECT_NEAR(back.front().velocity.y(), 0.5, 0.15);
      EXPECT_EQ(tracker.tracks().front().reacquired, 1);
    } else {
      EXPECT_TRUE(back.empty());
      ASSERT_EQ(tracker.tracks().size(), 1u);
      EXPECT_NE(tracker.tracks().front().id, id);
    }
  }
  plus.tracker.reacquire_s = 2.0;
  {  // a box 2 m off where the person would be after 1 s (gate: 0.22 + 1.5 m)
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    walk(tracker, 0, 60);
    hide(tracker, 60, 90);
    walk(tracker, 90, 91, 2.0);
    EXPECT_TRUE(tracker.dynamicObstacles().empty());
  }
  {  // a wide box (a shelf) where the person would be
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    walk(tracker, 0, 60);
    hide(tracker, 60, 90);
    walk(tracker, 90, 91, 0.0, Vec3(1.6, 1.6, 1.8));
    EXPECT_TRUE(tracker.dynamicObstacles().empty());
  }
  {  // gone for longer than reacquire_s
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    walk(tracker, 0, 60);
    hide(tracker, 60, 130);
    walk(tracker, 130, 131);
    EXPECT_TRUE(tracker.dynamicObstacles().empty());
  }
}

// provisional_segment_slope (ours): a person reported provisionally (not yet confirmed) who
// reverses is reported at its new velocity within a few frames of the change detector's
// restart; the slope of the whole centre history still points along the old heading.
TEST(ProvisionalVelocity, FollowsAReversalFromTheChangeDetectorsRestart) {
  PerceptionConfig plus = test::plusPerceptionStruct();
  ASSERT_GT(plus.dynamic_filter.provisional_votes, 0);
  ASSERT_GE(plus.dynamic_filter.min_votes_dynamic, 20);
  const int reverse_at = 12, looked_at = reverse_at + 4;
  const double speed = 1.2;
  for (const bool segment : {false, true}) {
    plus.tracker.provisional_segment_slope = segment;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    for (int i = 0; i <= looked_at; ++i) {
      const double t = i * kDt;
      const double y = i < reverse_at ? speed * t : speed * (2 * reverse_at - i) * kDt;
      tracker.update({test::personBox(3.0, y)}, t, Vec3::Zero());
    }
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_GT(tracker.tracks().front().restarts, 0);
    const std::vector<DynamicObstacle> reported = tracker.dynamicObstacles();
    ASSERT_EQ(reported.size(), 1u);
    EXPECT_TRUE(tracker.tracks().front().vote.provisional);
    if (segment)
      EXPECT_LT(reported.front().velocity.y(), -0.8 * speed);
    else
      EXPECT_GT(reported.front().velocity.y(), 0.0);
  }
}

// vote_slope_frames (ours): a person stands for 1.5 s, then walks away at 0.5 m/s, its centre
// measured with 2 mm of noise (as the footprint from depth points gives at 4 m). The filter
// has settled at rest, so the mean filter speed (released) reaches the vote's 0.4 m/s more
// than 10 frames after the start; the slope of the last 6 centres within 6. Standing, no vote
// calls it moving, with the key or without.
TEST(VoteSlope, APersonStartingToWalkVotesMovingSooner) {
  PerceptionConfig plus = test::plusPerceptionStruct();
  const int start = 45;
  // The first frame whose speed for the vote clears the threshold (-1: none).
  const auto firstFast = [&](int slope_frames, int frames, double speed) {
    plus.tracker.vote_slope_frames = slope_frames;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    CentreNoise noise(11, 0.002);
    for (int i = 0; i < frames; ++i) {
      const Vec2 n = noise();
      const double x = 4.0 + speed * std::max(0, i - start) * kDt;
      tracker.update({test::personBox(x + n.x(), n.y())}, i * kDt, Vec3::Zero());
      if (tracker.tracks().size() == 1 && tracker.lastVoteSpeed(tracker.tracks().front()) >
                                              plus.dynamic_filter.velocity_threshold_mps)
        return i;
    }
    return -1;
  };
  const int with = firstFast(6, 120, 0.5), without = firstFast(0, 120, 0.5);
  std::printf("fast for the vote %d frames after the start with the slope, %d without\n",
              with - start, without - start);
  EXPECT_GT(with, start);
  EXPECT_LE(with, start + 6);
  EXPECT_GT(without, start + 10);
  EXPECT_EQ(firstFast(6, 300, 0.0), -1);
  EXPECT_EQ(firstFast(0, 300, 0.0), -1);
}

// vote_slope_frames 1 is no slope, and a slope longer than the stored centres never applies.
// The tracker's configuration with one integer key set.
DynamicObstacleTrackerConfig trackerWith(const char* key, int value) {
  YAML::Node n;
  n[key] = value;
  return DynamicObstacleTrackerConfig::fromConfig(ConfigNode(n, "test.yaml", ""));
}

TEST(VoteSlope, BadKeysAreRejected) {
  const auto parse = [](int value) { return trackerWith("vote_slope_frames", value); };
  EXPECT_THROW(parse(1), ConfigError);
  EXPECT_THROW(parse(21), ConfigError);  // history_size 20
  EXPECT_EQ(parse(0).vote_slope_frames, 0);
  EXPECT_EQ(parse(6).vote_slope_frames, 6);
}

// restart_slope_frames (ours): with vigo_plus's tracker, a person walking at 1.4 m/s (5 mm of
// centre noise) reverses at once while it is not detected for two frames (as in crowd.yaml
// corridor goal 5 run 12). The velocity's restart comes from centres that straddle the turn,
// and the filter and the mean of its velocities converge from it; with the key the velocity
// is restarted once more two detections later, from the three centres measured since, and is
// reported within 0.3 m/s of the new velocity many frames sooner.
TEST(RestartSlope, AReversalIsReportedSoonerFromTheCentresSinceTheRestart) {
  PerceptionConfig plus = test::plusPerceptionStruct();
  EXPECT_EQ(plus.tracker.restart_slope_frames, 0);
  const double speed = 1.4;
  const int reverse_at = 60;
  const auto settledAfter = [&](int slope_frames, int* restarts) {
    plus.tracker.restart_slope_frames = slope_frames;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    CentreNoise noise(5, 0.005);
    int settled = -1;
    for (int i = 0; i < 110; ++i) {
      const double y =
          i < reverse_at ? -2.0 + speed * i * kDt : -2.0 + speed * (2 * reverse_at - i) * kDt;
      Box3 b = test::personBox(3.0, y);
      b.center.head<2>() += noise();
      const bool hidden = i == reverse_at - 1 || i == reverse_at;
      tracker.update(hidden ? std::vector<Box3>{} : std::vector<Box3>{b}, i * kDt);
      if (i < reverse_at + 2) continue;
      EXPECT_EQ(tracker.tracks().size(), 1u);
      const double err = (tracker.tracks().front().reported_velocity - Vec2(0.0, -speed)).norm();
      if (err > 0.3)
        settled = -1;
      else if (settled < 0)
        settled = i - reverse_at;
    }
    *restarts = tracker.tracks().front().restarts;
    return settled;
  };
  int restarts_with = 0, restarts_without = 0;
  const int with = settledAfter(2, &restarts_with), without = settledAfter(0, &restarts_without);
  std::printf("reversal reported within 0.3 m/s %d frames after it with the slope, %d without\n",
              with, without);
  ASSERT_GE(with, 0);
  ASSERT_GE(without, 0);
  EXPECT_GT(restarts_with, 0);
  EXPECT_EQ(restarts_with, restarts_without);  // the report changes, not the filter
  EXPECT_LE(with + 3, without);
  const auto parse = [](int value) { return trackerWith("restart_slope_frames", value); };
  EXPECT_THROW(parse(1), ConfigError);
  EXPECT_THROW(parse(21), ConfigError);  // history_size 20
  EXPECT_EQ(parse(3).restart_slope_frames, 3);
}

// provisional_hold_votes (ours): a provisional report survives single "not moving" votes and
// lapses after hold such votes in a row; without the hold it lapses at the first.
TEST(ProvisionalHold, ASingleFailedVoteDoesNotEndTheReport) {
  DynamicObstacleFilterConfig fc;
  fc.min_votes_dynamic = 20;
  fc.provisional_votes = 4;
  fc.provisional_ignores_border = true;
  const Box3 box = test::personBox(0.0, 0.0);
  for (const int hold : {0, 3}) {
    fc.provisional_hold_votes = hold;
    const DynamicObstacleFilter filter(fc);
    std::deque<Vec2> centers;
    DynamicVoteState s;
    std::vector<int> reported;
    // 6 moving votes, one failed, 3 moving, then 3 failed.
    const std::vector<double> speeds = {1, 1, 1, 1, 1, 1, 0, 1, 1, 1, 0, 0, 0};
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      centers.push_back(Vec2(0.04 * k, 0.0));
      filter.classify(speeds[k], centers, box, s);
      reported.push_back(s.provisional ? 1 : 0);
    }
    if (hold == 0)
      EXPECT_EQ(reported, (std::vector<int>{0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0}));
    else
      EXPECT_EQ(reported, (std::vector<int>{0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0}));
  }
}

// sticky_report (ours): a person reported provisionally whose box then fails the shape test
// (a 0.2 m sliver) drops out of the list at once without the key; with it, the tracker keeps
// reporting the person it still follows, where it is now and walking on.
TEST(StickyReport, AReportedPersonStaysReportedWhileItIsTracked) {
  PerceptionConfig plus = test::plusPerceptionStruct();
  for (const bool sticky : {false, true}) {
    plus.tracker.sticky_report = sticky;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    const int whole = 15, sliver = 3;
    double t = 0.0;
    for (int i = 0; i < whole + sliver; ++i) {
      t = i * kDt;
      const Vec3 size = i < whole ? Vec3(0.5, 0.5, 1.8) : Vec3(0.2, 0.2, 1.8);
      tracker.update({test::personBox(3.0, 1.0 * t, size)}, t, Vec3::Zero());
      if (i == whole - 1) {
        ASSERT_EQ(tracker.dynamicObstacles().size(), 1u) << sticky;
      }
    }
    const std::vector<DynamicObstacle> reported = tracker.dynamicObstacles();
    if (!sticky) {
      EXPECT_TRUE(reported.empty());
      continue;
    }
    ASSERT_EQ(reported.size(), 1u);
    EXPECT_NEAR(reported.front().position.y(), 1.0 * t, 0.15);
    EXPECT_GT(reported.front().velocity.y(), 0.5);
  }
}

// report_largest_size (ours): a confirmed person walks up to the camera and its last boxes are
// cut by the view (narrower and shorter). Reported with the largest size of its measured
// boxes, it keeps its whole footprint and height; without the key, the last box's.
TEST(ReportedSize, APersonCutByTheViewKeepsItsLargestSize) {
  PerceptionConfig plus = test::plusPerceptionStruct();
  for (const bool largest : {false, true}) {
    plus.tracker.report_largest_size = largest;
    DynamicObstacleTracker tracker(plus.tracker, plus.dynamic_filter);
    const int whole = 30, cut = 3;
    for (int i = 0; i < whole + cut; ++i) {
      const double t = i * kDt;
      const Vec3 size = i < whole ? Vec3(0.5, 0.5, 1.8) : Vec3(0.3, 0.5, 1.2);
      tracker.update({test::personBox(3.0, 1.0 * t, size)}, t, Vec3::Zero());
    }
    const std::vector<DynamicObstacle> reported = tracker.dynamicObstacles();
    ASSERT_EQ(reported.size(), 1u) << largest;
    const Vec3 expected = largest ? Vec3(0.5, 0.5, 1.8) : Vec3(0.3, 0.5, 1.2);
    EXPECT_NEAR((reported.front().size - expected).norm(), 0.0, 1e-9)
        << largest << ": " << reported.front().size.transpose();
    EXPECT_NEAR(reported.front().position.z(), 0.5 * expected.z(), 1e-9);
  }
}

}  // namespace
}  // namespace vigo
