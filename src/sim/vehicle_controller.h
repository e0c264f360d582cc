// Geometric tracking controller on SE(3) (Lee, Leok, McClamroch 2010): follows position,
// velocity, acceleration and yaw setpoints with a collective thrust and body torques.
#pragma once

#include "core/types.h"

namespace vigo {

struct ControllerGains {
  Vec3 kx{6.0, 6.0, 8.0};     // position (per kg)
  Vec3 kv{4.0, 4.0, 5.0};     // velocity (per kg)
  Vec3 kr{1.6, 1.6, 0.8};     // attitude (N m / rad)
  Vec3 kw{0.22, 0.22, 0.15};  // angular rate (N m s / rad)
  double max_tilt_rad{0.6};
  double max_thrust_to_weight{2.5};
};

struct ControlOutput {
  double thrust_n{0.0};  // along body z
  Vec3 torque_body{Vec3::Zero()};
};

class GeometricController {
 public:
  GeometricController(double mass_kg, const Vec3& inertia_diag, const ControllerGains& gains);
  ControlOutput compute(const VehicleState& state, const Setpoint& sp) const;

 private:
  double mass_;
  Vec3 inertia_;
  ControllerGains gains_;
};

}  // namespace vigo
