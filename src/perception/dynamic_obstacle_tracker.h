// Tracking of fused obstacle boxes across frames (paper Sec. III-A, third step): data
// association, one constant-velocity Kalman filter per track, track birth and death, and the
// histories that the dynamic filter and the region cleaner read.
#pragma once

#include <deque>
#include <vector>

#include "core/config.h"
#include "core/types.h"
#include "perception/dynamic_obstacle_filter.h"
#include "perception/kalman_filter.h"

namespace vigo {

// Defaults from the ICRA-era tracker (reference notes, section 3.1).
struct DynamicObstacleTrackerConfig {
  double timestep_s{0.033};          // used when frame times give no positive step
  double overlap_threshold{0.3};     // footprint overlap / each footprint area
  double match_distance_m{0.22};     // or centres closer than this
  double kf_e_p{0.3};
  double kf_e_q{0.002};
  double kf_e_r{0.3};
  int avg_velocity_history_size{10};  // reported velocity = mean of the last n filter velocities
  // Velocity observation for the filter. 1 (released code): one-frame difference between the
  // measured centre and the previous filtered position. n > 1 (ours): least-squares slope of
  // the last n measured centres against their frame times. A fused footprint is quantised
  // to map voxels (0.1 m), so a one-frame difference at 30 Hz jumps by ~1.5 m/s; the slope
  // over n frames has ~n^1.5 less noise and lags by (n - 1) / 2 frames.
  int velocity_window{1};
  // Ours: the velocity-consistency gate (turns). The people turn and reverse at once; the
  // filtered velocity and its 10-frame mean then lag by ~0.5 s (in the paper suite about 40%
  // of the velocity error was in the half second after a true velocity change). When the
  // least-squares slope of the last turn_window measured centres differs from the reported
  // velocity by more than turn_gate_mps for turn_frames frames in a row, the filter velocity
  // and the velocity history restart from that slope. turn_window 0: off (released).
  int turn_window{0};
  double turn_gate_mps{1.2};
  int turn_frames{3};
  int history_size{20};               // centre history (continuity filter)
  int box_history_size{50};           // box history (region cleaning)
  // Frames a track survives without a detection (predicted meanwhile). The released code
  // drops a track at its first missed frame (0); one missed frame must not reset the votes.
  int max_missed_frames{2};
  double ground_thickness_m{0.0};     // dynamic boxes stand on the ground: z = h/2 + this
  // Ours (released: 0, 0): corrections of two biases of a fused box, applied to the reported
  // position of a confirmed obstacle only (association, votes and cleaning use the filtered
  // box as before). Both were measured on the paper suite with `track-eval --samples`
  // (results/track_eval.md):
  // - latency_compensation_s: a footprint from the voxels lags behind a walking person (a
  //   voxel the person walks into needs several hits to become occupied, one it leaves several
  //   misses to become free): the reported position is predicted ahead by this time at the
  //   reported velocity (0.03 s for map_depth_fusion.footprint: voxels; a footprint from the
  //   frame's points does not lag).
  // - surface_offset_m: the camera sees only the near side of a person, and the near edge of
  //   the footprint lies in front of that surface (the nearest voxel's outer face, or the
  //   near quantile of the points, spread by stereo noise), while the trimmed extent is a
  //   little smaller than the object: the reported position moves away from the camera by
  //   this distance.
  double latency_compensation_s{0.0};
  double surface_offset_m{0.0};

  static DynamicObstacleTrackerConfig fromConfig(const ConfigNode& node);
};

struct Track {
  int id{-1};
  ConstantVelocityKalmanFilter kf;
  Box3 box;                      // filtered centre (x, y); measured z and size
  std::deque<Vec2> centers;      // measured centres, oldest first
  std::deque<double> center_times;  // their frame times
  std::deque<Vec2> velocities;   // filter velocities, oldest first
  std::deque<Box3> box_history;  // boxes, oldest first
  std::deque<Box3> measured_boxes;  // measured (fused) boxes, oldest first, history_size long
  Vec2 mean_velocity{Vec2::Zero()};
  DynamicVoteState vote;
  int turn_count{0};  // consecutive frames whose recent slope disagrees with the velocity
  int age{0};     // frames with a detection
  int missed{0};  // consecutive frames without one
};

class DynamicObstacleTracker {
 public:
  DynamicObstacleTracker(const DynamicObstacleTrackerConfig& tracker_config,
                         const DynamicObstacleFilterConfig& filter_config);

  // One frame of fused boxes at time `time_s`, seen from `camera_position`; `at_image_border`
  // (optional, one flag per box): the box's proposal is cut by the image's side.
  void update(const std::vector<Box3>& boxes, double time_s,
              const Vec3& camera_position = Vec3::Zero(),
              const std::vector<bool>* at_image_border = nullptr);

  const std::vector<Track>& tracks() const { return tracks_; }
  // Confirmed moving obstacles (position = box centre on the ground plane convention).
  std::vector<DynamicObstacle> dynamicObstacles() const;

  const DynamicObstacleTrackerConfig& config() const { return cfg_; }
  const DynamicObstacleFilter& filter() const { return filter_; }

 private:
  bool associates(const Box3& track_box, const Box3& box) const;
  void push(Track& t, const Box3& measured, double time_s);

  DynamicObstacleTrackerConfig cfg_;
  DynamicObstacleFilter filter_;
  std::vector<Track> tracks_;
  int next_id_{0};
  bool have_time_{false};
  double last_time_s_{0.0};
  Vec2 camera_xy_{Vec2::Zero()};
};

}  // namespace vigo
