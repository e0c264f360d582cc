#include "sensors/depth_camera.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "sensors/depth_convert.h"
#include "sim/mujoco_support.h"

namespace vigo {

namespace {

// One OSMesa context per process, made current once and kept (processes, not threads, are
// the unit of parallelism). The colour buffer grows to the largest camera requested.
struct OsMesaContext {
  OSMesaContext ctx{nullptr};
  std::vector<unsigned char> buffer;
  int width{0}, height{0};
};

OsMesaContext& osmesa() {
  static OsMesaContext c;
  return c;
}

void destroyContext() {
  OsMesaContext& c = osmesa();
  if (c.ctx) OSMesaDestroyContext(c.ctx);
  c.ctx = nullptr;
}

void ensureContext(int width, int height) {
  OsMesaContext& c = osmesa();
  if (!c.ctx) {
    // llvmpipe rasterizes in one thread per core by default; for a 640x480 depth frame the
    // hand-off costs more than it gains (bench_depth 1.38 -> 1.08 ms with one process on 2
    // idle cores), and with a worker process per core the threads only compete for the cores
    // (CI suite, --jobs 2: 66 s -> 43 s). So unless the user set LP_NUM_THREADS, render in the
    // calling thread. Read once, when the first context is created; the depth bytes do not
    // depend on it.
    setenv("LP_NUM_THREADS", "0", 0);
    c.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!c.ctx) throw MujocoError("OSMesaCreateContextExt failed: no off-screen OpenGL context");
    std::atexit(destroyContext);
  }
  if (width > c.width || height > c.height) {
    c.width = std::max(width, c.width);
    c.height = std::max(height, c.height);
    c.buffer.assign(static_cast<std::size_t>(c.width) * c.height * 4, 0);
  }
  if (!OSMesaMakeCurrent(c.ctx, c.buffer.data(), GL_UNSIGNED_BYTE, c.width, c.height))
    throw MujocoError("OSMesaMakeCurrent failed");
}

bool g_culling_allowed = true;

// Drop the scene's model geoms whose bounding sphere lies wholly outside the camera's view
// (behind it or beyond a side plane), so that llvmpipe neither transforms nor clips them.
// They would have drawn no pixel, so the depth image is the same bits. Geoms without a model
// bound (the floor plane, decor) are always kept; the margin is far above float rounding.
// Returns the number of geoms dropped.
int cullOutsideView(mjvScene* scn, double aspect) {
  if (!g_culling_allowed) return 0;
  const mjvGLCamera& c = scn->camera[0];
  const double f[3] = {c.forward[0], c.forward[1], c.forward[2]};
  const double u[3] = {c.up[0], c.up[1], c.up[2]};
  const double r[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2],
                       f[0] * u[1] - f[1] * u[0]};
  const double top = std::max(std::abs(c.frustum_top), std::abs(c.frustum_bottom));
  const double tan_v = top / c.frustum_near;
  const double tan_h = tan_v * aspect + std::abs(c.frustum_center) / c.frustum_near;
  const double sec_v = std::sqrt(1.0 + tan_v * tan_v), sec_h = std::sqrt(1.0 + tan_h * tan_h);
  int kept = 0;
  for (int i = 0; i < scn->ngeom; ++i) {
    const mjvGeom& g = scn->geoms[i];
    if (g.modelrbound > 0.0f) {
      const double p[3] = {g.pos[0] - c.pos[0], g.pos[1] - c.pos[1], g.pos[2] - c.pos[2]};
      const double x = p[0] * r[0] + p[1] * r[1] + p[2] * r[2];
      const double y = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
      const double z = p[0] * f[0] + p[1] * f[1] + p[2] * f[2];
      const double rb = 1.01 * g.modelrbound + 0.01;
      if (z < -rb || std::abs(x) - z * tan_h > rb * sec_h || std::abs(y) - z * tan_v > rb * sec_v)
        continue;
    }
    if (kept != i) scn->geoms[kept] = g;
    ++kept;
  }
  const int culled = scn->ngeom - kept;
  scn->ngeom = kept;
  return culled;
}

}  // namespace

DepthCamera::DepthCamera(World& world, const CameraSpec& spec, std::uint64_t noise_seed, int camera)
    : world_(world), spec_(spec), camera_(camera), rng_(noise_seed) {
  installMujocoHandlers();
  if (camera < 0 || camera >= world.numCameras())
    throw std::invalid_argument("DepthCamera: no camera " + std::to_string(camera) +
                                " (the world has " + std::to_string(world.numCameras()) + ")");
  intr_.width = spec.width;
  intr_.height = spec.height;
  intr_.fx = intr_.fy = spec.fx;
  // MuJoCo renders a centred principal point; with pixel centres at integer coordinates
  // (the OpenCV convention used by perception) that is (W-1)/2, (H-1)/2.
  intr_.cx = 0.5 * (spec.width - 1);
  intr_.cy = 0.5 * (spec.height - 1);
  intr_.min_range_m = spec.min_range_m;
  intr_.max_range_m = spec.max_range_m;
  noise_.enabled = spec.noise;
  noise_.baseline_m = spec.baseline_m;
  noise_.subpixel_px = spec.subpixel_px;
  noise_.dropout_prob = spec.dropout_prob;

  ensureContext(spec.width, spec.height);
  mjModel* m = const_cast<mjModel*>(world_.model());
  m->cam_fovy[world_.cameraId(camera_)] =
      2.0 * std::atan(0.5 * spec.height / spec.fx) * 180.0 / M_PI;
  // The drone's own geoms stay invisible to its camera.
  view_.emplace(m, spec.width, spec.height, std::initializer_list<int>{kWorldGeomGroup},
                "DepthCamera");
  view_->cam.type = mjCAMERA_FIXED;
  view_->cam.fixedcamid = world_.cameraId(camera_);
  raw_.resize(static_cast<std::size_t>(spec.width) * spec.height);
}

DepthCamera::~DepthCamera() = default;

void DepthCamera::setCullingAllowed(bool allowed) { g_culling_allowed = allowed; }

void DepthCamera::render(DepthFrame* frame) {
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  // Several cameras may share the process's GL context: bind this camera's buffer each time.
  OffscreenView& v = *view_;
  mjr_setBuffer(mjFB_OFFSCREEN, &v.con);
  mjv_updateScene(m, d, &v.opt, nullptr, &v.cam, mjCAT_STATIC | mjCAT_DYNAMIC, &v.scn);
  last_culled_ = cullOutsideView(&v.scn, static_cast<double>(spec_.width) / spec_.height);
  const mjrRect vp{0, 0, spec_.width, spec_.height};
  // Depth only: the colour buffer is never read, so it is neither cleared nor written (a
  // quarter of llvmpipe's work). Depth values depend only on the geometry, so they are the
  // same bits as with colour on. The mask is restored for other cameras (the chase view).
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  // mjr_render clears depth but not stencil, which llvmpipe does as a read-modify-write of
  // every depth-stencil word; a clear of both first, before anything is drawn, merges with
  // it into one plain fill (bench_depth: -0.09 ms). Nothing uses the stencil.
  glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  mjr_render(vp, &v.scn, &v.con);
  // The 24-bit depth as integers in the high bits of each word, stencil in the low byte
  // (GL_UNSIGNED_INT_24_8: Mesa copies the depth-stencil words, where GL_DEPTH_COMPONENT
  // unpacks them; mjr_readPixels asks for floats, which costs a second pass), converted
  // exactly as the float read-back would be.
  glReadPixels(0, 0, spec_.width, spec_.height, GL_DEPTH_STENCIL, GL_UNSIGNED_INT_24_8,
               raw_.data());
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  frame->time_s = d->time;
  frame->intrinsics = intr_;
  frame->world_T_camera = world_.cameraPose(camera_);
  // Buffer value to z-depth: z = n f / (f - d (f - n)); d == 1 means nothing was hit. Then
  // the stereo noise, from this camera's generator.
  DepthConversion conv;
  conv.width = spec_.width;
  conv.height = spec_.height;
  conv.near_m = v.scn.camera[0].frustum_near;
  conv.far_m = v.scn.camera[0].frustum_far;
  conv.min_range_m = static_cast<float>(spec_.min_range_m);
  conv.max_range_m = static_cast<float>(spec_.max_range_m);
  conv.fx = spec_.fx;
  depthBufferToMetres(raw_.data(), conv, noise_, rng_, frame->depth_m);
}

}  // namespace vigo
