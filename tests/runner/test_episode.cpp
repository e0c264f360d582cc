// The lockstep loop and the outcome logic: collision, success and freeze are what they say.
#include <gtest/gtest.h>

#include "runner/episode_runner.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";
}  // namespace

TEST(Episode, FlyingIntoAWallIsACollision) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  const EpisodeResult r = runner.run("course", "straight", 0, 1);
  EXPECT_EQ(r.outcome, Outcome::Collision);
  EXPECT_EQ(r.reason, "contact with blocking_wall");
  // The wall face is at x = 3.9 and the hull reaches 0.25 m ahead of the centre.
  EXPECT_NEAR(r.path_length_m, 3.65, 0.05);
  EXPECT_LT(r.min_clearance_static_m, 0.3);
}

TEST(Episode, ReachingTheGoalIsASuccess) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  const EpisodeResult r = runner.run("course", "straight", 0, 2);
  EXPECT_EQ(r.outcome, Outcome::Success);
  EXPECT_EQ(r.reason, "goal reached");
  EXPECT_NEAR(r.path_length_m, 4.0, 0.1);
  EXPECT_GT(r.flight_time_s, 3.0);
  EXPECT_LT(r.flight_time_s, 6.0);
  EXPECT_GT(r.timings.frames, 90);  // 30 Hz camera
}

TEST(Episode, APlannerThatNeverAnswersIsAFreeze) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  const EpisodeResult r = runner.run("course", "straight_silent", 0, 1);
  EXPECT_EQ(r.outcome, Outcome::Freeze);
  EXPECT_NE(r.reason.find("no valid trajectory"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.flight_time_s, s.episode.freeze_timeout_s, 0.01);
  EXPECT_LT(r.path_length_m, 0.01);  // it held its position
}

TEST(Episode, SameEpisodeSameDigest) {
  const SuiteSpec s = loadSuite(kData + "noisy_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  const EpisodeResult a = runner.run("course", "straight", 1, 2);
  const EpisodeResult b = runner.run("course", "straight", 1, 2);
  EXPECT_EQ(a.digest, b.digest);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.flight_time_s, b.flight_time_s);
  EXPECT_EQ(a.key.seed, b.key.seed);
  EXPECT_NE(a.key.seed, runner.run("course", "straight", 0, 2).key.seed);
}

TEST(Episode, BadArgumentsAreConfigErrors) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  EXPECT_THROW(runner.run("nowhere", "straight", 0, 1), ConfigError);
  EXPECT_THROW(runner.run("course", "straight", 0, 9), ConfigError);
  EXPECT_THROW(runner.run("course", "no_such_method", 0, 1), ConfigError);
}

TEST(Episode, TraceRecordsTheFlight) {
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  EpisodeTrace trace;
  int frames = 0;
  EpisodeOptions opt;
  opt.trace = &trace;
  opt.on_frame = [&](int, const DepthFrame& f) {
    ++frames;
    EXPECT_EQ(f.depth_m.size(), 640u * 480u);
  };
  const EpisodeResult r = runner.run("course", "straight", 0, 2, opt);
  EXPECT_EQ(frames, r.timings.frames);
  ASSERT_GT(trace.samples.size(), 100u);
  EXPECT_NEAR((trace.samples.back().position - trace.goal).norm(), 0.5, 0.1);
}

}  // namespace vigo
