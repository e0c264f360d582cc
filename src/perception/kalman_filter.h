// Constant-velocity Kalman filter in the horizontal plane, state [x, y, vx, vy], with the
// full state observed (position and a finite-difference velocity), as in the ICRA-era tracker.
#pragma once

#include <Eigen/Core>

namespace vigo {

class ConstantVelocityKalmanFilter {
 public:
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;

  // P0 = e_p I, Q = e_q I, R = e_r I.
  void init(const Vec4& state, double e_p, double e_q, double e_r);
  void predict(double dt);
  void update(const Vec4& measurement);
  // Replace the velocity part of the state (a restart after a turn), covariance unchanged.
  void setVelocity(double vx, double vy) {
    x_(2) = vx;
    x_(3) = vy;
  }

  const Vec4& state() const { return x_; }
  const Mat4& covariance() const { return p_; }

 private:
  Vec4 x_{Vec4::Zero()};
  Mat4 p_{Mat4::Identity()};
  Mat4 q_{Mat4::Identity()};
  Mat4 r_{Mat4::Identity()};
};

}  // namespace vigo
