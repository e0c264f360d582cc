#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <thread>
#include <tuple>

#include "results/result_store.h"

namespace vigo {
namespace {

namespace fs = std::filesystem;

// One scratch directory per test, named after it, emptied before and after.
class ResultStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("vigo_test_result_store_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  fs::path file(const std::string& name) const { return dir_ / name; }
  fs::path dir_;
};

// The suite name matches `ctest -R result_store` (ctest names tests "suite.test").
using result_store = ResultStoreTest;

ExperimentInfo experiment() {
  ExperimentInfo e;
  e.suite_name = "paper";
  e.suite_digest = "d1g35t";
  e.seed = 0x9E3779B97F4A7C15ull;  // above INT64_MAX: checks the unsigned round trip
  e.code_version = "0.1.0-abc";
  e.host = "testhost";
  e.config_text = "suite: paper\nmethods: [ego, vigo]\n";
  return e;
}

EpisodeResult episode(const std::string& method, const std::string& env, int run, int goal) {
  EpisodeResult r;
  r.key = EpisodeKey{method, env, run, goal,
                     1000u * static_cast<unsigned>(run) + static_cast<unsigned>(goal)};
  r.outcome = (run + goal) % 3 == 0
                  ? Outcome::Success
                  : ((run + goal) % 3 == 1 ? Outcome::Collision : Outcome::Freeze);
  r.reason = r.outcome == Outcome::Success ? "goal reached" : "contact with pillar_3";
  r.flight_time_s = 10.0 + 0.1 * run + 1.0 / 3.0;
  r.path_length_m = 20.0 + goal + 1e-12;
  r.min_clearance_static_m = 0.25 * goal;
  r.min_clearance_dynamic_m = std::numeric_limits<double>::infinity();  // "large if none"
  r.replans = run * 3 + goal;
  r.planner_failures = goal % 2;
  r.digest =
      "digest-" + method + "-" + env + "-" + std::to_string(run) + "-" + std::to_string(goal);
  r.timings = EpisodeTimings{1.5, 2.5, 3.5, 4.5, 12.25, 100 + run, 0.75, 1.25, 0.125};
  // Failure facts: recorded for every episode but those of run 3 (as if merged from a version 1
  // file); two people, one seen and confirmed, one never (NaN = never, stored as NULL).
  r.facts.recorded = run != 3;
  if (r.facts.recorded) {
    r.facts.end = r.outcome == Outcome::Success  ? EndEvent::GoalReached
                  : r.outcome == Outcome::Freeze ? EndEvent::NoPathTimeout
                  : goal % 2 == 0                ? EndEvent::MovingContact
                                                 : EndEvent::StaticContact;
    r.facts.contact_mover = r.facts.end == EndEvent::MovingContact ? 1 : -1;
    if (r.outcome == Outcome::Freeze) {
      r.facts.hold_start_s = 4.0 + 1.0 / 3.0;
      r.facts.hold_mover = 0;
      r.facts.hold_mover_clearance_m = 2.0 / 3.0;
    }
    MoverFacts a;
    a.name = "person_0";
    a.first_in_view_s = 0.1 * goal;
    a.last_in_view_s = 1.0 / 3.0 + goal;
    a.first_dynamic_s = 0.2 * goal;
    a.last_dynamic_s = 0.9 + goal;
    a.in_view_last_frame = true;
    MoverFacts b;
    b.name = "walker";
    b.dynamic_last_frame = goal == 4;
    r.facts.movers = {a, b};
  }
  return r;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// Deterministic "random" bytes that are not an SQLite header.
std::string junkBytes(std::size_t n) {
  std::string s(n, '\0');
  std::uint64_t x = 12345;
  for (auto& c : s) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    c = static_cast<char>(x >> 56);
  }
  return s;
}

void sqlExec(const fs::path& p, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

void expectSameEpisodes(const std::vector<EpisodeResult>& a, const std::vector<EpisodeResult>& b,
                        bool timings) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(deterministicDifference(a[i], b[i]), "") << "episode " << i;
    if (timings) {
      EXPECT_EQ(a[i].timings.wall_ms, b[i].timings.wall_ms);
      EXPECT_EQ(a[i].timings.frames, b[i].timings.frames);
      EXPECT_EQ(a[i].timings.plan_p99_ms, b[i].timings.plan_p99_ms);
    }
  }
}

// Runs `f`, expects a StoreError, returns its message.
template <class F>
std::string storeErrorOf(F&& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no StoreError thrown";
  return {};
}

TEST_F(result_store, CreateAndReopenRoundTrip) {
  const fs::path p = file("bench.sqlite");
  std::vector<EpisodeResult> added;
  {
    ResultStore store = ResultStore::createOrOpen(p, experiment());
    store.registerMethod("ego", "ego: {horizon: 7.5}\n");
    store.registerMethod("vigo", "vigo: {vision: true}\n");
    EpisodeResult a = episode("vigo", "forest", 2, 3);
    a.min_clearance_static_m = std::numeric_limits<double>::quiet_NaN();  // stored as NULL
    a.key.seed = std::numeric_limits<std::uint64_t>::max();
    EpisodeResult b = episode("ego", "warehouse", 0, 1);
    EXPECT_TRUE(store.addEpisode(a));
    EXPECT_TRUE(store.addEpisode(b));
    added = {b, a};  // (method, env, run, goal) order
  }
  ResultStore store = ResultStore::createOrOpen(p, experiment());
  ExperimentInfo e = store.experiment();
  EXPECT_EQ(e.suite_name, "paper");
  EXPECT_EQ(e.suite_digest, "d1g35t");
  EXPECT_EQ(e.seed, 0x9E3779B97F4A7C15ull);
  EXPECT_EQ(e.code_version, "0.1.0-abc");
  EXPECT_EQ(e.host, "testhost");
  EXPECT_EQ(e.config_text, experiment().config_text);
  EXPECT_FALSE(e.date.empty());
  ASSERT_EQ(store.methods().size(), 2u);
  EXPECT_EQ(store.methods()[0], (MethodInfo{"ego", "ego: {horizon: 7.5}\n"}));
  expectSameEpisodes(store.episodes(true), added, true);
  EXPECT_TRUE(std::isnan(store.episodes(false)[1].min_clearance_static_m));
  EXPECT_EQ(store.episodes(false)[1].key.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(store.episodes(false)[0].timings.frames, 0);  // timings only on request
  EXPECT_EQ(store.episodes(true)[0].timings.frames, 100);

  ResultStore read_only = ResultStore::openReadOnly(p);
  expectSameEpisodes(read_only.episodes(true), added, true);
  EXPECT_NE(
      storeErrorOf([&] { read_only.addEpisode(episode("ego", "forest", 9, 9)); }).find("read-only"),
      std::string::npos);
}

TEST_F(result_store, FileIsMarkedWithApplicationIdAndSchemaVersion) {
  const fs::path p = file("bench.sqlite");
  ResultStore::createOrOpen(p, experiment());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(p.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto pragma = [&](const char* sql) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, sql, -1, &s, nullptr);
    sqlite3_step(s);
    std::int64_t v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return v;
  };
  EXPECT_EQ(pragma("PRAGMA application_id"), 0x5649474F);
  EXPECT_EQ(pragma("PRAGMA user_version"), 2);
  EXPECT_EQ(pragma("SELECT count(*) FROM enums WHERE name = 'end_event'"), 5);
  EXPECT_EQ(pragma("SELECT count(*) FROM enums WHERE name = 'outcome'"), 3);
  EXPECT_EQ(pragma("SELECT value FROM enums WHERE name = 'outcome' AND description = 'freeze'"), 2);
  sqlite3_close(db);
}

TEST_F(result_store, CompletedEpisodesAfterAdding) {
  ResultStore store = ResultStore::createOrOpen(file("bench.sqlite"), experiment());
  store.registerMethod("vigo", "");
  EXPECT_TRUE(store.completedEpisodes().empty());
  store.addEpisode(episode("vigo", "forest", 0, 1));
  store.addEpisode(episode("vigo", "forest", 0, 2));
  std::set<EpisodeId> expected{{"vigo", "forest", 0, 1}, {"vigo", "forest", 0, 2}};
  EXPECT_EQ(store.completedEpisodes(), expected);
  EXPECT_TRUE(store.completedEpisodes().contains(episodeId(episode("vigo", "forest", 0, 2).key)));
}

TEST_F(result_store, EpisodesAreOrderedByMethodEnvRunGoal) {
  ResultStore store = ResultStore::createOrOpen(file("bench.sqlite"), experiment());
  store.registerMethod("vigo", "");
  store.registerMethod("ego", "");
  for (auto [m, e, r, g] :
       std::vector<std::tuple<const char*, const char*, int, int>>{{"vigo", "warehouse", 1, 1},
                                                                   {"ego", "forest", 10, 1},
                                                                   {"vigo", "forest", 2, 1},
                                                                   {"ego", "forest", 2, 7},
                                                                   {"ego", "forest", 2, 1}})
    store.addEpisode(episode(m, e, r, g));
  std::vector<std::string> order;
  for (const auto& r : store.episodes(false)) order.push_back(toString(episodeId(r.key)));
  EXPECT_EQ(order, (std::vector<std::string>{"ego/forest/run 2/goal 1", "ego/forest/run 2/goal 7",
                                             "ego/forest/run 10/goal 1", "vigo/forest/run 2/goal 1",
                                             "vigo/warehouse/run 1/goal 1"}));
}

TEST_F(result_store, DuplicateEpisodeNeverCreatesASecondRow) {
  ResultStore store = ResultStore::createOrOpen(file("bench.sqlite"), experiment());
  store.registerMethod("vigo", "");
  EpisodeResult r = episode("vigo", "forest", 3, 4);
  EXPECT_TRUE(store.addEpisode(r));
  EpisodeResult same = r;
  same.timings.wall_ms = 999.0;  // timings are not part of the identity
  EXPECT_FALSE(store.addEpisode(same));
  EpisodeResult other = r;
  other.digest = "something-else";
  std::string msg = storeErrorOf([&] { store.addEpisode(other); });
  EXPECT_NE(msg.find("vigo/forest/run 3/goal 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("digest"), std::string::npos) << msg;
  EXPECT_EQ(store.episodeCount(), 1u);
  EXPECT_EQ(store.episodes(true)[0].timings.wall_ms, r.timings.wall_ms);
}

TEST_F(result_store, MethodsMustBeRegisteredWithOneSettingsText) {
  ResultStore store = ResultStore::createOrOpen(file("bench.sqlite"), experiment());
  EXPECT_NE(storeErrorOf([&] {
              store.addEpisode(episode("vigo", "forest", 0, 1));
            }).find("not registered"),
            std::string::npos);
  store.registerMethod("vigo", "a: 1\n");
  store.registerMethod("vigo", "a: 1\n");
  EXPECT_NE(
      storeErrorOf([&] { store.registerMethod("vigo", "a: 2\n"); }).find("different settings"),
      std::string::npos);
  EXPECT_EQ(store.methods().size(), 1u);
}

TEST_F(result_store, ResumeOfADifferentExperimentIsRefusedAndLeavesTheFile) {
  const fs::path p = file("bench.sqlite");
  {
    ResultStore store = ResultStore::createOrOpen(p, experiment());
    store.registerMethod("vigo", "");
    store.addEpisode(episode("vigo", "forest", 0, 1));
  }
  const std::string before = readBytes(p);
  ExperimentInfo other = experiment();
  other.code_version = "0.2.0";
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, other); });
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("code_version ('0.1.0-abc' vs '0.2.0')"), std::string::npos) << msg;
  other = experiment();
  other.seed = 7;
  EXPECT_NE(storeErrorOf([&] { ResultStore::createOrOpen(p, other); }).find("seed"),
            std::string::npos);
  other = experiment();
  other.suite_digest = "changed";
  EXPECT_NE(storeErrorOf([&] { ResultStore::createOrOpen(p, other); }).find("suite_digest"),
            std::string::npos);
  EXPECT_EQ(readBytes(p), before);
  // Metadata may differ on a resume.
  other = experiment();
  other.host = "another-host";
  other.date = "2030-01-01T00:00:00Z";
  EXPECT_EQ(ResultStore::createOrOpen(p, other).episodeCount(), 1u);
}

TEST_F(result_store, ForeignSqliteFileIsRefusedAndUnchanged) {
  const fs::path p = file("other.sqlite");
  sqlExec(p,
          "CREATE TABLE runs(id INTEGER PRIMARY KEY, x REAL); INSERT INTO runs(x) VALUES (1.5);");
  const std::string before = readBytes(p);
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, experiment()); });
  EXPECT_NE(msg.find("not a ViGO bench database"), std::string::npos) << msg;
  EXPECT_NE(msg.find("runs"), std::string::npos) << msg;
  EXPECT_NE(storeErrorOf([&] { ResultStore::openReadOnly(p); }).find("not a ViGO bench database"),
            std::string::npos);
  EXPECT_EQ(readBytes(p), before);
}

TEST_F(result_store, WrongSchemaVersionIsRefused) {
  const fs::path p = file("bench.sqlite");
  ResultStore::createOrOpen(p, experiment());
  sqlExec(p, "PRAGMA user_version = 3;");
  const std::string before = readBytes(p);
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, experiment()); });
  EXPECT_NE(msg.find("schema version 3"), std::string::npos) << msg;
  EXPECT_NE(storeErrorOf([&] { ResultStore::openReadOnly(p); }).find("schema version 3"),
            std::string::npos);
  EXPECT_EQ(readBytes(p), before);
}

// The schema of version 1 (before the failure facts), as the previous program wrote it.
const char* const kSchemaV1 = R"sql(
CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, suite_name TEXT NOT NULL,
  suite_digest TEXT NOT NULL, seed TEXT NOT NULL, code_version TEXT NOT NULL, host TEXT NOT NULL,
  date TEXT NOT NULL, config TEXT NOT NULL);
CREATE TABLE methods (id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL UNIQUE, settings TEXT NOT NULL);
CREATE TABLE enums (name TEXT NOT NULL, value INTEGER NOT NULL, description TEXT NOT NULL,
  PRIMARY KEY (name, value));
CREATE TABLE episodes (id INTEGER PRIMARY KEY AUTOINCREMENT,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  method_id INTEGER NOT NULL REFERENCES methods(id) ON DELETE CASCADE,
  env TEXT NOT NULL, run INTEGER NOT NULL, goal INTEGER NOT NULL, seed TEXT NOT NULL,
  outcome INTEGER NOT NULL CHECK (outcome IN (0, 1, 2)), reason TEXT NOT NULL,
  flight_time_s REAL, path_length_m REAL, min_clearance_static_m REAL, min_clearance_dynamic_m REAL,
  replans INTEGER NOT NULL, planner_failures INTEGER NOT NULL, digest TEXT NOT NULL,
  UNIQUE (experiment_id, method_id, env, run, goal));
CREATE TABLE timings (episode_id INTEGER PRIMARY KEY REFERENCES episodes(id) ON DELETE CASCADE,
  render_ms REAL, perception_ms REAL, planning_ms REAL, physics_ms REAL, wall_ms REAL, frames INTEGER,
  plan_median_ms REAL, plan_p99_ms REAL);
INSERT INTO enums VALUES ('outcome', 0, 'success'), ('outcome', 1, 'collision'), ('outcome', 2, 'freeze');
INSERT INTO experiments(suite_name, suite_digest, seed, code_version, host, date, config)
  VALUES ('paper', 'd1g35t', '11400714819323198485', '0.1.0-abc', 'testhost', '2026-01-01T00:00:00Z',
          'suite: scenarios/paper.yaml' || char(10) || 'runs: 1' || char(10));
INSERT INTO methods(name, settings) VALUES ('vigo', '');
INSERT INTO episodes(experiment_id, method_id, env, run, goal, seed, outcome, reason, flight_time_s,
  path_length_m, min_clearance_static_m, min_clearance_dynamic_m, replans, planner_failures, digest)
  VALUES (1, 1, 'forest', 0, 1, '1', 1, 'contact with person_1', 3.5, 4.0, 0.5, 0.0, 10, 0, 'abc'),
         (1, 1, 'forest', 0, 2, '2', 0, 'goal reached', 5.5, 6.0, 0.5, 1.0, 12, 0, 'def');
INSERT INTO timings VALUES (1, 1, 2, 3, 4, 5, 60, 0.5, 0.9);
PRAGMA application_id = 1447642959;
PRAGMA user_version = 1;
)sql";

TEST_F(result_store, Version1DatabaseIsReadWithUnknownFactsButNeverWritten) {
  const fs::path p = file("old.sqlite");
  sqlExec(p, kSchemaV1);
  const std::string before = readBytes(p);
  ResultStore store = ResultStore::openReadOnly(p);
  const std::vector<EpisodeResult> eps = store.episodes(true);
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].outcome, Outcome::Collision);
  EXPECT_EQ(eps[0].reason, "contact with person_1");
  EXPECT_FALSE(eps[0].facts.recorded);
  EXPECT_TRUE(eps[0].facts.movers.empty());
  EXPECT_EQ(eps[0].timings.frames, 60);
  EXPECT_EQ(eps[0].timings.facts_ms, 0.0);
  ExperimentInfo info = store.experiment();
  const std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, info); });
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("schema version 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("failure facts"), std::string::npos) << msg;
  // Merged into a new file, the episodes keep their facts unknown.
  EXPECT_EQ(mergeStores(file("new.sqlite"), {p}).total, 2u);
  EXPECT_FALSE(ResultStore::openReadOnly(file("new.sqlite")).episodes(false)[0].facts.recorded);
  EXPECT_EQ(readBytes(p), before);
}

TEST_F(result_store, CorruptFileIsRefusedAndUnchanged) {
  for (std::size_t size : {std::size_t{10}, std::size_t{4096}, std::size_t{20000}}) {
    const fs::path p = file("junk" + std::to_string(size) + ".sqlite");
    writeBytes(p, junkBytes(size));
    const std::string before = readBytes(p);
    std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, experiment()); });
    EXPECT_NE(msg.find("file is not a database"), std::string::npos) << msg;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(storeErrorOf([&] { ResultStore::openReadOnly(p); }).find("file is not a database"),
              std::string::npos);
    EXPECT_EQ(readBytes(p), before) << size;
  }
  // Nothing else was created beside the files (no journal, no half database).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 3);
}

TEST_F(result_store, EmptyFileIsInitialised) {
  // What a creation killed before its schema transaction committed leaves behind.
  const fs::path p = file("bench.sqlite");
  writeBytes(p, "");
  ResultStore store = ResultStore::createOrOpen(p, experiment());
  EXPECT_EQ(store.experiment().suite_name, "paper");
  EXPECT_NE(storeErrorOf([&] {
              writeBytes(file("empty.sqlite"), "");
              ResultStore::openReadOnly(file("empty.sqlite"));
            }).find("empty database"),
            std::string::npos);
}

TEST_F(result_store, MissingDirectoryGivesStoreError) {
  std::string msg =
      storeErrorOf([] { ResultStore::createOrOpen("/nonexistent-dir/x.sqlite", experiment()); });
  EXPECT_NE(msg.find("/nonexistent-dir/x.sqlite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists("/nonexistent-dir"));

  EXPECT_NE(storeErrorOf([&] { ResultStore::createOrOpen(dir_, experiment()); }).find("directory"),
            std::string::npos);
  EXPECT_NE(storeErrorOf([] {
              ResultStore::openReadOnly("/nonexistent-dir/x.sqlite");
            }).find("no such file"),
            std::string::npos);
}

TEST_F(result_store, DirectoryWhereNothingCanBeCreatedGivesStoreError) {
  // /proc refuses new files even for root, unlike a chmod'ed directory.
  const fs::path p = "/proc/vigo-test-result-store.sqlite";
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, experiment()); });
  EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(result_store, ReadOnlyDirectoryGivesStoreError) {
  const fs::path ro = file("readonly");
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(ro.c_str(), W_OK) == 0)
    GTEST_SKIP() << "running with privileges that ignore directory permissions";
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(ro / "x.sqlite", experiment()); });
  EXPECT_NE(msg.find("not writable"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(ro / "x.sqlite"));
}

TEST_F(result_store, WriteProtectedFileGivesStoreErrorAndStaysUnchanged) {
  const fs::path p = file("bench.sqlite");
  ResultStore::createOrOpen(p, experiment());
  const std::string before = readBytes(p);
  fs::permissions(p, fs::perms::owner_read);
  if (::access(p.c_str(), W_OK) == 0)
    GTEST_SKIP() << "running with privileges that ignore file permissions";
  std::string msg = storeErrorOf([&] { ResultStore::createOrOpen(p, experiment()); });
  EXPECT_NE(msg.find("not writable"), std::string::npos) << msg;
  EXPECT_EQ(ResultStore::openReadOnly(p).experiment().suite_name, "paper");  // reading still works
  EXPECT_EQ(readBytes(p), before);
}

TEST_F(result_store, KillDuringWritesLeavesWholeEpisodes) {
  const fs::path p = file("bench.sqlite");
  {
    ResultStore store = ResultStore::createOrOpen(p, experiment());
    store.registerMethod("vigo", "");
  }
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child writes episodes until it is killed; it never returns into the test runner.
    try {
      ResultStore store = ResultStore::createOrOpen(p, experiment());
      for (int run = 0;; ++run) store.addEpisode(episode("vigo", "forest", run, 1));
    } catch (...) {
    }
    _exit(3);
  }
  // Kill once some episodes are committed (the database file grows at a commit; on a loaded
  // machine the child may take a while to start), at whatever point of a transaction the
  // child is.
  const auto empty_size = fs::file_size(p);
  for (int i = 0; i < 1000 && fs::file_size(p) <= empty_size; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child stopped writing by itself";

  ResultStore store = ResultStore::createOrOpen(p, experiment());  // rolls back a hot journal
  std::vector<EpisodeResult> stored = store.episodes(true);
  ASSERT_GT(stored.size(), 0u);
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(deterministicDifference(stored[i], episode("vigo", "forest", stored[i].key.run, 1)),
              "");
    EXPECT_EQ(stored[i].timings.frames, 100 + stored[i].key.run)
        << "episode without its timings row";
  }
  // Runs 0..n-1 without gaps: each transaction was all or nothing.
  std::set<int> runs;
  for (const auto& r : stored) runs.insert(r.key.run);
  EXPECT_EQ(*runs.rbegin(), static_cast<int>(runs.size()) - 1);
}

// --- merge -------------------------------------------------------------------------------

void fillStore(const fs::path& p, const ExperimentInfo& e,
               const std::vector<EpisodeResult>& results) {
  ResultStore store = ResultStore::createOrOpen(p, e);
  store.registerMethod("ego", "ego settings\n");
  store.registerMethod("vigo", "vigo settings\n");
  for (const auto& r : results) store.addEpisode(r);
}

std::vector<EpisodeResult> allEpisodes() {
  std::vector<EpisodeResult> out;
  for (const char* m : {"ego", "vigo"})
    for (const char* env : {"forest", "warehouse"})
      for (int run = 0; run < 4; ++run)
        for (int goal = 1; goal <= 3; ++goal) out.push_back(episode(m, env, run, goal));
  return out;
}

TEST_F(result_store, MergeOfTwoShardsEqualsTheSingleDatabase) {
  const std::vector<EpisodeResult> all = allEpisodes();
  fillStore(file("single.sqlite"), experiment(), all);
  std::vector<EpisodeResult> a, b;
  for (const auto& r : all) (r.key.run % 2 == 0 ? a : b).push_back(r);
  std::reverse(b.begin(), b.end());  // a shard writes in its own order
  b.push_back(all.front());          // an identical duplicate is kept once
  fillStore(file("shard_a.sqlite"), experiment(), a);
  fillStore(file("shard_b.sqlite"), experiment(), b);

  MergeSummary summary =
      mergeStores(file("merged.sqlite"), {file("shard_a.sqlite"), file("shard_b.sqlite")});
  EXPECT_EQ(summary.inputs, 2u);
  EXPECT_EQ(summary.added, all.size());
  EXPECT_EQ(summary.identical_skipped, 1u);
  EXPECT_EQ(summary.total, all.size());

  ResultStore merged = ResultStore::openReadOnly(file("merged.sqlite"));
  ResultStore single = ResultStore::openReadOnly(file("single.sqlite"));
  expectSameEpisodes(merged.episodes(true), single.episodes(true), true);
  EXPECT_EQ(merged.methods(), single.methods());
  EXPECT_EQ(experimentMismatch(merged.experiment(), single.experiment()), "");
  EXPECT_EQ(merged.experiment().config_text, single.experiment().config_text);

  // Merging again into the (compatible) output appends nothing new.
  summary = mergeStores(file("merged.sqlite"), {file("shard_b.sqlite")});
  EXPECT_EQ(summary.added, 0u);
  EXPECT_EQ(summary.total, all.size());
}

TEST_F(result_store, MergeAppendsToACompatibleOutput) {
  const std::vector<EpisodeResult> all = allEpisodes();
  std::vector<EpisodeResult> a(all.begin(), all.begin() + 10), b(all.begin() + 10, all.end());
  fillStore(file("out.sqlite"), experiment(), a);
  fillStore(file("shard_b.sqlite"), experiment(), b);
  MergeSummary summary = mergeStores(file("out.sqlite"), {file("shard_b.sqlite")});
  EXPECT_EQ(summary.added, b.size());
  expectSameEpisodes(ResultStore::openReadOnly(file("out.sqlite")).episodes(false), all, false);
}

TEST_F(result_store, MergeRefusesDifferentSuitesCodeVersionsAndSeeds) {
  fillStore(file("a.sqlite"), experiment(), {episode("ego", "forest", 0, 1)});
  struct Case {
    const char* field;
    void (*change)(ExperimentInfo&);
  };
  for (const Case& c : {Case{"suite_name", [](ExperimentInfo& e) { e.suite_name = "other"; }},
                        Case{"suite_digest", [](ExperimentInfo& e) { e.suite_digest = "other"; }},
                        Case{"code_version", [](ExperimentInfo& e) { e.code_version = "other"; }},
                        Case{"seed", [](ExperimentInfo& e) { e.seed = 1; }}}) {
    ExperimentInfo e = experiment();
    c.change(e);
    const fs::path b = file(std::string("b_") + c.field + ".sqlite");
    fillStore(b, e, {episode("ego", "forest", 1, 1)});
    std::string msg = storeErrorOf([&] { mergeStores(file("out.sqlite"), {file("a.sqlite"), b}); });
    EXPECT_NE(msg.find(file("a.sqlite").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(b.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("different ") + c.field), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(file("out.sqlite"))) << "a refused merge must not create its output";
  }
  // An existing but incompatible output is refused and left as it was.
  ExperimentInfo e = experiment();
  e.code_version = "other";
  fillStore(file("out_other.sqlite"), e, {});
  const std::string before = readBytes(file("out_other.sqlite"));
  std::string msg =
      storeErrorOf([&] { mergeStores(file("out_other.sqlite"), {file("a.sqlite")}); });
  EXPECT_NE(msg.find("different code_version"), std::string::npos) << msg;
  EXPECT_EQ(readBytes(file("out_other.sqlite")), before);
}

TEST_F(result_store, MergeRefusesConflictingDuplicates) {
  EpisodeResult r = episode("vigo", "forest", 0, 1);
  fillStore(file("a.sqlite"), experiment(), {r});
  r.digest = "different";
  fillStore(file("b.sqlite"), experiment(), {r});
  std::string msg = storeErrorOf([&] {
    mergeStores(file("out.sqlite"), {file("a.sqlite"), file("b.sqlite")});
  });
  EXPECT_NE(msg.find("vigo/forest/run 0/goal 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("digest"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(file("out.sqlite")));

  // A foreign output file is refused and untouched.
  sqlExec(file("foreign.sqlite"), "CREATE TABLE t(x);");
  const std::string before = readBytes(file("foreign.sqlite"));
  EXPECT_NE(storeErrorOf([&] {
              mergeStores(file("foreign.sqlite"), {file("a.sqlite")});
            }).find("not a ViGO bench database"),
            std::string::npos);
  EXPECT_EQ(readBytes(file("foreign.sqlite")), before);
}

TEST_F(result_store, FailureFactsSurviveTheRoundTrip) {
  const fs::path p = file("bench.sqlite");
  EpisodeResult hit = episode("vigo", "forest", 0, 4);  // collision with mover 1, facts recorded
  EpisodeResult freeze = episode("vigo", "forest", 0, 2);
  EpisodeResult unknown = episode("vigo", "forest", 3, 1);
  ASSERT_EQ(hit.facts.end, EndEvent::MovingContact);
  ASSERT_EQ(freeze.facts.end, EndEvent::NoPathTimeout);
  ASSERT_FALSE(unknown.facts.recorded);
  fillStore(p, experiment(), {hit, freeze, unknown});
  const std::vector<EpisodeResult> back = ResultStore::openReadOnly(p).episodes(true);
  ASSERT_EQ(back.size(), 3u);
  expectSameEpisodes(back, {freeze, hit, unknown}, false);  // (method, env, run, goal) order
  const EpisodeFacts& f = back[1].facts;
  EXPECT_TRUE(f.recorded);
  EXPECT_EQ(f.end, EndEvent::MovingContact);
  EXPECT_EQ(f.contact_mover, 1);
  EXPECT_TRUE(std::isnan(f.hold_start_s));
  EXPECT_EQ(f.hold_mover, -1);
  ASSERT_EQ(f.movers.size(), 2u);
  EXPECT_EQ(f.movers[0].name, "person_0");
  EXPECT_EQ(f.movers[0].last_in_view_s, 1.0 / 3.0 + 4);  // exact
  EXPECT_TRUE(f.movers[0].in_view_last_frame);
  EXPECT_FALSE(f.movers[0].dynamic_last_frame);
  EXPECT_EQ(f.movers[1].name, "walker");
  EXPECT_TRUE(std::isnan(f.movers[1].first_in_view_s));
  EXPECT_TRUE(f.movers[1].dynamic_last_frame);
  EXPECT_EQ(back[0].facts.end, EndEvent::NoPathTimeout);
  EXPECT_EQ(back[0].facts.hold_start_s, 4.0 + 1.0 / 3.0);
  EXPECT_EQ(back[0].facts.hold_mover, 0);
  EXPECT_EQ(back[0].facts.hold_mover_clearance_m, 2.0 / 3.0);
  EXPECT_FALSE(back[2].facts.recorded);
  EXPECT_TRUE(back[2].facts.movers.empty());
  EXPECT_EQ(back[1].timings.facts_ms, 0.125);

  // A stored episode whose facts differ is refused, naming the field.
  ResultStore store = ResultStore::createOrOpen(p, experiment());
  EpisodeResult other = hit;
  other.facts.movers[0].first_dynamic_s = kNever;
  std::string msg = storeErrorOf([&] { store.addEpisode(other); });
  EXPECT_NE(msg.find("movers[0].first_dynamic_s"), std::string::npos) << msg;
  other = hit;
  other.facts.recorded = false;
  EXPECT_NE(storeErrorOf([&] { store.addEpisode(other); }).find("facts (recorded vs not recorded)"),
            std::string::npos);
  EXPECT_FALSE(store.addEpisode(hit));  // identical facts: nothing written
}

TEST_F(result_store, MergeComparesTheFailureFacts) {
  EpisodeResult r = episode("vigo", "forest", 0, 4);  // a collision with mover 1
  fillStore(file("a.sqlite"), experiment(), {r});
  r.facts.movers[1].dynamic_last_frame = false;
  fillStore(file("b.sqlite"), experiment(), {r});
  std::string msg = storeErrorOf([&] {
    mergeStores(file("out.sqlite"), {file("a.sqlite"), file("b.sqlite")});
  });
  EXPECT_NE(msg.find("vigo/forest/run 0/goal 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("movers[1].dynamic_last_frame"), std::string::npos) << msg;
  r.facts.movers[1].dynamic_last_frame = true;
  r.facts.contact_mover = 0;
  fillStore(file("c.sqlite"), experiment(), {r});
  EXPECT_NE(storeErrorOf([&] {
              mergeStores(file("out.sqlite"), {file("a.sqlite"), file("c.sqlite")});
            }).find("contact_mover (1 vs 0)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(file("out.sqlite")));
  // Identical facts merge.
  EXPECT_EQ(mergeStores(file("out.sqlite"), {file("a.sqlite"), file("a.sqlite")}).total, 1u);
  expectSameEpisodes(ResultStore::openReadOnly(file("out.sqlite")).episodes(false),
                     ResultStore::openReadOnly(file("a.sqlite")).episodes(false), false);
}

}  // namespace
}  // namespace vigo
