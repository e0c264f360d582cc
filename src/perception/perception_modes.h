// The three perception modes behind the Perception interface, and the factory that picks one
// from configuration data:
//   vision        the full vision-aided 3D dynamic map (paper Sec. III-A)
//   ground_truth  occupancy map from depth + the true moving obstacles in view (ablations, tests)
//   map_only      occupancy map only (ViGO without vision, the EGO baseline)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "perception/camera_view.h"
#include "perception/dynamic_obstacle_filter.h"
#include "perception/dynamic_obstacle_tracker.h"
#include "perception/dynamic_region_cleaner.h"
#include "perception/map_depth_fusion.h"
#include "perception/occupancy_map.h"
#include "perception/perception.h"
#include "perception/udepth_detector.h"

namespace vigo {

enum class PerceptionMode { Vision, GroundTruth, MapOnly };

struct GroundTruthPerceptionConfig {
  CameraViewConfig view;
  double clean_margin_m{0.3};  // freed around each true obstacle: x, y +- (w/2 + m), z to top + m

  static GroundTruthPerceptionConfig fromConfig(const ConfigNode& node);
};

// Everything in configs/perception.yaml.
struct PerceptionConfig {
  PerceptionMode mode{PerceptionMode::Vision};
  OccupancyMapConfig occupancy_map;
  UDepthDetectorConfig udepth_detector;
  MapDepthFusionConfig map_depth_fusion;
  DynamicObstacleTrackerConfig tracker;
  DynamicObstacleFilterConfig dynamic_filter;
  DynamicRegionCleanerConfig region_cleaning;
  GroundTruthPerceptionConfig ground_truth;

  static PerceptionConfig fromConfig(const ConfigNode& node);
};

class MapOnlyPerception : public Perception {
 public:
  MapOnlyPerception(const OccupancyMapConfig& config, const Box3& world_bounds)
      : map_(config, world_bounds) {}
  void processFrame(const PerceptionInput& input) override;
  const StaticMapView& staticMap() const override { return map_; }
  std::vector<DynamicObstacle> dynamicObstacles() const override { return {}; }
  PerceptionDiagnostics diagnostics() const override;
  const OccupancyMap& occupancyMap() const { return map_; }

 private:
  OccupancyMap map_;
};

class GroundTruthPerception : public Perception {
 public:
  GroundTruthPerception(const PerceptionConfig& config, const Box3& world_bounds);
  void processFrame(const PerceptionInput& input) override;
  const StaticMapView& staticMap() const override { return map_; }
  std::vector<DynamicObstacle> dynamicObstacles() const override { return obstacles_; }
  PerceptionDiagnostics diagnostics() const override;
  const OccupancyMap& occupancyMap() const { return map_; }

 private:
  GroundTruthPerceptionConfig cfg_;
  OccupancyMap map_;
  DynamicRegionCleaner cleaner_;
  std::vector<DynamicObstacle> obstacles_;
};

// A fused box of one camera of a rig, with how its proposal lies in that camera's image.
struct RigBox {
  Box3 box;
  ViewCut cut;
  int camera{0};  // 0: the forward camera
};

// Boxes of different cameras whose footprints overlap (or come within `gap_m`) are one object
// that spans two views: each becomes their union, as far from the image's edges as the farther
// of the two. Boxes of one camera are left apart (the detector separated them). Order kept.
inline constexpr double kRigMergeGapM = 0.05;
void mergeAcrossCameras(std::vector<RigBox>& boxes, double gap_m = kRigMergeGapM);

class VisionPerception : public Perception {
 public:
  VisionPerception(const PerceptionConfig& config, const Box3& world_bounds);
  void processFrame(const PerceptionInput& input) override;
  const StaticMapView& staticMap() const override { return map_; }
  std::vector<DynamicObstacle> dynamicObstacles() const override {
    return tracker_.dynamicObstacles();
  }
  std::vector<DynamicObstacle> sideCutMovers() const override { return tracker_.sideCutMovers(); }
  PerceptionDiagnostics diagnostics() const override;

  // Intermediate results of the last frame, for tests, benchmarks and visualisation; the
  // proposals and fused boxes are the forward camera's (the rig's others go to the tracker only).
  const OccupancyMap& occupancyMap() const { return map_; }
  const std::vector<RegionProposal>& lastProposals() const { return proposals_; }
  const std::vector<FusedObstacle>& lastFused() const { return fused_; }
  const DynamicObstacleTracker& tracker() const { return tracker_; }

 private:
  OccupancyMap map_;
  UDepthDetector detector_;
  MapDepthFusion fusion_;
  DynamicObstacleTracker tracker_;
  DynamicRegionCleaner cleaner_;
  std::vector<RegionProposal> proposals_;
  std::vector<FusedObstacle> fused_;

  // Map update, detection and fusion of one camera's frame, appending its boxes to `out`;
  // `keep` stores its proposals and fused boxes as the last frame's. Returns whether the map
  // fused the frame (occupancy_map.update_rate_hz).
  bool detectIn(const DepthFrame& frame, int camera, std::vector<RigBox>* out, bool keep);
};

// `perception_cfg` is the root of configs/perception.yaml (or the `perception:` node of a
// method config); `world_bounds` is the environment's box (the occupancy map's extent).
// Every mode, `none` (perception/null_perception.h) too. An unknown mode or key is a ConfigError.
std::unique_ptr<Perception> makePerception(const ConfigNode& perception_cfg,
                                           const Box3& world_bounds);
std::unique_ptr<Perception> makePerception(const PerceptionConfig& config,
                                           const Box3& world_bounds);

}  // namespace vigo
