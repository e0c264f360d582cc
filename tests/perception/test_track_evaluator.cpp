#include <gtest/gtest.h>

#include "perception/track_evaluator.h"

namespace vigo {
namespace {

DynamicObstacle obs(int id, const Vec3& p, const Vec3& v, const Vec3& s) {
  return DynamicObstacle{id, p, v, s};
}

TEST(TrackEvaluator, ArithmeticOnHandMadeFrames) {
  TrackEvaluator ev;
  const Vec3 person(0.5, 0.5, 1.8);
  const std::vector<DynamicObstacle> truth{obs(100, Vec3(0, 0, 0.9), Vec3(1, 0, 0), person),
                                           obs(101, Vec3(10, 0, 0.9), Vec3(0, 1, 0), person)};
  // Frame 1: one track 0.3 m off truth 100, velocity off by (0, 0.4), size off by (0.1, 0.1, 0.1);
  // one track 5 m from everything (false); truth 101 in view but unmatched.
  ev.addFrame({obs(1, Vec3(0.3, 0, 0.9), Vec3(1, 0.4, 0), Vec3(0.6, 0.6, 1.9)),
               obs(2, Vec3(5, 0, 0.9), Vec3(0, 0, 0), person)},
              truth, {true, true});
  // Frame 2: track 1 exactly on truth 100; track 3 0.1 m from truth 101 (out of view); track 2
  // false again.
  ev.addFrame({obs(1, Vec3(0, 0, 0.9), Vec3(1, 0, 0), person),
               obs(3, Vec3(10, 0.1, 0.9), Vec3(0, 1, 0), person),
               obs(2, Vec3(5, 0, 0.9), Vec3(0, 0, 0), person)},
              truth, {true, false});
  const TrackEvalResult r = ev.result();
  EXPECT_EQ(r.matched_samples, 3);
  EXPECT_NEAR(r.position_error_m, (0.3 + 0.0 + 0.1) / 3.0, 1e-12);
  EXPECT_NEAR(r.velocity_error_mps, (0.4 + 0.0 + 0.0) / 3.0, 1e-12);
  EXPECT_NEAR(r.size_error_m, (0.1 + 0.0 + 0.0) / 3.0, 1e-12);
  EXPECT_EQ(r.in_view_samples, 3);
  EXPECT_EQ(r.in_view_matched, 2);  // truth 100 twice; truth 101 in view once, unmatched
  EXPECT_NEAR(r.recall, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(r.false_dynamic, 1);  // track 2, counted once
}

TEST(TrackEvaluator, NearestTruthWithinRadiusAndEmptyInputs) {
  TrackEvaluator ev(TrackEvaluatorConfig{0.5});
  const Vec3 s(0.5, 0.5, 1.8);
  ev.addFrame({obs(7, Vec3(0.6, 0, 0), Vec3::Zero(), s)}, {obs(1, Vec3(0, 0, 0), Vec3::Zero(), s)},
              {true});
  TrackEvalResult r = ev.result();
  EXPECT_EQ(r.matched_samples, 0);
  EXPECT_EQ(r.false_dynamic, 1);
  EXPECT_DOUBLE_EQ(r.recall, 0.0);
  EXPECT_DOUBLE_EQ(r.position_error_m, 0.0);

  TrackEvaluator ev2;
  ev2.addFrame({obs(1, Vec3(0.9, 0, 0), Vec3::Zero(), s)},
               {obs(1, Vec3(0, 0, 0), Vec3::Zero(), s), obs(2, Vec3(1.0, 0, 0), Vec3::Zero(), s)},
               {true, true});
  r = ev2.result();
  EXPECT_NEAR(r.position_error_m, 0.1, 1e-12);  // the nearer truth wins
  EXPECT_NEAR(r.recall, 0.5, 1e-12);
  EXPECT_THROW(ev2.addFrame({}, {obs(1, Vec3::Zero(), Vec3::Zero(), s)}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace vigo
