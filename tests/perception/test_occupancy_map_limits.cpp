// What a map may ask for: at most OccupancyMap::kMaxVoxels voxels (world bounds / resolution),
// a resolution in [0.01, 10] m; past a limit the error names the key.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "core/config.h"
#include "perception/occupancy_map.h"

namespace vigo {

TEST(OccupancyMapLimits, VoxelCount) {
  OccupancyMapConfig c;
  c.resolution_m = 0.1;
  // 2^25 voxels exactly: 512 x 256 x 256 at 0.1 m.
  EXPECT_NO_THROW(OccupancyMap(c, Box3{Vec3::Zero(), Vec3(51.2, 25.6, 25.6)}));
  try {
    OccupancyMap(c, Box3{Vec3::Zero(), Vec3(51.3, 25.6, 25.6)});
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("perception.occupancy_map.resolution_m"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 2^25"), std::string::npos) << e.what();
  }
}

TEST(OccupancyMapLimits, Resolution) {
  const auto parse = [](const std::string& v) {
    return OccupancyMapConfig::fromConfig(parseConfigText("resolution_m: " + v, "map.yaml"));
  };
  EXPECT_EQ(parse("0.01").resolution_m, 0.01);
  EXPECT_EQ(parse("10").resolution_m, 10.0);
  for (const char* bad : {"0.0099", "10.01"}) {
    try {
      parse(bad);
      FAIL() << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "resolution_m") << e.what();
      EXPECT_NE(std::string(e.what()).find("[0.01, 10]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace vigo
