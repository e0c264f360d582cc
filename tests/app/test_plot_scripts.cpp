// The plotting scripts: they draw a small database made by `vigo bench` and a hand-written
// sweep, and refuse missing or foreign files with exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kSource = VIGO_SOURCE_DIR;
const std::string kVigo = std::string(VIGO_BINARY_DIR) + "/src/app/vigo";
// Debian's matplotlib is importable from the system interpreter only.
const std::string kPython = "/usr/bin/python3";

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(VIGO_BINARY_DIR) / "test_tmp" / ("plots_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

int exitCode(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int plotBench(const std::string& args) {
  return exitCode(kPython + " " + quoted(kSource + "/tools/plot_bench.py") + " " + args);
}
int plotSweep(const std::string& args) {
  return exitCode(kPython + " " + quoted(kSource + "/tools/plot_sweep.py") + " " + args);
}

void expectPng(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  EXPECT_GT(fs::file_size(p), 1000u) << p;
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG") << p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST(PlotBench, DrawsASmallDatabase) {
  const fs::path dir = tempDir("bench");
  const fs::path db = dir / "tiny.sqlite";
  ASSERT_EQ(exitCode(quoted(kVigo) + " bench " + quoted(kSource + "/tests/data/tiny_suite.yaml") +
                     " --methods straight,straight_silent --runs 1 -q --db " + quoted(db.string())),
            0);
  ASSERT_TRUE(fs::exists(db));
  const fs::path out = dir / "plots";
  ASSERT_EQ(plotBench(quoted(db.string()) + " --out " + quoted(out.string())), 0);
  expectPng(out / "rates_overall.png");
  expectPng(out / "rates_by_env.png");
  expectPng(out / "planner_times.png");
}

TEST(PlotBench, RefusesMissingAndForeignFiles) {
  const fs::path dir = tempDir("bench_bad");
  EXPECT_EQ(plotBench(quoted((dir / "missing.sqlite").string()) + " --out " + quoted(dir.string())),
            2);
  write(dir / "text.sqlite", "this is not a database\n");
  EXPECT_EQ(plotBench(quoted((dir / "text.sqlite").string()) + " --out " + quoted(dir.string())),
            2);
  write(dir / "sweep.json", "{\"parameter\": \"x\"}\n");
  EXPECT_EQ(plotBench(quoted((dir / "sweep.json").string()) + " --out " + quoted(dir.string())), 2);
  EXPECT_FALSE(fs::exists(dir / "rates_overall.png"));
}

TEST(PlotSweep, DrawsAHandWrittenSweep) {
  const fs::path dir = tempDir("sweep");
  write(dir / "sweep.json", R"({
    "parameter": "speed_max",
    "values": [0.5, 1.0, 1.5],
    "tables": [
      {"value": 0.5, "methods": {"vigo": {"success_rate": 0.95, "collision_rate": 0.02, "freeze_rate": 0.03, "episodes": 42},
                                 "ego": {"success_rate": 0.80, "collision_rate": 0.18, "freeze_rate": 0.02, "episodes": 42}}},
      {"value": 1.0, "methods": {"vigo": {"success_rate": 0.92, "collision_rate": 0.03, "freeze_rate": 0.05, "episodes": 42},
                                 "ego": {"success_rate": 0.66, "collision_rate": 0.32, "freeze_rate": 0.02, "episodes": 42}}},
      {"value": 1.5, "methods": {"vigo": {"success_rate": 0.85, "collision_rate": 0.08, "freeze_rate": 0.07, "episodes": 42}}}
    ]
  })");
  ASSERT_EQ(plotSweep(quoted((dir / "sweep.json").string()) + " --out " +
                      quoted((dir / "plots").string())),
            0);
  expectPng(dir / "plots" / "sweep_speed_max.png");
}

TEST(PlotSweep, RefusesBadInput) {
  const fs::path dir = tempDir("sweep_bad");
  const std::string out = " --out " + quoted(dir.string());
  EXPECT_EQ(plotSweep(quoted((dir / "missing.json").string()) + out), 2);
  write(dir / "garbage.json", "not json at all");
  EXPECT_EQ(plotSweep(quoted((dir / "garbage.json").string()) + out), 2);
  write(dir / "keys.json", R"({"parameter": "x", "values": [1]})");
  EXPECT_EQ(plotSweep(quoted((dir / "keys.json").string()) + out), 2);
  write(
      dir / "rate.json",
      R"({"parameter": "x", "values": [1], "tables": [{"value": 1, "methods": {"vigo": {"success_rate": 92.6}}}]})");
  EXPECT_EQ(plotSweep(quoted((dir / "rate.json").string()) + out), 2);
  write(
      dir / "value.json",
      R"({"parameter": "x", "values": [1], "tables": [{"value": 2, "methods": {"vigo": {"success_rate": 0.5}}}]})");
  EXPECT_EQ(plotSweep(quoted((dir / "value.json").string()) + out), 2);
  EXPECT_FALSE(fs::exists(dir / "sweep_x.png"));
}
