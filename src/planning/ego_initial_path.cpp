#include "planning/ego_initial_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/rng.h"

namespace vigo {

namespace {

// One quintic per axis (columns: coefficients of t^0..t^5) over [0, duration].
struct Quintic {
  Eigen::Matrix<double, 3, 6> c{Eigen::Matrix<double, 3, 6>::Zero()};
  double duration{0.0};

  static Quintic make(const Vec3& p0, const Vec3& v0, const Vec3& a0, const Vec3& p1,
                      const Vec3& v1, const Vec3& a1, double duration) {
    Quintic q;
    q.duration = duration;
    const double t = duration;
    q.c.col(0) = p0;
    q.c.col(1) = v0;
    q.c.col(2) = 0.5 * a0;
    Eigen::Matrix3d m;
    m << t * t * t, t * t * t * t, t * t * t * t * t,  //
        3 * t * t, 4 * t * t * t, 5 * t * t * t * t,   //
        6 * t, 12 * t * t, 20 * t * t * t;
    Eigen::Matrix3d rhs;  // rows: position, velocity, acceleration residuals; columns: axes
    rhs.row(0) = (p1 - (p0 + v0 * t + 0.5 * a0 * t * t)).transpose();
    rhs.row(1) = (v1 - (v0 + a0 * t)).transpose();
    rhs.row(2) = (a1 - a0).transpose();
    const Eigen::Matrix3d high = m.partialPivLu().solve(rhs);  // rows c3, c4, c5
    q.c.col(3) = high.row(0).transpose();
    q.c.col(4) = high.row(1).transpose();
    q.c.col(5) = high.row(2).transpose();
    return q;
  }
  Vec3 position(double t) const {
    t = std::clamp(t, 0.0, duration);
    Vec3 r = c.col(5);
    for (int k = 4; k >= 0; --k) r = r * t + c.col(k);
    return r;
  }
  Vec3 velocity(double t) const {
    t = std::clamp(t, 0.0, duration);
    Vec3 r = 5.0 * c.col(5);
    for (int k = 4; k >= 1; --k) r = r * t + k * c.col(k);
    return r;
  }
  Vec3 acceleration(double t) const {
    t = std::clamp(t, 0.0, duration);
    Vec3 r = 20.0 * c.col(5);
    for (int k = 4; k >= 2; --k) r = r * t + (k * (k - 1.0)) * c.col(k);
    return r;
  }
};

// Consecutive quintic pieces.
struct PiecewiseQuintic {
  std::vector<Quintic> pieces;
  double duration() const {
    double d = 0.0;
    for (const Quintic& q : pieces) d += q.duration;
    return d;
  }
  const Quintic& locate(double* t) const {
    for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
      if (*t <= pieces[i].duration) return pieces[i];
      *t -= pieces[i].duration;
    }
    return pieces.back();
  }
  Vec3 position(double t) const { return locate(&t).position(t); }
  Vec3 acceleration(double t) const { return locate(&t).acceleration(t); }
};

// Samples of the curve at equal time steps of at most dt: fewer than 7 samples or two
// samples farther apart than 1.5 ctrl_pt_dist make dt shrink by 1.5 (bounded loop). The
// step is T/M so that the last sample is the target itself.
std::optional<EgoInitialPath> sampleCurve(const PiecewiseQuintic& curve, const BsplineState& start,
                                          const Vec3& target_vel, double dt,
                                          const EgoInitialPathParams& params) {
  const double duration = curve.duration();
  if (!(duration > 0.0) || !(dt > 0.0)) return std::nullopt;
  for (int attempt = 0; attempt <= params.max_shrink_steps; ++attempt, dt /= 1.5) {
    const int m = std::clamp(static_cast<int>(std::ceil(duration / dt - 1e-9)), 1, 100000);
    const double step = duration / m;
    EgoInitialPath path;
    path.dt = step;
    bool too_far = false;
    for (int k = 0; k <= m; ++k) {
      const Vec3 p = curve.position(k * step);
      if (!path.points.empty() && (p - path.points.back()).norm() > 1.5 * params.ctrl_pt_dist) {
        too_far = true;
        break;
      }
      path.points.push_back(p);
    }
    if (too_far || path.points.size() < 7) continue;
    path.boundary.start_velocity = start.velocity;
    path.boundary.start_acceleration = start.acceleration;
    path.boundary.end_velocity = target_vel;
    path.boundary.end_acceleration = curve.acceleration(duration);
    return path;
  }
  return std::nullopt;
}

// Equal arc-length re-sampling of a polyline at spacing `seg` (the last point always kept).
std::vector<Vec3> resampleByArcLength(const std::vector<Vec3>& line, double seg) {
  std::vector<Vec3> out;
  if (line.empty()) return out;
  out.push_back(line.front());
  double carry = 0.0;  // arc length since the last output point
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vec3 a = line[i - 1], b = line[i];
    const double len = (b - a).norm();
    double pos = seg - carry;  // where on this edge the next point falls
    while (pos <= len && out.size() < 100000) {
      out.push_back(a + (b - a) * (pos / len));
      pos += seg;
    }
    carry = len - (pos - seg);
  }
  // The end point: replace a point that is very close, else append.
  if ((out.back() - line.back()).norm() < 0.5 * seg && out.size() > 1)
    out.back() = line.back();
  else if ((out.back() - line.back()).norm() > 1e-9)
    out.push_back(line.back());
  return out;
}

}  // namespace

double egoDurationEstimate(double distance, double max_vel, double max_acc) {
  if (max_vel * max_vel / max_acc > distance) return std::sqrt(distance / max_acc);
  return (distance - max_vel * max_vel / max_acc) / max_vel + 2.0 * max_vel / max_acc;
}

std::optional<EgoInitialPath> egoPolynomialInit(const BsplineState& start, const Vec3& target,
                                                const Vec3& target_vel, double dt,
                                                const EgoInitialPathParams& params) {
  const double d = (target - start.position).norm();
  const double duration = egoDurationEstimate(d, params.max_vel, params.max_acc);
  if (!(duration > 0.0)) return std::nullopt;
  PiecewiseQuintic curve;
  curve.pieces.push_back(Quintic::make(start.position, start.velocity, start.acceleration, target,
                                       target_vel, Vec3::Zero(), duration));
  return sampleCurve(curve, start, target_vel, dt, params);
}

std::optional<EgoInitialPath> egoRandomPolynomialInit(const BsplineState& start, const Vec3& target,
                                                      const Vec3& target_vel, double dt,
                                                      int consecutive_failures, std::uint64_t seed,
                                                      const EgoInitialPathParams& params) {
  const Vec3 chord = target - start.position;
  const double d = chord.norm();
  if (!(d > 1e-6)) return std::nullopt;
  Vec3 side = chord.cross(Vec3::UnitZ());
  side = side.norm() > 1e-6 ? side.normalized() : Vec3::UnitY();
  Rng rng(seed);
  const double scale = 0.989 - 0.978 / (std::max(0, consecutive_failures) + 0.989);
  const Vec3 mid = 0.5 * (start.position + target) + side * (rng.uniform(-0.4, 0.4) * d * scale) +
                   Vec3::UnitZ() * (rng.uniform(-0.2, 0.2) * d * scale);
  // The released code fits a two-piece minimum-snap curve through the mid-point; here two
  // quintics meet there with the average start-target velocity and zero acceleration (C2,
  // no optimisation of the mid state), each timed by the trapezoid estimate.
  const double t1 = std::max(
      egoDurationEstimate((mid - start.position).norm(), params.max_vel, params.max_acc), 0.1);
  const double t2 =
      std::max(egoDurationEstimate((target - mid).norm(), params.max_vel, params.max_acc), 0.1);
  const Vec3 v_mid = chord / (t1 + t2);
  PiecewiseQuintic curve;
  curve.pieces.push_back(Quintic::make(start.position, start.velocity, start.acceleration, mid,
                                       v_mid, Vec3::Zero(), t1));
  curve.pieces.push_back(
      Quintic::make(mid, v_mid, Vec3::Zero(), target, target_vel, Vec3::Zero(), t2));
  return sampleCurve(curve, start, target_vel, dt, params);
}

std::optional<EgoInitialPath> egoPreviousTrajectoryInit(const BsplineTrajectory& previous,
                                                        double t_now, const Vec3& target,
                                                        const Vec3& target_vel, double dt,
                                                        const EgoInitialPathParams& params) {
  if (!previous.valid() || !(dt > 0.0)) return std::nullopt;
  const double end_t = previous.duration();
  t_now = std::clamp(t_now, 0.0, end_t);
  std::vector<Vec3> line;
  const int n_old = std::clamp(static_cast<int>(std::floor((end_t - t_now) / dt)), 0, 100000);
  for (int k = 0; k <= n_old; ++k) line.push_back(previous.position(t_now + k * dt));
  if ((line.back() - previous.position(end_t)).norm() > 1e-9)
    line.push_back(previous.position(end_t));
  // Quintic from the old end state to the new target (duration = distance / v_max x 2).
  const BsplineState end = previous.state(end_t);
  const double d = (target - end.position).norm();
  if (d > 1e-6) {
    const double duration = d / params.max_vel * 2.0;
    const Quintic q = Quintic::make(end.position, end.velocity, end.acceleration, target,
                                    target_vel, Vec3::Zero(), duration);
    const int m = std::clamp(static_cast<int>(std::ceil(duration / dt)), 1, 100000);
    for (int k = 1; k <= m; ++k) line.push_back(q.position(duration * k / m));
  }
  double seg = params.ctrl_pt_dist;
  std::vector<Vec3> points = resampleByArcLength(line, seg);
  for (int s = 0; s < params.max_shrink_steps && points.size() < 7; ++s) {
    seg /= 1.5;
    points = resampleByArcLength(line, seg);
  }
  const double max_points = params.planning_horizon / params.ctrl_pt_dist * 3.0;
  if (points.size() < 7 || static_cast<double>(points.size()) > max_points) return std::nullopt;
  EgoInitialPath path;
  path.points = std::move(points);
  path.dt = dt;
  const BsplineState now = previous.state(t_now);
  path.boundary.start_velocity = now.velocity;
  path.boundary.start_acceleration = now.acceleration;
  path.boundary.end_velocity = target_vel;
  path.boundary.end_acceleration = Vec3::Zero();
  return path;
}

std::optional<ControlPoints> egoFitInitialPath(const EgoInitialPath& path,
                                               const BsplineState& start) {
  auto fitted = BsplineTrajectory::fit(path.points, path.dt, path.boundary);
  if (!fitted || fitted->cols() < 7) return std::nullopt;
  const auto head = BsplineTrajectory::boundaryControlPoints(start.position, start.velocity,
                                                             start.acceleration, path.dt);
  const auto tail = BsplineTrajectory::boundaryControlPoints(
      path.points.back(), path.boundary.end_velocity, path.boundary.end_acceleration, path.dt);
  const Eigen::Index n = fitted->cols();
  for (int k = 0; k < 3; ++k) {
    fitted->col(k) = head[static_cast<std::size_t>(k)];
    fitted->col(n - 3 + k) = tail[static_cast<std::size_t>(k)];
  }
  return fitted;
}

}  // namespace vigo
