// Dynamic obstacle filtering (paper Sec. III-A, third step): which tracks are moving. A track
// votes "dynamic" when its mean speed clears a threshold, its motion is continuous (the
// continuity filter rejects the back-and-forth shaking that detection noise gives static
// objects) and its box is person-shaped; the decision is a vote over recent frames.
#pragma once

#include <algorithm>
#include <deque>

#include "core/config.h"
#include "core/types.h"

namespace vigo {

// Defaults from the ICRA-era firstLayerDetect / secondLayerDetect (reference notes, 3.1).
struct DynamicObstacleFilterConfig {
  double velocity_threshold_mps{0.4};
  double continuity_thresh{0.8};
  int continuity_filter_history_size{20};
  int continuity_filter_interval{10};
  int vote_history_size{20};
  int dynamic_thresh{16};
  int static_thresh{4};
  // Ours: a track is not called dynamic before it has this many votes. The released vote
  // takes the latest vote while the history is short, so a track is confirmed ~6 frames
  // after birth, while its velocity (a new track starts at rest, and the filter and the
  // 10-frame mean take ~0.5 s to converge) is still a fraction of the true one.
  int min_votes_dynamic{1};
  // Ours: the early report to the planner. A track that is not (yet) confirmed but whose last
  // provisional_votes votes are all "dynamic" is given to the planner as a moving obstacle
  // (DynamicVoteState::provisional) while confirmation waits for min_votes_dynamic votes. The
  // two decisions differ in what a mistake costs: a confirmed track's voxels are cleared from
  // the map, so a static object called dynamic vanishes from it; a provisional one stays in
  // the map and is only avoided as moving too, so a mistake costs a detour. A person running
  // across the view is avoided at its predicted motion from the first consistent frames. 0:
  // off (the planner gets confirmed tracks only).
  int provisional_votes{0};
  // Ours: the provisional report does not apply the image_border_px gate. A person walking
  // into the view is cut by the image's side for its first frames, exactly when an early
  // report matters; the gate exists to keep the sliding visible part of a long static object
  // out of the map cleaning, which a provisional report does not touch.
  bool provisional_ignores_border{false};
  // Ours: hysteresis of the provisional report. Once reported, a track stays provisional until
  // its last provisional_hold_votes (loose) votes are all "not moving", instead of lapsing at
  // the first one. A person seen close up fails a single frame's gate now and then (a shape
  // or edge test of a box the view or an occluder cuts), and each lapse hands the planner's
  // obstacle memory a coasting guess in place of a measured track. 0: off (lapses at once).
  // Measured and not kept in vigo_plus: 3 votes scored 375 of 420 on crowd.yaml against 381
  // (results/vigo_plus.md).
  int provisional_hold_votes{0};
  // Ours: the edge-consistency gate. A box that grows or shrinks at one side (a static object
  // coming into view, the visible part of a long shelf or wall sliding with the camera, the
  // square footprint growing away from the camera) has a moving centre but one fixed edge; a
  // moving object moves both edges. Per horizontal axis, the motion both edges share (same
  // sign: the smaller displacement; else none) between the newest measured box and the one
  // edge_consistency_frames before it (fewer while the track is young, but at least
  // edge_consistency_min_frames; a younger track passes), as a fraction of the centre's
  // motion, must reach edge_consistency_thresh for a "dynamic" vote. 0 disables (released).
  double edge_consistency_thresh{0.0};
  int edge_consistency_frames{10};
  int edge_consistency_min_frames{3};
  // Ours: a box whose depth-image proposal reaches within this many pixels of the image's
  // left or right edge votes "static" (the released code's field-of-view margin, whose test
  // was inverted there). The view cuts such an object: its visible part, a shelf's end or a
  // person half in view, moves with the camera, not with the object. 0 disables.
  int image_border_px{0};
  // Ours: the shape test of a box that the view cuts at the top or the bottom. A person near
  // the camera is taller than the vertical field of view at its distance (+-32 deg: 1.2 m at
  // 1 m), so its box is too short and does not reach the ground, and the released test calls
  // it not person-shaped exactly while it walks up to the drone. A box whose depth-image
  // proposal reaches within this many pixels of the image's top or bottom has a height that
  // is only a lower bound and, cut at the bottom, an unknown lowest point: it fails only the
  // bounds that the hidden part cannot mend (too tall, too wide, too thin). 0: every box takes
  // the whole test (released). The same relief for a box cut at a side (its widths as lower
  // bounds) was measured and left out (crowd.yaml, vigo_plus: 361 of 420 against 373 with the
  // top and bottom only), probably because the sliding visible part of a static object at the
  // image's side then passes the provisional report, which skips the border gate.
  int view_cut_margin_px{0};
  // Ours: the same relief for a box cut at the image's left or right side (within
  // view_cut_margin_px): its widths are lower bounds, so it fails only the bounds its hidden
  // part cannot mend (too wide, too tall, too short while uncut at the top and bottom). A
  // person walking into the view from beyond its side is a sliver of 0.1-0.2 m for its first
  // frames. false: the widths take the whole test. Measured and not kept in vigo_plus: 366 of
  // 420 on crowd.yaml against 381; it reports the slivers of walls too (results/vigo_plus.md).
  bool view_cut_sides{false};
  // Ours: the moved-in evidence as a witness of motion where the shape test cannot see a
  // person. A box whose moved-in fraction (ViewCut::moved_in, measured by the fusion when
  // map_depth_fusion.moved_in_window_s is set) reaches moved_in_min_fraction stands where the
  // camera saw free space a moment ago, which a static object never does. With relief
  // "sides", such a box cut at the image's left or right side takes the side relief of
  // view_cut_sides (its widths are lower bounds): the sliver of a person walking into the
  // view passes, the sliver of a wall at the view's side does not (it never stood in free
  // space). With "shape", such a box needs no person shape at all. 0: off. Measured and not
  // kept in vigo_plus: crowd runs 0-59, 1119 (sides) and 1118 (shape) of 1260 against 1125;
  // fewer people seen and never reported, more reported early and then hit
  // (results/vigo_plus.md).
  enum class MovedInRelief { Sides, Shape };
  double moved_in_min_fraction{0.0};
  MovedInRelief moved_in_relief{MovedInRelief::Sides};
  // Person-shape test (metres).
  double size_ratio_lower{0.2};  // width / height and length / height
  double size_ratio_upper{0.7};
  double fused_box_width_limit_lower_m{0.4};  // not both widths below
  double fused_box_width_limit_upper_m{1.2};  // not both widths above
  double height_limit_lower_m{1.3};
  double height_limit_upper_m{2.0};
  double lowest_point_limit_m{0.2};  // the box must reach down to the ground

  static DynamicObstacleFilterConfig fromConfig(const ConfigNode& node);
};

// How far a box's depth-image proposal lies from each image edge, in pixels (0: it touches the
// edge). The default is a box well inside the view.
struct ViewCut {
  static constexpr int kInside = 1 << 20;
  int left{kInside}, right{kInside}, top{kInside}, bottom{kInside};
  // Not a cut, but carried with it from the fusion to the filter: the box's moved-in
  // evidence (MapDepthFusionConfig::moved_in_window_s, FusedObstacle::movedInFraction).
  // Negative: not measured.
  double moved_in{-1.0};
  // Neither a cut by the image: an occluder borders the box on that side
  // (MapDepthFusionConfig::occluder_jump_m), so its widths are only lower bounds.
  bool occluded_left{false};
  bool occluded_right{false};
};

// What the filter reads and writes in a track.
struct DynamicVoteState {
  std::deque<int> votes;
  bool force_dynamic{false};
  bool dynamic{false};
  bool provisional{false};      // not confirmed, but reported to the planner (provisional_votes)
  std::deque<int> loose_votes;  // the votes without the image-border gate (provisional only)
};

class DynamicObstacleFilter {
 public:
  explicit DynamicObstacleFilter(const DynamicObstacleFilterConfig& config) : cfg_(config) {}

  // Mean cosine between consecutive displacement vectors over the centre history (oldest
  // first); returns the threshold itself while the history is short (passes, as released).
  double continuity(const std::deque<Vec2>& centers) const;
  // `cut`: where the view cuts the box (see view_cut_margin_px).
  bool isPersonShaped(const Box3& box, const ViewCut& cut = {}) const;
  // The box's moved-in evidence clears moved_in_min_fraction (false when off or not measured).
  bool movedIn(const ViewCut& cut) const {
    return cfg_.moved_in_min_fraction > 0.0 && cut.moved_in >= cfg_.moved_in_min_fraction;
  }
  // The box's proposal is cut by the image's side (image_border_px): it votes static.
  bool atImageBorder(const ViewCut& cut) const {
    return cfg_.image_border_px > 0 && std::min(cut.left, cut.right) < cfg_.image_border_px;
  }
  // Shared edge motion / centre motion over the measured boxes (oldest first), in [0, 1];
  // 1 while fewer than edge_consistency_min_frames + 1 boxes are stored.
  double edgeConsistency(const std::deque<Box3>& measured_boxes) const;
  // One frame: first-layer vote, then the vote over the recent history. `measured_boxes`
  // (the track's measured boxes, oldest first) feeds the edge-consistency gate; null skips it.
  // `cut`: where the view cuts the box's proposal (image_border_px, view_cut_margin_px).
  void classify(double mean_speed_mps, const std::deque<Vec2>& centers, const Box3& box,
                DynamicVoteState& state, const std::deque<Box3>* measured_boxes = nullptr,
                const ViewCut& cut = {}) const;

  const DynamicObstacleFilterConfig& config() const { return cfg_; }

 private:
  DynamicObstacleFilterConfig cfg_;
};

}  // namespace vigo
