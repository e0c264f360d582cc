// track-eval and record-problems on the worker pool end to end: the same bytes for one and for
// two worker processes (the JSON, the samples CSV, the problem file), and a worker that dies is
// a clear error (non-zero exit naming the episode, no output file), not a hang.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_support.h"

namespace fs = std::filesystem;

namespace {

using vigo::test::CmdResult;
using vigo::test::kVigo;

// Two environments (a static course, one crossing person), 2 runs: 4 episodes of ViGO.
const std::string kSuite = std::string(VIGO_SOURCE_DIR) + "/tests/data/methods_suite.yaml";

// `env`: variable assignments put before the command (the test hooks). Stderr to `err`.
CmdResult sh(const std::string& args, const std::string& err, const std::string& env = "") {
  return vigo::test::runCommand(env + " " + kVigo + " " + args + " 2>" + err);
}

std::string dir() { return vigo::test::scratchDir("vigo_workers_cli_"); }

std::string bytes(const std::string& path) { return vigo::test::fileBytes(path); }

}  // namespace

TEST(WorkersCli, TrackEvalGivesTheSameJsonAndSamplesForOneAndTwoJobs) {
  const std::string d = dir();
  const std::string args = "track-eval " + kSuite + " --runs 2 --format json --samples ";
  const CmdResult one = sh(args + d + "/s1.csv --jobs 1", d + "/e1.txt");
  ASSERT_EQ(one.code, 0) << bytes(d + "/e1.txt");
  const CmdResult two = sh(args + d + "/s2.csv --jobs 2", d + "/e2.txt");
  ASSERT_EQ(two.code, 0) << bytes(d + "/e2.txt");
  EXPECT_NE(one.out.find("\"episodes\":4"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("\"crossing\""), std::string::npos) << one.out;
  EXPECT_EQ(one.out, two.out);
  const std::string samples = bytes(d + "/s1.csv");
  EXPECT_NE(samples.find("\nM,crossing,1,"), std::string::npos);  // matched samples of run 1
  EXPECT_EQ(samples, bytes(d + "/s2.csv"));
  // --first-run 1 --runs 1: the samples of run 1, and nothing else.
  const CmdResult later = sh("track-eval " + kSuite + " --first-run 1 --runs 1 --format json " +
                                 "--jobs 1 --samples " + d + "/s3.csv",
                             d + "/e3.txt");
  ASSERT_EQ(later.code, 0) << bytes(d + "/e3.txt");
  EXPECT_NE(later.out.find("\"episodes\":2"), std::string::npos) << later.out;
  std::istringstream all(samples);
  std::string line, run1;
  while (std::getline(all, line)) {
    const std::size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    if (c != std::string::npos && line.substr(b + 1, c - b - 1) == "1") run1 += line + "\n";
  }
  EXPECT_FALSE(run1.empty());
  EXPECT_EQ(bytes(d + "/s3.csv"), run1);
}

TEST(WorkersCli, RecordProblemsWritesTheSameFileForOneAndTwoJobs) {
  const std::string d = dir();
  const std::string args = "record-problems " + kSuite + " --every 4 --out ";
  const CmdResult one = sh(args + d + "/p1.problems --jobs 1", d + "/e1.txt");
  ASSERT_EQ(one.code, 0) << bytes(d + "/e1.txt");
  const CmdResult two = sh(args + d + "/p2.problems --jobs 2", d + "/e2.txt");
  ASSERT_EQ(two.code, 0) << bytes(d + "/e2.txt");
  EXPECT_NE(one.out.find("planning problems"), std::string::npos) << one.out;
  EXPECT_EQ(one.out.substr(0, one.out.find(" to ")), two.out.substr(0, two.out.find(" to ")));
  const std::string a = bytes(d + "/p1.problems");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, bytes(d + "/p2.problems"));
}

TEST(WorkersCli, AWorkerThatDiesIsAnErrorNamingItsEpisode) {
  const std::string d = dir();
  const std::string hook = "VIGO_TEST_CRASH_EPISODE=vigo/crossing/0/1";
  const CmdResult te =
      sh("track-eval " + kSuite + " --env crossing --format json --jobs 2", d + "/e1.txt", hook);
  EXPECT_EQ(te.code, 1);
  EXPECT_EQ(te.out, "");
  const std::string e1 = bytes(d + "/e1.txt");
  EXPECT_NE(e1.find("episode crossing run 0 goal 1 (method vigo) killed by signal 11"),
            std::string::npos)
      << e1;

  const std::string out = d + "/crash.problems";
  fs::remove(out);
  const CmdResult rp = sh("record-problems " + kSuite + " --env crossing --jobs 1 --out " + out,
                          d + "/e2.txt", hook);
  EXPECT_EQ(rp.code, 1);
  EXPECT_NE(bytes(d + "/e2.txt").find("killed by signal 11"), std::string::npos)
      << bytes(d + "/e2.txt");
  EXPECT_FALSE(fs::exists(out));
}
