// The perception interface of the lockstep loop: one depth frame in, the static map and the
// list of moving obstacles out (paper Sec. III-A).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/depth_image.h"
#include "core/map_view.h"
#include "core/types.h"

namespace vigo {

// Everything perception receives for one frame. `true_moving_obstacles` is the simulator's
// ground truth at frame time; real perception must not use it (only the `ground_truth`
// mode does, for ablations and tests, and the evaluator compares against it).
struct PerceptionInput {
  const DepthFrame* frame{nullptr};
  // The rig's other cameras at the same time (a method's `sensor_rig`); empty for the single
  // camera of every suite. Each carries its own pose.
  std::vector<const DepthFrame*> rig_frames;
  VehicleState state;  // vehicle state at frame time
  std::vector<DynamicObstacle> true_moving_obstacles;
};

// What tools (pictures, the tracking evaluator, the problem recorder) may see of perception
// beyond its outputs; empty for a mode that has none of it. A copy of the last frame's state.
struct PerceptionDiagnostics {
  struct Proposal {
    int u_min{0}, u_max{0}, v_min{0}, v_max{0};  // depth-image pixels, inclusive
    Box3 world_box;
  };
  std::vector<Proposal> proposals;  // the detector's region proposals
  std::vector<Box3> fused;          // their boxes refined by map-depth fusion
  struct Track {
    int id{-1};
    int age{0};     // frames with a detection
    int missed{0};  // consecutive frames without one
    Box3 box;       // filtered centre (x, y); measured z and size
    int votes{0};   // the dynamic votes in the window
    bool dynamic{false};
    bool cut_by_view{false};            // the last detection was cut by the image's side
    std::optional<Box3> last_measured;  // the last measured (fused) box
  };
  std::vector<Track> tracks;  // every track of the tracker, confirmed or not
  // The occupancy map's grid: the corner of voxel (0, 0, 0) and the voxels per axis.
  struct Grid {
    Vec3 origin{Vec3::Zero()};
    Eigen::Vector3i dims{Eigen::Vector3i::Zero()};
  };
  std::optional<Grid> map_grid;
};

class Perception {
 public:
  virtual ~Perception() = default;
  virtual void processFrame(const PerceptionInput& input) = 0;
  // The static occupancy map (valid for the lifetime of this object).
  virtual const StaticMapView& staticMap() const = 0;
  // Confirmed moving obstacles as of the last processed frame.
  virtual std::vector<DynamicObstacle> dynamicObstacles() const = 0;
  // Moving tracks that the view cuts at its side and that are not among dynamicObstacles()
  // (DynamicObstacleTracker::sideCutMovers): candidates, not confirmed obstacles. Empty for
  // perception without a tracker.
  virtual std::vector<DynamicObstacle> sideCutMovers() const { return {}; }
  virtual PerceptionDiagnostics diagnostics() const { return {}; }
};

}  // namespace vigo
