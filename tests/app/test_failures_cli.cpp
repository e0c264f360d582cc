// `vigo failures` end to end: the breakdown of a benchmark database in Markdown and JSON, the
// classes in --help, clear errors (exit 2) for bad input, old databases.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "results/failure_breakdown.h"
#include "results/result_store.h"

namespace fs = std::filesystem;

namespace {

using vigo::test::CmdResult;
using vigo::test::kVigo;

const std::string kSuite = std::string(VIGO_SOURCE_DIR) + "/tests/data/failures_suite.yaml";

// Stdout and stderr together.
CmdResult run(const std::string& args) {
  return vigo::test::runCommand(kVigo + " " + args + " 2>&1");
}

std::string dir() { return vigo::test::scratchDir("vigo_failures_cli_"); }

// A database with one tracked-person collision and one success of method "vigo".
std::string scriptedDb() {
  const std::string p = dir() + "/scripted.sqlite";
  fs::remove(p);
  vigo::ExperimentInfo e;
  e.suite_name = "failures";
  e.suite_digest = "x";
  e.code_version = "test";
  e.config_text = "suite: " + kSuite + "\nruns: 1\n";
  vigo::ResultStore store = vigo::ResultStore::createOrOpen(p, e);
  store.registerMethod("vigo", "");
  vigo::EpisodeResult r;
  r.key = vigo::EpisodeKey{"vigo", "crossing", 2, 1, 5};
  r.outcome = vigo::Outcome::Collision;
  r.reason = "contact with walker";
  r.flight_time_s = 5.0;
  r.digest = "a";
  r.facts.recorded = true;
  r.facts.end = vigo::EndEvent::MovingContact;
  r.facts.contact_mover = 0;
  vigo::MoverFacts w;
  w.name = "walker";
  w.first_in_view_s = w.first_dynamic_s = 1.0;
  w.last_in_view_s = w.last_dynamic_s = 4.99;
  w.in_view_last_frame = w.dynamic_last_frame = true;
  r.facts.movers = {w};
  store.addEpisode(r);
  r.key.goal = 2;
  r.outcome = vigo::Outcome::Success;
  r.reason = "goal reached";
  r.facts.end = vigo::EndEvent::GoalReached;
  r.facts.contact_mover = -1;
  store.addEpisode(r);
  return p;
}

}  // namespace

TEST(FailuresCli, HelpExplainsEveryClass) {
  const CmdResult r = run("failures --help");
  EXPECT_EQ(r.code, 0);
  for (vigo::FailureClass c : vigo::allFailureClasses())
    EXPECT_NE(r.out.find(std::string("  ") + vigo::failureClassName(c) + ": "), std::string::npos)
        << vigo::failureClassName(c) << "\n"
        << r.out;
}

TEST(FailuresCli, MarkdownAndJsonOfAScriptedDatabase) {
  const std::string db = scriptedDb();
  const CmdResult md = run("failures --db " + db);
  ASSERT_EQ(md.code, 0) << md.out;
  EXPECT_NE(md.out.find("| vigo | 2 | 50.00 % (1) |"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("## tracked (1)"), std::string::npos) << md.out;
  EXPECT_NE(
      md.out.find("vigo episode " + kSuite + " --env crossing --goal 1 --run 2 --method vigo"),
      std::string::npos)
      << md.out;
  const CmdResult js = run("failures --db " + db + " --format json --method vigo --env crossing");
  ASSERT_EQ(js.code, 0) << js.out;
  const auto j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j.at("methods").at(0).at("counts").at("tracked"), 1);
  EXPECT_EQ(j.at("failures").at("tracked").size(), 1u);
}

TEST(FailuresCli, BadInputIsExit2NamingTheFileOrKey) {
  const std::string db = scriptedDb();
  CmdResult r = run("failures --db " + dir() + "/missing.sqlite");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("missing.sqlite"), std::string::npos) << r.out;
  const std::string junk = dir() + "/junk.sqlite";
  std::ofstream(junk) << "this is not a database, not even an SQLite file, just text long enough\n";
  r = run("failures --db " + junk);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("junk.sqlite"), std::string::npos) << r.out;
  r = run("failures --db " + db + " --method nosuch");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown method 'nosuch'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vigo"), std::string::npos) << r.out;
  r = run("failures --db " + db + " --env nowhere");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'nowhere'"), std::string::npos) << r.out;
  r = run("failures --db " + db + " --format csv");
  EXPECT_NE(r.code, 0);
}

TEST(FailuresCli, AVersion1DatabaseGivesTableAndUnknownFailures) {
  const std::string db = scriptedDb();
  const std::string old = dir() + "/old.sqlite";
  fs::copy_file(db, old, fs::copy_options::overwrite_existing);
  // What the previous program wrote: no failure facts, schema version 1.
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(old.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h,
                         "DROP VIEW episodes_readable; DROP TABLE episode_movers; "
                         "ALTER TABLE episodes DROP COLUMN end_event; ALTER TABLE episodes DROP "
                         "COLUMN contact_mover; "
                         "ALTER TABLE episodes DROP COLUMN hold_start_s; ALTER TABLE episodes DROP "
                         "COLUMN hold_mover; "
                         "ALTER TABLE episodes DROP COLUMN hold_mover_clearance_m; "
                         "ALTER TABLE timings DROP COLUMN facts_ms; PRAGMA user_version = 1;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(h);
  sqlite3_close(h);
  const CmdResult table = run("table --db " + old);
  EXPECT_EQ(table.code, 0) << table.out;
  EXPECT_NE(table.out.find("| vigo |"), std::string::npos) << table.out;
  const CmdResult f = run("failures --db " + old);
  EXPECT_EQ(f.code, 0) << f.out;
  EXPECT_NE(f.out.find("## unknown (1)"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("facts not recorded"), std::string::npos) << f.out;
}

TEST(FailuresCli, BenchRecordsTheFactsThroughTheWorkers) {
  const std::string db = dir() + "/bench.sqlite";
  fs::remove(db);
  ASSERT_EQ(run("bench " + kSuite + " --runs 1 --jobs 2 -q --db " + db).code, 0);
  const CmdResult r = run("failures --db " + db + " --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& counts = j.at("methods").at(0).at("counts");
  EXPECT_EQ(counts.at("static"), 1) << r.out;  // course goal 1: the wall
  EXPECT_EQ(counts.at("unknown"), 0) << r.out;
  EXPECT_EQ(j.at("failures").at("static").at(0).at("replay"),
            "vigo episode " + kSuite + " --env course --goal 1 --run 0 --method straight");
}
