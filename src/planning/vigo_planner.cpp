#include "planning/vigo_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "planning/path_search.h"

namespace vigo {

VigoPlannerConfig VigoPlannerConfig::fromConfig(const ConfigNode& node) {
  node.expectKeys({"type", "limits", "navigation", "optimizer", "dynamic_cost", "guide_points"});
  VigoPlannerConfig c;
  const ConfigNode limits = node.child("limits");
  if (limits.valid()) {
    limits.expectKeys({"v_max", "a_max"});
    c.v_max_mps = limits.getPositive("v_max", c.v_max_mps);
    c.a_max_mps2 = limits.getPositive("a_max", c.a_max_mps2);
  }
  const ConfigNode nav = node.child("navigation");
  if (nav.valid()) {
    nav.expectKeys({"replan_period_s",
                    "max_path_length_m",
                    "flight_height_m",
                    "cruise_speed_mps",
                    "profile_acceleration_mps2",
                    "knot_interval_s",
                    "min_path_samples",
                    "min_plan_distance_m",
                    "max_tracking_error_m",
                    "yaw_rate_max_radps",
                    "yaw_step_s",
                    "yaw_min_speed_mps",
                    "trajectory_sample_step_s",
                    "escape_directions",
                    "escape_distance_m",
                    "escape_attempts",
                    "escape_max_bearing_deg",
                    "contingency_clearance_m",
                    "obstacle_memory_s",
                    "obstacle_memory_growth_mps",
                    "obstacle_memory_min_report_s",
                    "obstacle_memory_turns_at_walls",
                    "obstacle_memory_last_seen",
                    "obstacle_memory_last_seen_min_report_s",
                    "trail_ghost_s",
                    "turn_back_copy_range_m",
                    "yaw_to_goal",
                    "yaw_lead_s",
                    "look_offset_deg",
                    "look_range_m",
                    "keep_in_view_deg",
                    "keep_in_view_max_deg",
                    "keep_side_cut_in_view",
                    "avoid_side_cut_movers",
                    "side_cut_yield_speed_mps",
                    "hull_margin_m",
                    "hull_face_margin_m",
                    "hull_half_width_m",
                    "hull_face_lead_s",
                    "escape_seen_first",
                    "escape_looks_ahead",
                    "unseen_escape_looks_ahead",
                    "unseen_plan_looks_ahead",
                    "look_only_approaching",
                    "look_covers_most",
                    "scan_amplitude_deg",
                    "scan_period_s",
                    "threat_look_deg",
                    "threat_walk_speed_mps",
                    "threat_horizon_s",
                    "start_hold_s",
                    "fallback_path",
                    "fallback_clearance_m",
                    "candidate_clearance_m",
                    "candidate_slow_factor",
                    "candidate_side_offset_m",
                    "stuck_escape_s",
                    "stuck_escape_clearance_m",
                    "escape_retreat_m"});
    c.replan_period_s = nav.getPositive("replan_period_s", c.replan_period_s);
    c.max_path_length_m = nav.getPositive("max_path_length_m", c.max_path_length_m);
    c.flight_height_m = nav.getDouble("flight_height_m", c.flight_height_m);
    c.cruise_speed_mps = nav.getPositive("cruise_speed_mps", c.cruise_speed_mps);
    c.profile_acceleration_mps2 =
        nav.getPositive("profile_acceleration_mps2", c.profile_acceleration_mps2);
    c.knot_interval_s = nav.getInRange("knot_interval_s", 0.01, 1.0, c.knot_interval_s);
    c.min_path_samples = nav.getIntInRange("min_path_samples", 5, 1000, c.min_path_samples);
    c.min_plan_distance_m = nav.getNonNegative("min_plan_distance_m", c.min_plan_distance_m);
    c.max_tracking_error_m = nav.getPositive("max_tracking_error_m", c.max_tracking_error_m);
    c.yaw_rate_max_radps = nav.getPositive("yaw_rate_max_radps", c.yaw_rate_max_radps);
    c.yaw_step_s = nav.getInRange("yaw_step_s", 0.001, 1.0, c.yaw_step_s);
    c.yaw_min_speed_mps = nav.getNonNegative("yaw_min_speed_mps", c.yaw_min_speed_mps);
    c.trajectory_sample_step_s =
        nav.getInRange("trajectory_sample_step_s", 0.001, 1.0, c.trajectory_sample_step_s);
    c.escape_directions = nav.getIntInRange("escape_directions", 0, 64, c.escape_directions);
    c.escape_distance_m = nav.getPositive("escape_distance_m", c.escape_distance_m);
    c.escape_attempts = nav.getIntInRange("escape_attempts", 0, 64, c.escape_attempts);
    c.escape_max_bearing_deg =
        nav.getInRange("escape_max_bearing_deg", 0.0, 180.0, c.escape_max_bearing_deg);
    c.contingency_clearance_m =
        nav.getInRange("contingency_clearance_m", 0.0, 10.0, c.contingency_clearance_m);
    c.stuck_escape_s = nav.getInRange("stuck_escape_s", 0.0, 60.0, c.stuck_escape_s);
    c.stuck_escape_clearance_m =
        nav.getInRange("stuck_escape_clearance_m", 0.0, 5.0, c.stuck_escape_clearance_m);
    c.escape_retreat_m = nav.getInRange("escape_retreat_m", 0.0, 100.0, c.escape_retreat_m);
    c.obstacle_memory_s = nav.getNonNegative("obstacle_memory_s", c.obstacle_memory_s);
    c.obstacle_memory_growth_mps =
        nav.getInRange("obstacle_memory_growth_mps", 0.0, 10.0, c.obstacle_memory_growth_mps);
    c.obstacle_memory_min_report_s =
        nav.getInRange("obstacle_memory_min_report_s", 0.0, 60.0, c.obstacle_memory_min_report_s);
    c.obstacle_memory_turns_at_walls =
        nav.getBool("obstacle_memory_turns_at_walls", c.obstacle_memory_turns_at_walls);
    c.obstacle_memory_last_seen =
        nav.getBool("obstacle_memory_last_seen", c.obstacle_memory_last_seen);
    c.obstacle_memory_last_seen_min_report_s =
        nav.getInRange("obstacle_memory_last_seen_min_report_s", 0.0, 60.0,
                       c.obstacle_memory_last_seen_min_report_s);
    c.trail_ghost_s = nav.getInRange("trail_ghost_s", 0.0, 10.0, c.trail_ghost_s);
    c.turn_back_copy_range_m =
        nav.getInRange("turn_back_copy_range_m", 0.0, 100.0, c.turn_back_copy_range_m);
    c.yaw_to_goal = nav.getBool("yaw_to_goal", c.yaw_to_goal);
    c.yaw_lead_s = nav.getInRange("yaw_lead_s", 0.0, 10.0, c.yaw_lead_s);
    c.look_offset_deg = nav.getInRange("look_offset_deg", 0.0, 180.0, c.look_offset_deg);
    c.look_range_m = nav.getPositive("look_range_m", c.look_range_m);
    c.keep_in_view_deg = nav.getInRange("keep_in_view_deg", 0.0, 180.0, c.keep_in_view_deg);
    c.keep_in_view_max_deg =
        nav.getInRange("keep_in_view_max_deg", 0.0, 180.0, c.keep_in_view_max_deg);
    c.keep_side_cut_in_view = nav.getBool("keep_side_cut_in_view", c.keep_side_cut_in_view);
    c.avoid_side_cut_movers = nav.getBool("avoid_side_cut_movers", c.avoid_side_cut_movers);
    c.side_cut_yield_speed_mps =
        nav.getNonNegative("side_cut_yield_speed_mps", c.side_cut_yield_speed_mps);
    c.hull_margin_m = nav.getInRange("hull_margin_m", 0.0, 1.0, c.hull_margin_m);
    c.hull_face_margin_m = nav.getInRange("hull_face_margin_m", 0.0, 1.0, c.hull_face_margin_m);
    c.hull_half_width_m = nav.getInRange("hull_half_width_m", 0.01, 5.0, c.hull_half_width_m);
    c.hull_face_lead_s = nav.getInRange("hull_face_lead_s", 0.0, 5.0, c.hull_face_lead_s);
    c.escape_seen_first = nav.getBool("escape_seen_first", c.escape_seen_first);
    c.escape_looks_ahead = nav.getBool("escape_looks_ahead", c.escape_looks_ahead);
    c.unseen_escape_looks_ahead =
        nav.getBool("unseen_escape_looks_ahead", c.unseen_escape_looks_ahead);
    c.unseen_plan_looks_ahead = nav.getBool("unseen_plan_looks_ahead", c.unseen_plan_looks_ahead);
    c.look_only_approaching = nav.getBool("look_only_approaching", c.look_only_approaching);
    c.look_covers_most = nav.getBool("look_covers_most", c.look_covers_most);
    c.scan_amplitude_deg = nav.getInRange("scan_amplitude_deg", 0.0, 90.0, c.scan_amplitude_deg);
    c.scan_period_s = nav.getInRange("scan_period_s", 0.1, 100.0, c.scan_period_s);
    c.threat_look_deg = nav.getInRange("threat_look_deg", 0.0, 90.0, c.threat_look_deg);
    c.threat_walk_speed_mps =
        nav.getInRange("threat_walk_speed_mps", 0.0, 10.0, c.threat_walk_speed_mps);
    c.threat_horizon_s = nav.getInRange("threat_horizon_s", 0.1, 10.0, c.threat_horizon_s);
    c.start_hold_s = nav.getInRange("start_hold_s", 0.0, 60.0, c.start_hold_s);
    const std::string fallback =
        nav.getString("fallback_path", c.fallback_astar ? "astar" : "none");
    if (fallback != "astar" && fallback != "none")
      nav.at("fallback_path").fail("expected 'astar' or 'none', got '" + fallback + "'");
    c.fallback_astar = fallback == "astar";
    c.fallback_clearance_m = nav.getNonNegative("fallback_clearance_m", c.fallback_clearance_m);
    c.candidate_clearance_m = nav.getNonNegative("candidate_clearance_m", c.candidate_clearance_m);
    c.candidate_slow_factor =
        nav.getInRange("candidate_slow_factor", 0.05, 1.0, c.candidate_slow_factor);
    c.candidate_side_offset_m =
        nav.getNonNegative("candidate_side_offset_m", c.candidate_side_offset_m);
  }
  c.optimizer = ReguideConfig::fromConfig(node.child("optimizer"), node.child("dynamic_cost"),
                                          node.child("guide_points"), c.v_max_mps, c.a_max_mps2);
  if (c.cruise_speed_mps > c.v_max_mps)
    node.at("navigation").fail("cruise_speed_mps must not exceed limits.v_max");
  return c;
}

namespace {

// The smallest horizontal clearance of the positions position_at(t_k), t_k = time_at(k) for
// k = 0..n, to the obstacles' linear predictions at the same times, to the circle of each
// footprint's half diagonal (infinite without obstacles).
template <class TimeAt, class PositionAt>
double worstClearance(int n, TimeAt time_at, PositionAt position_at,
                      const std::vector<DynamicObstacle>& obstacles) {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) {
    const double t = time_at(k);
    const Vec2 p = position_at(t).template head<2>();
    for (const DynamicObstacle& o : obstacles) {
      const Vec2 c = o.position.head<2>() + t * o.velocity.head<2>();
      worst = std::min(worst, (p - c).norm() - 0.5 * o.size.head<2>().norm());
    }
  }
  return worst;
}

// Samples dt apart along the polyline `path` with a speed profile that starts at v0, speeds
// up to the cruise speed and comes to rest at its end (bounded number of samples).
std::vector<Vec3> pathSamples(const std::vector<Vec3>& path, double v0, double cruise, double acc,
                              double dt, int min_samples) {
  std::vector<double> arc(path.size(), 0.0);  // arc length at each vertex
  for (std::size_t i = 1; i < path.size(); ++i)
    arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();
  const double len = arc.back();
  std::size_t seg = 1;
  auto at = [&](double s) {  // s is non-decreasing over the calls
    while (seg + 1 < path.size() && arc[seg] < s) ++seg;
    const double l = arc[seg] - arc[seg - 1];
    const double u = l > 1e-12 ? std::clamp((s - arc[seg - 1]) / l, 0.0, 1.0) : 1.0;
    return Vec3(path[seg - 1] + (path[seg] - path[seg - 1]) * u);
  };
  std::vector<Vec3> out;
  out.push_back(path.front());
  if (len > 1e-9) {
    const int max_samples = 10 * static_cast<int>(std::ceil(len / (cruise * dt))) + 100;
    double s = 0.0, v = std::max(0.0, v0);
    for (int k = 0; k < max_samples && len - s > 1e-6; ++k) {
      double v_next = std::min(v + acc * dt, cruise);
      v_next = std::min(v_next, std::sqrt(2.0 * acc * (len - s)));
      s = std::min(len, s + 0.5 * (v + v_next) * dt);
      v = v_next;
      out.push_back(at(s));
    }
    if ((out.back() - path.back()).norm() > 1e-6) out.push_back(path.back());
  }
  // A short path still needs free control points between the fixed ends.
  if (static_cast<int>(out.size()) < min_samples) {
    const Vec3 a = path.front(), b = path.back();
    out.clear();
    seg = 1;
    for (int k = 0; k < min_samples; ++k) {
      out.push_back(len > 1e-9 ? at(len * k / (min_samples - 1))
                               : Vec3(a + (b - a) * (static_cast<double>(k) / (min_samples - 1))));
    }
  }
  return out;
}

}  // namespace

std::optional<ControlPoints> initialControlPoints(const BsplineState& start, const Vec3& goal,
                                                  const VigoPlannerConfig& config) {
  return initialControlPoints(start, std::vector<Vec3>{start.position, goal}, config);
}

std::optional<ControlPoints> initialControlPoints(const BsplineState& start,
                                                  const std::vector<Vec3>& path,
                                                  const VigoPlannerConfig& config) {
  if (path.size() < 2) return std::nullopt;
  const double dt = config.knot_interval_s;
  const Vec3 goal = path.back();
  const Vec3 first = path[1] - path[0];
  const Vec3 dir = first / std::max(first.norm(), 1e-9);
  const std::vector<Vec3> samples =
      pathSamples(path, start.velocity.dot(dir), config.cruise_speed_mps,
                  config.profile_acceleration_mps2, dt, config.min_path_samples);
  BsplineBoundary boundary;
  boundary.start_velocity = start.velocity;
  boundary.start_acceleration = start.acceleration;
  auto fitted = BsplineTrajectory::fit(samples, dt, boundary);
  if (!fitted || fitted->cols() < 7) return std::nullopt;
  ControlPoints ctrl = *fitted;
  // The fit is least squares; the boundary control points must hold the states exactly.
  const auto head = BsplineTrajectory::boundaryControlPoints(start.position, start.velocity,
                                                             start.acceleration, dt);
  const Eigen::Index n = ctrl.cols();
  for (int k = 0; k < 3; ++k) {
    ctrl.col(k) = head[static_cast<std::size_t>(k)];
    ctrl.col(n - 1 - k) = goal;
  }
  return ctrl;
}

VigoPlanner::VigoPlanner(const VigoPlannerConfig& config)
    : config_(config), optimizer_(config.optimizer) {}

void VigoPlanner::reset(const VehicleState& start, const Vec3& goal) {
  stats_ = PlannerStats{};
  last_plan_ = VigoPlanDiagnostics{};
  last_failure_.clear();
  goal_ = goal;
  start_yaw_ = start.yaw();
  next_replan_s_ = -std::numeric_limits<double>::infinity();
  first_plan_ = true;
  trajectory_.reset();
  failing_since_s_.reset();
  yaw_profile_.clear();
  memory_.clear();
  unseen_.clear();
  seen_.clear();
  side_cut_.clear();
  flown_.clear();
  flown_length_m_ = 0.0;
  view_history_.clear();
  view_marked_s_ = -std::numeric_limits<double>::infinity();
  view_half_angle_rad_ = 0.0;
}

bool VigoPlanner::currentTrajectoryCollides(const PlannerInput& input) const {
  if (!trajectory_ || input.map == nullptr) return false;
  const double tau = std::max(0.0, input.time_s - trajectory_start_s_);
  const double step = config_.optimizer.static_check_step_fraction * input.map->resolution();
  if (TrajectoryChecks::staticCollision(*trajectory_, *input.map, step, tau, nullptr)) return true;
  return config_.optimizer.dynamic_enabled &&
         TrajectoryChecks::dynamicCollision(*trajectory_, input.obstacles, config_.optimizer, tau);
}

namespace {

// Below this speed an obstacle counts as standing for the planner's copies, turns and looks
// (a standing person or a static object the tracker reports: its velocity is noise).
constexpr double kMinMoverSpeedMps = 0.3;
// A person's footprint (m), the least a side-cut mover is avoided as.
constexpr double kPersonFootprintM = 0.5;

bool isMover(const DynamicObstacle& o) { return o.velocity.head<2>().norm() >= kMinMoverSpeedMps; }

// `o` at offset d from the drone (moving at v) closes on it: their relative velocity has a
// component of at least kMinMoverSpeedMps toward the drone.
bool closesOn(const DynamicObstacle& o, const Vec2& d, const Vec2& v) {
  return (o.velocity.head<2>() - v).dot(d) <= -kMinMoverSpeedMps * d.norm();
}

// The distance (m) a person at `from` walking along the unit vector `dir` covers before its
// leading side (the footprint's half-extent along `dir` ahead of its centre) reaches an
// occupied voxel of `map` at the person's centre height, searched up to `range_m`; nullopt if
// none is reached. Sampled at the map's resolution from kOwnReachM ahead of the leading side:
// the person's own voxels are nearer (the map keeps a track's voxels until it is confirmed, and
// the body leads a lagging estimate, or is wider than a box the view cut), and would turn it
// back at once.
std::optional<double> distanceToWall(const StaticMapView& map, const Vec3& from, const Vec2& dir,
                                     const Vec3& size, double range_m) {
  constexpr double kOwnReachM = 0.5;
  const double lead = 0.5 * (std::abs(dir.x()) * size.x() + std::abs(dir.y()) * size.y());
  const double step = map.resolution();
  for (double s = kOwnReachM; s <= range_m + step + 1e-9; s += step) {
    Vec3 q = from;
    q.head<2>() += (s + lead) * dir;
    if (map.isOccupied(q)) return std::min(s - step, range_m);
  }
  return std::nullopt;
}

}  // namespace

void VigoPlanner::tick(const PlannerInput& raw_input) {
  if (raw_input.map == nullptr) {
    last_failure_ = "no map";
    return;
  }
  if (config_.escape_retreat_m > 0.0) {
    const Vec3& p = raw_input.state.position;
    const double step = flown_.empty() ? 0.0 : (p - flown_.back()).head<2>().norm();
    if (flown_.empty() || step >= kRetreatSampleM) {
      flown_.push_back(p);
      flown_length_m_ += step;
      while (flown_.size() > 2) {  // drop the oldest while the rest still spans the length
        const double oldest = (flown_[1] - flown_[0]).head<2>().norm();
        if (flown_length_m_ - oldest < config_.escape_retreat_m) break;
        flown_length_m_ -= oldest;
        flown_.pop_front();
      }
    }
  }
  if (config_.threat_look_deg > 0.0 && raw_input.view_half_angle_rad > 0.0 &&
      raw_input.time_s - view_marked_s_ >= kViewMarkPeriodS - 1e-9) {
    // The views of this frame, from the drone's position (the camera's offset on the body is
    // a few centimetres, below the history's cell).
    view_marked_s_ = raw_input.time_s;
    view_half_angle_rad_ = raw_input.view_half_angle_rad;
    const double yaw = raw_input.state.yaw();
    for (const double on_body : raw_input.view_yaws_rad)
      view_history_.mark(*raw_input.map, raw_input.state.position, yaw + on_body,
                         raw_input.view_half_angle_rad, raw_input.time_s);
  }
  PlannerInput input = raw_input;
  std::optional<ClearanceMapView> hull;  // hull_margin_m: every query of this tick sees it
  if (config_.hull_margin_m > 0.0) {
    hull.emplace(*raw_input.map, config_.hull_margin_m);
    input.map = &*hull;
  }
  // Obstacle memory: refresh what is seen, coast what was seen recently and is not seen now.
  unseen_.clear();
  unseen_s_ = raw_input.time_s;
  if (config_.obstacle_memory_s > 0.0) {
    for (const DynamicObstacle& o : raw_input.obstacles) {
      auto it = std::find_if(memory_.begin(), memory_.end(),
                             [&](const Remembered& r) { return r.obstacle.id == o.id; });
      if (it == memory_.end()) {
        memory_.push_back(Remembered{o, raw_input.time_s, raw_input.time_s});
      } else {
        *it = Remembered{o, raw_input.time_s, it->first_s};
      }
    }
    std::erase_if(memory_, [&](const Remembered& r) {
      return raw_input.time_s - r.seen_s > config_.obstacle_memory_s;
    });
    for (const Remembered& r : memory_) {
      if (r.seen_s >= raw_input.time_s) continue;  // seen now
      if (r.seen_s - r.first_s < config_.obstacle_memory_min_report_s) continue;
      DynamicObstacle o = r.obstacle;
      const double unseen_s = raw_input.time_s - r.seen_s;
      std::optional<DynamicObstacle> mirror;
      if (config_.obstacle_memory_turns_at_walls) {
        const double ahead_s = config_.obstacle_memory_s - unseen_s;
        mirror = coastTurningAtWalls(*raw_input.map, unseen_s, ahead_s, o);
      } else {
        o.position.head<2>() += unseen_s * o.velocity.head<2>();
      }
      o.size.head<2>().array() += 2.0 * config_.obstacle_memory_growth_mps * unseen_s;
      input.obstacles.push_back(o);
      unseen_.push_back(o);
      if (mirror) {
        mirror->size = o.size;
        input.obstacles.push_back(*mirror);
      }
      if (config_.obstacle_memory_last_seen && isMover(r.obstacle) &&
          r.seen_s - r.first_s >= config_.obstacle_memory_last_seen_min_report_s) {
        DynamicObstacle standing = r.obstacle;  // where it was last seen, at rest
        standing.velocity.setZero();
        input.obstacles.push_back(standing);
      }
    }
  }
  if (config_.avoid_side_cut_movers) addClosingSideCutMovers(input);
  if (config_.trail_ghost_s > 0.0) addTrailingCopies(input.obstacles);
  if (config_.turn_back_copy_range_m > 0.0)
    addTurnedBackCopies(input.state.position, input.obstacles);
  bool replan = input.time_s >= next_replan_s_;
  if (!replan && trajectory_ && currentTrajectoryCollides(input)) replan = true;
  if (!replan) return;
  next_replan_s_ = input.time_s + config_.replan_period_s;
  if (config_.keep_in_view_deg > 0.0) {  // read by setTrajectory
    seen_ = raw_input.obstacles;
    if (config_.keep_side_cut_in_view) side_cut_ = raw_input.side_cut_movers;
  }
  plan(input);
}

std::optional<DynamicObstacle> coastTurningAtWalls(const StaticMapView& map, double unseen_s,
                                                   double ahead_s, DynamicObstacle& o) {
  const Vec2 v = o.velocity.head<2>();
  const double speed = v.norm();
  const double walk_m = unseen_s * speed;
  const Vec2 dir = isMover(o) ? Vec2(v / speed) : Vec2::Zero();
  // A standing one coasts as is (a guess of a few centimetres).
  const std::optional<double> wall =
      isMover(o)
          ? distanceToWall(map, o.position, dir, o.size, walk_m + std::max(0.0, ahead_s) * speed)
          : std::nullopt;
  if (!wall) {
    o.position.head<2>() += unseen_s * v;
    return std::nullopt;
  }
  if (*wall < walk_m) {
    // Turned back at the wall; once only (walking back, it crosses its own trail, whose voxels
    // the map may still hold where the camera has not looked since).
    o.position.head<2>() += (2.0 * *wall - walk_m) * dir;
    o.velocity.head<2>() = -v;
    return std::nullopt;
  }
  o.position.head<2>() += walk_m * dir;
  DynamicObstacle mirror = o;
  mirror.position.head<2>() += 2.0 * (*wall - walk_m) * dir;
  mirror.velocity.head<2>() = -v;
  return mirror;
}

namespace {

// Appends to `obstacles` the copy that copyOf(o, copy) makes of each obstacle o moving at
// 0.3 m/s or more (standing people and static objects get none); copyOf starts from `copy`
// equal to o and returns false to make none.
template <class CopyOf>
void appendCopiesOfMovers(std::vector<DynamicObstacle>& obstacles, CopyOf copyOf) {
  const std::size_t n = obstacles.size();
  obstacles.reserve(2 * n);  // the references below stay valid while copies are appended
  for (std::size_t i = 0; i < n; ++i) {
    const DynamicObstacle& o = obstacles[i];
    if (!isMover(o)) continue;
    DynamicObstacle copy = o;
    if (copyOf(o, copy)) obstacles.push_back(copy);
  }
}

}  // namespace

void VigoPlanner::addClosingSideCutMovers(PlannerInput& input) {
  const Vec2 v = input.state.velocity.head<2>();
  for (DynamicObstacle o : input.side_cut_movers) {
    if (!closesOn(o, (o.position - input.state.position).head<2>(), v)) continue;
    o.size.x() = std::max(o.size.x(), kPersonFootprintM);
    o.size.y() = std::max(o.size.y(), kPersonFootprintM);
    input.obstacles.push_back(o);
  }
}

bool VigoPlanner::sideCutMoverCloses(const PlannerInput& input) const {
  const Vec2 v = input.state.velocity.head<2>();
  for (const DynamicObstacle& o : input.side_cut_movers) {
    const Vec2 d = (o.position - input.state.position).head<2>();
    if (d.norm() <= config_.look_range_m && closesOn(o, d, v)) return true;
  }
  return false;
}

void VigoPlanner::addTrailingCopies(std::vector<DynamicObstacle>& obstacles) const {
  appendCopiesOfMovers(obstacles, [&](const DynamicObstacle& o, DynamicObstacle& copy) {
    copy.position.head<2>() -= config_.trail_ghost_s * o.velocity.head<2>();
    return true;
  });
}

void VigoPlanner::addTurnedBackCopies(const Vec3& drone,
                                      std::vector<DynamicObstacle>& obstacles) const {
  appendCopiesOfMovers(obstacles, [&](const DynamicObstacle& o, DynamicObstacle& copy) {
    const Eigen::Vector2d away = (o.position - drone).head<2>();
    if (away.norm() > config_.turn_back_copy_range_m) return false;
    if (o.velocity.head<2>().dot(away) <= 0.0) return false;  // walking toward the drone
    copy.velocity.head<2>() = -o.velocity.head<2>();
    return true;
  });
}

void VigoPlanner::plan(const PlannerInput& input) {
  const auto wall_start = WallClock::now();
  const StaticMapView& map = *input.map;
  const double now = input.time_s;
  stats_.replans += 1;
  last_plan_ = VigoPlanDiagnostics{};

  double start_yaw = 0.0;
  const BsplineState start = planStart(input, &start_yaw);
  last_plan_.start = start;
  last_plan_.start_yaw = start_yaw;
  last_plan_.obstacles = input.obstacles;
  if (now < config_.start_hold_s) {  // warm-up: hover while perception builds its tracks
    setTrajectory(hoverTrajectory(start.position), map, now, start_yaw);
    finishPlan(input, wall_start, true, "");
    return;
  }
  const Vec3 local_goal = freeLocalGoal(input.goal, start.position, map);
  last_plan_.local_goal = local_goal;

  const double dist = (local_goal - start.position).norm();
  if (map.isInflatedOccupied(local_goal) && dist > config_.min_plan_distance_m) {
    finishPlan(input, wall_start, false, "no free local goal on the way to the goal");
    return;
  }
  if (dist < config_.min_plan_distance_m && start.velocity.norm() < config_.yaw_min_speed_mps) {
    // At the goal and at rest: hover where we are.
    setTrajectory(hoverTrajectory(start.position), map, now, start_yaw);
    finishPlan(input, wall_start, true, "");
    return;
  }
  const VigoPlannerConfig* path_config = &config_;
  VigoPlannerConfig yielding;
  if (config_.side_cut_yield_speed_mps > 0.0 && sideCutMoverCloses(input)) {
    yielding = config_;
    yielding.cruise_speed_mps =
        std::min(config_.cruise_speed_mps, config_.side_cut_yield_speed_mps);
    path_config = &yielding;
  }
  const auto initial = initialControlPoints(start, local_goal, *path_config);
  if (!initial) {
    finishPlan(input, wall_start, false, "B-spline fit of the initial path failed");
    return;
  }
  ReguideResult result =
      optimizer_.optimize(*initial, config_.knot_interval_s, map, input.obstacles);
  last_plan_.reguide_iterations = result.reguide_iterations;
  last_plan_.solver_iterations = result.solver_iterations;
  if (!result.success && result.static_collision && config_.fallback_astar)
    retryFromAstarPath(start, local_goal, map, input.obstacles, &result);
  if (result.success && config_.candidate_clearance_m > 0.0 && !input.obstacles.empty())
    chooseCandidate(start, local_goal, map, input.obstacles, &result);
  last_plan_.guides = result.guides;
  if (!result.success) {
    escapeOrFail(input, start, start_yaw, wall_start, result.failure);
    return;
  }
  bool look_around = true;
  if (config_.unseen_plan_looks_ahead) {
    const BsplineTrajectory& traj = result.trajectory;
    const double until = std::min(traj.duration(), VigoPlannerConfig::kUnseenPlanCheckS);
    const int n = std::max(1, static_cast<int>(std::ceil(until / 0.05)));
    for (int i = 1; i <= n && look_around; ++i)
      look_around = !map.isUnknown(traj.position(until * i / n));
  }
  setTrajectory(result.trajectory, map, now, start_yaw, look_around);
  finishPlan(input, wall_start, true, "");
}

BsplineState VigoPlanner::planStart(const PlannerInput& input, double* start_yaw) const {
  // The trajectory being flown (continuity), or odometry on the first plan or when the
  // vehicle has drifted away from it.
  BsplineState start{input.state.position, input.state.velocity, input.state.acceleration};
  *start_yaw = first_plan_ ? input.state.yaw() : start_yaw_;
  if (trajectory_) {
    const double tau = input.time_s - trajectory_start_s_;
    const BsplineState s = trajectory_->state(tau);
    if (tau <= trajectory_->duration() &&
        (s.position - input.state.position).norm() <= config_.max_tracking_error_m) {
      start = s;
    } else if ((s.position - input.state.position).norm() <= config_.max_tracking_error_m) {
      start = BsplineState{s.position, Vec3::Zero(), Vec3::Zero()};
    }
    *start_yaw = yawAt(input.time_s);
  }
  if (!config_.optimizer.plan_in_z) {
    start.velocity.z() = 0.0;
    start.acceleration.z() = 0.0;
  }
  return start;
}

Vec3 VigoPlanner::freeLocalGoal(const Vec3& episode_goal, const Vec3& from,
                                const StaticMapView& map) const {
  // On the straight way to the episode goal, within the planning horizon, moved back toward
  // the start while it is inside an inflated obstacle.
  Vec3 goal = episode_goal;
  if (!config_.optimizer.plan_in_z) goal.z() = config_.flight_height_m;
  Vec3 to_goal = goal - from;
  const double goal_dist = to_goal.norm();
  Vec3 local_goal = goal;
  if (goal_dist > config_.max_path_length_m)
    local_goal = from + to_goal * (config_.max_path_length_m / goal_dist);
  const double len = (local_goal - from).norm();
  const int steps = static_cast<int>(std::ceil(len / map.resolution()));
  const Vec3 outer = local_goal;
  for (int s = 1; s <= steps && map.isInflatedOccupied(local_goal); ++s)
    local_goal = outer + (from - outer) * (static_cast<double>(s) / steps);
  return local_goal;
}

BsplineTrajectory VigoPlanner::hoverTrajectory(const Vec3& at) const {
  ControlPoints hover(3, BsplineTrajectory::kMinPoints + 3);
  for (Eigen::Index i = 0; i < hover.cols(); ++i) hover.col(i) = at;
  return BsplineTrajectory(hover, config_.knot_interval_s);
}

void VigoPlanner::retryFromAstarPath(const BsplineState& start, const Vec3& local_goal,
                                     const StaticMapView& map,
                                     const std::vector<DynamicObstacle>& obstacles,
                                     ReguideResult* result) {
  // Fallback path (see fallback_astar in the header): the straight initial path could not
  // be bent around the static obstacles; start once more from an A* path to the local goal.
  // The path keeps fallback_clearance_m from the inflated obstacles where it can (a path
  // along the inflation boundary is cut at the corners by the fitted B-spline).
  const OccupancyAstar astar(config_.optimizer.guide.astar);
  const ClearanceMapView roomy(map, config_.fallback_clearance_m);
  AstarResult path = astar.search(start.position, local_goal, roomy);
  std::vector<Vec3> way = path.ok ? shortcutPath(path.path, roomy) : std::vector<Vec3>{};
  if (!path.ok) {
    path = astar.search(start.position, local_goal, map);
    if (path.ok) way = shortcutPath(path.path, map);
  }
  const auto alt = path.ok ? initialControlPoints(start, way, config_) : std::nullopt;
  if (!alt) {
    result->failure +=
        path.ok ? "; fit of the A* path failed" : "; no A* path to the local goal: " + path.failure;
    return;
  }
  ReguideResult second = optimizer_.optimize(*alt, config_.knot_interval_s, map, obstacles);
  last_plan_.reguide_iterations += second.reguide_iterations;
  last_plan_.solver_iterations += second.solver_iterations;
  if (second.success) {
    *result = std::move(second);
  } else {
    result->failure += "; from the A* path: " + second.failure;
  }
}

namespace {
// worstClearance at samples 0.05 s apart over [0, horizon_s].
template <typename PositionAt>
double clearanceOverHorizon(double horizon_s, PositionAt position_at,
                            const std::vector<DynamicObstacle>& obstacles) {
  constexpr double kStep = 0.05;
  const int steps = static_cast<int>(std::ceil(horizon_s / kStep));
  return worstClearance(
      steps, [&](int k) { return std::min(horizon_s, k * kStep); }, position_at, obstacles);
}
}  // namespace

double predictedClearance(const BsplineTrajectory& traj,
                          const std::vector<DynamicObstacle>& obstacles, double horizon_s) {
  return clearanceOverHorizon(
      horizon_s, [&](double t) { return traj.position(std::min(t, traj.duration())); }, obstacles);
}

void VigoPlanner::chooseCandidate(const BsplineState& start, const Vec3& local_goal,
                                  const StaticMapView& map,
                                  const std::vector<DynamicObstacle>& obstacles,
                                  ReguideResult* result) {
  const double horizon = config_.optimizer.field.prediction_horizon_s;
  const double cap = config_.candidate_clearance_m;
  double best = std::min(cap, predictedClearance(result->trajectory, obstacles, horizon));
  if (best >= cap) return;
  std::vector<ControlPoints> initials;
  VigoPlannerConfig slow = config_;
  slow.cruise_speed_mps *= config_.candidate_slow_factor;
  if (auto c = initialControlPoints(start, local_goal, slow)) initials.push_back(std::move(*c));
  const Vec3 way = local_goal - start.position;
  if (config_.candidate_side_offset_m > 0.0 && way.head<2>().norm() > 1e-6) {
    const Vec3 side = Vec3(-way.y(), way.x(), 0.0) / way.head<2>().norm();
    for (const double sign : {1.0, -1.0}) {
      const Vec3 mid = start.position + 0.5 * way + sign * config_.candidate_side_offset_m * side;
      if (map.isInflatedOccupied(mid)) continue;
      if (auto c = initialControlPoints(start, std::vector<Vec3>{start.position, mid, local_goal},
                                        config_))
        initials.push_back(std::move(*c));
    }
  }
  for (const ControlPoints& initial : initials) {
    ReguideResult r = optimizer_.optimize(initial, config_.knot_interval_s, map, obstacles);
    last_plan_.reguide_iterations += r.reguide_iterations;
    last_plan_.solver_iterations += r.solver_iterations;
    if (!r.success) continue;
    const double c = std::min(cap, predictedClearance(r.trajectory, obstacles, horizon));
    if (c > best + 1e-9) {
      best = c;
      *result = std::move(r);
      if (best >= cap) return;
    }
  }
}

void VigoPlanner::escapeOrFail(const PlannerInput& input, const BsplineState& start,
                               double start_yaw, WallClock::time_point wall_start,
                               const std::string& failure) {
  // Deviation from the paper (documented in the header): holding position in front of an
  // approaching person is a collision waiting to happen, so before giving up try to move
  // out of the predicted cones. The escape trajectory is optimised and checked exactly like
  // any other (same costs, same static and dynamic collision checks); the call still counts
  // as a planner failure.
  const double now = input.time_s;
  noteFailure(now);
  const bool nothing_to_fly = !trajectory_ || now - trajectory_start_s_ >= trajectory_->duration();
  const bool stuck = config_.stuck_escape_s > 0.0 && nothing_to_fly &&
                     now - *failing_since_s_ >= config_.stuck_escape_s - 1e-9;
  const bool keep_previous = !stuck && trajectory_ && !currentTrajectoryCollides(input);
  bool blind = false;  // the escape's way crosses never-observed space
  if (const auto esc = keep_previous ? std::nullopt
                                     : escape(start, input.state.yaw(), *input.map, input.obstacles,
                                              stuck, &blind)) {
    const bool look_ahead =
        config_.escape_looks_ahead || (config_.unseen_escape_looks_ahead && blind);
    setTrajectory(*esc, *input.map, now, start_yaw, !look_ahead);
    stats_.failures += 1;
    last_failure_ = failure + (stuck ? " (escaping, stuck)" : " (escaping)");
    recordPlanTime(wall_start);
    first_plan_ = false;
    if (stuck) failing_since_s_ = now + esc->duration();  // wait at rest again before the next
    return;
  }
  finishPlan(input, wall_start, false, failure);
}

void VigoPlanner::recordPlanTime(WallClock::time_point wall_start) {
  const double ms =
      std::chrono::duration<double, std::milli>(WallClock::now() - wall_start).count();
  stats_.plan_wall_ms.push_back(ms);
  last_plan_.wall_ms = ms;
}

void VigoPlanner::finishPlan(const PlannerInput& input, WallClock::time_point wall_start, bool ok,
                             const std::string& why) {
  recordPlanTime(wall_start);
  last_plan_.success = ok;
  if (ok) {
    first_plan_ = false;
    failing_since_s_.reset();
    return;
  }
  noteFailure(input.time_s);
  stats_.failures += 1;
  last_failure_ = why;
  // Keep flying the previous trajectory while it is still collision-free.
  if (trajectory_ && !currentTrajectoryCollides(input)) return;
  trajectory_.reset();
  yaw_profile_.clear();
}

void VigoPlanner::noteFailure(double now) {
  if (!failing_since_s_) failing_since_s_ = now;
}

namespace {

// No inflated occupancy within `radius` of the straight way a -> b (horizontally; sampled at
// the map's resolution along the way and on rings of 16 directions around each sample).
bool wayKeepsClear(const StaticMapView& map, const Vec3& a, const Vec3& b, double radius) {
  const double res = map.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / res)));
  const int rings = static_cast<int>(std::ceil(radius / res - 1e-9));
  for (int i = 0; i <= n; ++i) {
    const Vec3 q = a + (b - a) * (static_cast<double>(i) / n);
    if (map.isInflatedOccupied(q)) return false;
    for (int r = 1; r <= rings; ++r) {
      const double d = std::min(radius, r * res);
      for (int k = 0; k < 16; ++k) {
        const double t = 2.0 * M_PI * k / 16.0;
        if (map.isInflatedOccupied(q + d * Vec3(std::cos(t), std::sin(t), 0.0))) return false;
      }
    }
  }
  return true;
}

}  // namespace

std::optional<BsplineTrajectory> VigoPlanner::escape(const BsplineState& start, double heading,
                                                     const StaticMapView& map,
                                                     const std::vector<DynamicObstacle>& obstacles,
                                                     bool stuck, bool* unseen_way) const {
  if (config_.escape_directions <= 0 || config_.escape_attempts <= 0) return std::nullopt;
  if (!stuck && (!config_.optimizer.dynamic_enabled || obstacles.empty())) return std::nullopt;
  // Predicted clearance of a straight move start -> candidate at the cruise speed against the
  // obstacles' linear predictions over the prediction horizon (time-aligned).
  const double horizon = config_.optimizer.field.prediction_horizon_s;
  auto clearance = [&](const Vec3& to) {
    const double len = (to - start.position).norm();
    return worstClearance(
        20, [&](int k) { return horizon * k / 20.0; },
        [&](double t) {
          const double s = std::min(len, config_.cruise_speed_mps * t);
          return len > 1e-9 ? Vec3(start.position + (to - start.position) * (s / len))
                            : start.position;
        },
        obstacles);
  };
  // The way to `to` crosses space the map has never observed.
  auto unseen = [&](const Vec3& to) {
    const int n =
        std::max(1, static_cast<int>(std::ceil((to - start.position).norm() / map.resolution())));
    for (int i = 1; i <= n; ++i)
      if (map.isUnknown(start.position + (to - start.position) * (static_cast<double>(i) / n)))
        return true;
    return false;
  };
  // Ranked: seen ways first (escape_seen_first); when stuck, then ways that keep
  // stuck_escape_clearance_m from the map; then by score, the larger first (the predicted
  // clearance, or when stuck the nearness to the goal).
  struct Candidate {
    bool unseen{false};  // ranked after the seen ways (escape_seen_first)
    bool clear{true};
    double score{0.0};
    Vec3 to;
    bool blind{false};  // the way crosses never-observed space
  };
  std::vector<Candidate> candidates;
  auto addCandidate = [&](Vec3 to) {
    if (!config_.optimizer.plan_in_z) to.z() = config_.flight_height_m;
    if (map.isInflatedOccupied(to)) return;
    const bool blind =
        (config_.escape_seen_first || config_.unseen_escape_looks_ahead) && unseen(to);
    const bool unseen_way = config_.escape_seen_first && blind;
    if (stuck)
      candidates.push_back(
          {unseen_way, wayKeepsClear(map, start.position, to, config_.stuck_escape_clearance_m),
           -(to - goal_).head<2>().norm(), to, blind});
    else
      candidates.push_back({unseen_way, true, clearance(to), to, blind});
  };
  for (int k = 0; k < config_.escape_directions; ++k) {
    const double a = 2.0 * M_PI * k / config_.escape_directions;
    if (std::abs(wrapAngle(a - heading)) > config_.escape_max_bearing_deg * M_PI / 180.0 + 1e-9)
      continue;
    addCandidate(start.position + config_.escape_distance_m * Vec3(std::cos(a), std::sin(a), 0.0));
  }
  if (config_.escape_retreat_m > 0.0)
    for (const Vec3& to :
         retreatGoals(start.position, config_.escape_distance_m, 2.0 * map.resolution()))
      addCandidate(to);
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    if (a.unseen != b.unseen) return !a.unseen;
    if (a.clear != b.clear) return a.clear;
    return a.score > b.score;
  });
  const int attempts = std::min<int>(config_.escape_attempts, static_cast<int>(candidates.size()));
  std::optional<BsplineTrajectory> contingency;
  bool contingency_blind = false;
  double contingency_clearance = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < attempts; ++k) {
    const Candidate& c = candidates[static_cast<std::size_t>(k)];
    const auto initial = initialControlPoints(start, c.to, config_);
    if (!initial) continue;
    ReguideResult r = optimizer_.optimize(*initial, config_.knot_interval_s, map, obstacles);
    if (r.success) {
      if (unseen_way) *unseen_way = c.blind;
      return r.trajectory;
    }
    if (config_.contingency_clearance_m > 0.0 && r.last_pass && !r.static_collision) {
      const double cl = predictedClearance(r.trajectory, obstacles, horizon);
      if (cl > contingency_clearance) {
        contingency_clearance = cl;
        contingency = std::move(r.trajectory);
        contingency_blind = c.blind;
      }
    }
  }
  if (contingency) {
    // Holding: the drone stays where it is while the obstacles walk on.
    const double hold = clearanceOverHorizon(
        horizon, [&](double) { return start.position; }, obstacles);
    if (hold < config_.contingency_clearance_m &&
        contingency_clearance > hold + kContingencyGainM) {
      if (unseen_way) *unseen_way = contingency_blind;
      return contingency;
    }
  }
  return std::nullopt;
}

std::vector<Vec3> VigoPlanner::retreatGoals(const Vec3& from, double distance,
                                            double min_distance) const {
  std::vector<Vec3> out;
  for (auto it = flown_.rbegin(); it != flown_.rend(); ++it) {
    Vec3 d = *it - from;
    d.z() = 0.0;
    const double n = d.norm();
    if (n < min_distance) continue;
    out.push_back(from + d * (std::min(n, distance) / n));
  }
  return out;
}

namespace {

// hull_face_margin_m: the nearest occupied point is searched every kFaceSampleS along the
// first kFaceHorizonS of a trajectory (replanned every 0.1 s, so the rest is never flown), on
// a grid of half the map's resolution.
constexpr double kFaceSampleS = 0.1;
constexpr double kFaceHorizonS = 2.5;

struct Nearest {
  double distance{0.0}, bearing{0.0};
};

// The nearest occupied point of `map` around traj's position every kFaceSampleS from its
// start over its first kFaceHorizonS, within the hull's half diagonal plus the margin (none:
// nullopt).
std::vector<std::optional<Nearest>> faceSamples(const BsplineTrajectory& traj,
                                                const StaticMapView& map,
                                                const VigoPlannerConfig& config) {
  const double res = map.resolution(), step = 0.5 * res;
  // Beyond the half diagonal plus the margin no heading can touch the surface; the grid's
  // spacing may put the nearest sample up to step / sqrt(2) farther than the surface.
  const double reach = std::sqrt(2.0) * config.hull_half_width_m + config.hull_face_margin_m;
  const int n = static_cast<int>(std::ceil(reach / step));
  const double slack = step * std::sqrt(0.5);
  const double horizon = std::min(traj.duration(), kFaceHorizonS);
  std::vector<std::optional<Nearest>> out;
  for (double t = 0.0; t <= horizon + 1e-9; t += kFaceSampleS) {
    const Vec3 p = traj.position(t);
    double best = reach + slack, bearing = 0.0;
    bool found = false;
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        const double d = std::hypot(i * step, j * step);
        if (d >= best) continue;
        for (int k = -1; k <= 1; ++k) {
          if (map.isOccupied(p + Vec3(i * step, j * step, k * res))) {
            best = d;
            bearing = std::atan2(j * step, i * step);
            found = true;
            break;
          }
        }
      }
    }
    out.push_back(found ? std::optional<Nearest>(Nearest{std::max(0.0, best - slack), bearing})
                        : std::nullopt);
  }
  return out;
}

}  // namespace

double headingFacingSurface(double heading, double way, double bearing, double distance,
                            double half_width, double margin) {
  // Extent toward the surface at an angle a between its direction and a face's normal (at
  // most 45 deg: the hull is the same every 90 deg): half_width (cos a + sin a), which is
  // sqrt(2) half_width cos(45 deg - a).
  const double ratio = (distance - margin) / (std::sqrt(2.0) * half_width);
  const double max_off = 0.25 * M_PI - std::acos(std::clamp(ratio, std::sqrt(0.5), 1.0));
  if (max_off >= 0.25 * M_PI) return heading;
  // The face nearest to the way's direction: turning to another would sweep a corner past
  // the surface.
  const double quarter = 0.5 * M_PI;
  const double face = bearing + quarter * std::round(wrapAngle(way - bearing) / quarter);
  const double off = wrapAngle(heading - face);
  if (std::abs(off) <= max_off) return heading;
  return wrapAngle(face + std::copysign(max_off, off));
}

void VigoPlanner::setTrajectory(const BsplineTrajectory& traj, const StaticMapView& map,
                                double start_s, double start_yaw, bool look_around) {
  trajectory_ = traj;
  trajectory_start_s_ = start_s;
  start_yaw_ = start_yaw;
  // Yaw toward the goal or the direction of travel, rate-limited, integrated once per
  // trajectory so that setpoint() stays a pure function of time.
  // threat_look_deg: one offset for the whole trajectory, from where it starts (the next
  // replan, a tenth of a second on, looks again).
  double threat_offset = 0.0;
  if (look_around && config_.threat_look_deg > 0.0 && traj.duration() > 0.0) {
    const Vec3 v = traj.velocity(0.0);
    if (v.head<2>().norm() > config_.yaw_min_speed_mps) {
      ThreatLookParams params;
      params.max_offset_rad = config_.threat_look_deg * M_PI / 180.0;
      params.half_angle_rad = view_half_angle_rad_;
      params.walk_speed_mps = config_.threat_walk_speed_mps;
      params.horizon_s = config_.threat_horizon_s;
      threat_offset =
          threatOffset(view_history_, map, traj, start_s, std::atan2(v.y(), v.x()), params);
    }
  }
  const std::vector<std::optional<Nearest>> face = config_.hull_face_margin_m > 0.0
                                                       ? faceSamples(traj, map, config_)
                                                       : std::vector<std::optional<Nearest>>{};
  auto heading = [&](double t) -> std::optional<double> {
    const Vec3 v = traj.velocity(t);
    const Vec3 to_goal = goal_ - traj.position(t);
    const bool far = to_goal.head<2>().norm() > 1.0;  // near the goal: face the travel direction
    Vec3 dir = config_.yaw_to_goal && far ? to_goal : v;
    if (v.head<2>().norm() <= config_.yaw_min_speed_mps) return std::nullopt;
    if (!config_.yaw_to_goal && config_.yaw_lead_s > 0.0) {
      // Look where the drone will be: the chord to its position yaw_lead_s ahead.
      const Vec3 chord =
          traj.position(std::min(t + config_.yaw_lead_s, traj.duration())) - traj.position(t);
      if (chord.head<2>().norm() > 0.05) dir = chord;
    }
    double target = std::atan2(dir.y(), dir.x());
    const double way = target;
    if (look_around) {
      bool drawn = false;
      target = lookAround(traj, t, start_s, target, &drawn);
      if (!drawn && threat_offset != 0.0) target += threat_offset;
    }
    if (config_.scan_amplitude_deg > 0.0)
      target += config_.scan_amplitude_deg * M_PI / 180.0 *
                std::sin(2.0 * M_PI * (start_s + t) / config_.scan_period_s);
    if (!face.empty()) {
      // The nearest surface over [t, t + lead] (from the sample before t), if any.
      const auto first = static_cast<std::size_t>(std::floor(t / kFaceSampleS));
      const auto last =
          static_cast<std::size_t>(std::floor((t + config_.hull_face_lead_s) / kFaceSampleS));
      const Nearest* nearest = nullptr;
      for (std::size_t i = first; i <= last && i < face.size(); ++i)
        if (face[i] && (!nearest || face[i]->distance < nearest->distance)) nearest = &*face[i];
      if (nearest)
        target = headingFacingSurface(target, way, nearest->bearing, nearest->distance,
                                      config_.hull_half_width_m, config_.hull_face_margin_m);
    }
    return target;
  };
  yaw_profile_ = YawProfile(traj.duration(), config_.yaw_step_s, config_.yaw_rate_max_radps,
                            start_yaw, heading);
}

namespace {

// The distance and bearing from p to the nearest obstacle of `obstacles` within range_m, each
// moved on by its velocity for t, among those accept(o, offset) lets through; nullopt if none.
template <class Accept>
std::optional<Nearest> nearestBearing(const std::vector<DynamicObstacle>& obstacles, const Vec3& p,
                                      double t, double range_m, Accept accept) {
  std::optional<Nearest> nearest;
  for (const DynamicObstacle& o : obstacles) {
    const Vec2 d = (o.position + t * o.velocity - p).head<2>();
    if (d.norm() < (nearest ? nearest->distance : range_m) && accept(o, d))
      nearest = Nearest{d.norm(), std::atan2(d.y(), d.x())};
  }
  return nearest;
}

}  // namespace

double VigoPlanner::lookAround(const BsplineTrajectory& traj, double tau, double start_s,
                               double heading, bool* drawn) const {
  const Vec3 p = traj.position(tau);
  const double t = start_s + tau - unseen_s_;  // time since the estimates
  bool unused = false;
  bool& by_person = drawn != nullptr ? *drawn : unused;
  by_person = true;
  if (config_.look_covers_most) return coveringHeading(p, t, heading);
  if (config_.look_offset_deg > 0.0) {
    const auto unseen = nearestBearing(
        unseen_, p, t, config_.look_range_m, [&](const DynamicObstacle& o, const Vec2& d) {
          return !config_.look_only_approaching || o.velocity.head<2>().dot(d) < 0.0;
        });
    const double max_offset = config_.look_offset_deg * M_PI / 180.0;
    if (unseen)
      return heading + std::clamp(wrapAngle(unseen->bearing - heading), -max_offset, max_offset);
  }
  if (config_.keep_in_view_deg > 0.0) {
    // Standing people and static objects draw no turn.
    auto seen = nearestBearing(seen_, p, t, config_.look_range_m,
                               [](const DynamicObstacle& o, const Vec2&) { return isMover(o); });
    if (config_.keep_side_cut_in_view && !side_cut_.empty()) {
      // A nearer track cut by the view's side, if it closes on the drone.
      const Vec2 v = traj.velocity(tau).head<2>();
      const auto cut = nearestBearing(
          side_cut_, p, t, seen ? seen->distance : config_.look_range_m,
          [&](const DynamicObstacle& o, const Vec2& d) { return closesOn(o, d, v); });
      if (cut) seen = cut;
    }
    if (seen) {
      const double keep = config_.keep_in_view_deg * M_PI / 180.0;
      const double max_turn = config_.keep_in_view_max_deg * M_PI / 180.0;
      const double off = wrapAngle(seen->bearing - heading);
      const double turn = off > keep ? off - keep : (off < -keep ? off + keep : 0.0);
      return heading + std::clamp(turn, -max_turn, max_turn);
    }
  }
  by_person = false;
  return heading;
}

double VigoPlanner::coveringHeading(const Vec3& p, double t, double heading) const {
  struct Weighed {
    double bearing, window, weight;
  };
  std::vector<Weighed> people;
  const double keep = config_.keep_in_view_deg * M_PI / 180.0;
  auto add = [&](const std::vector<DynamicObstacle>& obstacles, double window, double factor,
                 bool unseen) {
    for (const DynamicObstacle& o : obstacles) {
      const Vec2 d = (o.position + t * o.velocity - p).head<2>();
      if (d.norm() >= config_.look_range_m || (!unseen && !isMover(o))) continue;
      if (unseen && config_.look_only_approaching && o.velocity.head<2>().dot(d) >= 0.0) continue;
      people.push_back({std::atan2(d.y(), d.x()), window, factor / std::max(d.norm(), 0.5)});
    }
  };
  if (config_.keep_in_view_deg > 0.0) add(seen_, keep, 1.0, false);
  if (config_.look_offset_deg > 0.0) add(unseen_, 0.5 * keep, 2.0, true);
  if (people.empty()) return heading;
  constexpr double kStep = 5.0 * M_PI / 180.0;
  const double max_turn =
      std::max(config_.look_offset_deg, config_.keep_in_view_max_deg) * M_PI / 180.0;
  const int steps = static_cast<int>(std::floor(max_turn / kStep + 1e-9));
  double best = 0.0, best_turn = 0.0;
  for (int k = 0; k <= steps; ++k)
    for (int sign : {1, -1}) {  // least turn first, so the first of equal scores is kept
      if (k == 0 && sign < 0) continue;
      const double turn = sign * k * kStep;
      double score = 0.0;
      for (const Weighed& w : people)
        if (std::abs(wrapAngle(w.bearing - (heading + turn))) <= w.window + 1e-9) score += w.weight;
      if (score > best + 1e-9) {
        best = score;
        best_turn = turn;
      }
    }
  return heading + best_turn;
}

double VigoPlanner::yawAt(double time_s) const {
  if (yaw_profile_.empty()) return start_yaw_;
  return yaw_profile_.at(time_s - trajectory_start_s_);
}

std::optional<Setpoint> VigoPlanner::setpoint(double time_s) const {
  if (!trajectory_) return std::nullopt;
  const BsplineState s = trajectory_->trackedState(std::max(0.0, time_s - trajectory_start_s_));
  Setpoint sp;
  sp.position = s.position;
  sp.velocity = s.velocity;
  sp.acceleration = s.acceleration;
  sp.yaw = yawAt(time_s);
  return sp;
}

PlannerDiagnostics VigoPlanner::diagnostics() const {
  PlannerDiagnostics d;
  for (const GuidePair& g : last_plan_.guides) d.guides.push_back({g.point, g.direction});
  const RecedingHorizonParams& field = config_.optimizer.field;
  std::optional<double> end_margin;
  if (field.shape == FieldShape::kTube) end_margin = field.safety_distance_m;
  if (field.shape == FieldShape::kFrustum) end_margin = field.end_margin_m;
  d.cone = PlannerDiagnostics::Cone{field.use_prediction ? field.prediction_horizon_s : 0.0,
                                    field.safety_distance_m, end_margin};
  PlannerDiagnostics::Call call;
  call.start = last_plan_.start;
  call.start_yaw = last_plan_.start_yaw;
  call.obstacles = last_plan_.obstacles;
  call.success = last_plan_.success;
  if (trajectory_) call.trajectory = trajectory_->controlPoints();
  d.last_call = std::move(call);
  return d;
}

std::vector<Vec3> VigoPlanner::currentTrajectory() const {
  std::vector<Vec3> out;
  if (!trajectory_) return out;
  return trajectory_->sampledPositions(config_.trajectory_sample_step_s);
}

std::unique_ptr<Planner> makeVigoPlanner(const ConfigNode& cfg) {
  return std::make_unique<VigoPlanner>(VigoPlannerConfig::fromConfig(cfg));
}

}  // namespace vigo
