// The batch benchmark end to end: results do not depend on --jobs or on sharding, an
// interrupted run resumes to the same database, and bad input leaves existing data untouched.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_support.h"
#include "results/result_store.h"

namespace fs = std::filesystem;

namespace {

using vigo::test::CmdResult;
using vigo::test::kVigo;

const std::string kTiny = std::string(VIGO_SOURCE_DIR) + "/tests/data/tiny_suite.yaml";
const std::string kMethods = "--methods straight,straight_silent --runs 1";

// `env`: variable assignments put before the command (the test hooks). Stderr joins stdout.
CmdResult sh(const std::string& args, const std::string& env = "") {
  return vigo::test::runCommand(env + " " + kVigo + " " + args + " 2>&1");
}

std::string dir() { return vigo::test::scratchDir("vigo_bench_cli_"); }

std::string db(const std::string& name) {
  const std::string p = dir() + "/" + name;
  fs::remove(p);
  fs::remove(p + "-journal");
  return p;
}

// Deterministic content of a database: every episode's key, outcome and digest, in order.
std::string rows(const std::string& path) {
  std::ostringstream s;
  for (const auto& r : vigo::ResultStore::openReadOnly(path).episodes(false))
    s << r.key.method << "/" << r.key.env << "/" << r.key.run << "/" << r.key.goal << " "
      << vigo::outcomeName(r.outcome) << " " << r.digest << " " << r.flight_time_s << "\n";
  return s.str();
}

std::string bytes(const std::string& path) { return vigo::test::fileBytes(path); }

}  // namespace

TEST(BenchCli, SameDatabaseForOneAndTwoJobsAndForMergedShards) {
  const std::string a = db("jobs1.sqlite"), b = db("jobs2.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " --jobs 1 -q --db " + a).code, 0);
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " --jobs 2 -q --db " + b).code, 0);
  const std::string ra = rows(a);
  EXPECT_EQ(std::count(ra.begin(), ra.end(), '\n'), 8);  // 4 trajectories x 2 methods
  EXPECT_EQ(ra, rows(b));

  // tools/compare_results.sh says the same: identical (exit 0). One episode with a changed
  // reason is a difference (exit 1), still with the other method left out, not with its own
  // method left out; a missing file is bad input (exit 2).
  const std::string cmp = std::string(VIGO_SOURCE_DIR) + "/tools/compare_results.sh ";
  const CmdResult same = vigo::test::runCommand(cmp + a + " " + b + " 2>&1");
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find("identical"), std::string::npos) << same.out;
  const std::string c = db("changed.sqlite");
  fs::copy_file(a, c);
  ASSERT_EQ(vigo::test::runCommand(
                "sqlite3 " + c +
                " \"update episodes set reason = reason || '.'"
                " where id = (select min(e.id) from episodes e join methods m on m.id = e.method_id"
                " where m.name = 'straight_silent')\"")
                .code,
            0);
  const CmdResult differ = vigo::test::runCommand(cmp + a + " " + c + " 2>&1");
  EXPECT_EQ(differ.code, 1) << differ.out;
  EXPECT_NE(differ.out.find("1 episodes changed"), std::string::npos) << differ.out;
  EXPECT_EQ(vigo::test::runCommand(cmp + a + " " + c + " --exclude straight 2>&1").code, 1);
  EXPECT_EQ(vigo::test::runCommand(cmp + a + " " + c + " --exclude straight_silent 2>&1").code, 0);
  EXPECT_EQ(vigo::test::runCommand(cmp + a + " " + b + " --only straight 2>&1").code, 0);
  EXPECT_EQ(vigo::test::runCommand(cmp + a + " " + dir() + "/none.sqlite 2>&1").code, 2);

  const std::string s1 = db("shard1.sqlite"), s2 = db("shard2.sqlite"), m = db("merged.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " -q --shard 1/2 --db " + s1).code, 0);
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " -q --shard 2/2 --db " + s2).code, 0);
  EXPECT_NE(rows(s1), ra);
  const CmdResult mr = sh("merge " + m + " " + s1 + " " + s2);
  ASSERT_EQ(mr.code, 0) << mr.out;
  EXPECT_EQ(rows(m), ra);
}

// --first-run: runs 1..1 fly exactly the episodes that run 1 of a two-run database flew.
TEST(BenchCli, FirstRunFliesTheSameEpisodesAsThoseRunsOfALongerBench) {
  const std::string both = db("runs01.sqlite"), second = db("run1.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " --methods straight --runs 2 -q --db " + both).code, 0);
  const CmdResult r =
      sh("bench " + kTiny + " --methods straight --first-run 1 --runs 1 -q --db " + second);
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream all(rows(both));
  std::string line, run1;
  while (std::getline(all, line))
    if (line.find("/1/") != std::string::npos && line.find("straight/") == 0) run1 += line + "\n";
  EXPECT_FALSE(run1.empty());
  EXPECT_EQ(rows(second), run1);
}

TEST(BenchCli, KilledRunResumesToTheSameTable) {
  const std::string full = db("full.sqlite"), killed = db("killed.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " -q --jobs 1 --db " + full).code, 0);
  // Start, kill -9 after a while, resume.
  const pid_t pid = fork();
  if (pid == 0) {
    execl(kVigo.c_str(), "vigo", "bench", kTiny.c_str(), "--methods", "straight,straight_silent",
          "--runs", "1", "-q", "--jobs", "1", "--db", killed.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once some (not all) episodes are stored: poll the database (bounded wait).
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::size_t stored = 0;
    try {
      if (fs::exists(killed)) stored = vigo::ResultStore::openReadOnly(killed).episodeCount();
    } catch (const std::exception&) {
      // busy or not yet initialised: try again
    }
    if (stored >= 2) break;
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const CmdResult again = sh("bench " + kTiny + " " + kMethods + " -q --jobs 2 --db " + killed);
  EXPECT_NE(again.code, 0);  // exists: refuses without --resume
  EXPECT_NE(again.out.find("--resume"), std::string::npos) << again.out;
  const CmdResult resumed =
      sh("bench " + kTiny + " " + kMethods + " -q --jobs 2 --resume --db " + killed);
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(rows(killed), rows(full));
  const CmdResult t1 = sh("table --db " + full + " --format json"),
                  t2 = sh("table --db " + killed + " --format json");
  EXPECT_EQ(t1.code, 0);
  EXPECT_EQ(t1.out, t2.out);
  EXPECT_NE(t1.out.find("\"success_rate\""), std::string::npos) << t1.out;
}

TEST(BenchCli, BadInputLeavesExistingDataUntouched) {
  const std::string good = db("good.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " --methods straight --runs 1 -q --db " + good).code, 0);
  const std::string before = bytes(good);

  // A corrupt file and a foreign SQLite file are refused and left as they were.
  const std::string corrupt = dir() + "/corrupt.sqlite";
  std::ofstream(corrupt, std::ios::binary) << std::string(4096, '\x5a');
  const std::string corrupt_bytes = bytes(corrupt);
  CmdResult r = sh("bench " + kTiny + " --methods straight --runs 1 -q --resume --db " + corrupt);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find(corrupt), std::string::npos) << r.out;
  EXPECT_EQ(bytes(corrupt), corrupt_bytes);
  r = sh("table --db " + corrupt);
  EXPECT_NE(r.code, 0);

  // An unwritable path.
  r = sh("bench " + kTiny + " --methods straight --runs 1 -q --db /nonexistent-dir/x.sqlite");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("/nonexistent-dir"), std::string::npos) << r.out;

  // A suite with errors, an unknown method, a bad shard: nothing is written.
  const std::string bad_suite = dir() + "/bad_suite.yaml";
  std::ofstream(bad_suite) << "name: tiny\nseed: 7\nruns: -1\nenvironments: []\n";
  r = sh("bench " + bad_suite + " --resume -q --db " + good);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("runs"), std::string::npos) << r.out;
  r = sh("bench " + kTiny + " --methods teleport --resume -q --db " + good);
  EXPECT_NE(r.code, 0);
  r = sh("bench " + kTiny + " --methods straight --runs 1 --shard 3/2 --resume -q --db " + good);
  EXPECT_NE(r.code, 0);
  // A method with a bad key is refused before anything runs: its key is named, the database
  // is untouched, and a new one is not created.
  const std::string cfg = dir() + "/bad_key_configs";
  fs::create_directories(cfg);
  fs::copy(std::string(VIGO_SOURCE_DIR) + "/configs", cfg,
           fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  std::ofstream(cfg + "/straight_typo.yaml") << "base: straight\nplanner:\n  speed_typo: 1\n";
  r = sh("bench " + kTiny + " --methods straight_typo --configs " + cfg + " --resume -q --db " +
         good);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("speed_typo"), std::string::npos) << r.out;
  const std::string fresh = db("never_written.sqlite");
  r = sh("bench " + kTiny + " --methods straight_typo --configs " + cfg + " -q --db " + fresh);
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(bytes(good), before);

  // Merging databases of different suites is refused.
  const std::string other = db("other.sqlite"), out = db("out.sqlite");
  ASSERT_EQ(sh("bench " + std::string(VIGO_SOURCE_DIR) +
               "/tests/data/noisy_suite.yaml --methods straight --runs 1 -q --db " + other)
                .code,
            0);
  r = sh("merge " + out + " " + good + " " + other);
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(out));
}

TEST(BenchCli, CheckAgainstABaseline) {
  const std::string d = db("check.sqlite");
  const std::string ok = dir() + "/baseline_ok.json", bad = dir() + "/baseline_bad.json";
  std::ofstream(ok) << R"({"tolerance": 0.1, "methods": {"straight": {"success_rate": 0.75}}})";
  std::ofstream(bad) << R"({"tolerance": 0.1, "methods": {"straight": {"success_rate": 0.95}}})";
  CmdResult r =
      sh("bench " + kTiny + " --methods straight --runs 1 -q --db " + d + " --check " + ok);
  EXPECT_EQ(r.code, 0) << r.out;
  r = sh("bench " + kTiny + " --methods straight --runs 1 -q --resume --db " + d + " --check " +
         bad);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("straight"), std::string::npos) << r.out;
}

TEST(BenchCli, SweepWritesOneTablePerValue) {
  const std::string out = dir() + "/sweep";
  fs::remove_all(out);
  CmdResult r =
      sh("sweep " + std::string(VIGO_SOURCE_DIR) + "/tests/data/sweep_speed.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("obstacle_speed = 0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("obstacle_speed = 1.5"), std::string::npos) << r.out;
  const std::string json = bytes(out + "/test_speed.json");
  EXPECT_NE(json.find("\"parameter\": \"obstacle_speed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"value\": 1.5"), std::string::npos) << json;
  // Different speeds are different experiments: the people are elsewhere.
  const auto a = vigo::ResultStore::openReadOnly(out + "/test_speed_0.sqlite").episodes(false);
  const auto b = vigo::ResultStore::openReadOnly(out + "/test_speed_1.sqlite").episodes(false);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NE(a[0].min_clearance_dynamic_m, b[0].min_clearance_dynamic_m);
  // A config key sweep changes the method's behaviour.
  r = sh("sweep " + std::string(VIGO_SOURCE_DIR) + "/tests/data/sweep_config.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto slow = vigo::ResultStore::openReadOnly(out + "/test_config_0.sqlite").episodes(false);
  const auto fast = vigo::ResultStore::openReadOnly(out + "/test_config_1.sqlite").episodes(false);
  ASSERT_EQ(slow.size(), fast.size());
  EXPECT_GT(slow.back().flight_time_s, fast.back().flight_time_s);
  // A bad sweep file names its key.
  const std::string bad = dir() + "/bad_sweep.yaml";
  std::ofstream(bad) << "name: x\nsuite: " << kTiny << "\nparameter: wind\nvalues: [1]\n";
  r = sh("sweep " + bad + " --out " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("parameter"), std::string::npos) << r.out;
}

// sweep --first-run: each value flies runs K.. (here run 1 of a 1-run sweep), whose people walk
// elsewhere than in the default sweep's run 0.
TEST(BenchCli, SweepFirstRunFliesLaterRuns) {
  const std::string sweep = std::string(VIGO_SOURCE_DIR) + "/tests/data/sweep_speed.yaml";
  const std::string first = dir() + "/sweep_first0", later = dir() + "/sweep_first1";
  fs::remove_all(first);
  fs::remove_all(later);
  ASSERT_EQ(sh("sweep " + sweep + " --out " + first).code, 0);
  const CmdResult r = sh("sweep " + sweep + " --first-run 1 --out " + later);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* value : {"_0", "_1"}) {
    const auto a =
        vigo::ResultStore::openReadOnly(first + "/test_speed" + value + ".sqlite").episodes(false);
    const auto b =
        vigo::ResultStore::openReadOnly(later + "/test_speed" + value + ".sqlite").episodes(false);
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(b.size(), 2u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].key.run, 0);
      EXPECT_EQ(b[i].key.run, 1);
      EXPECT_NE(a[i].min_clearance_dynamic_m, b[i].min_clearance_dynamic_m);
    }
  }
}

// vigo compare: the same episodes of two methods paired; straight flies 3 of the 4 tiny
// trajectories and straight_silent none (it never plans), so straight_silent is worse
// (McNemar p = 0.25): --fail-if-worse exits 4 at a level above p, 0 below it and 0 the other
// way round; databases of another suite, and unknown methods, are refused naming them.
TEST(BenchCli, CompareFindsTheFlipsAndChecksForARegression) {
  const std::string both = db("compare.sqlite"), other = db("compare_other.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " -q --db " + both).code, 0);
  CmdResult r = sh("compare " + both + " " + both + " --methods straight,straight_silent");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| all | 4 | 3 (75.00 %) | 0 (0.00 %) | 3 | 0 | 0.250 |"), std::string::npos)
      << r.out;
  r = sh("compare " + both + " " + both + " --methods straight,straight_silent --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"only_a\": 3"), std::string::npos) << r.out;
  const std::string pair = " --methods straight,straight_silent --fail-if-worse ";
  r = sh("compare " + both + " " + both + pair + "0.5");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("B is worse"), std::string::npos) << r.out;
  EXPECT_EQ(sh("compare " + both + " " + both + pair + "0.1").code, 0);
  EXPECT_EQ(
      sh("compare " + both + " " + both + " --methods straight_silent,straight --fail-if-worse 0.5")
          .code,
      0);
  r = sh("compare " + both + " " + both + " --methods nobody");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown method 'nobody'"), std::string::npos) << r.out;
  const std::string noisy = std::string(VIGO_SOURCE_DIR) + "/tests/data/noisy_suite.yaml";
  ASSERT_EQ(sh("bench " + noisy + " --methods straight --runs 1 -q --db " + other).code, 0);
  r = sh("compare " + both + " " + other);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("different suite_name"), std::string::npos) << r.out;
}

// vigo compare pools several databases on a side: runs 0 and 1 flown separately pair with the
// same runs flown together, episode for episode; a database given twice, or one of another
// suite, is refused by name.
TEST(BenchCli, ComparePoolsDatabasesOfSeparateRuns) {
  const std::string run0 = db("pool_run0.sqlite"), run1 = db("pool_run1.sqlite"),
                    both = db("pool_both.sqlite"), other = db("pool_other.sqlite");
  const std::string bench = "bench " + kTiny + " --methods straight -q ";
  ASSERT_EQ(sh(bench + "--runs 1 --db " + run0).code, 0);
  ASSERT_EQ(sh(bench + "--first-run 1 --runs 1 --db " + run1).code, 0);
  ASSERT_EQ(sh(bench + "--runs 2 --db " + both).code, 0);
  CmdResult r = sh("compare " + run0 + "," + run1 + " " + both + " --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"unpaired_a\": 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"unpaired_b\": 0"), std::string::npos) << r.out;
  r = sh("compare " + run0 + "," + run1 + " " + both);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::size_t all = r.out.find("| all | 8 |");  // 4 trajectories x 2 runs
  ASSERT_NE(all, std::string::npos) << r.out;
  const std::string line = r.out.substr(all, r.out.find('\n', all) - all);
  EXPECT_NE(line.find("| 0 | 0 | 1.000 |"), std::string::npos) << line;  // no flips
  r = sh("compare " + run0 + " " + both + " --format json");  // one run only: half unpaired
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"unpaired_b\": 4"), std::string::npos) << r.out;
  r = sh("compare " + run0 + "," + run0 + " " + both);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("pooled databases must hold different episodes"), std::string::npos)
      << r.out;
  const std::string noisy = std::string(VIGO_SOURCE_DIR) + "/tests/data/noisy_suite.yaml";
  ASSERT_EQ(sh("bench " + noisy + " --methods straight --runs 1 -q --db " + other).code, 0);
  r = sh("compare " + run0 + "," + other + " " + both);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cannot be pooled"), std::string::npos) << r.out;
}

// vigo report with two databases of the same suite and seed judges the success rate by the
// paired test of vigo compare. Method "straight" flies 3 of the 4 tiny trajectories in A and
// none in B (there it is straight_silent's settings under the same name): the two-proportion
// z-test calls 75 % against 0 % significant (|z| = 2.19), McNemar's exact test on the 3 flips
// does not (p = 0.25). The freezes (0 of 4 against 4 of 4) stay judged by the z-test.
TEST(BenchCli, ReportJudgesPairedSuccessRatesByMcNemar) {
  const std::string root = dir() + "/report_paired";
  fs::remove_all(root);
  for (const char* side : {"/a", "/b"}) fs::create_directories(root + side);
  const std::string configs = std::string(VIGO_SOURCE_DIR) + "/configs/";
  fs::copy_file(configs + "straight.yaml", root + "/a/straight.yaml");
  fs::copy_file(configs + "straight.yaml", root + "/b/straight_base.yaml");
  std::ofstream(root + "/b/straight.yaml") << "base: straight_base\nplanner:\n  answers: false\n";
  for (const char* side : {"a", "b"})
    ASSERT_EQ(sh("bench " + kTiny + " --methods straight --runs 1 -q --configs " + root + "/" +
                 side + " --db " + root + "/" + side + ".sqlite")
                  .code,
              0);
  const CmdResult r = sh("report --db " + root + "/a.sqlite --db " + root + "/b.sqlite --out " +
                         root + "/out --maps-per-class 0");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string page = bytes(root + "/out/index.html");
  const std::size_t table = page.find("id=\"comparison-table\"");
  ASSERT_NE(table, std::string::npos);
  const std::size_t row = page.find("<td class=\"name\">straight</td>", table);
  ASSERT_NE(row, std::string::npos) << page.substr(table, 2000);
  const std::string cells = page.substr(row, page.find("</tr>", row) - row);
  // The cells of B: success, collision, freeze, after A's three.
  std::vector<std::string> b;
  for (std::size_t at = cells.find("<td class=\""); at != std::string::npos;
       at = cells.find("<td class=\"", at + 1))
    b.push_back(cells.substr(at, cells.find('>', at) - at));
  ASSERT_EQ(b.size(), 4u) << cells;  // the name cell and B's three
  EXPECT_NE(b[1].find("down"), std::string::npos) << b[1];
  EXPECT_EQ(b[1].find("sig"), std::string::npos) << b[1];
  EXPECT_NE(b[3].find("sig"), std::string::npos) << b[3];
}

// A worker killed by a signal and a worker that hangs past --episode-timeout cost only their
// episodes: both are recorded as lost with their cause, the rest of the batch runs, vigo exits
// 5 naming them, `vigo table` says they are missing, and --resume retries them into the same
// database as a run that never failed.
TEST(BenchCli, CrashedAndHungEpisodesAreLostAloneAndResumeRetriesThem) {
  const std::string clean = db("lost_clean.sqlite"), hit = db("lost_hit.sqlite");
  ASSERT_EQ(sh("bench " + kTiny + " " + kMethods + " --jobs 2 -q --db " + clean).code, 0);
  const std::string hooks =
      "VIGO_TEST_CRASH_EPISODE=straight/box/0/1 VIGO_TEST_HANG_EPISODE=straight_silent/course/0/2";
  // The watchdog is wall time: 5 s leaves room for a loaded machine, where a tiny episode
  // took over 2 s and was lost as hung too (seen with a benchmark running beside the tests).
  const CmdResult r =
      sh("bench " + kTiny + " " + kMethods + " --jobs 2 -q --episode-timeout 5 --db " + hit, hooks);
  EXPECT_EQ(r.code, 5) << r.out;
  EXPECT_NE(r.out.find("straight/box/run 0/goal 1: killed by signal 11"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("straight_silent/course/run 0/goal 2: timed out after 5 s"),
            std::string::npos)
      << r.out;
  {
    const auto store = vigo::ResultStore::openReadOnly(hit);
    EXPECT_EQ(store.lostEpisodes().size(), 2u);
    EXPECT_EQ(store.episodeCount() + 2, vigo::ResultStore::openReadOnly(clean).episodeCount());
  }
  const CmdResult table = sh("table --db " + hit);
  EXPECT_EQ(table.code, 0);
  EXPECT_NE(table.out.find("2 episodes are missing"), std::string::npos) << table.out;

  const CmdResult resumed =
      sh("bench " + kTiny + " " + kMethods + " --jobs 2 -q --resume --db " + hit);
  EXPECT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_EQ(rows(hit), rows(clean));
  EXPECT_TRUE(vigo::ResultStore::openReadOnly(hit).lostEpisodes().empty());
  EXPECT_EQ(sh("table --db " + hit).out.find("missing"), std::string::npos);
}
