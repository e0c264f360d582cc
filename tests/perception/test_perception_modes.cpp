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

// Every value of the struct's defaults is the one configs/perception.yaml states (the YAML
// file is the statement of the perception; the defaults only repeat it, so they must agree).
TEST(PerceptionConfig, StructDefaultsArePerceptionYaml) {
  const PerceptionConfig y = test::shippedPerceptionStruct();
  const PerceptionConfig d;
#define PERCEPTION_EXPECT_DEFAULT(field) EXPECT_TRUE(d.field == y.field) << #field
  PERCEPTION_EXPECT_DEFAULT(mode);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.resolution_m);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.p_hit);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.p_miss);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.p_min);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.p_max);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.p_occ);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.depth_min_m);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.depth_max_m);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.raycast_max_length_m);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.depth_filter_margin_px);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.depth_skip_pixel);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.raycast_stop_traversals);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.cycle_skip_offset);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.update_rate_hz);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.local_update_range_m);
  PERCEPTION_EXPECT_DEFAULT(occupancy_map.robot_size_m);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.row_downsample);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.column_downsample);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.min_dist_m);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.max_dist_m);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.threshold_point);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.threshold_line);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.min_length_line);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.min_box_area);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.blur_kernel_cols);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.blur_kernel_bins);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.blur_sigma);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.depth_continuity_px);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.far_depth_factor);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.drop_ground);
  PERCEPTION_EXPECT_DEFAULT(udepth_detector.ground_height_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.raw_box_width_limit_upper_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.raw_box_height_limit_upper_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.raw_box_height_clamp_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.inflate_coefficient);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.map_refine_floor_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.square_footprint_max);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.voxels);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.hull_through_centres);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.column_min_fraction);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.split_components);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.component_gap_voxels);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.footprint_from_points);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.point_skip_px);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.point_margin_m);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.point_trim_fraction);
  PERCEPTION_EXPECT_DEFAULT(map_depth_fusion.point_min_count);
  PERCEPTION_EXPECT_DEFAULT(tracker.timestep_s);
  PERCEPTION_EXPECT_DEFAULT(tracker.overlap_threshold);
  PERCEPTION_EXPECT_DEFAULT(tracker.match_distance_m);
  PERCEPTION_EXPECT_DEFAULT(tracker.kf_e_p);
  PERCEPTION_EXPECT_DEFAULT(tracker.kf_e_q);
  PERCEPTION_EXPECT_DEFAULT(tracker.kf_e_r);
  PERCEPTION_EXPECT_DEFAULT(tracker.avg_velocity_history_size);
  PERCEPTION_EXPECT_DEFAULT(tracker.velocity_window);
  PERCEPTION_EXPECT_DEFAULT(tracker.turn_window);
  PERCEPTION_EXPECT_DEFAULT(tracker.turn_gate_mps);
  PERCEPTION_EXPECT_DEFAULT(tracker.turn_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_gate_mps);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_offset_ratio);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_base_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_min_base_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_time_min_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.change_time_max_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.size_tolerance_m);
  PERCEPTION_EXPECT_DEFAULT(tracker.size_window);
  PERCEPTION_EXPECT_DEFAULT(tracker.history_size);
  PERCEPTION_EXPECT_DEFAULT(tracker.box_history_size);
  PERCEPTION_EXPECT_DEFAULT(tracker.max_missed_frames);
  PERCEPTION_EXPECT_DEFAULT(tracker.ground_thickness_m);
  PERCEPTION_EXPECT_DEFAULT(tracker.latency_compensation_s);
  PERCEPTION_EXPECT_DEFAULT(tracker.surface_offset_m);
  PERCEPTION_EXPECT_DEFAULT(tracker.surface_offset_per_m2);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.velocity_threshold_mps);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.continuity_thresh);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.continuity_filter_history_size);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.continuity_filter_interval);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.vote_history_size);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.dynamic_thresh);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.static_thresh);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.min_votes_dynamic);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.provisional_votes);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.provisional_ignores_border);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.edge_consistency_thresh);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.edge_consistency_frames);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.edge_consistency_min_frames);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.image_border_px);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.size_ratio_lower);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.size_ratio_upper);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.fused_box_width_limit_lower_m);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.fused_box_width_limit_upper_m);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.height_limit_lower_m);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.height_limit_upper_m);
  PERCEPTION_EXPECT_DEFAULT(dynamic_filter.lowest_point_limit_m);
  PERCEPTION_EXPECT_DEFAULT(region_cleaning.history_size);
  PERCEPTION_EXPECT_DEFAULT(region_cleaning.history_skip);
  PERCEPTION_EXPECT_DEFAULT(region_cleaning.inflate_coefficient);
  PERCEPTION_EXPECT_DEFAULT(region_cleaning.extra_height_m);
  PERCEPTION_EXPECT_DEFAULT(region_cleaning.min_step_m);
  PERCEPTION_EXPECT_DEFAULT(ground_truth.view.range_m);
  PERCEPTION_EXPECT_DEFAULT(ground_truth.view.fov_rad);
  PERCEPTION_EXPECT_DEFAULT(ground_truth.clean_margin_m);
#undef PERCEPTION_EXPECT_DEFAULT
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
