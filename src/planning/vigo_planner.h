// ViGO navigation (paper Sec. III-B to III-E): every replanning period a straight initial path
// from the current state toward a local goal (on the straight way to the episode goal, at most
// max_path_length away) is fitted with a uniform cubic B-spline and optimised by the
// iterative re-guide optimizer against the static map (guide points) and the moving
// obstacles (receding-horizon distance field). Replans at once when the current trajectory
// is found in collision; on failure keeps the previous trajectory while it is collision-free,
// else tries an escape (local goals away from the predicted cones; ours, not in the paper:
// the released code holds, and holding in front of an approaching person collides), else
// reports no setpoint (the loop holds) and tries again every period.
#pragma once

#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "planning/bspline.h"
#include "planning/planner.h"
#include "planning/reguide_optimizer.h"
#include "planning/view_history.h"
#include "planning/yaw_profile.h"

namespace vigo {

// How much clearer than holding a contingency must be predicted (VigoPlannerConfig::
// contingency_clearance_m), so that noise in the predictions does not set the drone moving.
inline constexpr double kContingencyGainM = 0.1;
// escape_retreat_m: the spacing along the flown path of the positions the way back heads for.
inline constexpr double kRetreatSampleM = 0.5;
// threat_look_deg: how often the planner marks where the camera looks (about its frame rate).
inline constexpr double kViewMarkPeriodS = 1.0 / 30.0;

// Defaults are the paper's method as configs/vigo.yaml states it; the options of ours
// (escape, obstacle memory, fallback path, yaw along the travel direction) are off.
struct VigoPlannerConfig {
  // Limits shared by every method.
  double v_max_mps{1.5};
  double a_max_mps2{2.0};
  // Navigation.
  double replan_period_s{0.1};
  double max_path_length_m{7.0};
  double flight_height_m{1.0};
  double cruise_speed_mps{1.4};           // speed of the initial straight path
  double profile_acceleration_mps2{1.8};  // its speed-up / slow-down
  double knot_interval_s{0.2};
  int min_path_samples{5};
  double min_plan_distance_m{0.05};  // closer than this to the goal at rest: hover
  double max_tracking_error_m{0.5};  // beyond: start from odometry, not the trajectory
  double yaw_rate_max_radps{1.5};
  double yaw_step_s{0.02};
  double yaw_min_speed_mps{0.2};          // below: keep the heading
  double trajectory_sample_step_s{0.05};  // currentTrajectory() spacing
  // Escape on failure (ours, not in the paper; see VigoPlanner::escape): when the re-guide
  // optimizer fails while a moving obstacle is near, try local goals this far away in
  // escape_directions directions, best predicted clearance first, at most escape_attempts
  // optimizer calls. 0 directions: off (hold position as the released code does).
  int escape_directions{0};
  double escape_distance_m{1.5};
  int escape_attempts{3};
  // Escape directions at most this far from the current heading (ours): the camera looks
  // along the heading, so a person behind or beside the drone is not in the obstacle list and
  // a candidate there only looks clear. 180: every direction.
  double escape_max_bearing_deg{180.0};
  // Ours (vigo_plus): escapes through seen space first. An escape candidate whose straight way from
  // the drone to its local goal crosses a voxel the map has never observed (isUnknown) is
  // tried only after every candidate whose way the camera has seen, each group best
  // predicted clearance first. The map counts unknown space as free, and an escape beside
  // the view (vigo_plus turns up to 100 deg off the heading, the camera sees +-39.6 deg) is
  // flown at cruise speed toward obstacles nobody has seen yet.
  bool escape_seen_first{false};
  // Ours (off): an escape is flown facing its way. The look and the keep in view do not turn
  // the heading along an escape: it goes up to escape_max_bearing_deg off the heading, and
  // the keep would hold the camera on the person it flees while the way into space the view
  // has not seen stays unseen.
  bool escape_looks_ahead{false};
  // Ours (vigo_plus): the same, only for an escape whose straight way crosses space the map has
  // never observed (the escape_seen_first test). With the people known beside and behind the
  // drone (true people within +-90 deg, or a rig), most contacts left in crowd.yaml were
  // escapes into walls nobody had seen: corridor goal 7, an escape 60 deg off the heading at
  // cruise speed while the keep held the camera on the people, its static check passing
  // until 0.02 s before the contact. Facing the way lets the map see the wall in time; an
  // escape through seen space keeps the camera on the people it flees. Kept in vigo_plus by
  // fresh runs: crowd.yaml runs 500-539 and paper.yaml runs 300-339, 1564 of 1680 against 1558
  // (results/vigo_plus.md).
  bool unseen_escape_looks_ahead{false};
  // Ours (off): the same for every plan. While a new plan's first kUnseenPlanCheckS crosses space
  // the map has never observed, the look and the keep do not turn the heading from the travel
  // direction. Found with field_shape frustum, whose plans swerve beside a walker (crowd.yaml
  // corridor goal 5 run 17: 48 deg right, into never-observed space by the right wall, while
  // the keep held the camera 70 deg left, on the person).
  bool unseen_plan_looks_ahead{false};
  static constexpr double kUnseenPlanCheckS = 1.0;
  // Contingency instead of a hold (ours): when no escape passes the checks and holding where
  // the drone is would come within this predicted clearance of a moving obstacle (over the
  // prediction horizon, time-aligned), fly the escape attempt whose last optimizer pass is
  // statically collision-free and predicted clearest, if it is clearer than the hold by
  // kContingencyGainM. It violates only the dynamic safety margin, which holding violates
  // more. 0: off (hold). Measured and not kept in vigo_plus: crowd.yaml 381 of 420 with 0.8
  // against 381 (with the rig 395 against 393; results/vigo_plus.md).
  double contingency_clearance_m{0.0};
  // Escape when stuck (ours, vigo_plus): when every replan has failed for this long while the
  // drone has nothing left to fly (no trajectory, or at rest at the end of the last one), it
  // escapes even with no moving obstacle near, once per stuck_escape_s at rest. The released
  // planner (and the escape above) would hover there for good: it keeps the finished
  // trajectory, which is collision-free. Found in every time-limit freeze of vigo_plus: the
  // drone rested short of its goal for 35 s, each replan failing on remains of a person in the
  // map (voxels below and above the close view, which the camera cannot clear from there).
  // A stuck escape ranks its candidates by the ways the camera has seen (escape_seen_first),
  // then by whether the straight way keeps stuck_escape_clearance_m from the inflated map,
  // then by nearness to the goal; each is optimised and checked like any plan. 0: off. Kept in
  // vigo_plus (1 s) by fresh runs: crowd.yaml runs 380-419 and paper.yaml runs 180-219, 1528
  // of 1680 against 1525 (results/vigo_plus.md).
  double stuck_escape_s{0.0};
  double stuck_escape_clearance_m{0.4};
  // The way back (ours): an escape also tries the ways toward where the drone was over the
  // last escape_retreat_m of its flown path (a position every kRetreatSampleM of travel, each
  // at least two map cells away; a candidate goes at most escape_distance_m toward one),
  // whatever their bearing to the heading. The bearing limit keeps escapes where the camera
  // looks, since a person beside or behind the drone is not in the obstacle list; the way
  // back is the one place behind the drone that was observed on the way in and that nothing
  // static blocks (the drone was there), and the people the drone passed on it are still held
  // by the obstacle memory. They are ranked and checked like every other candidate. Found in
  // crowd.yaml hall goal 4 run 13: a person walked past the drone's side at the end of its
  // walk; every escape within the 100 deg limit crossed its way or met a wall, the drone held,
  // and it was walked into while the way it had come stayed clear. 0: off. Measured and not
  // kept in vigo_plus: 3 m flew 1550 of 1680 fresh trajectories (crowd.yaml runs 460-499,
  // paper.yaml runs 260-299) against 1557 (results/vigo_plus.md).
  double escape_retreat_m{0.0};
  // Obstacle memory (ours, not in the paper): a moving obstacle that left the camera's view
  // stays in the planner's obstacle list for this long, at its last estimate moved by its
  // last velocity (a constant-velocity track coasting without measurements). 0: off.
  double obstacle_memory_s{0.0};
  // Growing uncertainty of a remembered obstacle (ours): its footprint grows by this much per
  // second unseen on every side, because where a person went after leaving the view is
  // known less and less well (it may turn or stop). 0: the last size, as coasted.
  double obstacle_memory_growth_mps{0.0};
  // Ours (off): the memory keeps only obstacles that were reported for at least this long. A
  // report of a few frames (a provisional track that lapsed at once) carries a velocity from a
  // few centres, and coasting it for obstacle_memory_s puts a guess where nobody walks. 0:
  // every reported obstacle is remembered. Measured and not kept in vigo_plus: 0.3 s scored
  // 375 of 420 on crowd.yaml against 381, and 716 of 840 held out against 723.
  double obstacle_memory_min_report_s{0.0};
  // Walls turn remembered people back (ours): a remembered person coasts at its last
  // velocity until its leading side reaches static occupancy in the map (nobody walks through
  // a wall, a shelf or a tree), and there turns back the way it came at the same speed (once).
  // Where the turn is still ahead (before the memory forgets the person) the planner also gets the
  // mirror copy: a person beyond the wall walking back toward it, who steps out of it where
  // and when the coasted one steps in, so that the constant-velocity predictions the planner
  // works with carry the turn. People walking across a corridor or an aisle turn at its side,
  // and a drone that lost such a person near the camera otherwise avoids a guess walking on
  // through the wall while the person comes back. false: coast through (as before).
  bool obstacle_memory_turns_at_walls{false};
  // Where a person was last seen (ours, off): each remembered moving person not seen now also
  // stands, for the planner, where it was last seen (at rest, its last size), for as long as
  // the memory holds it. The coasted estimate assumes the person walks on as it did; a person
  // who stops or turns back out of view (people turn at the ends of their walks, the crowd's
  // at once) is near where it was last seen, or walks back through it, and a drone that
  // crosses there behind it meets it. The place seen empty again does not clear it: a person
  // who walked on and turns back passes through it later. Found with the true people in view
  // (crowd.yaml corridor goal 7 run 12, a temporary print): a person crossing 1.5 m from the
  // start left the view walking away, turned back 0.7 s later, and met the drone as it
  // crossed 0.7 m from where the person had been seen last; of vigo_gt's six failures of that
  // trajectory, the four such are flown with the key. false: the coasted estimate only.
  // Measured and not kept in vigo_plus: it flew 379 of crowd.yaml's 420 against 384 (lost 13
  // -> 17); with the true people in view 400 against 398 (results/vigo_plus.md).
  bool obstacle_memory_last_seen{false};
  // Ours (with obstacle_memory_last_seen): only a person reported for at least this long
  // before it was lost gets the copy where it was last seen; a report of a few frames (a
  // provisional track that lapsed, a track that flickered) puts it where nobody stands. 0: all.
  // Measured and not kept: 1 s flew 382 of crowd.yaml's 420 against 384.
  double obstacle_memory_last_seen_min_report_s{0.0};
  // The ground a person just walked (ours, off): each moving obstacle (seen or remembered) also
  // stands, for the planner, where it was this many seconds ago, walking on at the same
  // velocity (a trailing copy). A person may turn back at any moment (people reverse at the
  // ends of their walks at once in the crowd suite; real people stop and turn), and a drone
  // that crosses a person's line just behind it has no time left when it does: the copy keeps
  // the strip of trail_ghost_s x the person's speed behind the person clear by the dynamic
  // safety distance. Obstacles slower than 0.3 m/s get none. 0: off.
  double trail_ghost_s{0.0};
  // A person turning back (ours, off): each moving obstacle within this range of the drone
  // that walks away from it also stands, for the planner, where it is now, walking back the
  // way it came at the same speed (a turned-back copy). People turn back at once at the ends
  // of their walks in the crowd suite, and real people stop and turn; a drone that follows or
  // passes close behind a person on the constant-velocity prediction has no time left when
  // it does. Obstacles slower than 0.3 m/s, or walking toward the drone, get none. 0: off.
  // Measured and not kept in vigo_plus: 3 m flew 1061 of 1260 crowd trajectories (runs 0-59)
  // against 1107; it dodges the copies into walls (results/vigo_plus.md).
  double turn_back_copy_range_m{0.0};
  // Heading: toward the episode goal (true, as the authors' navigation does: "yaw fixed to
  // the goal direction", reference notes 6.1), so that the camera keeps looking at the region
  // the drone must cross while it detours; or toward the direction of travel (false, ours).
  bool yaw_to_goal{true};
  // Looking into the turn (ours; with yaw_to_goal false): the heading follows the chord from
  // the drone's position to where the trajectory puts it yaw_lead_s later, instead of the
  // velocity now, so that the camera sees the way the drone turns into before it is there
  // (a person in a crossing aisle, round a corner). 0: off (the velocity's direction).
  // Measured and not kept in vigo_plus: 1 s scored 378 of 420 on crowd.yaml against 381, and
  // 397 against 398 with the true people in view (results/vigo_plus.md).
  double yaw_lead_s{0.0};
  // Looking for a person who left the view (ours): while the obstacle memory holds a person
  // not seen now whose coasted position is within look_range_m of the drone, the heading
  // turns from the travel direction toward it by at most look_offset_deg, so that the camera
  // finds it again instead of the drone flying on with a guess. The camera sees +-39.6 deg:
  // beyond that offset the way ahead itself leaves the view while the look lasts (vigo_plus
  // turns up to 60 deg; 30 deg, which keeps the way ahead in view, measured no better:
  // results/vigo_plus.md). 0: off (the heading follows the travel direction).
  double look_offset_deg{0.0};
  double look_range_m{4.0};
  // Keeping a person in view (ours): while no remembered person draws the look, the nearest
  // moving person seen now within look_range_m of the trajectory whose bearing from the
  // heading exceeds keep_in_view_deg turns the heading just enough to keep it at that bearing
  // (by at most keep_in_view_max_deg from the travel direction). A person the drone passes
  // close by otherwise slides to the image's side, where the view cuts it into a sliver that
  // fails the person-shape test, and its track dies while it is near. 0: off.
  double keep_in_view_deg{0.0};
  double keep_in_view_max_deg{60.0};
  // Ours (with keep_in_view_deg): the keep also turns toward a moving track that the view cuts
  // at its side and that perception does not report (PlannerInput::side_cut_movers), if it
  // closes on the drone (their relative velocity has a component of at least 0.3 m/s toward
  // the drone). A person on a collision course keeps a constant bearing, and near the edge of
  // the +-39.6 deg view it stays a sliver cut by the image's side, fails the person-shape test
  // and is never reported; the turn brings it whole into the view. The visible part of a wall
  // at the image's side slides along with the drone (no closing speed) and draws no turn.
  bool keep_side_cut_in_view{false};
  // Ours (off): the same side-cut movers, where they close on the drone, are avoided as moving
  // obstacles too (at least a person's 0.5 m footprint: the view hides the rest of it).
  bool avoid_side_cut_movers{false};
  // Ours (off): yield to a side-cut mover. While one of those movers closes on the drone within
  // look_range_m, each replan's initial path cruises at no more than this speed, so that a
  // person on a collision course at constant bearing passes ahead of the drone instead of
  // meeting it (braking turns the bearing; it needs neither the person's shape nor a good
  // estimate of its motion, which a sliver at the image's side does not give). Found in
  // paper.yaml corridor goal 1 (runs 1, 14, 17, 19: person_1 at the image's left edge for
  // 1.2 s while it closed, every vote static). 0: off.
  double side_cut_yield_speed_mps{0.0};
  // Ours (off): the hull's corners. The map inflates each occupied voxel by a square of
  // ceil(half size / resolution) voxels (0.3 m for the 0.5 m hull), which clears the hull
  // only while it is aligned with the map's axes; turned by 45 deg its corners reach its
  // half-diagonal (0.354 m), and the heading turns off the way with the look and the keep.
  // With a margin, every map query of the planner (its checks, guide points, escapes, path
  // search) sees a point as inflated-occupied also when the map is at one of 8 points that
  // far around it (ClearanceMapView): about the inflation plus the margin along the axes.
  double hull_margin_m{0.0};
  // Ours (off): the hull turns a face, not a corner, toward static occupancy it passes close
  // by. The hull is a square of side 2 hull_half_width_m, so its extent toward a flat surface
  // is hull_half_width_m (cos a + sin a) at an angle a (at most 45 deg) between the surface's
  // normal and the nearest face's: the half width facing it, its half diagonal (0.354 m for
  // the 0.5 m hull) across a corner, more than the map's inflation of 0.3 m clears. The look
  // and the keep turn the heading up to 60 deg off the way, so a drone passing a pillar with
  // its plan outside the inflation can still touch it with a corner (paper.yaml, corridor
  // goal 7, runs 2, 3 and 5: yawed 42-44 deg, pillar_5). With a margin, the heading of the yaw
  // profile turns by the least angle that keeps that extent at most the distance to the
  // nearest occupied point minus the margin, the tightest over the next hull_face_lead_s of
  // the trajectory (the yaw rate needs about 0.5 s for 45 deg), with the face nearest to the
  // travel direction toward it: turning to another face would sweep a corner past it, so near
  // a wall the look and the keep are held within a few degrees of the way. Only the heading
  // changes; the translation does not. 0: off.
  double hull_face_margin_m{0.0};
  double hull_half_width_m{0.25};
  double hull_face_lead_s{0.5};
  // Ours (off): the look turns only toward a remembered person whose coasted motion closes on
  // the drone (its velocity has a component toward the drone's position on the trajectory).
  // A person walking away is no threat, and looking at it turns the camera off the way ahead.
  bool look_only_approaching{false};
  // Ours (off): the look and the keep weigh every person near the trajectory, not the nearest
  // one alone. The heading (within the larger of look_offset_deg and keep_in_view_max_deg of
  // the travel direction, on a 5 deg grid) is the one that covers the most weight: each moving
  // person seen now within look_range_m counts 1 / distance (at least 0.5 m) when within
  // keep_in_view_deg of it, each remembered person not seen now (standing or not) twice that
  // when within half of keep_in_view_deg; the least turn among the best. Found in paper.yaml
  // corridor run 106 goal 7: the keep held the nearest person in view while another, just starting
  // to walk at the drone, left the view and walked into it. Measured and not kept in
  // vigo_plus: on fresh crowd.yaml runs 420-459 and paper.yaml runs 220-259 it flew 1535 of
  // 1680 against 1546, with more people lost (results/vigo_plus.md).
  bool look_covers_most{false};
  // Scanning (ours): the heading sweeps scan_amplitude_deg to either side of the travel
  // direction, a sine of period scan_period_s in the episode's time. A person on a collision
  // course keeps a constant bearing atan(v_person / v_drone) (for a crossing at right angles),
  // outside the camera's +-40 deg for any person faster than 0.84 times the drone; the sweep
  // brings such a bearing into view for part of every period (the provisional report and the
  // obstacle memory carry it between). 0: off.
  double scan_amplitude_deg{0.0};
  double scan_period_s{2.0};
  // Looking where an unseen person could come from (ours, off): while no person draws the look
  // or the keep, the heading turns from the travel direction by up to threat_look_deg (5 deg
  // steps) toward the ground from which a person walking at threat_walk_speed_mps could reach
  // the trajectory within threat_horizon_s and that the camera has not looked at for a while
  // (planning/view_history.h: the planner keeps where and when the camera's view, from
  // PlannerInput's view_yaws_rad and view_half_angle_rad, has covered the ground, stopped at
  // the map's walls). Unlike the fixed sweep above it does not look at walls, nor at a side it
  // has just seen, and it looks the way of the travel when that is where the stale ground is.
  // A person crossing on a collision course keeps a constant bearing near or beyond the edge
  // of the +-39.6 deg view; the turn toward the open side brings it in. 0: off. Measured and
  // not kept in vigo_plus: 30 deg flew 382 of crowd.yaml's 420 against 384 (people never in
  // view 7 -> 3, but seen and unconfirmed at the view's side 11 -> 14; results/vigo_plus.md).
  double threat_look_deg{0.0};
  double threat_walk_speed_mps{1.5};
  double threat_horizon_s{2.0};
  // Warm-up (ours): for the first start_hold_s of the episode the drone hovers where it
  // started, facing the way it started, while perception builds its map and its tracks. Each
  // trajectory starts with an empty map and no tracks; a track needs about 20 frames (0.67 s
  // at 30 Hz) before its velocity has converged and the vote confirms it, so a drone that
  // leaves at once flies its first metre among people it cannot yet tell from pillars. 0: off
  // (plan from the first tick). Measured and not kept in vigo_plus: 0.7 s scored 361 of 420 on
  // crowd.yaml against 381, and 725 against 723 on its held-out runs 20-59 (results/vigo_plus.md):
  // probably because people walk toward a hovering drone from any side, not from ahead.
  double start_hold_s{0.0};
  // Fallback path: when the optimizer cannot bend the straight initial path around the
  // static obstacles (the re-guide loop ends in static collision), plan once more from an
  // A* path (shortcut) to the local goal. The released ICRA-era code falls back to an RRT
  // path with a min-snap polynomial (only without moving obstacles); ours uses the same
  // bounded, deterministic A* as the guide points, with or without moving obstacles.
  // Without it a long wall across the way (the hall's shelves) freezes the drone.
  // Several candidates per replan (ours): when the plan's predicted clearance to the moving
  // obstacles (VigoPlanner::predictedClearance) is below candidate_clearance_m, the call also
  // optimizes two kinds of alternative from other initial paths: the same straight path at
  // candidate_slow_factor times the cruise speed (yield, and let the person pass), and a
  // detour through a point candidate_side_offset_m to either side of the straight path's
  // middle (pass on the other side). The successful candidate with the largest clearance,
  // capped at candidate_clearance_m, is flown; ties go to the earlier one, the plan itself
  // first. Every candidate is optimized and checked like the plan itself. 0: off (one
  // optimization per call, as the paper's planner). Measured and not kept in vigo_plus: 1 m
  // scored 373 of 420 on crowd.yaml against 381, and 396 against 398 with the true people in
  // view (results/vigo_plus.md).
  double candidate_clearance_m{0.0};
  double candidate_slow_factor{0.5};
  double candidate_side_offset_m{1.0};
  bool fallback_astar{false};
  double fallback_clearance_m{0.3};  // room the fallback path keeps from the inflation (if it can)
  ReguideConfig optimizer;
  static VigoPlannerConfig fromConfig(const ConfigNode& node);
};

// Statistics of the last planning call (for tests and the benchmark).
struct VigoPlanDiagnostics {
  bool success{false};
  int reguide_iterations{0};
  int solver_iterations{0};
  double wall_ms{0.0};
  Vec3 local_goal{Vec3::Zero()};
  BsplineState start;  // the state the call planned from (trajectory or odometry)
  double start_yaw{0.0};
  std::vector<GuidePair> guides;
  // The moving obstacles the call planned against: the loop's list plus the remembered
  // ones (obstacle memory), as a replay must give them.
  std::vector<DynamicObstacle> obstacles;
};

class VigoPlanner : public Planner {
 public:
  explicit VigoPlanner(const VigoPlannerConfig& config);
  void reset(const VehicleState& start, const Vec3& goal) override;
  void tick(const PlannerInput& input) override;
  std::optional<Setpoint> setpoint(double time_s) const override;
  const PlannerStats& stats() const override { return stats_; }
  std::vector<Vec3> currentTrajectory() const override;
  std::string lastFailure() const override { return last_failure_; }
  PlannerDiagnostics diagnostics() const override;

  const VigoPlannerConfig& config() const { return config_; }
  const VigoPlanDiagnostics& lastPlan() const { return last_plan_; }
  // The trajectory being flown and its start time (nullopt when holding).
  const std::optional<BsplineTrajectory>& trajectory() const { return trajectory_; }
  double trajectoryStartTime() const { return trajectory_start_s_; }

 private:
  using WallClock = std::chrono::steady_clock;
  // One planning call, in the steps below.
  void plan(const PlannerInput& input);
  // The state (and yaw) the call plans from: the trajectory being flown, or odometry.
  BsplineState planStart(const PlannerInput& input, double* start_yaw) const;
  // The local goal on the straight way to the episode goal, moved back out of obstacles.
  Vec3 freeLocalGoal(const Vec3& episode_goal, const Vec3& from, const StaticMapView& map) const;
  BsplineTrajectory hoverTrajectory(const Vec3& at) const;
  // The fallback path: the optimizer once more from an A* path (replaces *result on success).
  void retryFromAstarPath(const BsplineState& start, const Vec3& local_goal,
                          const StaticMapView& map, const std::vector<DynamicObstacle>& obstacles,
                          ReguideResult* result);
  // A failed call: an escape trajectory if one is needed and found, else finishPlan(false).
  void escapeOrFail(const PlannerInput& input, const BsplineState& start, double start_yaw,
                    WallClock::time_point wall_start, const std::string& failure);
  // Several candidates (candidate_clearance_m): replaces *result by the alternative with the
  // largest predicted clearance when the plan's is below the threshold.
  void chooseCandidate(const BsplineState& start, const Vec3& local_goal, const StaticMapView& map,
                       const std::vector<DynamicObstacle>& obstacles, ReguideResult* result);
  void recordPlanTime(WallClock::time_point wall_start);
  // Statistics of the call; on failure keeps the previous trajectory while it is free.
  void finishPlan(const PlannerInput& input, WallClock::time_point wall_start, bool ok,
                  const std::string& why);
  bool currentTrajectoryCollides(const PlannerInput& input) const;
  // `stuck`: the stuck escape (stuck_escape_s), also without obstacles, ranked toward the goal.
  // `unseen_way` (if given): whether the returned escape's way crosses never-observed space.
  std::optional<BsplineTrajectory> escape(const BsplineState& start, double heading,
                                          const StaticMapView& map,
                                          const std::vector<DynamicObstacle>& obstacles, bool stuck,
                                          bool* unseen_way = nullptr) const;
  // escape_retreat_m: local goals toward the kept flown positions, newest first, at most
  // `distance` from `from`, skipping positions nearer than `min_distance`.
  std::vector<Vec3> retreatGoals(const Vec3& from, double distance, double min_distance) const;
  // A failed call at `now`: starts the run of failures the stuck escape measures.
  void noteFailure(double now);
  // `look_around`: the look and the keep may turn the heading (lookAround).
  // `map`: the static map the hull's face reads (hull_face_margin_m).
  void setTrajectory(const BsplineTrajectory& traj, const StaticMapView& map, double start_s,
                     double start_yaw, bool look_around = true);
  double yawAt(double time_s) const;
  // avoid_side_cut_movers: the side-cut movers of `input` that close on the drone, appended to
  // its obstacles.
  static void addClosingSideCutMovers(PlannerInput& input);
  // side_cut_yield_speed_mps: whether a side-cut mover closes on the drone within look_range_m.
  bool sideCutMoverCloses(const PlannerInput& input) const;
  // trail_ghost_s: a trailing copy of every moving obstacle, appended to `obstacles`.
  void addTrailingCopies(std::vector<DynamicObstacle>& obstacles) const;
  // turn_back_copy_range_m: a turned-back copy of every receding obstacle near `drone`.
  void addTurnedBackCopies(const Vec3& drone, std::vector<DynamicObstacle>& obstacles) const;
  // The heading toward the nearest remembered obstacle not seen now (look_offset_deg), else
  // the heading that keeps the nearest moving one seen now in view (keep_in_view_deg), or
  // `heading` when none is within look_range_m of the trajectory at tau. `drawn` (if given):
  // whether a person drew the heading (false: `heading` returned as it came).
  double lookAround(const BsplineTrajectory& traj, double tau, double start_s, double heading,
                    bool* drawn = nullptr) const;
  // look_covers_most: the heading that covers the most weight of the people near p (t after
  // the estimates), `heading` when none is near.
  double coveringHeading(const Vec3& p, double t, double heading) const;

  VigoPlannerConfig config_;
  ReguideOptimizer optimizer_;
  PlannerStats stats_;
  VigoPlanDiagnostics last_plan_;
  std::string last_failure_;
  Vec3 goal_{Vec3::Zero()};
  double start_yaw_{0.0};
  double next_replan_s_{0.0};
  bool first_plan_{true};
  std::optional<BsplineTrajectory> trajectory_;
  double trajectory_start_s_{0.0};
  // Since when every replan has failed (stuck_escape_s); after a stuck escape, when it ends.
  std::optional<double> failing_since_s_;
  YawProfile yaw_profile_;  // yaw every yaw_step_s from trajectory_start_s_
  struct Remembered {
    DynamicObstacle obstacle;
    double seen_s{0.0};
    double first_s{0.0};  // when it was first reported
  };
  std::vector<Remembered> memory_;         // last estimate of every obstacle id seen
  std::vector<DynamicObstacle> unseen_;    // the remembered ones not seen now, coasted to unseen_s_
  std::vector<DynamicObstacle> seen_;      // the obstacles reported at the last planning call
  std::vector<DynamicObstacle> side_cut_;  // the side-cut movers at the last planning call
  // escape_retreat_m: flown positions kRetreatSampleM apart (the newest last) and the length
  // they span.
  std::deque<Vec3> flown_;
  double flown_length_m_{0.0};
  double unseen_s_{0.0};
  // threat_look_deg: where and when the camera has looked, marked once per camera frame.
  ViewHistory view_history_;
  double view_marked_s_{0.0};
  double view_half_angle_rad_{0.0};  // the last input's
};

// hull_face_margin_m: `heading` turned by the least angle that keeps a square hull of half
// width `half_width`, with the face nearest to the way's direction (`way`) toward a flat
// surface whose nearest point is `distance` away at `bearing` (world angles, rad), at an
// extent toward it of at most distance - margin (that face head on when even that is too
// much). Unchanged where every heading clears the surface.
double headingFacingSurface(double heading, double way, double bearing, double distance,
                            double half_width, double margin);

// obstacle_memory_turns_at_walls: moves the remembered `o` (as last reported) on by its
// velocity for unseen_s, turning it back where its leading side meets static occupancy of
// `map`, and returns the mirror copy of a turn still ahead within ahead_s (nullopt if none).
std::optional<DynamicObstacle> coastTurningAtWalls(const StaticMapView& map, double unseen_s,
                                                   double ahead_s, DynamicObstacle& o);

// The initial trajectory of one planning call: a straight path from the start state to the
// (local) goal with a speed profile up to the cruise speed, fitted by least squares, with
// the first three control points set exactly from the start state and the last three at the
// goal (at rest). nullopt if the fit fails.
std::optional<ControlPoints> initialControlPoints(const BsplineState& start, const Vec3& goal,
                                                  const VigoPlannerConfig& config);
// The same along a polyline from the start position to the goal (the fallback path).
std::optional<ControlPoints> initialControlPoints(const BsplineState& start,
                                                  const std::vector<Vec3>& path,
                                                  const VigoPlannerConfig& config);

// The smallest horizontal clearance of `traj` to the moving obstacles over `horizon_s` from its
// start, time-aligned with their linear predictions (the vehicle at rest at the end once the
// trajectory is over), to the circle of each obstacle's footprint half diagonal. Infinite
// without obstacles.
double predictedClearance(const BsplineTrajectory& traj,
                          const std::vector<DynamicObstacle>& obstacles, double horizon_s);

std::unique_ptr<Planner> makeVigoPlanner(const ConfigNode& cfg);

}  // namespace vigo
