#include "sim/world.h"

#include <cmath>

#include "sim/mujoco_support.h"

namespace vigo {

World::World(const EnvironmentSpec& env, std::vector<MovingObstacle> movers,
             const CameraSpec& camera, const EpisodeSpec& episode, const Vec3& start,
             double start_yaw)
    : env_(env),
      movers_(std::move(movers)),
      episode_(episode),
      controller_(drone_.mass_kg, drone_.inertia, ControllerGains{}) {
  m_ = loadModelFromString(buildMjcf(env_, movers_, camera, episode_, drone_, start, start_yaw));
  d_ = mj_makeData(m_);
  drone_body_ = mj_name2id(m_, mjOBJ_BODY, "drone");
  drone_geom_ = mj_name2id(m_, mjOBJ_GEOM, "drone_hull");
  for (int i = 0; i <= static_cast<int>(camera.extra_yaw_deg.size()); ++i)
    cam_ids_.push_back(mj_name2id(m_, mjOBJ_CAMERA, rigCameraName(i).c_str()));
  for (const auto& mv : movers_) {
    const int b = mj_name2id(m_, mjOBJ_BODY, mv.name.c_str());
    mover_mocap_.push_back(m_->body_mocapid[b]);
  }
  placeMovers(0.0);
  mj_forward(m_, d_);
}

World::~World() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

std::vector<DynamicObstacle> World::movingObstaclesAt(double t) const {
  std::vector<DynamicObstacle> out;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    DynamicObstacle o;
    o.id = static_cast<int>(i);
    o.position = movers_[i].trajectory.position(t);
    o.velocity = movers_[i].trajectory.velocity(t);
    o.size = movers_[i].size;
    out.push_back(o);
  }
  return out;
}

void World::placeMovers(double t) {
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Vec3 p = movers_[i].trajectory.position(t);
    const Vec3 v = movers_[i].trajectory.velocity(t);
    mjtNum* pos = d_->mocap_pos + 3 * mover_mocap_[i];
    pos[0] = p.x(), pos[1] = p.y(), pos[2] = p.z();
    // People face their walking direction.
    const double yaw = v.head<2>().norm() > 1e-9 ? std::atan2(v.y(), v.x()) : 0.0;
    mjtNum* q = d_->mocap_quat + 4 * mover_mocap_[i];
    q[0] = std::cos(0.5 * yaw), q[1] = 0, q[2] = 0, q[3] = std::sin(0.5 * yaw);
  }
}

VehicleState World::vehicleState() const {
  VehicleState s;
  s.time_s = d_->time;
  const mjtNum* q = d_->qpos;  // free joint: x y z qw qx qy qz
  s.position = Vec3(q[0], q[1], q[2]);
  s.attitude = Quat(q[3], q[4], q[5], q[6]).normalized();
  s.velocity = Vec3(d_->qvel[0], d_->qvel[1], d_->qvel[2]);
  s.angular_velocity = Vec3(d_->qvel[3], d_->qvel[4], d_->qvel[5]);
  s.acceleration = last_acc_;
  return s;
}

void World::setVehiclePose(const Vec3& position, double yaw) {
  mjtNum* q = d_->qpos;
  q[0] = position.x(), q[1] = position.y(), q[2] = position.z();
  q[3] = std::cos(0.5 * yaw), q[4] = 0, q[5] = 0, q[6] = std::sin(0.5 * yaw);
  for (int i = 0; i < 6; ++i) d_->qvel[i] = 0;
  last_acc_.setZero();
}

void World::updateKinematics() {
  mj_kinematics(m_, d_);
  mj_camlight(m_, d_);
}

void World::step(const Setpoint& sp) {
  const double t_next = d_->time + m_->opt.timestep;
  if (episode_.ideal_vehicle) {
    // Ideal vehicle: the body is exactly at the setpoint, level, facing the setpoint yaw.
    mjtNum* q = d_->qpos;
    q[0] = sp.position.x(), q[1] = sp.position.y(), q[2] = sp.position.z();
    q[3] = std::cos(0.5 * sp.yaw), q[4] = 0, q[5] = 0, q[6] = std::sin(0.5 * sp.yaw);
    d_->qvel[0] = sp.velocity.x(), d_->qvel[1] = sp.velocity.y(), d_->qvel[2] = sp.velocity.z();
    d_->qvel[3] = d_->qvel[4] = d_->qvel[5] = 0;
    last_acc_ = sp.acceleration;
    d_->time = t_next;
    placeMovers(d_->time);
    mj_forward(m_, d_);
    return;
  }
  const VehicleState s = vehicleState();
  const ControlOutput u = controller_.compute(s, sp);
  const Mat3 r = s.attitude.toRotationMatrix();
  const Vec3 force = r.col(2) * u.thrust_n;
  const Vec3 torque = r * u.torque_body;
  mjtNum* xf = d_->xfrc_applied + 6 * drone_body_;
  for (int i = 0; i < 3; ++i) xf[i] = force[i], xf[3 + i] = torque[i];
  const Vec3 v0(d_->qvel[0], d_->qvel[1], d_->qvel[2]);
  mj_step(m_, d_);
  placeMovers(d_->time);
  // Contacts for the new state (mj_step's collision pass saw the state before integration).
  mj_kinematics(m_, d_);
  mj_collision(m_, d_);
  const Vec3 v1(d_->qvel[0], d_->qvel[1], d_->qvel[2]);
  last_acc_ = (v1 - v0) / m_->opt.timestep;
}

std::optional<std::string> World::droneContact() const {
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if (c.dist > 0) continue;
    int other = -1;
    if (c.geom1 == drone_geom_) other = c.geom2;
    if (c.geom2 == drone_geom_) other = c.geom1;
    if (other < 0) continue;
    const char* name = mj_id2name(m_, mjOBJ_GEOM, other);
    return std::string(name ? name : "geom_" + std::to_string(other));
  }
  return std::nullopt;
}

Iso3 World::cameraPose(int camera) const {
  // MuJoCo camera frame: x right, y up, looking along -z. Optical: x right, y down, z forward.
  const int id = cameraId(camera);
  const mjtNum* xp = d_->cam_xpos + 3 * id;
  const mjtNum* xm = d_->cam_xmat + 9 * id;
  Mat3 rc;
  rc << xm[0], xm[1], xm[2], xm[3], xm[4], xm[5], xm[6], xm[7], xm[8];
  Mat3 flip = Mat3::Identity();
  flip(1, 1) = -1;
  flip(2, 2) = -1;
  Iso3 t = Iso3::Identity();
  t.linear() = rc * flip;
  t.translation() = Vec3(xp[0], xp[1], xp[2]);
  return t;
}

}  // namespace vigo
