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

// Defaults from the ICRA-era tracker (reference notes, section 3.1); the options of ours are off.
struct DynamicObstacleTrackerConfig {
  double timestep_s{0.033};       // used when frame times give no positive step
  double overlap_threshold{0.3};  // footprint overlap / each footprint area
  double match_distance_m{0.22};  // or centres closer than this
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
  // Ours: the change detector, a faster test for the same turns that uses the precision of
  // the footprint from depth points. A line is fitted to the centres of the current segment
  // (the detections since the last restart, at most change_base_frames of them, before the
  // last change_frames ones); the residuals of the last change_frames centres against it are
  // fitted by r_j = a + b j (j = 1..change_frames frames after the last fitted one). A turn
  // makes them grow from zero along b, at the frame j0 = -a.b / |b|^2 when the person turned:
  // a turn is detected when |b| / frame step > change_gate_mps, j0 lies between
  // change_time_min_frames and change_time_max_frames, the offset across b is under
  // change_offset_ratio |b| and every residual's part along b is larger than the one before.
  // A footprint that shrinks or grows (a person half hidden, leaving the view, merging) moves
  // the centre in a step (a large offset, no growth) or without a common direction, and so
  // does not count; neither does any change while the footprint's size (x or y) of the last
  // change_frames + 1 detections differs by more than size_tolerance_m from the median size
  // of the segment's earlier ones. On a detection the velocity restarts from the slope of the
  // last change_frames centres through the fitted line's point at the change time (the
  // knot), and a new segment starts. change_frames 0: off. The segment needs
  // change_min_base_frames fitted centres first.
  int change_frames{0};
  double change_gate_mps{1.0};
  double change_offset_ratio{0.3};
  int change_base_frames{12};
  int change_min_base_frames{5};
  double change_time_min_frames{-0.5};
  double change_time_max_frames{1.0};
  // Ours: the reported velocity (the obstacle's velocity given to the planner and to the
  // evaluation) holds its last value while the measured footprint's size (x or y) differs by
  // more than size_tolerance_m from the median of the previous size_window ones: such a
  // centre moves with the visible part of the person, not with the person. It resumes once
  // the size is steady again (a lasting change becomes the median within size_window / 2
  // frames) or at a restart of the velocity. The filter, the votes and the histories are
  // unchanged. size_window 0: off.
  double size_tolerance_m{0.05};
  int size_window{0};
  int history_size{20};      // centre history (continuity filter)
  int box_history_size{50};  // box history (region cleaning)
  // Frames a track survives without a detection (predicted meanwhile). The released code
  // drops a track at its first missed frame (0); ours (vigo_plus: 2): one missed frame must not
  // reset the votes.
  int max_missed_frames{0};
  // Ours: re-acquisition of a moving track. A track that dies while it is dynamic or
  // provisional (a person that walked behind a pillar or out of the view) is kept, unseen
  // and not reported, for reacquire_s seconds. A new box that is person-shaped and lies within
  // match_distance_m + reacquire_speed_mps * (time unseen) of where the track would have
  // walked at its last velocity resumes that track (nearest first) instead of starting a new
  // one at rest: it keeps its identity, its filter, its velocity and its votes, so the person
  // is a moving obstacle again at the first frame it reappears, where a new track needs ~0.5 s
  // of votes. reacquire_speed_mps bounds how far a person walks off its last velocity while
  // unseen (walking speed). 0: a dead track is gone (released). Measured and not kept in
  // vigo_plus: 3 s scored 371 of 420 on crowd.yaml against 373 without (377 against 381 with
  // the look toward remembered people); the planner's obstacle memory already carries a lost
  // person over the gap, and a track resumed from the wrong box costs more than it gains.
  double reacquire_s{0.0};
  double reacquire_speed_mps{1.5};
  // Ours: the velocity of a provisional report (DynamicObstacleFilterConfig::provisional_votes)
  // is the least-squares slope of the measured centres since the last restart of the change
  // detector's segment (a turn), not of the whole centre history. A person who turns (the
  // crowd's people walk back and forth) is otherwise reported, for up to history_size frames,
  // at a blend of the old and the new motion, which points back along the old heading; if the
  // report then lapses, the planner's obstacle memory coasts it that wrong way. false: the
  // whole history (as first built). Measured and not kept in vigo_plus: crowd.yaml 378 of 420
  // against 381 (results/vigo_plus.md).
  bool provisional_segment_slope{false};
  // Ours (0: off): the speed the filter's first-layer vote compares with its threshold is the
  // larger of the mean filter speed (released) and the speed of the least-squares slope of
  // the last vote_slope_frames measured centres. The mean of avg_velocity_history_size filter
  // velocities lags behind a filter settled at rest: a person who starts to walk after
  // standing (the authors' people turn in place for seconds at each end of their walks)
  // reaches 0.4 m/s 0.35 s after a start at 0.5 m/s, while its centre is measured within 2 cm
  // (paper.yaml corridor run 106 goal 7: three "moving" frames before the view cut the person,
  // one short of the provisional report). The slope of 6 centres reaches it after about 4
  // frames; a static object's 1 cm jitter gives it about 0.07 m/s. Only the vote reads it; the
  // reported velocity is unchanged.
  int vote_slope_frames{0};
  // Ours (0: off): this many detections after a restart of the velocity (the turn gate or the
  // change detector), the velocity is restarted once more, from the least-squares slope of the
  // centres measured since the restart (its own and the ones after it). The first restart's
  // estimate comes from centres that straddle the turn, and the filter and the mean of its
  // velocities start from it: a person who turned back at once at 1.4 m/s was reported at
  // about 0.1 m/s at the restart and reached 1.2 m/s 0.4 s later (crowd.yaml corridor goal 5
  // run 12, the rig: the drone crossed behind the person, who came back), while its measured
  // centres showed the new motion from the first frames after the turn. Measured and not kept
  // in vigo_plus: 2 flew 381 of crowd.yaml's 420 against 384 (results/vigo_plus.md).
  int restart_slope_frames{0};
  // Ours (off): a reported obstacle has the largest size (x, y and z each) of its measured
  // boxes (history_size long), not the last one's. A person does not shrink, but its box does
  // when it comes so near that the view cuts it, which is when its size matters most.
  // Measured and not kept in vigo_plus: crowd.yaml 377 of 420 against 381 (results/vigo_plus.md).
  bool report_largest_size{false};
  // Ours (off): a track once reported to the planner (confirmed or provisional) stays
  // reported while the tracker keeps it, at its measured position and its velocity (the
  // filter's once confirmed, else the slope of its centres), instead of dropping out of the
  // list when a vote fails. A person seen close up or at the view's side fails a shape or
  // edge test now and then; each lapse hands the planner's obstacle memory a coasting guess
  // in place of a track the tracker still follows frame by frame. Measured and not kept in
  // vigo_plus: crowd.yaml 372 of 420 against 381 (`lost` 14 -> 22; results/vigo_plus.md).
  bool sticky_report{false};
  double ground_thickness_m{0.0};  // dynamic boxes stand on the ground: z = h/2 + this
  // Ours (released: none): corrections of two biases of a fused box, both measured on the
  // paper suite with `track-eval --samples` (results/track_eval.md):
  // - latency_compensation_s: a footprint from the voxels lags behind a walking person (a
  //   voxel the person walks into needs several hits to become occupied, one it leaves several
  //   misses to become free): the reported position of a confirmed obstacle is predicted ahead
  //   by this time at the reported velocity (0.03 s for map_depth_fusion.footprint: voxels; a
  //   footprint from the frame's points does not lag). Association, votes and cleaning use the
  //   filtered box.
  // - surface_offset_m + surface_offset_per_m2 * d^2: the camera sees only the near side of an
  //   object, and the near edge of its footprint lies in front of that surface (the near
  //   quantile of the points, spread by stereo noise, which grows with the squared distance
  //   d; or the nearest voxel's outer face). Every measured centre moves away from the camera
  //   by this offset at its horizontal distance d before it enters the tracker. A constant
  //   offset leaves the velocity biased whenever the distance changes (the drone flying
  //   towards a person sees the centre recede as the bias shrinks); this one does not. The
  //   box history (region cleaning) keeps the boxes where they were seen: the voxels to clear
  //   were made by the same points, in front of the surface.
  double latency_compensation_s{0.0};
  double surface_offset_m{0.0};
  double surface_offset_per_m2{0.0};

  static DynamicObstacleTrackerConfig fromConfig(const ConfigNode& node);
};

struct Track {
  int id{-1};
  ConstantVelocityKalmanFilter kf;
  Box3 box;                         // filtered centre (x, y); measured z and size
  std::deque<Vec2> centers;         // measured centres, oldest first
  std::deque<double> center_times;  // their frame times
  std::deque<Vec2> velocities;      // filter velocities, oldest first
  std::deque<Box3> box_history;     // boxes as seen (without the surface offset), oldest first
  std::deque<Box3> measured_boxes;  // measured (fused) boxes, oldest first, history_size long
  Vec2 mean_velocity{Vec2::Zero()};
  Vec2 reported_velocity{Vec2::Zero()};  // mean_velocity, held while the footprint's size jumps
  DynamicVoteState vote;
  int turn_count{0};          // consecutive frames whose recent slope disagrees with the velocity
  int segment_frames{0};      // detections since the last restart of the change detector's segment
  int restarts{0};            // velocity restarts by the turn gate or the change detector
  int since_restart{-1};      // detections since the last velocity restart (-1: none, or re-seeded)
  bool cut_by_view{false};    // the last detection's proposal was cut by the image's side
  int age{0};                 // frames with a detection
  int missed{0};              // consecutive frames without one
  double lost_s{0.0};         // time of the frame it died in (a lost track, reacquire_s)
  int reacquired{0};          // times a re-acquisition resumed this track
  bool reported_once{false};  // ever confirmed or provisional (sticky_report)
  bool confirmed_once{false};  // ever confirmed (sticky_report)
};

class DynamicObstacleTracker {
 public:
  DynamicObstacleTracker(const DynamicObstacleTrackerConfig& tracker_config,
                         const DynamicObstacleFilterConfig& filter_config);
  // The speed the filter's first-layer vote reads for track t (vote_slope_frames).
  double lastVoteSpeed(const Track& t) const;

  // One frame of fused boxes at time `time_s`, seen from `camera_position` (the surface offset
  // is measured from it); `cuts` (optional, one per box): how far each box's proposal lies
  // from the image's edges.
  void update(const std::vector<Box3>& boxes, double time_s,
              const Vec3& camera_position = Vec3::Zero(),
              const std::vector<ViewCut>* cuts = nullptr);

  const std::vector<Track>& tracks() const { return tracks_; }
  // Confirmed moving obstacles, and the provisional ones (DynamicObstacleFilterConfig::
  // provisional_votes) (position = box centre on the ground plane convention).
  std::vector<DynamicObstacle> dynamicObstacles() const;
  // Ours: the moving tracks that the view cuts at its side and that are not reported (neither
  // confirmed nor provisional): seen in this frame, at least kSideCutMinAge frames old, with a
  // mean speed above the filter's velocity threshold. Such a track is what a person at the
  // edge of the view looks like (its box a sliver, cut by the image's side, so it fails the
  // person-shape test and the border gate), and also what the sliding visible part of a wall
  // or shelf looks like. Position: the box centre; velocity: the mean velocity.
  static constexpr int kSideCutMinAge = 3;
  std::vector<DynamicObstacle> sideCutMovers() const;

  const DynamicObstacleTrackerConfig& config() const { return cfg_; }
  const DynamicObstacleFilter& filter() const { return filter_; }

 private:
  bool associates(const Box3& track_box, const Box3& box) const;
  void push(Track& t, const Box3& measured, double time_s, const Vec2& offset);
  bool detectChange(const Track& t, Vec2* velocity) const;
  bool sizeJumped(const Track& t) const;
  // The velocity estimate (filter state, the history of its velocities, their mean) set to v.
  void seedVelocity(Track& t, const Vec2& v) const;
  // seedVelocity, counted as a restart (Track::restarts, Track::since_restart).
  void restartVelocity(Track& t, const Vec2& v) const;
  // The update of a track matched to a measured box (offset: its surface offset), after the
  // filter's prediction to this frame.
  void updateMatched(Track& t, const Box3& m, double time_s, double dt, const Vec2& prev,
                     const Vec2& offset, const ViewCut& cut);
  // Unused boxes that resume a lost moving track (reacquire_s); marks them used.
  void reacquire(const std::vector<Box3>& boxes, double time_s, const std::vector<Vec2>& offsets,
                 const std::vector<ViewCut>& cuts, std::vector<bool>& box_used,
                 std::vector<Track>& kept);

  DynamicObstacleTrackerConfig cfg_;
  DynamicObstacleFilter filter_;
  std::vector<Track> tracks_;
  std::vector<Track> lost_;  // dead moving tracks that a new box may resume (reacquire_s)
  int next_id_{0};
  bool have_time_{false};
  double last_time_s_{0.0};
  Vec2 camera_xy_{Vec2::Zero()};
};

}  // namespace vigo
