#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "test_support.h"

namespace vigo {
namespace {

constexpr double kRate = 30.0;

struct CrossingResult {
  int first_dynamic_frame{-1};
  int frames_dynamic{0};
  double worst_velocity_error_after_settle{0.0};
  double mean_velocity_error_after_settle{0.0};
  int within_015{0}, settled{0};
  double worst_position_error_after_settle{0.0};
};

// A person walking at 1 m/s along +y at x = person_x, in front of a wall, seen by a level
// camera at height 1 m moving along +x at camera_speed.
CrossingResult runCrossing(const PerceptionConfig& config, double camera_speed, double person_x,
                           int frames, bool noise) {
  PerceptionInput in;
  VisionPerception p(config, test::testWorld());
  Rng rng(7);
  test::DepthNoise dn;
  dn.enabled = noise;
  CrossingResult r;
  const double settle_frames =
      30;  // frames after the first confirmation before velocity is checked
  for (int i = 0; i < frames; ++i) {
    const double t = i / kRate;
    const Vec3 cam(camera_speed * t, 0.0, 1.0);
    const Box3 person = test::personBox(person_x, -2.0 + 1.0 * t);
    const std::vector<Box3> scene{test::groundSlab(),
                                  test::makeBox(Vec3(9, -6, 0), Vec3(9.5, 6, 3)), person};
    const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(cam, 0.0), t,
                                           test::d435Intrinsics(), dn, &rng);
    in.frame = &f;
    p.processFrame(in);
    const auto dyn = p.dynamicObstacles();
    if (!dyn.empty()) {
      ++r.frames_dynamic;
      if (r.first_dynamic_frame < 0) r.first_dynamic_frame = i;
    }
    if (r.first_dynamic_frame >= 0 && i >= r.first_dynamic_frame + settle_frames) {
      EXPECT_EQ(dyn.size(), 1u) << "frame " << i;
      for (const auto& o : dyn) {
        const double ev = (o.velocity - Vec3(0, 1, 0)).norm();
        r.worst_velocity_error_after_settle = std::max(r.worst_velocity_error_after_settle, ev);
        r.mean_velocity_error_after_settle += ev;
        ++r.settled;
        if (ev <= 0.15) ++r.within_015;
        r.worst_position_error_after_settle =
            std::max(r.worst_position_error_after_settle,
                     (o.position.head<2>() - person.center.head<2>()).norm());
      }
    }
  }
  if (r.settled > 0) r.mean_velocity_error_after_settle /= r.settled;
  std::printf(
      "first dynamic frame %d, dynamic frames %d, velocity error mean %.3f worst %.3f (%d/%d "
      "frames "
      "within 0.15 m/s), worst position error %.3f\n",
      r.first_dynamic_frame, r.frames_dynamic, r.mean_velocity_error_after_settle,
      r.worst_velocity_error_after_settle, r.within_015, r.settled,
      r.worst_position_error_after_settle);
  return r;
}

// Our pipeline (vigo_plus): the velocity settles within ~0.15 m/s: on average well inside,
// nearly always inside, never far.
void expectGoodVelocity(const CrossingResult& r) {
  ASSERT_GT(r.settled, 30);
  EXPECT_LE(r.mean_velocity_error_after_settle, 0.10);
  EXPECT_GE(r.within_015, 0.85 * r.settled);
  EXPECT_LE(r.worst_velocity_error_after_settle, 0.25);
}

// The released pipeline (vigo): a one-frame velocity difference of a voxel footprint, so a
// noisier velocity (measured: mean 0.12-0.13 m/s, worst 0.3-0.4 m/s), still clearly the
// person's 1 m/s.
void expectReleasedVelocity(const CrossingResult& r) {
  ASSERT_GT(r.settled, 30);
  EXPECT_LE(r.mean_velocity_error_after_settle, 0.18);
  EXPECT_GE(r.within_015, 0.5 * r.settled);
  EXPECT_LE(r.worst_velocity_error_after_settle, 0.55);
}

TEST(DynamicTracking, PersonCrossingStaticCameraIsDynamicWithRightVelocity) {
  const CrossingResult r = runCrossing(test::plusPerceptionStruct(), 0.0, 4.0, 120, true);
  ASSERT_GE(r.first_dynamic_frame, 0);
  EXPECT_LE(r.first_dynamic_frame, 45);  // 1.5 s at 30 Hz
  expectGoodVelocity(r);
  EXPECT_LE(r.worst_position_error_after_settle, 0.4);
}

TEST(DynamicTracking, PersonCrossingSlowlyMovingCameraIsDynamic) {
  const CrossingResult r = runCrossing(test::plusPerceptionStruct(), 0.3, 5.0, 120, true);
  ASSERT_GE(r.first_dynamic_frame, 0);
  EXPECT_LE(r.first_dynamic_frame, 45);
  expectGoodVelocity(r);
}

TEST(DynamicTracking, ReleasedPipelineTracksACrossingPerson) {
  for (const double camera_speed : {0.0, 0.3}) {
    const CrossingResult r = runCrossing(test::shippedPerceptionStruct(), camera_speed,
                                         camera_speed > 0 ? 5.0 : 4.0, 120, true);
    ASSERT_GE(r.first_dynamic_frame, 0) << "camera speed " << camera_speed;
    EXPECT_LE(r.first_dynamic_frame, 45);
    expectReleasedVelocity(r);
    EXPECT_LE(r.worst_position_error_after_settle, 0.5);
  }
}

// The released map fuses two 30 Hz frames in three (occupancy_map.update_rate_hz 20) and
// cleans the dynamic regions only with its updates, as the released code does on the same
// 20 Hz timer: on a frame the map drops, not one voxel changes, though the tracker has moved
// the crossing person's box on.
TEST(DynamicTracking, ReleasedMapIsLeftAloneOnTheFramesItDrops) {
  VisionPerception p(test::shippedPerceptionStruct(), test::testWorld());
  const OccupancyMap& map = p.occupancyMap();
  const Index3 d = map.dims();
  const int n = d.x() * d.y() * d.z();
  const auto occupied = [&] {
    std::vector<bool> o(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) o[static_cast<std::size_t>(i)] = map.isOccupiedAt(i);
    return o;
  };
  Rng rng(7);
  test::DepthNoise dn;
  dn.enabled = true;
  PerceptionInput in;
  int dropped_while_dynamic = 0, cleaned_fused_frames = 0;
  std::vector<bool> before = occupied();
  for (int i = 0; i < 120; ++i) {
    const double t = i / kRate;
    const std::vector<Box3> scene{test::groundSlab(),
                                  test::makeBox(Vec3(9, -6, 0), Vec3(9.5, 6, 3)),
                                  test::personBox(4.0, -2.0 + 1.0 * t)};
    const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(Vec3(0, 0, 1), 0.0), t,
                                           test::d435Intrinsics(), dn, &rng);
    in.frame = &f;
    const bool dynamic_before = !p.dynamicObstacles().empty();
    p.processFrame(in);
    const std::vector<bool> after = occupied();
    const bool changed = after != before;
    if (i % 3 == 1) {  // ticks at 0, 0.05, 0.1, ... s: frames 1, 4, 7, ... come between two
      EXPECT_FALSE(changed) << "frame " << i;
      if (dynamic_before) ++dropped_while_dynamic;
    } else if (dynamic_before && changed) {
      ++cleaned_fused_frames;
    }
    before = after;
  }
  EXPECT_GE(dropped_while_dynamic, 10);
  EXPECT_GE(cleaned_fused_frames, 10);
}

// Static pillars seen from a drone flying past them at 1 m/s, noise on: the detector sees
// them (they are person-sized in footprint and reach the ground) but must never call them
// dynamic.
TEST(DynamicTracking, StaticPillarsFromMovingDroneAreNeverDynamic) {
  VisionPerception p(test::shippedPerceptionStruct(), test::testWorld());
  Rng rng(11);
  test::DepthNoise dn;
  dn.enabled = true;
  PerceptionInput in;
  const std::vector<Box3> scene{test::groundSlab(),
                                test::makeBox(Vec3(5.0, 0.8, 0), Vec3(5.4, 1.2, 3)),
                                test::makeBox(Vec3(6.5, -1.4, 0), Vec3(7.0, -0.9, 3)),
                                test::makeBox(Vec3(14, -6, 0), Vec3(14.5, 6, 3))};
  int tracked_frames = 0;
  for (int i = 0; i < 150; ++i) {
    const double t = i / kRate;
    const Vec3 cam(0.5 + 1.0 * t, 0.0, 1.0 + 0.05 * std::sin(3.0 * t));
    const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(cam, 0.1 * std::sin(t)), t,
                                           test::d435Intrinsics(), dn, &rng);
    in.frame = &f;
    p.processFrame(in);
    EXPECT_TRUE(p.dynamicObstacles().empty()) << "frame " << i;
    if (!p.tracker().tracks().empty()) ++tracked_frames;
  }
  EXPECT_GT(tracked_frames, 50);  // the pillars were detected and tracked, not just missed
}

}  // namespace
}  // namespace vigo

// min_votes_dynamic: a track that votes "moving" from its first frame is not confirmed before
// it has that many votes; with 1 (released) it is confirmed once its votes exceed static_thresh.
TEST(DynamicTracking, MinVotesDelaysConfirmation) {
  for (const int min_votes : {1, 20}) {
    vigo::DynamicObstacleFilterConfig fc;
    fc.min_votes_dynamic = min_votes;
    const vigo::DynamicObstacleFilter filter(fc);
    vigo::Box3 box;
    box.center = vigo::Vec3(0.0, 0.0, 0.9);
    box.size = vigo::Vec3(0.5, 0.5, 1.8);
    std::deque<vigo::Vec2> centers;
    vigo::DynamicVoteState state;
    int first_dynamic = -1;
    for (int k = 0; k < 30; ++k) {
      centers.push_back(vigo::Vec2(0.04 * k, 0.0));
      filter.classify(1.2, centers, box, state);
      if (state.dynamic && first_dynamic < 0) first_dynamic = k + 1;
    }
    EXPECT_EQ(first_dynamic,
              std::max(min_votes, fc.static_thresh + 1));  // sum <= static_thresh: static
  }
}

// provisional_votes (ours): a track that votes "moving" from its first frame is reported to
// the planner after that many votes, long before min_votes_dynamic confirms it (and its
// voxels are cleared); a track whose last votes are not all "moving" is not reported; once
// confirmed it is no longer provisional.
TEST(DynamicTracking, ProvisionalReportComesBeforeConfirmation) {
  vigo::DynamicObstacleFilterConfig fc;
  fc.min_votes_dynamic = 20;
  fc.provisional_votes = 5;
  const vigo::DynamicObstacleFilter filter(fc);
  vigo::Box3 box;
  box.center = vigo::Vec3(0.0, 0.0, 0.9);
  box.size = vigo::Vec3(0.5, 0.5, 1.8);
  std::deque<vigo::Vec2> centers;
  vigo::DynamicVoteState moving, paused;
  int first_provisional = -1, first_dynamic = -1, paused_reports = 0;
  for (int k = 0; k < 30; ++k) {
    centers.push_back(vigo::Vec2(0.04 * k, 0.0));
    filter.classify(1.2, centers, box, moving);
    if (moving.provisional && first_provisional < 0) first_provisional = k + 1;
    if (moving.dynamic && first_dynamic < 0) first_dynamic = k + 1;
    EXPECT_FALSE(moving.dynamic && moving.provisional);
    // The same track, but every fourth frame it votes "static" (below the speed threshold).
    filter.classify(k % 4 == 3 ? 0.0 : 1.2, centers, box, paused);
    if (k < 19 && paused.provisional) ++paused_reports;
  }
  EXPECT_EQ(first_provisional, 5);
  EXPECT_EQ(first_dynamic, 20);
  EXPECT_EQ(paused_reports, 0);  // every window of 5 votes holds a "static" one
  // Off (0): never provisional.
  fc.provisional_votes = 0;
  const vigo::DynamicObstacleFilter off(fc);
  vigo::DynamicVoteState s;
  for (int k = 0; k < 10; ++k) {
    off.classify(1.2, centers, box, s);
    EXPECT_FALSE(s.provisional);
  }
}

// provisional_ignores_border (ours): a person walking into the view, its proposal cut by the
// image's side, votes "static" (image_border_px) and so is neither confirmed nor provisional;
// with the key the provisional report comes after provisional_votes frames all the same.
TEST(DynamicTracking, ProvisionalReportOfAPersonCutByTheView) {
  vigo::DynamicObstacleFilterConfig fc;
  fc.min_votes_dynamic = 20;
  fc.provisional_votes = 5;
  fc.image_border_px = 8;
  vigo::Box3 box;
  box.center = vigo::Vec3(0.0, 0.0, 0.9);
  box.size = vigo::Vec3(0.5, 0.5, 1.8);
  for (const bool ignore : {false, true}) {
    fc.provisional_ignores_border = ignore;
    const vigo::DynamicObstacleFilter filter(fc);
    std::deque<vigo::Vec2> centers;
    vigo::DynamicVoteState s;
    int first_provisional = -1;
    for (int k = 0; k < 15; ++k) {
      centers.push_back(vigo::Vec2(0.04 * k, 0.0));
      vigo::ViewCut at_left;
      at_left.left = 3;  // within the 8 px border
      filter.classify(1.2, centers, box, s, nullptr, at_left);
      EXPECT_FALSE(s.dynamic);
      if (s.provisional && first_provisional < 0) first_provisional = k + 1;
    }
    EXPECT_EQ(first_provisional, ignore ? 5 : -1);
  }
}

// A person close to the camera: the view cuts its top and bottom (visible from 0.4 to 1.6 m).
// Without the margin the box fails the shape test (too short, not reaching the ground); with
// it, only a bound the hidden part cannot mend fails it, and only for a cut at the top or the
// bottom (a cut at a side leaves the whole test).
TEST(DynamicTracking, ShapeTestOfABoxCutByTheView) {
  vigo::DynamicObstacleFilterConfig fc;
  vigo::Box3 near_person;  // the middle 1.2 m of a 0.5 x 0.5 x 1.8 m person
  near_person.center = vigo::Vec3(0.0, 0.0, 1.0);
  near_person.size = vigo::Vec3(0.5, 0.5, 1.2);
  vigo::ViewCut top_bottom;
  top_bottom.top = 0;
  top_bottom.bottom = 2;
  EXPECT_FALSE(vigo::DynamicObstacleFilter(fc).isPersonShaped(near_person, top_bottom));
  fc.view_cut_margin_px = 4;
  const vigo::DynamicObstacleFilter cut(fc);
  EXPECT_TRUE(cut.isPersonShaped(near_person, top_bottom));
  vigo::ViewCut bottom_only;  // its top seen, its lower part below the view
  bottom_only.bottom = 0;
  EXPECT_TRUE(cut.isPersonShaped(near_person, bottom_only));
  // The cut must be the right one: a box cut only at a side, or only at the top (its bottom
  // is seen, 0.4 m up), or just outside the margin, or not at all, takes the whole test.
  vigo::ViewCut side;
  side.left = 0;
  vigo::ViewCut top_only;
  top_only.top = 0;
  vigo::ViewCut far;
  far.top = far.bottom = 4;
  EXPECT_FALSE(cut.isPersonShaped(near_person, side));
  EXPECT_FALSE(cut.isPersonShaped(near_person, top_only));
  EXPECT_FALSE(cut.isPersonShaped(near_person, far));
  EXPECT_FALSE(cut.isPersonShaped(near_person));
  // What no hidden part mends: too tall, too wide, too thin.
  vigo::Box3 wall = near_person;
  wall.size = vigo::Vec3(2.0, 2.0, 1.2);
  EXPECT_FALSE(cut.isPersonShaped(wall, top_bottom));
  vigo::Box3 tall = near_person;
  tall.size.z() = 2.4;
  EXPECT_FALSE(cut.isPersonShaped(tall, top_bottom));
  vigo::Box3 pole = near_person;
  pole.size = vigo::Vec3(0.2, 0.2, 1.2);
  EXPECT_FALSE(cut.isPersonShaped(pole, top_bottom));
}

// view_cut_sides: a person walking in from beyond the image's side is a sliver of itself; its
// widths are then lower bounds, but too tall, too short (its top and bottom in view) and too
// wide still fail.
TEST(DynamicTracking, ShapeTestOfASliverCutByTheImagesSide) {
  vigo::DynamicObstacleFilterConfig fc;
  fc.view_cut_margin_px = 8;
  vigo::Box3 sliver;  // 0.15 m of a 1.7 m person, its feet on the ground
  sliver.center = vigo::Vec3(0.0, 0.0, 0.85);
  sliver.size = vigo::Vec3(0.15, 0.12, 1.7);
  vigo::ViewCut left;
  left.left = 3;
  vigo::ViewCut right;
  right.right = 0;
  vigo::ViewCut outside_margin;
  outside_margin.left = 8;
  EXPECT_FALSE(vigo::DynamicObstacleFilter(fc).isPersonShaped(sliver, left));
  fc.view_cut_sides = true;
  const vigo::DynamicObstacleFilter sides(fc);
  EXPECT_TRUE(sides.isPersonShaped(sliver, left));
  EXPECT_TRUE(sides.isPersonShaped(sliver, right));
  EXPECT_FALSE(sides.isPersonShaped(sliver, outside_margin));
  EXPECT_FALSE(sides.isPersonShaped(sliver));
  vigo::Box3 tall = sliver;  // a pole or a tree trunk
  tall.size.z() = 2.6;
  tall.center.z() = 1.3;
  EXPECT_FALSE(sides.isPersonShaped(tall, left));
  vigo::Box3 low = sliver;  // a box's edge
  low.size.z() = 0.9;
  low.center.z() = 0.45;
  EXPECT_FALSE(sides.isPersonShaped(low, left));
  vigo::Box3 wall = sliver;  // too wide both ways
  wall.size.x() = wall.size.y() = 1.5;
  EXPECT_FALSE(sides.isPersonShaped(wall, left));
  vigo::Box3 floating = sliver;  // does not reach the ground
  floating.center.z() = 1.4;
  EXPECT_FALSE(sides.isPersonShaped(floating, left));
}
