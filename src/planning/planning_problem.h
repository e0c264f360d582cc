// Recorded planning problems: what one planning call of an episode saw (the start state it
// planned from, the episode goal, the moving obstacles and a voxel-exact copy of the static
// map), kept so that planners can be timed and compared on the same problems outside the
// simulator. `vigo record-problems` writes them; bench_planning and bench_ego read them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/map_view.h"
#include "core/types.h"
#include "planning/bspline.h"

namespace vigo {

// A frozen static map: one byte of flags per voxel over a regular grid, answering the
// StaticMapView queries exactly as the occupancy map it was copied from (same voxel
// quantisation; outside the grid: occupied and inflated-occupied, not unknown).
class MapSnapshot : public StaticMapView {
 public:
  enum Flag : std::uint8_t { kOccupied = 1, kInflated = 2, kUnknown = 4 };

  MapSnapshot() = default;
  // `flags` has dims.x * dims.y * dims.z entries, x fastest.
  MapSnapshot(const Vec3& origin, double resolution, const Eigen::Vector3i& dims,
              std::vector<std::uint8_t> flags);

  double resolution() const override { return res_; }
  bool isInflatedOccupied(const Vec3& p) const override;
  bool isOccupied(const Vec3& p) const override;
  bool isUnknown(const Vec3& p) const override;
  bool isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const override;

  const Vec3& origin() const { return origin_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  const std::vector<std::uint8_t>& flags() const { return flags_; }
  Vec3 voxelCenter(const Eigen::Vector3i& i) const {
    return origin_ + (i.cast<double>() + Vec3::Constant(0.5)) * res_;
  }

 private:
  // Flags of the voxel containing p, or -1 outside the grid.
  int flagsAt(const Vec3& p) const;

  Vec3 origin_{Vec3::Zero()};
  double res_{0.1};
  Eigen::Vector3i dims_{0, 0, 0};
  std::vector<std::uint8_t> flags_;
};

// Copies any map view voxel by voxel over the given grid (queries at voxel centres).
MapSnapshot snapshotMap(const StaticMapView& view, const Vec3& origin, const Eigen::Vector3i& dims);

struct RecordedProblem {
  // Where it came from.
  std::string env;
  int run{0};
  int goal_index{0};
  double time_s{0.0};
  // What the planner planned from.
  BsplineState start;
  double start_yaw{0.0};
  Vec3 goal{Vec3::Zero()};  // the episode goal (each planner picks its own local goal)
  std::vector<DynamicObstacle> obstacles;
  MapSnapshot map;
  // What the recording planner (ViGO) produced in the episode, so that a replay can be
  // checked against it: success and the control points of the planned trajectory.
  bool recorded_success{false};
  ControlPoints recorded_control_points;
};

struct ProblemSet {
  std::string description;  // suite, method and code version of the recording
  std::vector<RecordedProblem> problems;
};

// Binary file (little-endian, magic "VIGOPROB", version 1; maps run-length encoded).
// Written to a temporary file and renamed, so a failed write never leaves a partial file.
// Errors (std::invalid_argument: bad input, exit code 2) name the file and what was wrong.
void writeProblemSet(const std::string& path, const ProblemSet& set);
ProblemSet readProblemSet(const std::string& path);

// Problems alone in the file's layout, for passing them between processes: decodeProblems
// returns exactly what was encoded (non-finite numbers included), so a set written from
// decoded problems is the same bytes as one written from the originals.
std::string encodeProblems(const std::vector<RecordedProblem>& problems);
std::vector<RecordedProblem> decodeProblems(const std::string& bytes);

}  // namespace vigo
