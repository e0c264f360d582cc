// Recorded planning problems: a replay with a fresh planner reproduces the episode's plan
// exactly (so the map copy is voxel-exact and the problem holds everything a planning call
// depends on), files round-trip and are deterministic, and bad files are clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "runner/problem_file.h"
#include "runner/problem_recorder.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";

const ProblemSet& crossingProblems() {
  static const ProblemSet set = [] {
    const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
    const EpisodeRunner runner(s, kConfigs);
    RecordOptions o;
    o.envs = {"crossing"};
    o.every = 3;
    return recordProblems(runner, o);
  }();
  return set;
}

std::string tempPath(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/vigo_problems";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

std::vector<char> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expectInvalid(const std::string& path, const std::string& fragment) {
  try {
    readProblemSet(path);
    FAIL() << "no error for " << path;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}
}  // namespace

TEST(ProblemRecorder, ReplayReproducesTheEpisodesPlans) {
  const ProblemSet& set = crossingProblems();
  ASSERT_GE(set.problems.size(), 5u);
  const VigoPlannerConfig cfg =
      VigoPlannerConfig::fromConfig(loadConfigFile(kConfigs + "/vigo.yaml").at("planner"));
  int with_obstacles = 0;
  for (const RecordedProblem& p : set.problems) {
    with_obstacles += p.obstacles.empty() ? 0 : 1;
    const ReplayResult r = replayVigo(p, cfg);
    EXPECT_EQ(r.success, p.recorded_success) << "t = " << p.time_s;
    if (!p.recorded_success) continue;
    ASSERT_EQ(r.control_points.cols(), p.recorded_control_points.cols()) << "t = " << p.time_s;
    EXPECT_EQ(r.control_points, p.recorded_control_points) << "t = " << p.time_s;
  }
  // The person crosses in view: some problems carry tracked obstacles.
  EXPECT_GT(with_obstacles, 0);
  // Starting elsewhere gives another plan, so the comparison above can fail.
  RecordedProblem moved = set.problems[1];
  moved.start.position.y() += 0.3;
  const ReplayResult r = replayVigo(moved, cfg);
  EXPECT_FALSE(r.success && r.control_points == set.problems[1].recorded_control_points);
}

TEST(ProblemRecorder, MapSnapshotAnswersLikeTheMap) {
  const MapSnapshot& m = crossingProblems().problems.back().map;
  int occupied = 0, inflated = 0, unknown = 0;
  for (std::uint8_t f : m.flags()) {
    occupied += (f & MapSnapshot::kOccupied) ? 1 : 0;
    inflated += (f & MapSnapshot::kInflated) ? 1 : 0;
    unknown += (f & MapSnapshot::kUnknown) ? 1 : 0;
  }
  EXPECT_GT(occupied, 0);
  EXPECT_GT(inflated, occupied);  // inflation by the robot size
  EXPECT_GT(unknown, 0);
  // Re-snapshotting the snapshot is the identity; outside the grid is occupied, not unknown.
  const MapSnapshot again = snapshotMap(m, m.origin(), m.dims());
  EXPECT_EQ(again.flags(), m.flags());
  const Vec3 outside = m.origin() - Vec3::Constant(0.05);
  EXPECT_TRUE(m.isOccupied(outside));
  EXPECT_TRUE(m.isInflatedOccupied(outside));
  EXPECT_FALSE(m.isUnknown(outside));
}

TEST(ProblemRecorder, FilesRoundTripAndAreDeterministic) {
  const ProblemSet& set = crossingProblems();
  const std::string a = tempPath("a.problems"), b = tempPath("b.problems");
  writeProblemSet(a, set);
  const ProblemSet back = readProblemSet(a);
  EXPECT_EQ(back.description, set.description);
  ASSERT_EQ(back.problems.size(), set.problems.size());
  for (std::size_t k = 0; k < set.problems.size(); ++k) {
    const RecordedProblem &p = set.problems[k], &q = back.problems[k];
    EXPECT_EQ(q.env, p.env);
    EXPECT_EQ(q.goal_index, p.goal_index);
    EXPECT_EQ(q.time_s, p.time_s);
    EXPECT_EQ(q.start.velocity, p.start.velocity);
    EXPECT_EQ(q.obstacles.size(), p.obstacles.size());
    EXPECT_EQ(q.recorded_control_points, p.recorded_control_points);
    EXPECT_EQ(q.map.flags(), p.map.flags());
    EXPECT_EQ(q.map.origin(), p.map.origin());
  }
  // A second recording of the same episodes writes the same bytes.
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  RecordOptions o;
  o.envs = {"crossing"};
  o.every = 3;
  writeProblemSet(b, recordProblems(runner, o));
  EXPECT_EQ(bytesOf(a), bytesOf(b));
}

TEST(ProblemRecorder, BadFilesAreClearErrors) {
  const std::string good = tempPath("good.problems");
  writeProblemSet(good, crossingProblems());
  const std::vector<char> bytes = bytesOf(good);

  const std::string truncated = tempPath("truncated.problems");
  std::ofstream(truncated, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  expectInvalid(truncated, "truncated");

  const std::string foreign = tempPath("foreign.problems");
  std::ofstream(foreign) << "name: not a problem file\n";
  expectInvalid(foreign, "magic");

  const std::string trailing = tempPath("trailing.problems");
  {
    std::ofstream out(trailing, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out << "x";
  }
  expectInvalid(trailing, "trailing bytes");
  expectInvalid(tempPath("missing.problems"), "cannot open");

  // A write into a missing directory fails and leaves nothing behind.
  const std::string nowhere = tempPath("no_such_dir/x.problems");
  EXPECT_THROW(writeProblemSet(nowhere, crossingProblems()), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(nowhere));
  EXPECT_FALSE(std::filesystem::exists(nowhere + ".tmp"));
}

TEST(ProblemRecorder, OnlyViGOMethodsOnAnOccupancyMapRecord) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  for (const std::string m : {"ego", "vigo_gt"}) {
    RecordOptions o;
    o.method = m;
    o.envs = {"crossing"};
    EXPECT_THROW(recordProblems(runner, o), ConfigError) << m;
  }
}

TEST(ProblemRecorder, EgoPlansTheRecordedProblems) {
  const ProblemSet& set = crossingProblems();
  const EgoPlannerConfig cfg =
      EgoPlannerConfig::fromConfig(loadConfigFile(kConfigs + "/ego.yaml").at("planner"));
  int ok = 0;
  for (const RecordedProblem& p : set.problems) {
    const ReplayResult r = replayEgo(p, cfg);
    const ReplayResult again = replayEgo(p, cfg);
    EXPECT_EQ(r.success, again.success);
    EXPECT_EQ(r.control_points, again.control_points);
    ok += r.success ? 1 : 0;
  }
  // The crossing course is open: EGO plans most of its problems.
  EXPECT_GE(ok, static_cast<int>(set.problems.size()) / 2);
}

}  // namespace vigo
