#include "viz/chase_camera.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>

#include "sim/mjcf_builder.h"
#include "sim/mujoco_support.h"

namespace vigo {

namespace {

void setRgba(mjvGeom& g, float r, float gr, float b) {
  g.rgba[0] = r, g.rgba[1] = gr, g.rgba[2] = b, g.rgba[3] = 1.0f;
}

Vec3 toVec(const float* f) { return Vec3(f[0], f[1], f[2]); }

}  // namespace

ChaseCamera::ChaseCamera(World& world, const ChaseCameraSpec& spec) : world_(world), spec_(spec) {
  installMujocoHandlers();
  // The depth camera owns the process's one OSMesa context; a second context would not share
  // this renderer's GL objects with it.
  if (!OSMesaGetCurrentContext())
    throw MujocoError("ChaseCamera: no current OpenGL context (create a DepthCamera first)");
  // The drone itself is the subject of this view.
  view_.emplace(const_cast<mjModel*>(world_.model()), spec.width, spec.height,
                std::initializer_list<int>{kWorldGeomGroup, kDroneGeomGroup}, "ChaseCamera");
  view_->cam.type = mjCAMERA_FREE;
  rgb_.resize(static_cast<std::size_t>(spec.width) * spec.height * 3);
}

ChaseCamera::~ChaseCamera() = default;

void ChaseCamera::render(const Vec3& drone, double yaw, cv::Mat* bgr) {
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  OffscreenView& v = *view_;
  mjvCamera& cam = v.cam;
  mjvScene& scn = v.scn;
  // Behind and above: MuJoCo's free camera looks along (cos az, sin az) tilted by elevation.
  const Vec3 ahead = drone + spec_.lookat_ahead_m * Vec3(std::cos(yaw), std::sin(yaw), 0.0);
  for (int i = 0; i < 3; ++i) cam.lookat[i] = ahead[i];
  cam.distance = spec_.distance_m;
  cam.azimuth = yaw * 180.0 / M_PI;
  cam.elevation = spec_.elevation_deg;

  // Several renderers share the process's GL context: bind this one's buffer each time.
  mjr_setBuffer(mjFB_OFFSCREEN, &v.con);
  mjv_updateScene(m, d, &v.opt, nullptr, &cam, mjCAT_STATIC | mjCAT_DYNAMIC, &scn);
  // Every geom is grey in the model (the depth camera needs no colour); tell them apart here.
  for (int i = 0; i < scn.ngeom; ++i) {
    mjvGeom& g = scn.geoms[i];
    if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
    const int body = m->geom_bodyid[g.objid];
    if (m->geom_type[g.objid] == mjGEOM_PLANE)
      setRgba(g, 0.55f, 0.58f, 0.52f);
    else if (m->geom_group[g.objid] == kDroneGeomGroup)
      setRgba(g, 0.9f, 0.1f, 0.1f);
    else if (m->body_mocapid[body] >= 0)
      setRgba(g, 0.95f, 0.6f, 0.15f);
    else
      setRgba(g, 0.6f, 0.65f, 0.75f);
  }
  // The model's headlight is dim (the depth camera ignores light); brighten it in this scene only.
  if (scn.nlight > 0 && scn.lights[0].headlight) {
    for (int i = 0; i < 3; ++i) {
      scn.lights[0].ambient[i] = 0.45f;
      scn.lights[0].diffuse[i] = 0.6f;
      scn.lights[0].specular[i] = 0.1f;
    }
  }
  const mjrRect vp{0, 0, spec_.width, spec_.height};
  mjr_render(vp, &scn, &v.con);
  mjr_readPixels(rgb_.data(), nullptr, vp, &v.con);
  gl_ = mjv_averageCamera(&scn.camera[0], &scn.camera[1]);

  bgr->create(spec_.height, spec_.width, CV_8UC3);
  const int w = spec_.width, h = spec_.height;
  for (int row = 0; row < h; ++row) {
    const unsigned char* src =
        rgb_.data() + static_cast<std::size_t>(h - 1 - row) * w * 3;  // bottom-up
    unsigned char* dst = bgr->ptr<unsigned char>(row);
    for (int col = 0; col < w; ++col) {
      dst[3 * col + 0] = src[3 * col + 2];
      dst[3 * col + 1] = src[3 * col + 1];
      dst[3 * col + 2] = src[3 * col + 0];
    }
  }
}

std::optional<cv::Point2d> ChaseCamera::project(const Vec3& p) const {
  // The frustum of mjr_render: vertical extent from the scene camera, horizontal from the
  // viewport's aspect ratio.
  const Vec3 pos = toVec(gl_.pos), fwd = toVec(gl_.forward).normalized(),
             up = toVec(gl_.up).normalized();
  const Vec3 right = fwd.cross(up);
  const Vec3 r = p - pos;
  const double z = r.dot(fwd);
  const double near = gl_.frustum_near;
  if (z < near || gl_.frustum_top <= gl_.frustum_bottom) return std::nullopt;
  const double x = r.dot(right) * near / z, y = r.dot(up) * near / z;
  const double height = gl_.frustum_top - gl_.frustum_bottom;
  const double half_width = 0.5 * height * spec_.width / spec_.height;
  const double u = (x - (gl_.frustum_center - half_width)) / (2.0 * half_width) * spec_.width;
  const double v = (1.0 - (y - gl_.frustum_bottom) / height) * spec_.height;
  return cv::Point2d(u, v);
}

}  // namespace vigo
