// The static part of the vision-aided 3D dynamic map (paper Sec. III-A): a log-odds occupancy
// voxel grid over a fixed world box, updated by ray casting depth images, inflated by the
// robot size for planning.
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/config.h"
#include "core/depth_image.h"
#include "core/map_view.h"
#include "core/types.h"

namespace vigo {

// Defaults are the authors' committed values (reference notes, section 4); the options of
// ours are off.
struct OccupancyMapConfig {
  double resolution_m{0.1};
  double p_hit{0.70};
  double p_miss{0.35};
  double p_min{0.12};
  double p_max{0.97};
  double p_occ{0.80};
  double depth_min_m{0.5};
  double depth_max_m{5.0};
  double raycast_max_length_m{5.0};
  int depth_filter_margin_px{2};
  int depth_skip_pixel{2};
  // A ray traced back to the camera stops at the first voxel that this many other rays already
  // traversed this frame. The released map stops at 1, which leaves holes in the free space of
  // a static view (about 15% of the free voxels after 5 identical frames with a fixed pixel
  // grid; ~0.6% with cycle_skip_offset); 2 (ours, vigo_plus) keeps most of the saving where
  // rays are dense (near the camera); 4 leaves ~1% holes at ~45% more cost (fixed grid); 0: never.
  int raycast_stop_traversals{1};
  // Ours (not in the released code): the pixel-skip grid moves by one pixel every frame and
  // returns after depth_skip_pixel^2 frames, so that a still camera samples other pixels, and
  // the rays that the early stop cuts short change from frame to frame. With a fixed grid a
  // hovering camera traces the same rays every frame, and the voxels a person leaves that only
  // cut-short rays would cross are never cleared (ghosts in the static map). false: released.
  bool cycle_skip_offset{false};
  // How often the map fuses a depth frame. The released maps (ViGO's occupancy map and
  // EGO-Planner's grid map alike) keep the latest frame and fuse it on a 20 Hz timer, so a 30 Hz
  // camera has every third frame dropped; the detector still sees every frame. Here a frame is
  // fused when a tick of this rate (at t = n / rate) passed since the last fused frame, and it
  // is fused at its own time, up to one frame period sooner than the timer would. Frames of the
  // same time (the cameras of a rig) are fused together. 0: every frame (ours, vigo_plus).
  double update_rate_hz{20.0};
  Vec3 local_update_range_m{5.0, 5.0, 3.0};  // half extents of the update box around the camera
  Vec3 robot_size_m{0.5, 0.5, 0.3};          // inflation: ceil(half size / resolution) voxels
  // Whether the map keeps, per voxel, the time of the last frame whose update left it free
  // after a ray passed through it (lastFreeTime). Not a YAML key: perception turns it on when
  // a stage reads it (the fusion's moved_in_window_s), since it costs a world-sized array.
  bool record_free_times{false};

  static OccupancyMapConfig fromConfig(const ConfigNode& node);
};

// Integer voxel coordinates.
using Index3 = Eigen::Vector3i;

class OccupancyMap : public StaticMapView {
 public:
  // The most voxels one map may have (world bounds / resolution_m on each axis): 32 Mi, about
  // 12 times the largest shipped world at 0.1 m (2.6 M voxels).
  static constexpr double kMaxVoxels = double(1 << 25);

  // Throws std::invalid_argument (bad input) when the world needs more than kMaxVoxels voxels.
  OccupancyMap(const OccupancyMapConfig& config, const Box3& world_bounds);

  // Ray-cast one depth frame into the map: per-frame hit/miss counting, then one log-odds
  // update per touched voxel inside the local update box, then incremental inflation.
  // Returns false, leaving the map as it was, for a frame that update_rate_hz drops.
  bool integrateDepthFrame(const DepthFrame& frame);

  // StaticMapView. Outside the map: occupied and inflated-occupied, not unknown.
  double resolution() const override { return res_; }
  bool isInflatedOccupied(const Vec3& p) const override;
  bool isOccupied(const Vec3& p) const override;
  bool isUnknown(const Vec3& p) const override;
  bool isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const override;
  // Observed and not occupied (outside the map: false).
  bool isFree(const Vec3& p) const;

  // Voxel-level access for map-depth fusion and dynamic-region cleaning.
  const Index3& dims() const { return dims_; }
  const Box3& bounds() const { return bounds_; }
  bool toIndex(const Vec3& p, Index3& idx) const;
  int linear(const Index3& i) const { return (i.z() * dims_.y() + i.y()) * dims_.x() + i.x(); }
  Vec3 voxelCenter(const Index3& i) const {
    return origin_ + (i.cast<double>() + Vec3::Constant(0.5)) * res_;
  }
  bool isOccupiedAt(int linear_index) const { return log_odds_[linear_index] >= occ_log_; }
  // Set an occupied voxel to the minimum log-odds (free); returns true if it was occupied.
  bool clearVoxel(int linear_index);
  // True if the last integrated depth frame had an end point in this voxel (its update this
  // frame was a hit): what the current depth image shows, without the map's memory.
  bool hitInLastFrame(int linear_index) const { return hit_frame_[linear_index] == frame_id_; }
  // With record_free_times: the time of the last fused frame in which a ray passed through
  // this voxel and left it free (observed and below the occupancy threshold); -infinity if
  // that never happened or nothing is recorded. A voxel the current frame hits whose last
  // free time is recent holds something that moved into space the camera saw empty: a static
  // surface is never free (rays end at it), a person walks into free space.
  float lastFreeTime(int linear_index) const {
    return free_time_.empty() ? -std::numeric_limits<float>::infinity() : free_time_[linear_index];
  }
  // Voxel index range [lo, hi] (inclusive) covering a world box, clipped to the map; false if
  // the box misses the map.
  bool indexRange(const Vec3& box_min, const Vec3& box_max, Index3& lo, Index3& hi) const;

  // The ray ends of a row are computed 4 pixels at a time with AVX2 when the CPU has it (the
  // same bits as the scalar code); false forces the scalar code (tests compare the two).
  static void setSimdAllowed(bool allowed);

  // Number of voxels that received a log-odds update in the last frame (for benchmarks).
  std::size_t lastUpdatedVoxelCount() const { return last_updated_; }
  const OccupancyMapConfig& config() const { return cfg_; }

 private:
  // Per-frame counters live in a scratch grid around the camera (rays are at most
  // raycast_max_length long), so the world-sized arrays hold only what persists.
  struct ScratchVoxel {
    // Counts saturate. 2^15 ray ends in one voxel needs voxels far larger than the pixel
    // footprint (at 0.1 m and 0.5 m depth a voxel covers ~1500 sampled pixels).
    static constexpr unsigned kMaxHits = 0x7FFF, kMaxMisses = 0xFFFF;
    std::uint16_t hits : 15 {0};
    std::uint16_t ended : 1 {0};  // a ray already ended here this frame
    std::uint16_t misses{0};
    bool empty() const {
      return hits == 0 && misses == 0;
    }  // not counted this frame (a ray end counts)
  };

  void listVoxel(int scratch_index, int x, int y, int z);
  void traverseRay(const double cam_g[3], const double end_g[3], int x, int y, int z,
                   int scratch_index);
  void applyUpdates();
  void changeInflation(const Index3& g, int delta);

  OccupancyMapConfig cfg_;
  Box3 bounds_;
  Vec3 origin_;  // world position of voxel (0,0,0)'s min corner
  double res_;
  Index3 dims_;
  float hit_log_, miss_log_, min_log_, max_log_, occ_log_, unknown_log_;
  Index3 inflate_;

  std::vector<float> log_odds_;
  std::vector<std::uint16_t> inflation_count_;  // occupied voxels within the robot box
  std::vector<std::uint32_t> hit_frame_;        // frame id of the last hit update (0 = none)
  std::vector<float> free_time_;                // record_free_times: see lastFreeTime (else empty)
  float frame_time_s_{0.0f};                    // the time of the frame being fused

  Index3 scratch_dims_;
  Index3 scratch_origin_;  // world voxel index of scratch (0,0,0) this frame
  int scratch_stride_[3]{1, 1, 1};
  std::vector<ScratchVoxel> scratch_;
  std::vector<std::pair<int, int>> touched_;  // (scratch, world) indices to update this frame
  Index3 update_lo_{Index3::Zero()}, update_hi_{Index3::Zero()};  // local update box, inclusive
  Index3 camera_voxel_{Index3::Zero()};
  std::vector<Vec3> column_dirs_;  // per sampled image column: (u - cx) / fx * rotation x / res
  // Per-row work arrays (kept between frames): the column directions by axis, the row's
  // sampled depths, and every sampled pixel's ray end, voxel and kind.
  std::vector<double> col_x_, col_y_, col_z_;
  std::vector<float> row_depth_;
  std::vector<double> end_x_, end_y_, end_z_;
  std::vector<int> voxel_x_, voxel_y_, voxel_z_;
  std::vector<std::uint8_t> ray_kind_;
  std::uint32_t frame_id_{0};
  std::size_t last_updated_{0};
  // update_rate_hz: the tick and the time of the last fused frame (none yet: NaN).
  double last_tick_{std::numeric_limits<double>::quiet_NaN()};
  double last_fused_time_s_{std::numeric_limits<double>::quiet_NaN()};
};

}  // namespace vigo
