#include "planning/reguide_optimizer.h"

#include <algorithm>
#include <cmath>
#include <new>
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
                  "check_horizon_s", "collision_margin_m", "check_step_s"});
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
    c.field.vertical_margin_m = d.getNonNegative("vertical_margin_m", c.field.vertical_margin_m);
    const std::string check = d.getString(
        "check", c.dynamic_check == DynamicCheckMode::kCurrent ? "current" : "predicted");
    if (check == "predicted") {
      c.dynamic_check = DynamicCheckMode::kPredicted;
    } else if (check == "current") {
      c.dynamic_check = DynamicCheckMode::kCurrent;
    } else {
      d.at("check").fail("expected 'predicted' or 'current', got '" + check + "'");
    }
    c.dynamic_check_horizon_s = d.getNonNegative("check_horizon_s", c.dynamic_check_horizon_s);
    c.dynamic_collision_margin_m =
        d.getNonNegative("collision_margin_m", c.dynamic_collision_margin_m);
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
      const double ahead = config.dynamic_check == DynamicCheckMode::kPredicted ? t - t_from : 0.0;
      const Vec3 c = o.position + ahead * Vec3(o.velocity.x(), o.velocity.y(), 0.0);
      // Planar like the field unless the field has a vertical band.
      const double half_z = 0.5 * o.size.z() + config.dynamic_collision_margin_m;
      if (config.field.vertical_band && std::abs(p.z() - c.z()) > half_z) continue;
      const double radius =
          obstacleRadius(o, config.field.radius) + config.dynamic_collision_margin_m;
      if ((p.head<2>() - c.head<2>()).norm() < radius) return true;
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

}  // namespace

ReguideResult ReguideOptimizer::optimize(const ControlPoints& initial, double dt,
                                         const StaticMapView& map,
                                         const std::vector<DynamicObstacle>& obstacles) const {
  ReguideResult result;
  const int n = static_cast<int>(initial.cols());
  if (n < BsplineTrajectory::kMinPoints || !(dt > 0.0)) {
    result.failure = "optimizer: need at least 4 control points and a positive knot interval";
    return result;
  }
  const double check_step = config_.static_check_step_fraction * map.resolution();
  const RecedingHorizonField field = config_.dynamic_enabled
                                         ? RecedingHorizonField(obstacles, config_.field)
                                         : RecedingHorizonField();
  const std::vector<DynamicObstacle> no_obstacles;
  const std::vector<DynamicObstacle>& checked = config_.dynamic_enabled ? obstacles : no_obstacles;

  Objective obj;
  obj.config = &config_;
  obj.dt = dt;
  obj.first = 3;
  obj.last = n - 4;
  obj.dims = config_.plan_in_z ? 3 : 2;
  obj.w_control = config_.weight_control;
  obj.w_static = config_.weight_static;
  obj.w_dynamic = config_.weight_dynamic;
  obj.guides = &result.guides;
  obj.field = &field;
  const int n_vars = std::max(0, (obj.last - obj.first + 1) * obj.dims);

  ControlPoints points = initial;
  const BsplineState start_state = BsplineTrajectory(initial, dt).state(0.0);
  std::vector<bool> flagged;
  BsplineTrajectory traj(points, dt);
  bool sc = TrajectoryChecks::staticCollision(traj, map, check_step, 0.0, &flagged);
  bool dc = false;
  GuidePointAssigner assigner(config_.guide);

  auto assignRuns = [&](const std::vector<CollisionRun>& runs, std::string* why) {
    bool all_ok = true;
    for (const CollisionRun& run : runs) {
      std::string f;
      const auto a = assigner.assign(points, run, map, &f);
      if (!a) {
        all_ok = false;
        if (why != nullptr) *why = f;
        continue;
      }
      result.guides.insert(result.guides.end(), a->pairs.begin(), a->pairs.end());
      result.detours.push_back(a->detour);
      ++result.guide_assignments;
    }
    return all_ok;
  };

  auto anchorStart = [&](ControlPoints* pts, double knot) {
    const auto head = BsplineTrajectory::boundaryControlPoints(
        start_state.position, start_state.velocity, start_state.acceleration, knot);
    for (int k = 0; k < 3; ++k) pts->col(k) = head[static_cast<std::size_t>(k)];
  };

  // One L-BFGS solve from the current points; false (with a reason) on a usage error.
  auto solve = [&](std::string* why) {
    if (n_vars <= 0) return true;
    obj.base = points;
    std::vector<double> x(static_cast<std::size_t>(n_vars), 0.0);
    LbfgsParams param;
    param.memory = config_.lbfgs_memory;
    param.epsilon = config_.lbfgs_epsilon;
    param.past = config_.lbfgs_past;
    param.delta = config_.lbfgs_delta;
    param.max_iterations = config_.lbfgs_max_iterations;
    param.max_linesearch = config_.lbfgs_max_linesearch;
    LbfgsResult run;
    try {
      run = minimizeLbfgs(
          &x, [&](const double* v, double* g) { return obj.evaluate(v, g); }, param);
    } catch (const std::bad_alloc&) {
      *why = "optimizer: out of memory";
      return false;
    }
    result.last_lbfgs_status = run.status;
    result.solver_iterations += run.iterations;
    const bool usable = run.usable() || run.canceled();
    if (usable) {
      obj.unpack(x.data());
      if (obj.points.allFinite()) points = obj.points;
    }
    if (!usable) *why = "optimizer: L-BFGS error " + std::to_string(run.status);
    return usable;
  };

  for (int iter = 0; iter < config_.max_reguide_iterations; ++iter) {
    result.reguide_iterations = iter + 1;
    if (iter == 0) {
      std::string why;
      if (!assignRuns(GuidePointAssigner::findCollisionRuns(flagged, obj.first, obj.last), &why)) {
        result.failure = why;
        result.static_collision = sc;
        return result;
      }
    } else if (sc) {
      // isReguideRequired: a colliding point without guides, or whose guides are all
      // satisfied (so they no longer describe the obstacle), needs new guide points.
      std::vector<bool> required(flagged.size(), false);
      bool any_required = false;
      for (int i = obj.first; i <= obj.last; ++i) {
        if (!flagged[static_cast<std::size_t>(i)]) continue;
        bool has_any = false;
        const bool satisfied =
            allGuidesSatisfied(points, result.guides, i, config_.static_safe_distance_m, &has_any);
        if (!has_any || satisfied) required[static_cast<std::size_t>(i)] = any_required = true;
      }
      bool reguided = false;
      if (any_required) {
        std::vector<CollisionRun> runs;
        for (CollisionRun& run :
             GuidePointAssigner::findCollisionRuns(flagged, obj.first, obj.last)) {
          bool needs = false;
          for (int i : run.colliding) needs = needs || required[static_cast<std::size_t>(i)];
          if (needs) runs.push_back(std::move(run));
        }
        reguided = assignRuns(runs, nullptr);
      }
      if (!reguided) obj.w_static *= config_.inflate_factor;
    } else if (dc) {
      obj.w_dynamic *= config_.inflate_factor;
    }

    // Each pass starts from the initial knot interval so that scalings do not compound.
    obj.dt = dt;
    anchorStart(&points, obj.dt);
    std::string solve_failure;
    if (!solve(&solve_failure)) {
      result.failure = solve_failure;
      return result;
    }
    // Time re-parameterisation: uniform scaling to the limits. Scaling alone would also slow
    // down the start state (and replanning at 10 Hz would then decay the speed), so the
    // start control points are re-anchored to the start state at the new knot interval and
    // the problem is solved once more at that interval to smooth the junction.
    double scale = config_.time_scaling
                       ? BsplineTrajectory(points, obj.dt)
                             .feasibilityScale(config_.v_max_mps, config_.a_max_mps2,
                                               config_.feasibility_check_step_s)
                       : 1.0;
    for (int refine = 0;
         refine < config_.time_refine_iterations && scale > 1.0 + config_.time_refine_tolerance;
         ++refine) {
      obj.dt *= scale;
      anchorStart(&points, obj.dt);
      if (!solve(&solve_failure)) {
        result.failure = solve_failure;
        return result;
      }
      scale = BsplineTrajectory(points, obj.dt)
                  .feasibilityScale(config_.v_max_mps, config_.a_max_mps2,
                                    config_.feasibility_check_step_s);
    }
    ControlPoints final_points = points;
    if (scale > 1.0 && config_.anchor_scaled_start) anchorStart(&final_points, obj.dt * scale);
    result.time_scale = obj.dt * scale / dt;
    traj = BsplineTrajectory(final_points, obj.dt * scale);
    sc = TrajectoryChecks::staticCollision(traj, map, check_step, 0.0, &flagged);
    dc = TrajectoryChecks::dynamicCollision(traj, checked, config_, 0.0);
    result.static_collision = sc;
    result.dynamic_collision = dc;
    if (!sc && !dc) {
      result.success = true;
      result.trajectory = traj;
      return result;
    }
  }
  result.failure =
      std::string("optimizer: re-guide iterations exhausted with ") +
      (sc && dc ? "static and dynamic collision" : (sc ? "static collision" : "dynamic collision"));
  return result;
}

}  // namespace vigo
