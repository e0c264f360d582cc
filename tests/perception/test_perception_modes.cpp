#include <gtest/gtest.h>

#include "test_support.h"

namespace vigo {
namespace {

ConfigNode withMode(const std::string& mode) {
  YAML::Node n = YAML::Clone(test::shippedPerceptionConfig().yaml());
  n["mode"] = mode;
  return ConfigNode(n, "perception.yaml", "");
}

TEST(PerceptionConfig, ShippedFileLoadsWithTheAuthorsDefaults) {
  const PerceptionConfig c = test::shippedPerceptionStruct();
  EXPECT_EQ(c.mode, PerceptionMode::Vision);
  EXPECT_DOUBLE_EQ(c.occupancy_map.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(c.occupancy_map.p_hit, 0.70);
  EXPECT_DOUBLE_EQ(c.occupancy_map.p_occ, 0.80);
  EXPECT_EQ(c.udepth_detector.min_length_line, 6);
  EXPECT_DOUBLE_EQ(c.dynamic_filter.velocity_threshold_mps, 0.4);
  EXPECT_EQ(c.dynamic_filter.dynamic_thresh, 16);
  EXPECT_DOUBLE_EQ(c.tracker.kf_e_q, 0.002);
  EXPECT_EQ(c.region_cleaning.history_size, 50);
}

TEST(PerceptionConfig, UnknownKeyIsAConfigErrorNamingIt) {
  const ConfigNode c = parseConfigText(
      "mode: vision\noccupancy_map:\n  resolution_m: 0.1\n  p_hitt: 0.7\n", "p.yaml");
  try {
    makePerception(c, test::testWorld());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "occupancy_map.p_hitt");
    EXPECT_EQ(e.line(), 4);
  }
  EXPECT_THROW(
      makePerception(parseConfigText("mode: vision\ntraker: {}\n", "p.yaml"), test::testWorld()),
      ConfigError);
}

TEST(PerceptionConfig, UnknownModeAndBadValuesAreConfigErrors) {
  try {
    makePerception(withMode("lidar"), test::testWorld());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "mode");
    EXPECT_NE(std::string(e.what()).find("lidar"), std::string::npos);
  }
  EXPECT_THROW(makePerception(parseConfigText("occupancy_map: {}\n", "p.yaml"), test::testWorld()),
               ConfigError);
  EXPECT_THROW(
      makePerception(parseConfigText("mode: vision\noccupancy_map: {p_hit: 1.5}\n", "p.yaml"),
                     test::testWorld()),
      ConfigError);
  EXPECT_THROW(
      makePerception(
          parseConfigText("mode: vision\nmap_depth_fusion: {square_footprint: min}\n", "p.yaml"),
          test::testWorld()),
      ConfigError);
}

TEST(PerceptionModes, FactoryBuildsEachMode) {
  EXPECT_NE(
      dynamic_cast<VisionPerception*>(makePerception(withMode("vision"), test::testWorld()).get()),
      nullptr);
  EXPECT_NE(dynamic_cast<GroundTruthPerception*>(
                makePerception(withMode("ground_truth"), test::testWorld()).get()),
            nullptr);
  EXPECT_NE(dynamic_cast<MapOnlyPerception*>(
                makePerception(withMode("map_only"), test::testWorld()).get()),
            nullptr);
}

TEST(PerceptionModes, GroundTruthReturnsTheTrueObstaclesInView) {
  auto p = makePerception(withMode("ground_truth"), test::testWorld());
  DynamicObstacle ahead{3, Vec3(4.0, 0.5, 0.9), Vec3(0, 1, 0), Vec3(0.5, 0.5, 1.8)};
  DynamicObstacle behind{4, Vec3(-1.5, 0.0, 0.9), Vec3(1, 0, 0), Vec3(0.5, 0.5, 1.8)};
  DynamicObstacle far{5, Vec3(9.0, 0.0, 0.9), Vec3(1, 0, 0), Vec3(0.5, 0.5, 1.8)};
  const Box3 person = test::personBox(4.0, 0.5);
  PerceptionInput in;
  in.true_moving_obstacles = {ahead, behind, far};
  for (int i = 0; i < 6; ++i) {
    const DepthFrame f =
        test::renderDepth({person}, test::levelCameraPose(Vec3(0, 0, 1), 0.0), i / 30.0);
    in.frame = &f;
    p->processFrame(in);
  }
  const auto out = p->dynamicObstacles();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 3);
  EXPECT_EQ(out[0].position, ahead.position);
  EXPECT_EQ(out[0].velocity, ahead.velocity);
  EXPECT_EQ(out[0].size, ahead.size);
  // Its voxels were cleaned from the static map.
  EXPECT_FALSE(p->staticMap().isOccupied(Vec3(3.8, 0.5, 1.0)));
  EXPECT_FALSE(p->staticMap().isUnknown(Vec3(2.5, 0.5, 1.0)));
  EXPECT_FALSE(p->staticMap().isOccupied(Vec3(2.5, 0.5, 1.0)));
}

TEST(PerceptionModes, MapOnlyBuildsTheMapAndReportsNoObstacles) {
  auto p = makePerception(withMode("map_only"), test::testWorld());
  const Box3 person = test::personBox(4.0, 0.5);
  PerceptionInput in;
  in.true_moving_obstacles = {DynamicObstacle{1, person.center, Vec3(0, 1, 0), person.size}};
  for (int i = 0; i < 6; ++i) {
    const DepthFrame f =
        test::renderDepth({person}, test::levelCameraPose(Vec3(0, 0, 1), 0.0), i / 30.0);
    in.frame = &f;
    p->processFrame(in);
  }
  EXPECT_TRUE(p->dynamicObstacles().empty());
  EXPECT_TRUE(p->staticMap().isOccupied(Vec3(3.8, 0.5, 1.0)));
}

TEST(CameraView, RangeAndFieldOfView) {
  const Iso3 cam = test::levelCameraPose(Vec3(0, 0, 1), M_PI / 2);  // looking along +y
  CameraViewConfig v;
  EXPECT_TRUE(isInCameraView(Vec3(0, 5, 1), cam, v));
  EXPECT_TRUE(isInCameraView(Vec3(3, 4, 1), cam, v));     // 37 deg off axis, inside +-45
  EXPECT_FALSE(isInCameraView(Vec3(4, 3, 1), cam, v));    // 53 deg
  EXPECT_FALSE(isInCameraView(Vec3(0, 7.5, 1), cam, v));  // beyond 7 m
  EXPECT_FALSE(isInCameraView(Vec3(0, -2, 1), cam, v));   // behind
}

}  // namespace
}  // namespace vigo
