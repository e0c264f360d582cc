// The MuJoCo world of one episode: static geometry, moving obstacles as mocap bodies driven
// by their closed-form trajectories, and the drone (free rigid body with a tracking
// controller, or an ideal setpoint follower). Constant model, changing data.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "sim/mjcf_builder.h"
#include "sim/scenario.h"
#include "sim/vehicle_controller.h"

namespace vigo {

class World {
 public:
  World(const EnvironmentSpec& env, std::vector<MovingObstacle> movers, const CameraSpec& camera,
        const EpisodeSpec& episode, const Vec3& start, double start_yaw);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const mjModel* model() const { return m_; }
  mjData* data() const { return d_; }
  // The depth cameras: 0 is the forward one, then the rig's others (CameraSpec::extra_yaw_deg).
  int numCameras() const { return static_cast<int>(cam_ids_.size()); }
  int cameraId(int camera = 0) const { return cam_ids_.at(static_cast<std::size_t>(camera)); }
  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }
  const EnvironmentSpec& environment() const { return env_; }
  const std::vector<MovingObstacle>& movers() const { return movers_; }

  // Ground truth of the moving obstacles at time t (box centre, velocity, size).
  std::vector<DynamicObstacle> movingObstaclesAt(double t) const;
  // Place the moving obstacles at time t (mocap) without stepping.
  void placeMovers(double t);

  VehicleState vehicleState() const;
  // Put the drone at a pose at rest (for rendering a still frame or an ideal vehicle).
  void setVehiclePose(const Vec3& position, double yaw);
  // One physics step following the setpoint; moving obstacles advance with time.
  void step(const Setpoint& sp);
  // Kinematics only: positions of bodies and cameras for rendering at the current state.
  void updateKinematics();

  // Name of the first geom the drone touches, if any (at the current state).
  std::optional<std::string> droneContact() const;
  // World pose of a depth camera's optical frame (z forward, x right, y down).
  Iso3 cameraPose(int camera = 0) const;

 private:
  EnvironmentSpec env_;
  std::vector<MovingObstacle> movers_;
  EpisodeSpec episode_;
  DroneBodySpec drone_;
  GeometricController controller_;
  mjModel* m_{nullptr};
  mjData* d_{nullptr};
  int drone_body_{-1};
  int drone_geom_{-1};
  std::vector<int> cam_ids_;  // model ids of the depth cameras, forward first
  std::vector<int> mover_mocap_;
  Vec3 last_velocity_{Vec3::Zero()};
  Vec3 last_acc_{Vec3::Zero()};
};

}  // namespace vigo
