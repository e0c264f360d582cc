// The failure facts recorded during an episode: which true people were in view, which of them
// perception held among its dynamic obstacles, what ended the episode; and the one-to-one
// matching they use.
#include <gtest/gtest.h>

#include <cmath>

#include "results/failure_breakdown.h"
#include "runner/episode_facts.h"
#include "runner/episode_runner.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";

DynamicObstacle at(double x, double y, int id = -1) {
  DynamicObstacle o;
  o.id = id;
  o.position = Vec3(x, y, 0.9);
  o.size = Vec3(0.5, 0.5, 1.8);
  return o;
}

// The episode `straight` (optionally with ground-truth perception) flies in the failures suite.
EpisodeResult fly(const std::string& env, int run, int goal, bool ground_truth) {
  static const SuiteSpec suite = loadSuite(kData + "failures_suite.yaml");
  EpisodeRunner runner(suite, kConfigs);
  // The straight follower ignores obstacles whatever its perception: with ground-truth
  // perception its dynamic obstacles are the true people in view, which the facts must see.
  if (ground_truth) runner.setMethodOverride(YAML::Load("{perception: {mode: ground_truth}}"));
  return runner.run(env, "straight", run, goal);
}
}  // namespace

TEST(EpisodeFacts, MatchingIsOneToOneNearestFirstWithinOneMetreHorizontally) {
  const std::vector<DynamicObstacle> truth{at(5, 0), at(5, 0.8), at(9, 9)};
  // Perceived 0 is nearest to truth 1 (0.1 m) and truth 0 (0.7 m); perceived 1 only near truth 0.
  std::vector<DynamicObstacle> perceived{at(5, 0.7), at(5.2, -0.3)};
  perceived[1].position.z() = 3.0;  // height does not count
  EXPECT_EQ(matchDynamicToTruth(perceived, truth), (std::vector<int>{1, 0, -1}));
  EXPECT_EQ(matchDynamicToTruth({at(6.01, 0)}, truth), (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(matchDynamicToTruth({}, truth), (std::vector<int>{-1, -1, -1}));
}

TEST(EpisodeFacts, TheStraightFollowerHitsAPersonItSawButNeverConfirmed) {
  // Run 1: the walker crosses the line as the drone arrives (a fixed phase of the run seed).
  const EpisodeResult r = fly("crossing", 1, 1, false);
  ASSERT_EQ(r.outcome, Outcome::Collision) << r.reason;
  EXPECT_EQ(r.reason, "contact with walker");
  const EpisodeFacts& f = r.facts;
  ASSERT_TRUE(f.recorded);
  EXPECT_EQ(f.end, EndEvent::MovingContact);
  EXPECT_EQ(f.contact_mover, 0);
  ASSERT_EQ(f.movers.size(), 1u);
  const MoverFacts& w = f.movers[0];
  EXPECT_EQ(w.name, "walker");
  EXPECT_EQ(w.first_in_view_s, 0.0);  // in view from the first frame
  EXPECT_TRUE(std::isnan(w.first_dynamic_s)) << "perception 'none' has no dynamic obstacles";
  EXPECT_FALSE(w.dynamic_last_frame);
  EXPECT_EQ(classifyEpisode(r), FailureClass::SeenUnconfirmed);
  EXPECT_LT(r.timings.facts_ms, 0.05 * r.timings.wall_ms);
}

TEST(EpisodeFacts, WithGroundTruthPerceptionThePersonIsTrackedAtTheContact) {
  const EpisodeResult plain = fly("crossing", 1, 1, false);
  const EpisodeResult r = fly("crossing", 1, 1, true);
  ASSERT_EQ(r.outcome, Outcome::Collision) << r.reason;
  EXPECT_EQ(r.digest, plain.digest) << "the straight follower flies the same line";
  const MoverFacts& w = r.facts.movers.at(0);
  EXPECT_EQ(w.first_dynamic_s, 0.0);
  EXPECT_TRUE(w.dynamic_last_frame);
  EXPECT_LE(w.last_dynamic_s, r.flight_time_s);
  EXPECT_GT(w.last_dynamic_s, r.flight_time_s - 0.05);  // the last frame, at 30 Hz
  EXPECT_EQ(classifyEpisode(r), FailureClass::Tracked);
}

TEST(EpisodeFacts, StaticContactSuccessAndFreezeAreRecorded) {
  const EpisodeResult wall = fly("course", 0, 1, false);
  ASSERT_EQ(wall.outcome, Outcome::Collision);
  EXPECT_EQ(wall.facts.end, EndEvent::StaticContact);
  EXPECT_EQ(wall.facts.contact_mover, -1);
  ASSERT_EQ(wall.facts.movers.size(), 1u);
  EXPECT_EQ(wall.facts.movers[0].name, "person_1");
  EXPECT_EQ(classifyEpisode(wall), FailureClass::Static);

  const EpisodeResult ok = fly("course", 0, 2, false);
  ASSERT_EQ(ok.outcome, Outcome::Success);
  EXPECT_EQ(ok.facts.end, EndEvent::GoalReached);
  EXPECT_TRUE(std::isnan(ok.facts.hold_start_s));

  const SuiteSpec suite = loadSuite(kData + "failures_suite.yaml");
  const EpisodeRunner runner(suite, kConfigs);
  const EpisodeResult frozen = runner.run("course", "straight_silent", 0, 1);
  ASSERT_EQ(frozen.outcome, Outcome::Freeze);
  EXPECT_EQ(frozen.facts.end, EndEvent::NoPathTimeout);
  EXPECT_EQ(frozen.facts.hold_start_s, 0.0);
  EXPECT_EQ(frozen.facts.hold_mover, 0);
  EXPECT_GT(frozen.facts.hold_mover_clearance_m, 3.0);  // person_1 walks at x = 10.5
  EXPECT_EQ(classifyEpisode(frozen), FailureClass::FreezeStatic);
}

}  // namespace vigo
