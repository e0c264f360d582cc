// End-to-end tests of the `vigo` program: determinism across processes and clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

const std::string kVigo = std::string(VIGO_BINARY_DIR) + "/src/app/vigo";
const std::string kRoot = VIGO_SOURCE_DIR;
const std::string kTiny = kRoot + "/tests/data/tiny_suite.yaml";

struct CmdResult {
  int code;
  std::string out;  // stdout and stderr
};

CmdResult run(const std::string& args) {
  const std::string cmd = kVigo + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string field(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return {};
  auto v = k + key.size() + 3;
  const auto e = json.find_first_of(",}", v);
  return json.substr(v, e - v);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string tmp(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("vigo_cli_tests_" + std::to_string(getpid()));
  std::filesystem::create_directories(d);
  return (d / name).string();
}

}  // namespace

TEST(Cli, HelpExplainsTheCommands) {
  const CmdResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* c : {"check", "render", "episode"})
    EXPECT_NE(r.out.find(c), std::string::npos) << c;
}

TEST(Cli, CheckPrintsASummaryAndListsEnvironments) {
  CmdResult r = run("check " + kTiny);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("env course"), std::string::npos) << r.out;
  r = run("check " + kTiny + " --list-envs");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "wall\nbox\ncourse\n");
}

TEST(Cli, SameEpisodeSameDigestInTwoProcesses) {
  const std::string args =
      "episode " + kRoot +
      "/tests/data/noisy_suite.yaml --env course --goal 2 --run 1 --method straight";
  const CmdResult a = run(args), b = run(args);
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_EQ(field(a.out, "outcome"), "\"success\"");
  EXPECT_FALSE(field(a.out, "digest").empty());
  EXPECT_EQ(field(a.out, "digest"), field(b.out, "digest"));
  EXPECT_EQ(field(a.out, "flight_time_s"), field(b.out, "flight_time_s"));
}

TEST(Cli, SameRenderSameBytesInTwoProcesses) {
  const std::string a = tmp("render_a.png"), b = tmp("render_b.png");
  const std::string args =
      "render " + kRoot +
      "/tests/data/noisy_suite.yaml --env course --pose 0,0,1,0.3 --run 1 --out ";
  ASSERT_EQ(run(args + a).code, 0);
  ASSERT_EQ(run(args + b).code, 0);
  const std::string ba = readFile(a), bb = readFile(b);
  EXPECT_GT(ba.size(), 1000u);
  EXPECT_EQ(ba, bb);
}

TEST(Cli, EpisodeDumpWritesFramesAndTrajectory) {
  const auto dir = tmp("dump");
  std::filesystem::remove_all(dir);
  const CmdResult r =
      run("episode " + kTiny + " --env course --goal 2 --method straight --dump " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/trajectory.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/depth_00000.png"));
  EXPECT_NE(readFile(dir + "/trajectory.csv").find("t,x,y,z"), std::string::npos);
}

TEST(Cli, VersionIsTheCodeVersionOfTheDatabases) {
  const CmdResult r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("0.1.0+", 0), 0u) << r.out;
}

TEST(Cli, BadInputFailsWithAClearMessage) {
  struct Case {
    std::string args;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"check /no/such/suite.yaml", {"/no/such/suite.yaml", "cannot open"}},
      {"episode " + kTiny + " --env nowhere --goal 1", {"no environment named 'nowhere'"}},
      {"episode " + kTiny + " --env course --goal 9", {"goal 9 out of range"}},
      {"episode " + kTiny + " --env course --goal 1 --method teleport",
       {"unknown method 'teleport'"}},
      {"render " + kTiny + " --env course --pose 1,2,x,0 --out " + tmp("x.png"),
       {"--pose", "not a number"}},
      {"render " + kTiny + " --env course --pose 1,2 --out " + tmp("x.png"),
       {"--pose", "expected 4"}},
      {"episode " + kTiny, {"--env"}},
      {"track-eval " + kTiny + " --turn-rate -1", {"--turn-rate", "not in range 0"}},
      {"track-eval " + kTiny + " --obstacle-speed 0", {"--obstacle-speed", "not in range 0.01"}},
      {"bench " + kTiny + " --jobs 0", {"--jobs", "not in range 1 to 256"}},
      {"bench " + kTiny + " --jobs -3", {"--jobs", "not in range 1 to 256"}},
      {"bench " + kTiny + " --runs 0", {"--runs", "not in range 1 to 100000"}},
      {"bench --no-such-option", {"--no-such-option"}},
  };
  for (const auto& c : cases) {
    const CmdResult r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << " -> " << r.out;
    for (const auto& e : c.expect)
      EXPECT_NE(r.out.find(e), std::string::npos) << c.args << " -> " << r.out;
  }
}
