// Basic value types shared by every stage of the pipeline.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vigo {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;

// Full kinematic state of the vehicle in the world frame (z up).
struct VehicleState {
  double time_s{0.0};
  Vec3 position{Vec3::Zero()};
  Vec3 velocity{Vec3::Zero()};
  Vec3 acceleration{Vec3::Zero()};
  Quat attitude{Quat::Identity()};      // body to world
  Vec3 angular_velocity{Vec3::Zero()};  // body frame
  double yaw() const;
};

// What the planner asks the vehicle controller to follow.
struct Setpoint {
  Vec3 position{Vec3::Zero()};
  Vec3 velocity{Vec3::Zero()};
  Vec3 acceleration{Vec3::Zero()};
  double yaw{0.0};
};

// An axis-aligned box in the world frame: centre and full extents.
struct Box3 {
  Vec3 center{Vec3::Zero()};
  Vec3 size{Vec3::Zero()};
  Vec3 min() const { return center - 0.5 * size; }
  Vec3 max() const { return center + 0.5 * size; }
  bool contains(const Vec3& p) const {
    return ((p - center).cwiseAbs().array() <= 0.5 * size.array()).all();
  }
};

// A moving obstacle as perception reports it to the planner (paper Sec. III-A output):
// centre position, horizontal velocity and box size, all in the world frame.
struct DynamicObstacle {
  int id{-1};
  Vec3 position{Vec3::Zero()};
  Vec3 velocity{Vec3::Zero()};
  Vec3 size{Vec3::Zero()};
};

}  // namespace vigo
