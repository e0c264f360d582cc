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

void DepthCamera::render(DepthFrame* frame) {
  const mjModel* m = world_.model();
  mjData* d = world_.data();
  // Several cameras may share the process's GL context: bind this camera's buffer each time.
  OffscreenView& v = *view_;
  mjr_setBuffer(mjFB_OFFSCREEN, &v.con);
  mjv_updateScene(m, d, &v.opt, nullptr, &v.cam, mjCAT_STATIC | mjCAT_DYNAMIC, &v.scn);
  const mjrRect vp{0, 0, spec_.width, spec_.height};
  // Depth only: the colour buffer is never read, so it is neither cleared nor written (a
  // quarter of llvmpipe's work). Depth values depend only on the geometry, so they are the
  // same bits as with colour on. The mask is restored for other cameras (the chase view).
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  mjr_render(vp, &v.scn, &v.con);
  // The 24-bit buffer as integers (Mesa's copy path; mjr_readPixels asks for floats, which
  // costs a second pass), converted exactly as the float read-back would be.
  glReadPixels(0, 0, spec_.width, spec_.height, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, raw_.data());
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
