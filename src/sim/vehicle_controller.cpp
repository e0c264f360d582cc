#include "sim/vehicle_controller.h"

#include <algorithm>
#include <cmath>

namespace vigo {

namespace {
Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }
constexpr double kGravity = 9.81;
}  // namespace

GeometricController::GeometricController(double mass_kg, const Vec3& inertia_diag,
                                         const ControllerGains& gains)
    : mass_(mass_kg), inertia_(inertia_diag), gains_(gains) {}

ControlOutput GeometricController::compute(const VehicleState& s, const Setpoint& sp) const {
  const Vec3 ep = s.position - sp.position;
  const Vec3 ev = s.velocity - sp.velocity;
  // Desired force: feedback + gravity compensation + feed-forward acceleration.
  Vec3 f = mass_ * (-gains_.kx.cwiseProduct(ep) - gains_.kv.cwiseProduct(ev) + sp.acceleration +
                    Vec3(0, 0, kGravity));
  // Limit the tilt so that the vehicle never flips under a large position error.
  f.z() = std::max(f.z(), 0.2 * mass_ * kGravity);
  const double horiz = f.head<2>().norm();
  const double max_h = f.z() * std::tan(gains_.max_tilt_rad);
  if (horiz > max_h) f.head<2>() *= max_h / horiz;

  const Mat3 r = s.attitude.toRotationMatrix();
  const Vec3 b3d = f.normalized();
  const Vec3 b1c(std::cos(sp.yaw), std::sin(sp.yaw), 0.0);
  Vec3 b2d = b3d.cross(b1c);
  if (b2d.norm() < 1e-6) b2d = Vec3(-std::sin(sp.yaw), std::cos(sp.yaw), 0.0);
  b2d.normalize();
  const Vec3 b1d = b2d.cross(b3d);
  Mat3 rd;
  rd.col(0) = b1d;
  rd.col(1) = b2d;
  rd.col(2) = b3d;

  ControlOutput out;
  out.thrust_n = std::clamp(f.dot(r.col(2)), 0.0, gains_.max_thrust_to_weight * mass_ * kGravity);
  const Vec3 er = 0.5 * vee(rd.transpose() * r - r.transpose() * rd);
  const Vec3 ew = s.angular_velocity;  // desired body rate taken as zero
  const Vec3 jw = inertia_.cwiseProduct(s.angular_velocity);
  out.torque_body =
      -gains_.kr.cwiseProduct(er) - gains_.kw.cwiseProduct(ew) + s.angular_velocity.cross(jw);
  return out;
}

}  // namespace vigo
