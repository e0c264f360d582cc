// The experiment digest stored with every results database covers what defines the episodes:
// a suite's `moving:` override changes it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runner/batch_runner.h"
#include "sim/scenario.h"

namespace vigo {

TEST(ExperimentDigest, ChangesWithTheSuiteMovingOverride) {
  namespace fs = std::filesystem;
  const fs::path src = fs::path(VIGO_SOURCE_DIR) / "scenarios";
  const fs::path dir = fs::temp_directory_path() / ("vigo_digest_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"paper.yaml", "corridor.yaml", "forest.yaml", "hall.yaml"})
    fs::copy_file(src / f, dir / f);
  const std::vector<std::string> settings = {"method settings"};
  const std::string original = experimentDigest(loadSuite((src / "paper.yaml").string()), settings);
  EXPECT_EQ(experimentDigest(loadSuite((dir / "paper.yaml").string()), settings), original);
  std::ofstream(dir / "paper.yaml", std::ios::app)
      << "moving:\n  speed: 0.5\n  turn_rate_rad_s: 0.8\n";
  const std::string overridden =
      experimentDigest(loadSuite((dir / "paper.yaml").string()), settings);
  EXPECT_NE(overridden, original);
  std::ofstream(dir / "paper.yaml", std::ios::app) << "  leg_timing: whole_seconds\n";
  EXPECT_NE(experimentDigest(loadSuite((dir / "paper.yaml").string()), settings), overridden);
  fs::remove_all(dir);
}

}  // namespace vigo
