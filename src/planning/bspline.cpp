#include "planning/bspline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vigo {

namespace {
// Bound on the samples of maxSpeed()/maxAccelerationNorm(), whatever step the caller asks.
constexpr int kMaxFeasibilitySamples = 20000;

int sampleCount(double duration, double step_s) {
  if (!(step_s > 0.0)) return 1;
  const double n = std::ceil(duration / step_s);
  return std::clamp(static_cast<int>(n), 1, kMaxFeasibilitySamples);
}
}  // namespace

BsplineTrajectory::BsplineTrajectory(ControlPoints control_points, double knot_interval_s)
    : control_points_(std::move(control_points)), dt_(knot_interval_s) {}

void BsplineTrajectory::locate(double t, int* segment, double* u) const {
  const int n_seg = numSegments();
  const double s = std::clamp(t, 0.0, duration()) / dt_;
  int j = static_cast<int>(std::floor(s));
  j = std::clamp(j, 0, n_seg - 1);
  *segment = j;
  *u = std::clamp(s - j, 0.0, 1.0);
}

Vec3 BsplineTrajectory::position(double t) const {
  if (!valid()) return Vec3::Zero();
  int j;
  double u;
  locate(t, &j, &u);
  const double u2 = u * u, u3 = u2 * u, w = 1.0 - u;
  const double b0 = w * w * w / 6.0, b1 = (3 * u3 - 6 * u2 + 4) / 6.0,
               b2 = (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, b3 = u3 / 6.0;
  return b0 * control_points_.col(j) + b1 * control_points_.col(j + 1) +
         b2 * control_points_.col(j + 2) + b3 * control_points_.col(j + 3);
}

Vec3 BsplineTrajectory::velocity(double t) const {
  if (!valid()) return Vec3::Zero();
  int j;
  double u;
  locate(t, &j, &u);
  const double u2 = u * u, w = 1.0 - u;
  const double b0 = -0.5 * w * w, b1 = 0.5 * (3 * u2 - 4 * u), b2 = 0.5 * (-3 * u2 + 2 * u + 1),
               b3 = 0.5 * u2;
  return (b0 * control_points_.col(j) + b1 * control_points_.col(j + 1) +
          b2 * control_points_.col(j + 2) + b3 * control_points_.col(j + 3)) /
         dt_;
}

Vec3 BsplineTrajectory::acceleration(double t) const {
  if (!valid()) return Vec3::Zero();
  int j;
  double u;
  locate(t, &j, &u);
  const double b0 = 1.0 - u, b1 = 3 * u - 2, b2 = 1 - 3 * u, b3 = u;
  return (b0 * control_points_.col(j) + b1 * control_points_.col(j + 1) +
          b2 * control_points_.col(j + 2) + b3 * control_points_.col(j + 3)) /
         (dt_ * dt_);
}

BsplineState BsplineTrajectory::trackedState(double t) const {
  if (t >= duration()) return BsplineState{position(duration()), Vec3::Zero(), Vec3::Zero()};
  return state(t);
}

std::vector<Vec3> BsplineTrajectory::sampledPositions(double step) const {
  std::vector<Vec3> out;
  const int n = std::clamp(static_cast<int>(std::ceil(duration() / step)), 1, 100000);
  for (int k = 0; k <= n; ++k) out.push_back(position(duration() * k / n));
  return out;
}

BsplineState BsplineTrajectory::state(double t) const {
  return BsplineState{position(t), velocity(t), acceleration(t)};
}

ControlPoints BsplineTrajectory::velocityControlPoints() const {
  const Eigen::Index n = control_points_.cols();
  if (n < 2 || !(dt_ > 0.0)) return ControlPoints(3, 0);
  return (control_points_.rightCols(n - 1) - control_points_.leftCols(n - 1)) / dt_;
}

ControlPoints BsplineTrajectory::accelerationControlPoints() const {
  const ControlPoints v = velocityControlPoints();
  const Eigen::Index n = v.cols();
  if (n < 2) return ControlPoints(3, 0);
  return (v.rightCols(n - 1) - v.leftCols(n - 1)) / dt_;
}

ControlPoints BsplineTrajectory::jerkControlPoints() const {
  const ControlPoints a = accelerationControlPoints();
  const Eigen::Index n = a.cols();
  if (n < 2) return ControlPoints(3, 0);
  return (a.rightCols(n - 1) - a.leftCols(n - 1)) / dt_;
}

BsplineTrajectory BsplineTrajectory::timeScaled(double factor) const {
  if (!(factor > 0.0)) return *this;
  return BsplineTrajectory(control_points_, dt_ * factor);
}

double BsplineTrajectory::maxSpeed(double step_s) const {
  if (!valid()) return 0.0;
  const int n = sampleCount(duration(), step_s);
  double best = 0.0;
  for (int i = 0; i <= n; ++i) best = std::max(best, velocity(duration() * i / n).norm());
  return best;
}

double BsplineTrajectory::maxAccelerationNorm(double step_s) const {
  if (!valid()) return 0.0;
  const int n = sampleCount(duration(), step_s);
  double best = 0.0;
  for (int i = 0; i <= n; ++i) best = std::max(best, acceleration(duration() * i / n).norm());
  return best;
}

double BsplineTrajectory::feasibilityScale(double v_max, double a_max, double step_s) const {
  if (!valid() || !(v_max > 0.0) || !(a_max > 0.0)) return 1.0;
  // Speed scales with 1/factor and acceleration with 1/factor^2 under uniform scaling.
  const double fv = maxSpeed(step_s) / v_max;
  const double fa = std::sqrt(maxAccelerationNorm(step_s) / a_max);
  return std::max({1.0, fv, fa});
}

std::array<Vec3, 3> BsplineTrajectory::boundaryControlPoints(const Vec3& p, const Vec3& v,
                                                             const Vec3& a, double dt) {
  // Invert p = (P0 + 4 P1 + P2)/6, v = (P2 - P0)/(2 dt), a = (P0 - 2 P1 + P2)/dt^2.
  const Vec3 p1 = p - a * (dt * dt / 6.0);
  const Vec3 d2 = v * dt + a * (0.5 * dt * dt);
  const Vec3 d0 = v * dt - a * (0.5 * dt * dt);
  return {p1 - d0, p1, p1 + d2};
}

std::optional<ControlPoints> BsplineTrajectory::fit(const std::vector<Vec3>& samples, double dt,
                                                    const BsplineBoundary& boundary) {
  const int k = static_cast<int>(samples.size());
  if (k < 2 || !(dt > 0.0)) return std::nullopt;
  const int n = k + 2;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k + 4, n);
  Eigen::MatrixXd b(k + 4, 3);
  for (int i = 0; i < k; ++i) {
    a(i, i) = 1.0 / 6.0;
    a(i, i + 1) = 4.0 / 6.0;
    a(i, i + 2) = 1.0 / 6.0;
    b.row(i) = samples[static_cast<std::size_t>(i)].transpose();
  }
  const double iv = 1.0 / (2.0 * dt), ia = 1.0 / (dt * dt);
  a(k, 0) = -iv, a(k, 2) = iv;
  b.row(k) = boundary.start_velocity.transpose();
  a(k + 1, n - 3) = -iv, a(k + 1, n - 1) = iv;
  b.row(k + 1) = boundary.end_velocity.transpose();
  a(k + 2, 0) = ia, a(k + 2, 1) = -2 * ia, a(k + 2, 2) = ia;
  b.row(k + 2) = boundary.start_acceleration.transpose();
  a(k + 3, n - 3) = ia, a(k + 3, n - 2) = -2 * ia, a(k + 3, n - 1) = ia;
  b.row(k + 3) = boundary.end_acceleration.transpose();
  const Eigen::MatrixXd q = a.colPivHouseholderQr().solve(b);
  if (!q.allFinite()) return std::nullopt;
  return ControlPoints(q.transpose());
}

}  // namespace vigo
