#include "sim/mjcf_builder.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace vigo {

namespace {
std::string v3(const Vec3& v) {
  std::ostringstream s;
  s << std::setprecision(10) << v.x() << " " << v.y() << " " << v.z();
  return s.str();
}
}  // namespace

std::string buildMjcf(const EnvironmentSpec& env, const std::vector<MovingObstacle>& movers,
                      const CameraSpec& camera, const EpisodeSpec& episode,
                      const DroneBodySpec& drone, const Vec3& start, double start_yaw) {
  std::ostringstream x;
  x << std::setprecision(10);
  const double fovy_deg = 2.0 * std::atan(0.5 * camera.height / camera.fx) * 180.0 / M_PI;
  x << "<mujoco model=\"vigo_" << env.name << "\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <option timestep=\"" << 1.0 / episode.physics_hz
    << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\"/>\n"
    << "  <size nconmax=\"200\" njmax=\"400\"/>\n"
    // extent 1 keeps znear/zfar absolute (they scale with the extent).
    << "  <statistic extent=\"1\" center=\"0 0 1\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"" << camera.width << "\" offheight=\"" << camera.height
    << "\"/>\n"
    // No multisampling, no shadows, coarse tessellation: the measured fast recipe.
    << "    <quality shadowsize=\"0\" offsamples=\"0\" numslices=\"16\" numstacks=\"2\" "
       "numquads=\"1\"/>\n"
    << "    <map znear=\"0.05\" zfar=\"50\"/>\n"
    << "  </visual>\n"
    << "  <worldbody>\n";
  const Vec3 c = 0.5 * (env.bounds_min + env.bounds_max);
  const Vec3 e = env.bounds_max - env.bounds_min;
  x << "    <geom name=\"floor\" type=\"plane\" pos=\"" << c.x() << " " << c.y() << " 0\" size=\""
    << 0.5 * e.x() + 5 << " "
    << 0.5 * e.y() + 5
    // The third size is the rendering grid spacing: one quad, or the plane costs 10^5 triangles.
    << " " << std::max(e.x(), e.y()) + 10 << "\" group=\"" << kWorldGeomGroup << "\"/>\n";
  for (const auto& s : env.shapes) {
    if (s.kind == StaticShape::Kind::Box) {
      x << "    <geom name=\"" << s.name << "\" type=\"box\" pos=\"" << v3(s.center) << "\" size=\""
        << v3(0.5 * s.size) << "\" euler=\"0 0 " << s.yaw << "\" group=\"" << kWorldGeomGroup
        << "\"/>\n";
    } else {
      x << "    <geom name=\"" << s.name << "\" type=\"cylinder\" pos=\"" << v3(s.center)
        << "\" size=\"" << s.radius() << " " << 0.5 * s.size.z() << "\" group=\"" << kWorldGeomGroup
        << "\"/>\n";
    }
  }
  for (const auto& m : movers) {
    x << "    <body name=\"" << m.name << "\" mocap=\"true\" pos=\""
      << v3(m.trajectory.position(0.0)) << "\">\n      <geom name=\"" << m.name
      << "\" type=\"box\" size=\"" << v3(0.5 * m.size) << "\" group=\"" << kWorldGeomGroup
      << "\"/>\n    </body>\n";
  }
  x << "    <body name=\"drone\" pos=\"" << v3(start) << "\" euler=\"0 0 " << start_yaw << "\">\n"
    << "      <freejoint name=\"drone_free\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << drone.mass_kg << "\" diaginertia=\""
    << v3(drone.inertia) << "\"/>\n"
    << "      <geom name=\"drone_hull\" type=\"box\" size=\"" << v3(0.5 * drone.hull_size)
    << "\" group=\"" << kDroneGeomGroup
    << "\" mass=\"0\"/>\n"
    // MuJoCo cameras look along their -z with +y up; this one looks along body +x.
    << "      <camera name=\"depth\" pos=\"" << v3(camera.offset)
    << "\" xyaxes=\"0 -1 0 0 0 1\" fovy=\"" << fovy_deg << "\"/>\n";
  // The rig's other cameras: the forward camera turned by each yaw about the body's z axis
  // (its right axis (0, -1, 0) becomes (sin, -cos, 0)).
  for (std::size_t i = 0; i < camera.extra_yaw_deg.size(); ++i) {
    const double yaw = camera.extra_yaw_deg[i] * M_PI / 180.0;
    const Vec3 pos = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * camera.offset;
    x << "      <camera name=\"" << rigCameraName(static_cast<int>(i) + 1) << "\" pos=\"" << v3(pos)
      << "\" xyaxes=\"" << std::sin(yaw) << " " << -std::cos(yaw) << " 0 0 0 1\" fovy=\""
      << fovy_deg << "\"/>\n";
  }
  x << "    </body>\n"
    << "  </worldbody>\n"
    << "</mujoco>\n";
  return x.str();
}

}  // namespace vigo
