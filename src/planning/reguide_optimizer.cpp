#include "planning/reguide_optimizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <utility>
#include <vector>

#include "planning/lbfgs_adapter.h"

namespace vigo {

ReguideConfig ReguideConfig::fromConfig(const ConfigNode& optimizer, const ConfigNode& dynamic,
                                        const ConfigNode& guide, double v_max, double a_max) {
  ReguideConfig c;
  c.v_max_mps = v_max;
  c.a_max_mps2 = a_max;
  if (optimizer.valid()) {
    const ConfigNode& o = optimizer;
    o.expectKeys({"weight_control",
                  "weight_smooth",
                  "weight_static",
                  "weight_dynamic",
                  "inflate_factor",
                  "max_reguide_iterations",
                  "lbfgs_memory",
                  "lbfgs_max_iterations",
                  "lbfgs_epsilon",
                  "lbfgs_past",
                  "lbfgs_delta",
                  "lbfgs_max_linesearch",
                  "static_safe_distance_m",
                  "plan_in_z",
                  "static_check_step_fraction",
                  "feasibility_check_step_s",
                  "time_refine_iterations",
                  "time_refine_tolerance",
                  "control_limit_ratio",
                  "control_limit",
                  "static_penalty",
                  "anchor_scaled_start",
                  "time_scaling"});
    c.weight_control = o.getNonNegative("weight_control", c.weight_control);
    c.weight_smooth = o.getNonNegative("weight_smooth", c.weight_smooth);
    c.weight_static = o.getPositive("weight_static", c.weight_static);
    c.weight_dynamic = o.getPositive("weight_dynamic", c.weight_dynamic);
    c.inflate_factor = o.getInRange("inflate_factor", 1.0, 100.0, c.inflate_factor);
    c.max_reguide_iterations =
        o.getIntInRange("max_reguide_iterations", 1, 1000, c.max_reguide_iterations);
    c.lbfgs_memory = o.getIntInRange("lbfgs_memory", 1, 100, c.lbfgs_memory);
    c.lbfgs_max_iterations =
        o.getIntInRange("lbfgs_max_iterations", 1, 100000, c.lbfgs_max_iterations);
    c.lbfgs_epsilon = o.getPositive("lbfgs_epsilon", c.lbfgs_epsilon);
    c.lbfgs_past = o.getIntInRange("lbfgs_past", 0, 1000, c.lbfgs_past);
    c.lbfgs_delta = o.getNonNegative("lbfgs_delta", c.lbfgs_delta);
    c.lbfgs_max_linesearch =
        o.getIntInRange("lbfgs_max_linesearch", 1, 1000, c.lbfgs_max_linesearch);
    c.static_safe_distance_m = o.getPositive("static_safe_distance_m", c.static_safe_distance_m);
    c.plan_in_z = o.getBool("plan_in_z", c.plan_in_z);
    c.static_check_step_fraction =
        o.getInRange("static_check_step_fraction", 0.05, 1.0, c.static_check_step_fraction);
    c.time_refine_iterations =
        o.getIntInRange("time_refine_iterations", 0, 10, c.time_refine_iterations);
    c.time_refine_tolerance = o.getNonNegative("time_refine_tolerance", c.time_refine_tolerance);
    c.anchor_scaled_start = o.getBool("anchor_scaled_start", c.anchor_scaled_start);
    c.time_scaling = o.getBool("time_scaling", c.time_scaling);
    if (!c.time_scaling && (c.anchor_scaled_start || c.time_refine_iterations > 0))
      o.fail("anchor_scaled_start and time_refine_iterations need time_scaling: true");
    c.control_limit_ratio = o.getInRange("control_limit_ratio", 0.5, 1.0, c.control_limit_ratio);
    const std::string form =
        o.getString("control_limit", c.control_limit == ControlLimitForm::kAxis ? "axis" : "norm");
    if (form != "axis" && form != "norm")
      o.at("control_limit").fail("expected 'axis' or 'norm', got '" + form + "'");
    c.control_limit = form == "axis" ? ControlLimitForm::kAxis : ControlLimitForm::kNorm;
    const std::string shape =
        o.getString("static_penalty",
                    c.static_penalty == GuidePenaltyShape::kCubic ? "cubic" : "cubic_quadratic");
    if (shape != "cubic" && shape != "cubic_quadratic")
      o.at("static_penalty").fail("expected 'cubic' or 'cubic_quadratic', got '" + shape + "'");
    c.static_penalty =
        shape == "cubic" ? GuidePenaltyShape::kCubic : GuidePenaltyShape::kCubicQuadratic;
    c.feasibility_check_step_s =
        o.getInRange("feasibility_check_step_s", 0.001, 1.0, c.feasibility_check_step_s);
  }
  if (dynamic.valid()) {
    const ConfigNode& d = dynamic;
    d.expectKeys({"enabled", "use_prediction", "prediction_horizon_s", "safety_distance_m",
                  "obstacle_radius", "vertical_band", "vertical_margin_m", "check",
                  "check_horizon_s", "collision_margin_m", "check_step_s", "field_shape"});
    c.dynamic_enabled = d.getBool("enabled", c.dynamic_enabled);
    c.field.use_prediction = d.getBool("use_prediction", c.field.use_prediction);
    c.field.prediction_horizon_s =
        d.getPositive("prediction_horizon_s", c.field.prediction_horizon_s);
    c.field.safety_distance_m = d.getNonNegative("safety_distance_m", c.field.safety_distance_m);
    const std::string radius = d.getString(
        "obstacle_radius",
        c.field.radius == ObstacleRadius::kMinHalfWidth ? "min_half_width" : "half_diagonal");
    if (radius != "min_half_width" && radius != "half_diagonal")
      d.at("obstacle_radius")
          .fail("expected 'min_half_width' or 'half_diagonal', got '" + radius + "'");
    c.field.radius =
        radius == "min_half_width" ? ObstacleRadius::kMinHalfWidth : ObstacleRadius::kHalfDiagonal;
    c.field.vertical_band = d.getBool("vertical_band", c.field.vertical_band);
    static const std::array<std::pair<const char*, FieldShape>, 3> kShapes{
        {{"cone", FieldShape::kCone},
         {"tube", FieldShape::kTube},
         {"frustum", FieldShape::kFrustum}}};
    if (d.has("field_shape")) {
      const std::string shape = d.getString("field_shape");
      const auto it = std::find_if(kShapes.begin(), kShapes.end(),
                                   [&](const auto& k) { return shape == k.first; });
      if (it == kShapes.end())
        d.at("field_shape").fail("expected 'cone', 'tube' or 'frustum', got '" + shape + "'");
      c.field.shape = it->second;
    }
    c.field.vertical_margin_m = d.getNonNegative("vertical_margin_m", c.field.vertical_margin_m);
    const std::string check = d.getString(
        "check", c.dynamic_check == DynamicCheckMode::kCurrent
                     ? "current"
                     : (c.dynamic_check == DynamicCheckMode::kPredicted ? "predicted" : "swept"));
    if (check == "predicted") {
      c.dynamic_check = DynamicCheckMode::kPredicted;
    } else if (check == "current") {
      c.dynamic_check = DynamicCheckMode::kCurrent;
    } else if (check == "swept") {
      c.dynamic_check = DynamicCheckMode::kSwept;
    } else {
      d.at("check").fail("expected 'predicted', 'swept' or 'current', got '" + check + "'");
    }
    c.dynamic_check_horizon_s = d.getNonNegative("check_horizon_s", c.dynamic_check_horizon_s);
    c.dynamic_collision_margin_m =
        d.getNonNegative("collision_margin_m", c.dynamic_collision_margin_m);
    // The frustum's end circle is the check's collision circle.
    c.field.end_margin_m = c.dynamic_collision_margin_m;
    c.dynamic_check_step_s = d.getInRange("check_step_s", 0.005, 1.0, c.dynamic_check_step_s);
  }
  c.guide = GuidePointConfig::fromConfig(guide);
  c.guide.planar = !c.plan_in_z;
  return c;
}

bool TrajectoryChecks::staticCollision(const BsplineTrajectory& traj, const StaticMapView& map,
                                       double step_m, double t_from, std::vector<bool>* flagged) {
  const ControlPoints& p = traj.controlPoints();
  const int n = static_cast<int>(p.cols());
  if (flagged != nullptr) flagged->assign(static_cast<std::size_t>(std::max(n, 0)), false);
  if (!traj.valid()) return false;
  step_m = std::max(step_m, 1e-3);
  const double dt = traj.knotInterval();
  bool any = false;
  bool escaping = true;  // true until the first free sample
  for (int j = 0; j < traj.numSegments(); ++j) {
    if ((j + 1) * dt < t_from) continue;
    double poly = 0.0;
    for (int k = 0; k < 3; ++k) poly += (p.col(j + k + 1) - p.col(j + k)).norm();
    const int m = std::clamp(static_cast<int>(std::ceil(poly / step_m)), 1, 400);
    const int last = (j == traj.numSegments() - 1) ? m : m - 1;
    for (int s = 0; s <= last; ++s) {
      const double u = static_cast<double>(s) / m;
      const double t = (j + u) * dt;
      if (t < t_from) continue;
      const bool occ = map.isInflatedOccupied(traj.position(t));
      if (escaping) {
        if (occ) continue;
        escaping = false;
      }
      if (!occ) continue;
      any = true;
      if (flagged != nullptr)
        (*flagged)[static_cast<std::size_t>(j + 1 + (u >= 0.5 ? 1 : 0))] = true;
    }
  }
  return any;
}

bool TrajectoryChecks::dynamicCollision(const BsplineTrajectory& traj,
                                        const std::vector<DynamicObstacle>& obstacles,
                                        const ReguideConfig& config, double t_from) {
  if (!traj.valid() || obstacles.empty()) return false;
  const double t_end = std::min(traj.duration(), t_from + config.dynamic_check_horizon_s);
  const int steps = std::clamp(
      static_cast<int>(std::ceil((t_end - t_from) / config.dynamic_check_step_s)), 0, 10000);
  for (int s = 0; s <= steps; ++s) {
    const double t = steps > 0 ? t_from + (t_end - t_from) * s / steps : t_from;
    const Vec3 p = traj.position(t);
    for (const DynamicObstacle& o : obstacles) {
      const double ahead = config.dynamic_check == DynamicCheckMode::kCurrent ? 0.0 : t - t_from;
      const Vec3 c = o.position + ahead * Vec3(o.velocity.x(), o.velocity.y(), 0.0);
      // Planar like the field unless the field has a vertical band.
      const double half_z = 0.5 * o.size.z() + config.dynamic_collision_margin_m;
      if (config.field.vertical_band && std::abs(p.z() - c.z()) > half_z) continue;
      const double radius =
          obstacleRadius(o, config.field.radius) + config.dynamic_collision_margin_m;
      double d = (p.head<2>() - c.head<2>()).norm();
      if (config.dynamic_check == DynamicCheckMode::kSwept) {
        // Anywhere between where it is and where it would be at t: the nearest point of that
        // segment (its current position when it does not move).
        const Vec2 a = o.position.head<2>();
        const Vec2 ab = c.head<2>() - a;
        const double len2 = ab.squaredNorm();
        const double u = len2 > 0.0 ? std::clamp((p.head<2>() - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        d = (p.head<2>() - (a + u * ab)).norm();
      }
      if (d < radius) return true;
    }
  }
  return false;
}

namespace {

// C_control on the norms (paper Sec. III-C penalises V and A beyond the limits): quadratic
// hinge of |V_i| beyond v_lim and |A_i| beyond a_lim, normalised by the limits; adds the
// gradient with respect to the control points to *grad.
double normControlLimitCost(const ControlPoints& p, double dt, double v_lim, double a_lim,
                            ControlPoints* grad) {
  const Eigen::Index n = p.cols();
  if (n < 3 || !(dt > 0.0) || !(v_lim > 0.0) || !(a_lim > 0.0)) return 0.0;
  const double inv_dt = 1.0 / dt, inv_dt2 = inv_dt * inv_dt;
  double cost = 0.0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Vec3 v = (p.col(i + 1) - p.col(i)) * inv_dt;
    const double s = v.norm();
    if (s <= v_lim) continue;
    const double e = s - v_lim;
    cost += e * e / (v_lim * v_lim);
    const Vec3 dv = (2.0 * e / (v_lim * v_lim * s)) * v;  // d cost / d V_i
    grad->col(i + 1) += dv * inv_dt;
    grad->col(i) -= dv * inv_dt;
  }
  for (Eigen::Index i = 0; i + 2 < n; ++i) {
    const Vec3 a = (p.col(i + 2) - 2.0 * p.col(i + 1) + p.col(i)) * inv_dt2;
    const double s = a.norm();
    if (s <= a_lim) continue;
    const double e = s - a_lim;
    cost += e * e / (a_lim * a_lim);
    const Vec3 da = (2.0 * e / (a_lim * a_lim * s)) * a;
    grad->col(i + 2) += da * inv_dt2;
    grad->col(i + 1) -= 2.0 * da * inv_dt2;
    grad->col(i) += da * inv_dt2;
  }
  return cost;
}

// Everything the L-BFGS callback needs; x holds the displacement of the free control
// points from their values at the start of the solve.
struct Objective {
  const ReguideConfig* config{nullptr};
  double dt{0.1};
  int first{3}, last{0}, dims{2};
  double w_control{0.0}, w_static{0.0}, w_dynamic{0.0};
  ControlPoints base;
  ControlPoints points;
  ControlPoints grad;
  const std::vector<GuidePair>* guides{nullptr};
  const RecedingHorizonField* field{nullptr};

  void unpack(const double* x) {
    points = base;
    for (int i = first; i <= last; ++i)
      for (int d = 0; d < dims; ++d) points(d, i) += x[(i - first) * dims + d];
  }

  double evaluate(const double* x, double* g) {
    unpack(x);
    grad.setZero(3, points.cols());
    ControlPoints tmp = ControlPoints::Zero(3, points.cols());
    double cost = 0.0;
    const double v_lim = config->control_limit_ratio * config->v_max_mps;
    const double a_lim = config->control_limit_ratio * config->a_max_mps2;
    cost += w_control * (config->control_limit == ControlLimitForm::kNorm
                             ? normControlLimitCost(points, dt, v_lim, a_lim, &tmp)
                             : controlLimitCost(points, dt, v_lim, a_lim, &tmp));
    grad += w_control * tmp;
    tmp.setZero();
    cost += config->weight_smooth * smoothnessCost(points, dt, &tmp);
    grad += config->weight_smooth * tmp;
    if (!guides->empty()) {
      tmp.setZero();
      cost += w_static * staticGuideCost(points, *guides, config->static_safe_distance_m, &tmp,
                                         config->static_penalty);
      grad += w_static * tmp;
    }
    if (field != nullptr && !field->empty()) {
      tmp.setZero();
      cost += w_dynamic * field->cost(points, first, last, &tmp);
      grad += w_dynamic * tmp;
    }
    // Only the free control points are variables; in planar mode z is not one of them.
    for (int i = first; i <= last; ++i)
      for (int d = 0; d < dims; ++d) g[(i - first) * dims + d] = grad(d, i);
    return cost;
  }
};

// A guide pair is satisfied when its control point is at least d_safe past the guide point.
bool allGuidesSatisfied(const ControlPoints& p, const std::vector<GuidePair>& guides, int index,
                        double d_safe, bool* has_any) {
  bool all = true;
  *has_any = false;
  for (const GuidePair& g : guides) {
    if (g.index != index) continue;
    *has_any = true;
    if (d_safe - (p.col(index) - g.point).dot(g.direction) > 0.0) all = false;
  }
  return all;
}

// One optimize() call: the state of the re-guide loop and its steps.
class ReguideRun {
 public:
  ReguideRun(const ReguideConfig& config, const ControlPoints& initial, double dt,
             const StaticMapView& map, const std::vector<DynamicObstacle>& obstacles)
      : config_(config),
        dt_(dt),
        map_(map),
        obstacles_(obstacles),
        check_step_(config.static_check_step_fraction * map.resolution()),
        field_(config.dynamic_enabled ? RecedingHorizonField(obstacles, config.field)
                                      : RecedingHorizonField()),
        points_(initial),
        start_state_(BsplineTrajectory(initial, dt).state(0.0)),
        traj_(points_, dt),
        assigner_(config.guide) {
    const int n = static_cast<int>(initial.cols());
    obj_.config = &config_;
    obj_.dt = dt;
    obj_.first = 3;
    obj_.last = n - 4;
    obj_.dims = config_.plan_in_z ? 3 : 2;
    obj_.w_control = config_.weight_control;
    obj_.w_static = config_.weight_static;
    obj_.w_dynamic = config_.weight_dynamic;
    obj_.guides = &result_.guides;
    obj_.field = &field_;
    n_vars_ = std::max(0, (obj_.last - obj_.first + 1) * obj_.dims);
    sc_ = TrajectoryChecks::staticCollision(traj_, map_, check_step_, 0.0, &flagged_);
  }

  ReguideResult optimize() {
    for (int iter = 0; iter < config_.max_reguide_iterations; ++iter) {
      result_.reguide_iterations = iter + 1;
      if (iter == 0) {
        if (!assignInitialGuides()) return std::move(result_);
      } else if (sc_) {
        reguideOrInflateStatic();
      } else if (dc_) {
        obj_.w_dynamic *= config_.inflate_factor;
      }
      if (!solvePass()) return std::move(result_);
      if (collisionFree()) {
        result_.success = true;
        result_.trajectory = traj_;
        return std::move(result_);
      }
    }
    result_.trajectory = traj_;
    result_.last_pass = true;
    result_.failure = std::string("optimizer: re-guide iterations exhausted with ") +
                      (sc_ && dc_ ? "static and dynamic collision"
                                  : (sc_ ? "static collision" : "dynamic collision"));
    return std::move(result_);
  }

 private:
  // Guide points for the collision runs of the initial curve; false (with the reason in the
  // result) if one cannot be assigned.
  bool assignInitialGuides() {
    std::string why;
    if (assignGuides(GuidePointAssigner::findCollisionRuns(flagged_, obj_.first, obj_.last), &why))
      return true;
    result_.failure = why;
    result_.static_collision = sc_;
    return false;
  }

  // isReguideRequired: a colliding point without guides, or whose guides are all satisfied
  // (so they no longer describe the obstacle), needs new guide points; without any, the
  // static weight grows instead.
  void reguideOrInflateStatic() {
    std::vector<bool> required(flagged_.size(), false);
    bool any_required = false;
    for (int i = obj_.first; i <= obj_.last; ++i) {
      if (!flagged_[static_cast<std::size_t>(i)]) continue;
      bool has_any = false;
      const bool satisfied =
          allGuidesSatisfied(points_, result_.guides, i, config_.static_safe_distance_m, &has_any);
      if (!has_any || satisfied) required[static_cast<std::size_t>(i)] = any_required = true;
    }
    bool reguided = false;
    if (any_required) {
      std::vector<CollisionRun> runs;
      for (CollisionRun& run :
           GuidePointAssigner::findCollisionRuns(flagged_, obj_.first, obj_.last)) {
        bool needs = false;
        for (int i : run.colliding) needs = needs || required[static_cast<std::size_t>(i)];
        if (needs) runs.push_back(std::move(run));
      }
      reguided = assignGuides(runs, nullptr);
    }
    if (!reguided) obj_.w_static *= config_.inflate_factor;
  }

  bool assignGuides(const std::vector<CollisionRun>& runs, std::string* why) {
    bool all_ok = true;
    for (const CollisionRun& run : runs) {
      std::string f;
      const auto a = assigner_.assign(points_, run, map_, &f);
      if (!a) {
        all_ok = false;
        if (why != nullptr) *why = f;
        continue;
      }
      result_.guides.insert(result_.guides.end(), a->pairs.begin(), a->pairs.end());
      result_.detours.push_back(a->detour);
      ++result_.guide_assignments;
    }
    return all_ok;
  }

  // One pass: a solve from the initial knot interval (so that scalings do not compound),
  // then the time re-parameterisation; traj_ is its curve. False (with the reason in the
  // result) on a solver error.
  bool solvePass() {
    obj_.dt = dt_;
    anchorStart(&points_, obj_.dt);
    std::string why;
    if (!solve(&why)) {
      result_.failure = why;
      return false;
    }
    return timeScale();
  }

  // Time re-parameterisation: uniform scaling to the limits. Scaling alone would also slow
  // down the start state (and replanning at 10 Hz would then decay the speed), so the start
  // control points are re-anchored to the start state at the new knot interval and the
  // problem is solved once more at that interval to smooth the junction.
  bool timeScale() {
    double scale = config_.time_scaling ? feasibilityScale() : 1.0;
    for (int refine = 0;
         refine < config_.time_refine_iterations && scale > 1.0 + config_.time_refine_tolerance;
         ++refine) {
      obj_.dt *= scale;
      anchorStart(&points_, obj_.dt);
      std::string why;
      if (!solve(&why)) {
        result_.failure = why;
        return false;
      }
      scale = feasibilityScale();
    }
    ControlPoints final_points = points_;
    if (scale > 1.0 && config_.anchor_scaled_start) anchorStart(&final_points, obj_.dt * scale);
    result_.time_scale = obj_.dt * scale / dt_;
    traj_ = BsplineTrajectory(final_points, obj_.dt * scale);
    return true;
  }

  // The static and dynamic checks of traj_ (flagging its colliding control points).
  bool collisionFree() {
    static const std::vector<DynamicObstacle> kNone;
    sc_ = TrajectoryChecks::staticCollision(traj_, map_, check_step_, 0.0, &flagged_);
    dc_ = TrajectoryChecks::dynamicCollision(traj_, config_.dynamic_enabled ? obstacles_ : kNone,
                                             config_, 0.0);
    result_.static_collision = sc_;
    result_.dynamic_collision = dc_;
    return !sc_ && !dc_;
  }

  double feasibilityScale() const {
    return BsplineTrajectory(points_, obj_.dt)
        .feasibilityScale(config_.v_max_mps, config_.a_max_mps2, config_.feasibility_check_step_s);
  }

  void anchorStart(ControlPoints* pts, double knot) const {
    const auto head = BsplineTrajectory::boundaryControlPoints(
        start_state_.position, start_state_.velocity, start_state_.acceleration, knot);
    for (int k = 0; k < 3; ++k) pts->col(k) = head[static_cast<std::size_t>(k)];
  }

  // One L-BFGS solve from the current points; false (with a reason) on a usage error.
  bool solve(std::string* why) {
    if (n_vars_ <= 0) return true;
    obj_.base = points_;
    std::vector<double> x(static_cast<std::size_t>(n_vars_), 0.0);
    const LbfgsParams param{.memory = config_.lbfgs_memory,
                            .epsilon = config_.lbfgs_epsilon,
                            .past = config_.lbfgs_past,
                            .delta = config_.lbfgs_delta,
                            .max_iterations = config_.lbfgs_max_iterations,
                            .max_linesearch = config_.lbfgs_max_linesearch};
    LbfgsResult solved;
    try {
      solved = minimizeLbfgs(
          &x, [&](const double* v, double* g) { return obj_.evaluate(v, g); }, param);
    } catch (const std::bad_alloc&) {
      *why = "optimizer: out of memory";
      return false;
    }
    result_.last_lbfgs_status = solved.status;
    result_.solver_iterations += solved.iterations;
    const bool usable = solved.usable() || solved.canceled();
    if (usable) {
      obj_.unpack(x.data());
      if (obj_.points.allFinite()) points_ = obj_.points;
    }
    if (!usable) *why = "optimizer: L-BFGS error " + std::to_string(solved.status);
    return usable;
  }

  const ReguideConfig& config_;
  const double dt_;  // the initial knot interval
  const StaticMapView& map_;
  const std::vector<DynamicObstacle>& obstacles_;
  const double check_step_;
  const RecedingHorizonField field_;
  ReguideResult result_;
  Objective obj_;
  int n_vars_{0};
  ControlPoints points_;
  const BsplineState start_state_;
  std::vector<bool> flagged_;
  BsplineTrajectory traj_;
  bool sc_{false}, dc_{false};
  GuidePointAssigner assigner_;
};

}  // namespace

ReguideResult ReguideOptimizer::optimize(const ControlPoints& initial, double dt,
                                         const StaticMapView& map,
                                         const std::vector<DynamicObstacle>& obstacles) const {
  if (initial.cols() < BsplineTrajectory::kMinPoints || !(dt > 0.0)) {
    ReguideResult result;
    result.failure = "optimizer: need at least 4 control points and a positive knot interval";
    return result;
  }
  return ReguideRun(config_, initial, dt, map, obstacles).optimize();
}

}  // namespace vigo
