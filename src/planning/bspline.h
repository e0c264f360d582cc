// Uniform cubic B-spline trajectories (order 4), shared by every planner of the project.
// A spline with N control points P_0..P_{N-1} and knot interval dt covers the time span
// [0, (N-3) dt]; segment j (0 <= j < N-3) is shaped by P_j..P_{j+3}. The derivative of such a
// spline is again a uniform B-spline whose control points are finite differences
// (paper Sec. III-B: V_i = (P_{i+1} - P_i)/dt, A_i, J_i likewise).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace vigo {

// Control points as the columns of a 3 x N matrix (one column per point).
using ControlPoints = Eigen::Matrix3Xd;

// Position, velocity and acceleration at one time.
struct BsplineState {
  Vec3 position{Vec3::Zero()};
  Vec3 velocity{Vec3::Zero()};
  Vec3 acceleration{Vec3::Zero()};
};

// Boundary derivatives that the least-squares fit should reproduce.
struct BsplineBoundary {
  Vec3 start_velocity{Vec3::Zero()};
  Vec3 start_acceleration{Vec3::Zero()};
  Vec3 end_velocity{Vec3::Zero()};
  Vec3 end_acceleration{Vec3::Zero()};
};

class BsplineTrajectory {
 public:
  static constexpr int kOrder = 4;      // cubic
  static constexpr int kMinPoints = 4;  // one segment

  BsplineTrajectory() = default;
  // Requires at least kMinPoints columns and dt > 0 (checked by valid()).
  BsplineTrajectory(ControlPoints control_points, double knot_interval_s);

  bool valid() const { return control_points_.cols() >= kMinPoints && dt_ > 0.0; }
  const ControlPoints& controlPoints() const { return control_points_; }
  double knotInterval() const { return dt_; }
  int numSegments() const { return valid() ? static_cast<int>(control_points_.cols()) - 3 : 0; }
  double duration() const { return numSegments() * dt_; }

  // Evaluation at t in [0, duration()]; t is clamped into that span.
  Vec3 position(double t) const;
  Vec3 velocity(double t) const;
  Vec3 acceleration(double t) const;
  BsplineState state(double t) const;
  // What a vehicle tracks at time t: the state inside the span, the final position at rest
  // after its end.
  BsplineState trackedState(double t) const;
  // Positions at about `step` seconds apart, end points included (pictures, debugging).
  std::vector<Vec3> sampledPositions(double step) const;

  // Control points of the derivative splines (paper Sec. III-B): N-1, N-2 and N-3 columns.
  ControlPoints velocityControlPoints() const;
  ControlPoints accelerationControlPoints() const;
  ControlPoints jerkControlPoints() const;

  // Uniform time scaling: the same curve traversed `factor` times slower (factor > 0).
  BsplineTrajectory timeScaled(double factor) const;
  // Largest speed / acceleration norm on samples `step_s` apart (bounded sample count).
  double maxSpeed(double step_s) const;
  double maxAccelerationNorm(double step_s) const;
  // The factor >= 1 by which timeScaled() must slow the curve down so that the sampled
  // speed stays within v_max and the acceleration within a_max.
  double feasibilityScale(double v_max, double a_max, double step_s) const;

  // The three control points that put position, velocity and acceleration exactly at the
  // start (t = 0) of a spline with knot interval dt. The same three, reversed, fix the end.
  static std::array<Vec3, 3> boundaryControlPoints(const Vec3& p, const Vec3& v, const Vec3& a,
                                                   double dt);

  // Least-squares fit (Fast-Planner / EGO style): K >= 2 points sampled dt apart, plus rows
  // for start/end velocity and acceleration; returns K + 2 control points, or nullopt if the
  // input is too short or dt is not positive.
  static std::optional<ControlPoints> fit(const std::vector<Vec3>& samples, double dt,
                                          const BsplineBoundary& boundary);

 private:
  // Segment index and local parameter u in [0, 1] for time t.
  void locate(double t, int* segment, double* u) const;
  ControlPoints control_points_;
  double dt_{0.0};
};

}  // namespace vigo
