// The failure breakdown (`vigo failures`): scripted episodes stored through the results store
// and read back land in the class their facts say, in Markdown and JSON.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "results/failure_breakdown.h"
#include "results/result_store.h"

namespace vigo {
namespace {

namespace fs = std::filesystem;

MoverFacts person(const std::string& name) {
  MoverFacts m;
  m.name = name;
  return m;
}

// A collision with mover 1 of two; `hit` describes what perception knew of it.
EpisodeResult collisionWith(int goal, const MoverFacts& hit) {
  EpisodeResult r;
  r.key = EpisodeKey{"vigo", "hall", 0, goal, static_cast<std::uint64_t>(goal)};
  r.outcome = Outcome::Collision;
  r.reason = "contact with " + hit.name;
  r.flight_time_s = 6.0;
  r.digest = "d" + std::to_string(goal);
  r.facts.recorded = true;
  r.facts.end = EndEvent::MovingContact;
  r.facts.contact_mover = 1;
  MoverFacts other = person("person_0");
  other.first_in_view_s = 0.0, other.last_in_view_s = 5.9;
  other.first_dynamic_s = 0.5, other.last_dynamic_s = 5.9;
  other.in_view_last_frame = other.dynamic_last_frame = true;  // a different person: irrelevant
  r.facts.movers = {other, hit};
  return r;
}

EpisodeResult freezeEpisode(int goal, EndEvent end, double clearance) {
  EpisodeResult r;
  r.key = EpisodeKey{"vigo", "hall", 1, goal, 100u + static_cast<std::uint64_t>(goal)};
  r.outcome = Outcome::Freeze;
  r.reason = end == EndEvent::TimeLimit ? "time limit reached" : "no valid trajectory for 5 s";
  r.flight_time_s = 12.0;
  r.digest = "f" + std::to_string(goal);
  r.facts.recorded = true;
  r.facts.end = end;
  r.facts.movers = {person("person_0")};
  if (end == EndEvent::NoPathTimeout) {
    r.facts.hold_start_s = 7.0;
    r.facts.hold_mover = 0;
    r.facts.hold_mover_clearance_m = clearance;
  }
  return r;
}

// Every class once, and a success, as a benchmark would have stored them.
std::vector<EpisodeResult> scripted() {
  std::vector<EpisodeResult> out;
  out.push_back(collisionWith(1, person("person_1")));  // unseen
  MoverFacts seen = person("person_1");
  seen.first_in_view_s = 2.0, seen.last_in_view_s = 5.0;
  out.push_back(collisionWith(2, seen));  // seen_unconfirmed
  MoverFacts lost = seen;
  lost.first_dynamic_s = 2.5, lost.last_dynamic_s = 4.5;
  out.push_back(collisionWith(3, lost));  // lost
  MoverFacts tracked = lost;
  tracked.last_dynamic_s = 5.9, tracked.dynamic_last_frame = true,
  tracked.in_view_last_frame = true;
  out.push_back(collisionWith(4, tracked));  // tracked
  EpisodeResult wall = collisionWith(5, person("person_1"));
  wall.reason = "contact with wall_2";
  wall.facts.end = EndEvent::StaticContact;
  wall.facts.contact_mover = -1;
  out.push_back(wall);                                             // static
  out.push_back(freezeEpisode(1, EndEvent::NoPathTimeout, 1.25));  // blocked by a person
  out.push_back(freezeEpisode(2, EndEvent::NoPathTimeout, 4.0));   // static freeze
  out.push_back(freezeEpisode(3, EndEvent::TimeLimit, 0.0));       // time limit
  EpisodeResult ok = freezeEpisode(4, EndEvent::GoalReached, 0.0);
  ok.outcome = Outcome::Success;
  ok.reason = "goal reached";
  out.push_back(ok);
  EpisodeResult old = collisionWith(6, person("person_1"));
  old.facts = EpisodeFacts{};  // not recorded: an episode of a version 1 database
  out.push_back(old);
  return out;
}

class FailureBreakdownTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vigo_test_failures_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = dir_ / "bench.sqlite";
    ExperimentInfo e;
    e.suite_name = "paper";
    e.suite_digest = "x";
    e.code_version = "test";
    e.config_text = "suite: scenarios/paper.yaml\nruns: 2\n";
    ResultStore store = ResultStore::createOrOpen(db_, e);
    store.registerMethod("vigo", "");
    for (const auto& r : scripted()) store.addEpisode(r);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The episodes as `vigo failures` reads them: through the store.
  std::vector<EpisodeResult> stored() const {
    return ResultStore::openReadOnly(db_).episodes(false);
  }
  const EpisodeResult& find(const std::vector<EpisodeResult>& eps, int run, int goal) const {
    for (const auto& r : eps)
      if (r.key.run == run && r.key.goal == goal) return r;
    throw std::runtime_error("no such episode");
  }
  fs::path dir_, db_;
};
using failure_breakdown = FailureBreakdownTest;

TEST_F(failure_breakdown, EachStoredEpisodeLandsInTheClassOfItsFacts) {
  const auto eps = stored();
  auto cls = [&](int run, int goal) { return classifyEpisode(find(eps, run, goal)); };
  EXPECT_EQ(cls(0, 1), FailureClass::Unseen);
  EXPECT_EQ(cls(0, 2), FailureClass::SeenUnconfirmed);
  EXPECT_EQ(cls(0, 3), FailureClass::Lost);
  EXPECT_EQ(cls(0, 4), FailureClass::Tracked);
  EXPECT_EQ(cls(0, 5), FailureClass::Static);
  EXPECT_EQ(cls(0, 6), FailureClass::Unknown);
  EXPECT_EQ(cls(1, 1), FailureClass::FreezeBlockedByPerson);
  EXPECT_EQ(cls(1, 2), FailureClass::FreezeStatic);
  EXPECT_EQ(cls(1, 3), FailureClass::FreezeTimeLimit);
  EXPECT_EQ(cls(1, 4), std::nullopt);  // success
  // The person radius moves the line between the two no-path freezes.
  EXPECT_EQ(classifyEpisode(find(eps, 1, 2), FailureOptions{5.0}),
            FailureClass::FreezeBlockedByPerson);
  EXPECT_EQ(classifyEpisode(find(eps, 1, 1), FailureOptions{1.0}), FailureClass::FreezeStatic);
  // Facts that contradict the outcome are not guessed at.
  EpisodeResult odd = find(eps, 0, 4);
  odd.facts.contact_mover = 7;
  EXPECT_EQ(classifyEpisode(odd), FailureClass::Unknown);
}

TEST_F(failure_breakdown, CountsPerMethodAndOneListingPerClass) {
  const FailureBreakdown b = computeFailureBreakdown(stored());
  ASSERT_EQ(b.methods.size(), 1u);
  EXPECT_EQ(b.methods[0].method, "vigo");
  EXPECT_EQ(b.methods[0].episodes, 10);
  EXPECT_EQ(b.methods[0].success, 1);
  for (int n : b.methods[0].counts) EXPECT_EQ(n, 1);
  ASSERT_EQ(b.failures.size(), 9u);  // the success is not listed
  for (std::size_t i = 0; i < b.failures.size(); ++i)
    EXPECT_EQ(b.failures[i].cls, allFailureClasses()[i]);
}

TEST_F(failure_breakdown, MarkdownHasTheCountsTheFactsAndTheReplayCommands) {
  const ResultStore store = ResultStore::openReadOnly(db_);
  const FailureSource src{db_.string(), "paper",
                          suiteFileFromConfig(store.experiment().config_text)};
  EXPECT_EQ(src.suite_file, "scenarios/paper.yaml");
  const std::string md =
      formatFailuresMarkdown(computeFailureBreakdown(store.episodes(false)), src);
  EXPECT_NE(
      md.find(
          "| method | episodes | success | unseen | seen_unconfirmed | lost | tracked | static | "
          "freeze_blocked_by_person | freeze_static | freeze_time_limit | unknown |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| vigo | 10 | 10.00 % (1) | 10.00 % (1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("## unseen (1)"), std::string::npos) << md;
  EXPECT_NE(md.find("person_1: never in view"), std::string::npos) << md;
  EXPECT_NE(md.find("person_1: in view 2.00-5.00 s, never among the dynamic obstacles"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("lost 1.50 s before the contact; out of view then"), std::string::npos) << md;
  EXPECT_NE(md.find("## tracked (1)"), std::string::npos) << md;
  EXPECT_NE(md.find("contact with wall_2"), std::string::npos) << md;
  EXPECT_NE(md.find("held from 7.00 s; nearest person person_0 at 1.25 m"), std::string::npos)
      << md;
  EXPECT_NE(
      md.find("`vigo episode scenarios/paper.yaml --env hall --goal 4 --run 0 --method vigo`"),
      std::string::npos)
      << md;
  EXPECT_EQ(md.find("goal reached"), std::string::npos) << "a success is not listed";
}

TEST_F(failure_breakdown, JsonHasTheCountsSharesAndTheFailuresByClass) {
  const FailureSource src{db_.string(), "paper", "scenarios/paper.yaml"};
  const auto j = nlohmann::json::parse(formatFailuresJson(computeFailureBreakdown(stored()), src));
  EXPECT_EQ(j.at("suite_file"), "scenarios/paper.yaml");
  EXPECT_EQ(j.at("classes").size(), allFailureClasses().size());
  const auto& m = j.at("methods").at(0);
  EXPECT_EQ(m.at("method"), "vigo");
  EXPECT_EQ(m.at("episodes"), 10);
  EXPECT_EQ(m.at("counts").at("tracked"), 1);
  EXPECT_DOUBLE_EQ(m.at("shares").at("tracked").get<double>(), 0.1);
  const auto& tracked = j.at("failures").at("tracked").at(0);
  EXPECT_EQ(tracked.at("goal"), 4);
  EXPECT_EQ(tracked.at("recorded").at("end_event"), "moving_contact");
  EXPECT_EQ(tracked.at("recorded").at("movers").at(1).at("dynamic_last_frame"), true);
  EXPECT_EQ(tracked.at("replay"),
            "vigo episode scenarios/paper.yaml --env hall --goal 4 --run 0 --method vigo");
  EXPECT_TRUE(j.at("failures").at("unknown").at(0).at("recorded").is_null());
  EXPECT_EQ(j.at("failures").at("freeze_time_limit").size(), 1u);
  EXPECT_FALSE(j.at("failures").contains("success"));
}

}  // namespace
}  // namespace vigo
