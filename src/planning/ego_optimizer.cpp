#include "planning/ego_optimizer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "planning/ego_costs.h"
#include "planning/lbfgs_adapter.h"

namespace vigo {

EgoOptimizerConfig EgoOptimizerConfig::fromConfig(const ConfigNode& optimization,
                                                  const ConfigNode& solver, const ConfigNode& astar,
                                                  double max_vel, double max_acc,
                                                  double feasibility_tolerance) {
  EgoOptimizerConfig c;
  c.max_vel = max_vel;
  c.max_acc = max_acc;
  c.feasibility_tolerance = feasibility_tolerance;
  if (optimization.valid()) {
    optimization.expectKeys({"lambda_smooth", "lambda_collision", "lambda_feasibility",
                             "lambda_fitness", "dist0", "fit_a2", "fit_b2"});
    c.lambda_smooth = optimization.getNonNegative("lambda_smooth", c.lambda_smooth);
    c.lambda_collision = optimization.getPositive("lambda_collision", c.lambda_collision);
    c.lambda_feasibility = optimization.getNonNegative("lambda_feasibility", c.lambda_feasibility);
    c.lambda_fitness = optimization.getPositive("lambda_fitness", c.lambda_fitness);
    c.dist0 = optimization.getPositive("dist0", c.dist0);
    c.fit_a2 = optimization.getPositive("fit_a2", c.fit_a2);
    c.fit_b2 = optimization.getPositive("fit_b2", c.fit_b2);
  }
  if (solver.valid()) {
    solver.expectKeys({"memory", "max_iterations", "rebound_g_epsilon", "refine_g_epsilon",
                       "max_linesearch", "max_rebounds", "max_restarts", "rebound_min_evaluations",
                       "rebound_max_smoothness_per_point"});
    c.lbfgs_memory = solver.getIntInRange("memory", 1, 100, c.lbfgs_memory);
    c.lbfgs_max_iterations =
        solver.getIntInRange("max_iterations", 1, 100000, c.lbfgs_max_iterations);
    c.rebound_g_epsilon = solver.getPositive("rebound_g_epsilon", c.rebound_g_epsilon);
    c.refine_g_epsilon = solver.getPositive("refine_g_epsilon", c.refine_g_epsilon);
    c.lbfgs_max_linesearch =
        solver.getIntInRange("max_linesearch", 1, 1000, c.lbfgs_max_linesearch);
    c.max_rebounds = solver.getIntInRange("max_rebounds", 1, 1000, c.max_rebounds);
    c.max_restarts = solver.getIntInRange("max_restarts", 0, 100, c.max_restarts);
    c.rebound_min_evaluations =
        solver.getIntInRange("rebound_min_evaluations", 0, 100000, c.rebound_min_evaluations);
    c.rebound_max_smoothness_per_point =
        solver.getPositive("rebound_max_smoothness_per_point", c.rebound_max_smoothness_per_point);
  }
  if (astar.valid()) {
    // The shared A* reads its own keys; "planar" is ours to set (EGO searches in 3D).
    YAML::Node copy = YAML::Clone(astar.yaml());
    const bool planar = astar.getBool("planar", false);
    copy.remove("planar");
    c.astar = AstarConfig::fromConfig(ConfigNode(copy, astar.file(), astar.path()));
    c.astar.planar = planar;
  } else {
    c.astar.planar = false;
  }
  return c;
}

namespace {

// Last control point index examined for collisions: about the first 2/3 of the polygon
// (the code's N - 3 - (N - 6)/3, an index computation, floor intended).
int checkEndIndex(int n) {
  return std::min(n - 1, n - 3 - static_cast<int>(std::floor((n - 6) / 3.0)));
}

// Segments closer than this (in control points) are merged (the code's ENOUGH_INTERVAL).
constexpr int kMergeInterval = 2;

// Where the plane through q with normal r meets the polyline: start at the middle node and
// walk along the path until (node - q).r changes sign, then interpolate.
std::optional<Vec3> planeIntersection(const std::vector<Vec3>& path, const Vec3& q, const Vec3& r) {
  const int m = static_cast<int>(path.size());
  if (m < 2) return std::nullopt;
  auto s = [&](int k) { return (path[static_cast<std::size_t>(k)] - q).dot(r); };
  int k = m / 2;
  if (k >= m - 1) k = m - 2;
  if (s(k) > 0.0) {
    while (k > 0 && s(k) > 0.0) --k;
    if (s(k) > 0.0) return std::nullopt;
  } else {
    while (k + 1 < m && s(k + 1) <= 0.0) ++k;
    if (k + 1 >= m) return std::nullopt;
  }
  const double sa = s(k), sb = s(k + 1);
  const double f = (sb - sa) > 1e-12 ? -sa / (sb - sa) : 0.0;
  return Vec3(path[static_cast<std::size_t>(k)] +
              f * (path[static_cast<std::size_t>(k + 1)] - path[static_cast<std::size_t>(k)]));
}

// The {p, v} pair of control point `index` at q from the path intersection: v points from q
// to the intersection; p is the last free voxel before the obstacle surface met when
// marching from the intersection back toward q (q itself if no obstacle is met).
std::optional<GuidePair> surfacePair(int index, const Vec3& q, const Vec3& inter,
                                     const StaticMapView& map) {
  const Vec3 d = inter - q;
  const double dist = d.norm();
  if (dist < 1e-6) return std::nullopt;
  GuidePair pair;
  pair.index = index;
  pair.direction = d / dist;
  pair.point = q;
  const double res = map.resolution();
  const int steps = std::clamp(static_cast<int>(std::ceil(dist / res)), 1, 100000);
  Vec3 prev = inter;
  for (int l = 0; l <= steps; ++l) {
    const Vec3 p = inter - pair.direction * std::min(l * res, dist);
    if (map.isInflatedOccupied(p)) {
      pair.point = prev;
      break;
    }
    prev = p;
  }
  return pair;
}

}  // namespace

std::vector<EgoSegment> EgoOptimizer::collidingSegments(const ControlPoints& q,
                                                        const StaticMapView& map) const {
  std::vector<EgoSegment> segments;
  const int n = static_cast<int>(q.cols());
  if (n < 7) return segments;
  const int end_idx = checkEndIndex(n);
  const double step = 0.5 * map.resolution();
  bool prev_occ = false;
  for (int i = 3; i <= end_idx; ++i) {
    // Edge Q_{i-1} -> Q_i of the control polygon, sampled at half a voxel.
    const Vec3 a = q.col(i - 1), b = q.col(i);
    const int steps = std::clamp(static_cast<int>(std::ceil((b - a).norm() / step)), 1, 10000);
    for (int s = 1; s <= steps; ++s) {
      const bool occ = map.isInflatedOccupied(a + (b - a) * (static_cast<double>(s) / steps));
      if (occ && !prev_occ) {
        if (!segments.empty() && segments.back().out >= 0 &&
            (i - 1) - segments.back().out < kMergeInterval) {
          segments.back().out = -1;  // reopen: the gap is too short
        } else {
          segments.push_back(EgoSegment{i - 1, -1});
        }
      } else if (!occ && prev_occ) {
        segments.back().out = i;
      }
      prev_occ = occ;
    }
  }
  // Still inside at the end of the checked part: close at the next free control point.
  if (!segments.empty() && segments.back().out < 0) {
    for (int j = end_idx + 1; j < n; ++j)
      if (!map.isInflatedOccupied(q.col(j))) {
        segments.back().out = j;
        break;
      }
    if (segments.back().out < 0) segments.pop_back();
  }
  return segments;
}

bool EgoOptimizer::assignPairs(const ControlPoints& q, const std::vector<EgoSegment>& segments,
                               const StaticMapView& map, bool propagate,
                               std::vector<GuidePair>* pairs, std::string* why) const {
  const int n = static_cast<int>(q.cols());
  const int first_free = 3, last_free = n - 4;
  const OccupancyAstar astar(config_.astar);
  std::vector<std::vector<Vec3>> paths;
  paths.reserve(segments.size());
  for (const EgoSegment& seg : segments) {
    AstarResult r = astar.search(q.col(seg.in), q.col(seg.out), map);
    if (!r.ok) {
      if (why != nullptr) *why = r.failure;
      return false;
    }
    paths.push_back(std::move(r.path));
  }
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const EgoSegment& seg = segments[k];
    const std::vector<Vec3>& path = paths[k];
    if (seg.out - seg.in == 1) {
      // No point strictly inside: the chord midpoint and direction stand for the pair,
      // which goes to the first free end.
      const int idx = seg.in >= first_free ? seg.in : (seg.out <= last_free ? seg.out : -1);
      if (idx < 0) continue;
      const Vec3 mid = 0.5 * (q.col(seg.in) + q.col(seg.out));
      const Vec3 chord = q.col(seg.out) - q.col(seg.in);
      if (chord.norm() < 1e-9) continue;
      const auto inter = planeIntersection(path, mid, chord.normalized());
      if (!inter) continue;
      if (auto p = surfacePair(idx, mid, *inter, map)) pairs->push_back(*p);
      continue;
    }
    const int lo = std::max(seg.in + 1, first_free), hi = std::min(seg.out - 1, last_free);
    if (lo > hi) continue;
    std::vector<std::optional<GuidePair>> got(static_cast<std::size_t>(hi - lo + 1));
    for (int j = lo; j <= hi; ++j) {
      const Vec3 r = q.col(j + 1) - q.col(j - 1);
      if (r.norm() < 1e-9) continue;
      const auto inter = planeIntersection(path, q.col(j), r.normalized());
      if (!inter) continue;
      got[static_cast<std::size_t>(j - lo)] = surfacePair(j, q.col(j), *inter, map);
    }
    if (propagate) {
      // Points without a pair inherit their neighbour's: forward, then backward.
      for (std::size_t t = 1; t < got.size(); ++t)
        if (!got[t] && got[t - 1]) got[t] = got[t - 1];
      for (std::size_t t = got.size() - 1; t-- > 0;)
        if (!got[t] && got[t + 1]) got[t] = got[t + 1];
    }
    for (std::size_t t = 0; t < got.size(); ++t) {
      if (!got[t]) continue;
      GuidePair p = *got[t];
      p.index = lo + static_cast<int>(t);
      pairs->push_back(p);
    }
  }
  return true;
}

bool EgoOptimizer::curveCollides(const BsplineTrajectory& traj, const StaticMapView& map,
                                 double* hit_time) {
  if (!traj.valid()) return false;
  const double duration = traj.duration();
  const double t_end = duration * 2.0 / 3.0;
  // About one voxel of start-end distance per step (released code), but never coarser than
  // 0.05 s, so that a curve that comes back near its start is still sampled densely.
  const double chord = (traj.position(duration) - traj.position(0.0)).norm();
  const int steps = std::clamp(static_cast<int>(std::ceil(chord / map.resolution())), 1, 100000);
  const double t_step = std::min(duration / steps, 0.05);
  const int n = std::clamp(static_cast<int>(std::floor(t_end / t_step)), 0, 200000);
  for (int k = 0; k <= n; ++k) {
    const double t = k * t_step;
    if (map.isInflatedOccupied(traj.position(t))) {
      if (hit_time != nullptr) *hit_time = t;
      return true;
    }
  }
  return false;
}

double EgoOptimizer::exceedRatio(const BsplineTrajectory& traj) const {
  const ControlPoints v = traj.velocityControlPoints();
  const ControlPoints a = traj.accelerationControlPoints();
  const double max_v = v.cols() > 0 ? v.cwiseAbs().maxCoeff() : 0.0;
  const double max_a = a.cols() > 0 ? a.cwiseAbs().maxCoeff() : 0.0;
  const double tol = 1.0 + config_.feasibility_tolerance;
  if (max_v <= config_.max_vel * tol + 1e-4 && max_a <= config_.max_acc * tol + 1e-4) return 1.0;
  return std::max(max_v / config_.max_vel, std::sqrt(max_a / config_.max_acc));
}

// The L-BFGS objective over the free control points 3..N-4 (absolute coordinates, as in the
// released code), for the rebound phase (with the in-solve collision check) or the refine
// phase (fitting instead of collision).
struct EgoObjective {
  const EgoOptimizer* opt{nullptr};
  const StaticMapView* map{nullptr};
  double dt{0.1};
  bool refine{false};
  double lambda_c{0.5};
  const std::vector<GuidePair>* pairs{nullptr};
  const std::vector<Vec3>* ref{nullptr};
  ControlPoints points;
  ControlPoints grad;
  ControlPoints tmp;
  int evaluations{0};
  std::vector<GuidePair> pending;  // pairs found by the rebound check, for the next run
  bool check_disabled{false};
  bool abort{false};
  std::string abort_why;

  int numVars() const { return 3 * (static_cast<int>(points.cols()) - 6); }

  void unpack(const double* x) {
    const int n = static_cast<int>(points.cols());
    for (int i = 3; i <= n - 4; ++i)
      for (int d = 0; d < 3; ++d) points(d, i) = x[(i - 3) * 3 + d];
  }

  double evaluate(const double* x, double* g) {
    unpack(x);
    const EgoOptimizerConfig& c = opt->config();
    const int n = static_cast<int>(points.cols());
    grad.setZero(3, n);
    tmp.setZero(3, n);
    const double js = egoSmoothnessCost(points, &tmp);
    double cost = c.lambda_smooth * js;
    grad += c.lambda_smooth * tmp;
    tmp.setZero();
    cost += c.lambda_feasibility * egoFeasibilityCost(points, dt, c.max_vel, c.max_acc, &tmp);
    grad += c.lambda_feasibility * tmp;
    tmp.setZero();
    if (refine) {
      cost += c.lambda_fitness * egoFittingCost(points, *ref, c.fit_a2, c.fit_b2, &tmp);
      grad += c.lambda_fitness * tmp;
    } else {
      cost += lambda_c * egoCollisionCost(points, *pairs, c.dist0, &tmp);
      grad += lambda_c * tmp;
    }
    ++evaluations;
    if (!refine && evaluations > c.rebound_min_evaluations &&
        js / std::max(1, n - 6) < c.rebound_max_smoothness_per_point)
      reboundCheck();
    for (int i = 3; i <= n - 4; ++i)
      for (int d = 0; d < 3; ++d) g[(i - 3) * 3 + d] = grad(d, i);
    return cost;
  }

  // The rebound check (released code's check_collision_and_rebound): control points of the
  // first 2/3 that are occupied but outside every obstacle they already know get new pairs,
  // and the solve is cancelled at the end of the current iteration.
  void reboundCheck() {
    if (check_disabled || abort || !pending.empty()) return;
    const int n = static_cast<int>(points.cols());
    const int end_idx = checkEndIndex(n);
    const double res = map->resolution();
    std::vector<EgoSegment> segments;
    for (int i = 3; i <= end_idx; ++i) {
      if (!map->isInflatedOccupied(points.col(i))) continue;
      bool is_new = true;
      for (const GuidePair& p : *pairs)
        if (p.index == i && (points.col(i) - p.point).dot(p.direction) < res) {
          is_new = false;
          break;
        }
      if (!is_new) continue;
      int in = -1, out = -1;
      for (int k = i - 1; k >= 0; --k)
        if (!map->isInflatedOccupied(points.col(k))) {
          in = k;
          break;
        }
      for (int k = i + 1; k < n; ++k)
        if (!map->isInflatedOccupied(points.col(k))) {
          out = k;
          break;
        }
      if (out < 0) {
        abort = true;
        abort_why = "terminal point of the trajectory is in an obstacle";
        return;
      }
      if (in < 0) continue;
      segments.push_back(EgoSegment{in, out});
      i = out;
    }
    if (segments.empty()) return;
    // Segments whose A* fails are dropped.
    for (const EgoSegment& seg : segments) {
      std::vector<GuidePair> add;
      if (opt->assignPairs(points, {seg}, *map, true, &add, nullptr))
        pending.insert(pending.end(), add.begin(), add.end());
    }
    // Nothing could be added: stop checking in this run (the post-check deals with it)
    // instead of repeating the same searches at every evaluation.
    if (pending.empty()) check_disabled = true;
  }
};

namespace {

// One L-BFGS run from obj->points; the points are updated in place. Cancelled once the
// rebound check has new pairs (or found the end occupied).
LbfgsResult runLbfgs(EgoObjective* obj, double g_epsilon, const EgoOptimizerConfig& c) {
  const int n = static_cast<int>(obj->points.cols());
  std::vector<double> x(static_cast<std::size_t>(obj->numVars()));
  for (int i = 3; i <= n - 4; ++i)
    for (int d = 0; d < 3; ++d) x[static_cast<std::size_t>((i - 3) * 3 + d)] = obj->points(d, i);
  const LbfgsParams param{.memory = c.lbfgs_memory,
                          .epsilon = g_epsilon,
                          .past = 0,
                          .delta = 1e-5,
                          .max_iterations = c.lbfgs_max_iterations,
                          .max_linesearch = c.lbfgs_max_linesearch};
  const LbfgsResult r = minimizeLbfgs(
      &x, [obj](const double* v, double* g) { return obj->evaluate(v, g); }, param,
      [obj](int) { return !obj->pending.empty() || obj->abort; });
  obj->unpack(x.data());  // the last accepted iterate (liblbfgs reverts failed line searches)
  return r;
}

}  // namespace

EgoOptimizeResult EgoOptimizer::fail(EgoOptimizeResult r, const std::string& why) const {
  r.success = false;
  r.failure = why;
  return r;
}

EgoOptimizeResult EgoOptimizer::optimize(const ControlPoints& initial, double dt,
                                         const StaticMapView& map) const {
  EgoOptimizeResult result;
  const int n = static_cast<int>(initial.cols());
  if (n < 7 || !(dt > 0.0)) return fail(result, "too few control points");

  EgoObjective obj;
  obj.opt = this;
  obj.map = &map;
  obj.dt = dt;
  obj.points = initial;
  obj.lambda_c = config_.lambda_collision;
  std::vector<GuidePair> pairs;
  obj.pairs = &pairs;
  // Initial pairs; if an A* fails the solve starts without them and only the rebound check
  // can add some (released code).
  assignPairs(obj.points, collidingSegments(obj.points, map), map, true, &pairs, nullptr);

  bool ok = false;
  for (int run = 0; run < config_.max_rebounds && !ok; ++run) {
    obj.pending.clear();
    obj.check_disabled = false;
    // The evaluation counter runs on across restarts (released code: one counter per
    // rebound optimization), so a short restart run is checked too.
    const LbfgsResult run_result = runLbfgs(&obj, config_.rebound_g_epsilon, config_);
    result.lbfgs_runs += 1;
    result.evaluations = obj.evaluations;
    if (obj.abort) return fail(result, obj.abort_why);
    // New pairs from the rebound check: restart with them (also when the run ended before
    // the progress callback could cancel it, e.g. in a failed last line search).
    if (run_result.canceled() || !obj.pending.empty()) {
      pairs.insert(pairs.end(), obj.pending.begin(), obj.pending.end());
      result.rebounds += 1;
      continue;
    }
    if (!run_result.usable())
      return fail(result, "L-BFGS error " + std::to_string(run_result.status));
    double hit = 0.0;
    if (!curveCollides(BsplineTrajectory(obj.points, dt), map, &hit)) {
      ok = true;
      break;
    }
    result.pairs = pairs;
    result.trajectory = BsplineTrajectory(obj.points, dt);  // for diagnostics
    if (hit <= dt) return fail(result, "first knot span of the trajectory is in an obstacle");
    if (result.restarts >= config_.max_restarts)
      return fail(result, "trajectory still collides after " + std::to_string(result.restarts) +
                              " restarts");
    result.restarts += 1;
    obj.lambda_c *= 2.0;
    assignPairs(obj.points, collidingSegments(obj.points, map), map, true, &pairs, nullptr);
  }
  result.pairs = pairs;
  if (!ok) return fail(result, "rebound limit reached");

  BsplineTrajectory traj(obj.points, dt);
  const double ratio = exceedRatio(traj);
  result.exceed_ratio = ratio;
  if (ratio > 1.0) {
    BsplineTrajectory refined;
    int evals = 0;
    std::string why;
    const bool refined_ok = refine(traj, ratio, map, &refined, &evals, &why);
    result.evaluations += evals;
    if (!refined_ok) return fail(result, why);
    result.refined = true;
    traj = refined;
  }
  result.trajectory = traj;
  result.success = true;
  return result;
}

bool EgoOptimizer::refine(const BsplineTrajectory& traj, double ratio, const StaticMapView& map,
                          BsplineTrajectory* out, int* evaluations, std::string* why) const {
  const int n = static_cast<int>(traj.controlPoints().cols());
  const double dt = traj.knotInterval();
  const double duration = traj.duration();
  // lengthenTime: the spans between 2 dt and duration - 2 dt grow by the ratio, the first
  // and last two keep their timing (knots 5 .. last-5 of the clamped knot vector). The
  // stretched curve is evaluated as the original one under this piecewise-linear time map
  // (our splines are uniform; it stands in for the non-uniform knot vector).
  const double a = std::min(2.0 * dt, 0.5 * duration), b = std::max(duration - 2.0 * dt, a);
  const double new_duration = duration + (ratio - 1.0) * (b - a);
  auto originalTime = [&](double tau) {
    if (tau <= a) return tau;
    const double mid_end = a + (b - a) * ratio;
    if (tau <= mid_end) return a + (tau - a) / ratio;
    return b + (tau - mid_end);
  };
  // reparamBspline: N - 2 samples at equal steps of the new duration, fitted with the old
  // boundary derivatives (not rescaled, as in the released code).
  const double new_dt = new_duration / (n - 3);
  std::vector<Vec3> ref;
  ref.reserve(static_cast<std::size_t>(n - 2));
  for (int k = 0; k <= n - 3; ++k) ref.push_back(traj.position(originalTime(k * new_dt)));
  BsplineBoundary boundary;
  boundary.start_velocity = traj.velocity(0.0);
  boundary.start_acceleration = traj.acceleration(0.0);
  boundary.end_velocity = traj.velocity(duration);
  boundary.end_acceleration = traj.acceleration(duration);
  auto fitted = BsplineTrajectory::fit(ref, new_dt, boundary);
  if (!fitted || fitted->cols() != n) {
    *why = "refine: re-fit of the stretched curve failed";
    return false;
  }
  // Keep the start and end states exact (see egoFitInitialPath).
  const auto head = BsplineTrajectory::boundaryControlPoints(
      traj.position(0.0), boundary.start_velocity, boundary.start_acceleration, new_dt);
  const auto tail = BsplineTrajectory::boundaryControlPoints(
      traj.position(duration), boundary.end_velocity, boundary.end_acceleration, new_dt);
  for (int k = 0; k < 3; ++k) {
    fitted->col(k) = head[static_cast<std::size_t>(k)];
    fitted->col(n - 3 + k) = tail[static_cast<std::size_t>(k)];
  }

  EgoObjective obj;
  obj.opt = this;
  obj.map = &map;
  obj.dt = new_dt;
  obj.refine = true;
  obj.ref = &ref;
  obj.points = *fitted;
  const LbfgsResult run_result = runLbfgs(&obj, config_.refine_g_epsilon, config_);
  *evaluations = obj.evaluations;
  if (!run_result.usable()) {
    *why = "refine: L-BFGS error " + std::to_string(run_result.status);
    return false;
  }
  BsplineTrajectory refined(obj.points, new_dt);
  if (curveCollides(refined, map, nullptr)) {
    *why = "refined trajectory hits obstacles";
    return false;
  }
  *out = refined;
  return true;
}

}  // namespace vigo
