#include "perception/kalman_filter.h"

#include <Eigen/LU>

namespace vigo {

void ConstantVelocityKalmanFilter::init(const Vec4& state, double e_p, double e_q, double e_r) {
  x_ = state;
  p_ = e_p * Mat4::Identity();
  q_ = e_q * Mat4::Identity();
  r_ = e_r * Mat4::Identity();
}

void ConstantVelocityKalmanFilter::predict(double dt) {
  Mat4 a = Mat4::Identity();
  a(0, 2) = dt;
  a(1, 3) = dt;
  x_ = a * x_;
  p_ = a * p_ * a.transpose() + q_;
}

void ConstantVelocityKalmanFilter::update(const Vec4& z) {
  // H = I: the gain is P (P + R)^-1.
  const Mat4 k = p_ * (p_ + r_).inverse();
  x_ += k * (z - x_);
  p_ = (Mat4::Identity() - k) * p_;
}

}  // namespace vigo
