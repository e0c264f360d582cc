// A small analytic depth renderer for perception tests and benchmarks: a pinhole camera's
// rays against axis-aligned boxes, z-depth, optional seeded stereo noise. The ground truth
// of every test scene is therefore known exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/depth_image.h"
#include "core/rng.h"
#include "core/types.h"

namespace vigo::test {

inline Box3 makeBox(const Vec3& min, const Vec3& max) {
  Box3 b;
  b.center = 0.5 * (min + max);
  b.size = max - min;
  return b;
}

// A person-sized box standing on the ground at (x, y).
inline Box3 personBox(double x, double y, const Vec3& size = Vec3(0.5, 0.5, 1.8)) {
  Box3 b;
  b.center = Vec3(x, y, 0.5 * size.z());
  b.size = size;
  return b;
}

// Optical-frame pose of a level camera at `position` looking along `yaw` (world z up).
inline Iso3 levelCameraPose(const Vec3& position, double yaw) {
  Iso3 t = Iso3::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix() * bodyToOpticalRotation();
  t.translation() = position;
  return t;
}

inline CameraIntrinsics d435Intrinsics() {
  CameraIntrinsics in;
  in.width = 640;
  in.height = 480;
  in.fx = in.fy = 386.2;
  in.cx = 320.0;
  in.cy = 240.0;
  in.min_range_m = 0.2;
  in.max_range_m = 10.0;
  return in;
}

// Ray parameter of the first entry into a box (slab method); +inf if missed.
inline double rayBoxEntry(const Vec3& o, const Vec3& inv_d, const Vec3& bmin, const Vec3& bmax) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    double a = (bmin[k] - o[k]) * inv_d[k], b = (bmax[k] - o[k]) * inv_d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

struct DepthNoise {
  bool enabled{false};
  double subpixel_px{0.08};
  double baseline_m{0.05};
};

// Render z-depth of `boxes` seen from `world_T_camera`. Pixels with no hit, or outside the
// camera's valid range, are 0. Ray through pixel (u, v) has optical direction
// ((u - cx)/fx, (v - cy)/fy, 1), so its parameter is the z-depth.
inline DepthFrame renderDepth(const std::vector<Box3>& boxes, const Iso3& world_T_camera,
                              double time_s, const CameraIntrinsics& in = d435Intrinsics(),
                              const DepthNoise& noise = {}, Rng* rng = nullptr) {
  DepthFrame f;
  f.time_s = time_s;
  f.intrinsics = in;
  f.world_T_camera = world_T_camera;
  f.depth_m.assign(static_cast<std::size_t>(in.width) * in.height, 0.0f);
  const Mat3 r = world_T_camera.rotation();
  const Vec3 o = world_T_camera.translation();
  // Per box, the pixel rectangle its projection can cover (whole image if it reaches
  // behind the camera), so each pixel tests only the boxes that may cover it.
  struct Candidate {
    Vec3 min, max;
    int u0, u1, v0, v1;
  };
  std::vector<Candidate> cands;
  const Iso3 camera_T_world = world_T_camera.inverse();
  for (const Box3& b : boxes) {
    Candidate c{b.min(), b.max(), 0, in.width - 1, 0, in.height - 1};
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    bool in_front = true;
    for (int k = 0; k < 8; ++k) {
      const Vec3 w((k & 1) ? c.max.x() : c.min.x(), (k & 2) ? c.max.y() : c.min.y(),
                   (k & 4) ? c.max.z() : c.min.z());
      const Vec3 p = camera_T_world * w;
      if (p.z() < 0.05) {
        in_front = false;
        break;
      }
      umin = std::min(umin, in.fx * p.x() / p.z() + in.cx);
      umax = std::max(umax, in.fx * p.x() / p.z() + in.cx);
      vmin = std::min(vmin, in.fy * p.y() / p.z() + in.cy);
      vmax = std::max(vmax, in.fy * p.y() / p.z() + in.cy);
    }
    if (in_front) {
      c.u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
      c.u1 = std::min(in.width - 1, static_cast<int>(std::ceil(umax)) + 1);
      c.v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
      c.v1 = std::min(in.height - 1, static_cast<int>(std::ceil(vmax)) + 1);
      if (c.u0 > c.u1 || c.v0 > c.v1) continue;
    }
    cands.push_back(c);
  }
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const Vec3 d = r * Vec3((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1.0);
      const Vec3 inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
      double best = std::numeric_limits<double>::infinity();
      for (const Candidate& c : cands) {
        if (u < c.u0 || u > c.u1 || v < c.v0 || v > c.v1) continue;
        best = std::min(best, rayBoxEntry(o, inv, c.min, c.max));
      }
      if (!std::isfinite(best)) continue;
      double z = best;
      if (noise.enabled && rng != nullptr)
        z += rng->normal() * z * z * noise.subpixel_px / (in.fx * noise.baseline_m);
      if (z < in.min_range_m || z > in.max_range_m) continue;
      f.depth_m[static_cast<std::size_t>(v) * in.width + u] = static_cast<float>(z);
    }
  }
  return f;
}

}  // namespace vigo::test
