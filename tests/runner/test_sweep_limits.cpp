// What a sweep may ask for: at most kMaxSweepValues values and limits::kMaxRuns runs; past a
// limit the error names the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "runner/sweep.h"

namespace vigo {

namespace {
namespace fs = std::filesystem;

std::string writeSweep(int values, int runs) {
  const fs::path p =
      fs::temp_directory_path() / ("vigo_sweep_limits_" + std::to_string(getpid()) + ".yaml");
  std::ofstream out(p);
  out << "name: s\nsuite: " << VIGO_SOURCE_DIR << "/tests/data/tiny_suite.yaml\nruns: " << runs
      << "\nparameter: obstacle_speed\nvalues: [";
  for (int i = 0; i < values; ++i) out << (i ? ", " : "") << 0.1 * (i + 1);
  out << "]\n";
  return p.string();
}

void expectRefused(const std::string& path, const std::string& key, const std::string& fragment) {
  try {
    loadSweep(path);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(SweepLimits, Values) {
  EXPECT_EQ(loadSweep(writeSweep(kMaxSweepValues, 1)).values.size(), std::size_t(kMaxSweepValues));
  expectRefused(writeSweep(kMaxSweepValues + 1, 1), "values", "at most 100 values");
}

TEST(SweepLimits, Runs) {
  EXPECT_EQ(loadSweep(writeSweep(1, limits::kMaxRuns)).runs, limits::kMaxRuns);
  expectRefused(writeSweep(1, limits::kMaxRuns + 1), "runs", "[1, 1000]");
}

}  // namespace vigo
