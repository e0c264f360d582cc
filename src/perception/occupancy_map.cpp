#include "perception/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigo {

namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

Vec3 positiveVec3(const ConfigNode& node, const std::string& key, const Vec3& fallback,
                  bool allow_zero) {
  if (!node.has(key)) return fallback;
  const Vec3 v = node.getVec3(key);
  for (int k = 0; k < 3; ++k) {
    if (v[k] < 0.0 || (!allow_zero && v[k] == 0.0))
      node.at(key).fail(allow_zero ? "expected three numbers >= 0" : "expected three positive numbers");
  }
  return v;
}

}  // namespace

OccupancyMapConfig OccupancyMapConfig::fromConfig(const ConfigNode& node) {
  OccupancyMapConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"resolution_m", "p_hit", "p_miss", "p_min", "p_max", "p_occ", "depth_min_m",
                   "depth_max_m", "raycast_max_length_m", "depth_filter_margin_px",
                   "depth_skip_pixel", "raycast_stop_traversals", "local_update_range_m", "robot_size_m"});
  c.resolution_m = node.getPositive("resolution_m", c.resolution_m);
  c.p_hit = node.getInRange("p_hit", 0.5, 0.999, c.p_hit);
  c.p_miss = node.getInRange("p_miss", 0.001, 0.5, c.p_miss);
  c.p_min = node.getInRange("p_min", 0.001, 0.5, c.p_min);
  c.p_max = node.getInRange("p_max", 0.5, 0.999, c.p_max);
  c.p_occ = node.getInRange("p_occ", 0.5, 0.999, c.p_occ);
  if (c.p_occ > c.p_max) node.at("p_occ").fail("p_occ must not exceed p_max");
  if (c.p_hit == 0.5 || c.p_miss == 0.5) node.fail("p_hit and p_miss must differ from 0.5");
  c.depth_min_m = node.getNonNegative("depth_min_m", c.depth_min_m);
  c.depth_max_m = node.getPositive("depth_max_m", c.depth_max_m);
  if (c.depth_max_m <= c.depth_min_m) node.fail("depth_max_m must exceed depth_min_m");
  c.raycast_max_length_m = node.getPositive("raycast_max_length_m", c.raycast_max_length_m);
  c.depth_filter_margin_px = node.getIntInRange("depth_filter_margin_px", 0, 1000, c.depth_filter_margin_px);
  c.depth_skip_pixel = node.getIntInRange("depth_skip_pixel", 1, 1000, c.depth_skip_pixel);
  c.raycast_stop_traversals = node.getIntInRange("raycast_stop_traversals", 0, 1000, c.raycast_stop_traversals);
  c.local_update_range_m = positiveVec3(node, "local_update_range_m", c.local_update_range_m, false);
  c.robot_size_m = positiveVec3(node, "robot_size_m", c.robot_size_m, true);
  return c;
}

OccupancyMap::OccupancyMap(const OccupancyMapConfig& config, const Box3& world_bounds)
    : cfg_(config), bounds_(world_bounds), origin_(world_bounds.min()), res_(config.resolution_m) {
  for (int k = 0; k < 3; ++k)
    dims_[k] = std::max(1, static_cast<int>(std::ceil(world_bounds.size[k] / res_ - 1e-9)));
  hit_log_ = logit(cfg_.p_hit);
  miss_log_ = logit(cfg_.p_miss);
  min_log_ = logit(cfg_.p_min);
  max_log_ = logit(cfg_.p_max);
  occ_log_ = logit(cfg_.p_occ);
  // Slightly below the clamp floor, as in the released map: "unknown" is anything below it.
  unknown_log_ = min_log_ - 0.01f;
  for (int k = 0; k < 3; ++k)
    inflate_[k] = static_cast<int>(std::ceil(0.5 * cfg_.robot_size_m[k] / res_ - 1e-9));

  const std::size_t n = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  log_odds_.assign(n, unknown_log_);
  inflation_count_.assign(n, 0);
  hit_frame_.assign(n, 0);

  // Rays never leave a cube of half side raycast_max_length around the camera.
  const int r = static_cast<int>(std::ceil(cfg_.raycast_max_length_m / res_)) + 2;
  for (int k = 0; k < 3; ++k) scratch_dims_[k] = std::min(2 * r + 1, dims_[k]);
  scratch_stride_[1] = scratch_dims_.x();
  scratch_stride_[2] = scratch_dims_.x() * scratch_dims_.y();
  scratch_.assign(static_cast<std::size_t>(scratch_dims_.x()) * scratch_dims_.y() * scratch_dims_.z(),
                  ScratchVoxel{});
  scratch_origin_.setZero();
  touched_.reserve(1 << 16);
}

bool OccupancyMap::toIndex(const Vec3& p, Index3& idx) const {
  for (int k = 0; k < 3; ++k) {
    const double g = (p[k] - origin_[k]) / res_;
    if (!(g >= 0.0) || g >= dims_[k]) return false;
    idx[k] = static_cast<int>(g);
  }
  return true;
}

bool OccupancyMap::isInflatedOccupied(const Vec3& p) const {
  Index3 i;
  if (!toIndex(p, i)) return true;
  return inflation_count_[linear(i)] > 0;
}

bool OccupancyMap::isOccupied(const Vec3& p) const {
  Index3 i;
  if (!toIndex(p, i)) return true;
  return log_odds_[linear(i)] >= occ_log_;
}

bool OccupancyMap::isUnknown(const Vec3& p) const {
  Index3 i;
  if (!toIndex(p, i)) return false;
  return log_odds_[linear(i)] < min_log_ - 0.005f;
}

bool OccupancyMap::isFree(const Vec3& p) const {
  Index3 i;
  if (!toIndex(p, i)) return false;
  const float l = log_odds_[linear(i)];
  return l >= min_log_ - 0.005f && l < occ_log_;
}

// Same sampling as StaticMapView's default, without a virtual call per sample.
bool OccupancyMap::isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / res_)));
  for (int i = 0; i <= n; ++i) {
    if (OccupancyMap::isInflatedOccupied(a + (b - a) * (static_cast<double>(i) / n))) return true;
  }
  return false;
}

bool OccupancyMap::indexRange(const Vec3& box_min, const Vec3& box_max, Index3& lo, Index3& hi) const {
  // Voxels whose centre lies inside the box.
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, static_cast<int>(std::ceil((box_min[k] - origin_[k]) / res_ - 0.5)));
    hi[k] = std::min(dims_[k] - 1, static_cast<int>(std::floor((box_max[k] - origin_[k]) / res_ - 0.5)));
    if (lo[k] > hi[k]) return false;
  }
  return true;
}

bool OccupancyMap::clearVoxel(int linear_index) {
  float& l = log_odds_[linear_index];
  if (l < occ_log_) return false;
  l = min_log_;
  const int nx = dims_.x(), ny = dims_.y();
  const Index3 g(linear_index % nx, (linear_index / nx) % ny, linear_index / (nx * ny));
  changeInflation(g, -1);
  return true;
}

void OccupancyMap::changeInflation(const Index3& g, int delta) {
  const int x0 = std::max(0, g.x() - inflate_.x()), x1 = std::min(dims_.x() - 1, g.x() + inflate_.x());
  const int y0 = std::max(0, g.y() - inflate_.y()), y1 = std::min(dims_.y() - 1, g.y() + inflate_.y());
  const int z0 = std::max(0, g.z() - inflate_.z()), z1 = std::min(dims_.z() - 1, g.z() + inflate_.z());
  for (int z = z0; z <= z1; ++z) {
    for (int y = y0; y <= y1; ++y) {
      std::uint16_t* row = &inflation_count_[linear(Index3(0, y, z))];
      for (int x = x0; x <= x1; ++x) row[x] = static_cast<std::uint16_t>(row[x] + delta);
    }
  }
}

OccupancyMap::ScratchVoxel& OccupancyMap::touch(int si, int wi) {
  ScratchVoxel& v = scratch_[si];
  if ((v.stamp >> 1) != frame_id_) {
    v.stamp = frame_id_ << 1;
    v.hits = 0;
    v.misses = 0;
    touched_.emplace_back(si, wi);
  }
  return v;
}

// Amanatides-Woo traversal from the ray end back to the camera (grid coordinates), on flat
// scratch indices. The scratch window holds every voxel within raycast_max_length of the
// camera, so no step can leave it.
void OccupancyMap::castRay(const Vec3& cam_g, const Vec3& end_g, bool hit) {
  // Both points are inside the grid (non-negative), so truncation is floor.
  Index3 cur, target;
  for (int k = 0; k < 3; ++k) {
    cur[k] = std::min(static_cast<int>(end_g[k]), dims_[k] - 1);
    target[k] = static_cast<int>(cam_g[k]);
  }
  const Index3 s = cur - scratch_origin_;
  int si = s.x() * scratch_stride_[0] + s.y() * scratch_stride_[1] + s.z() * scratch_stride_[2];
  int wi = linear(cur);
  const int world_stride[3] = {1, dims_.x(), dims_.x() * dims_.y()};
  {
    ScratchVoxel& e = touch(si, wi);
    if (hit) {
      if (e.hits != 0xFFFF) ++e.hits;
    } else if (e.misses != 0xFFFF) {
      ++e.misses;
    }
    // Several rays ending in one voxel: count each, trace only the first.
    if (e.stamp & 1u) return;
    e.stamp |= 1u;
  }

  const Vec3 d = cam_g - end_g;
  int delta[3], wdelta[3];
  double t_max[3], t_delta[3];
  for (int k = 0; k < 3; ++k) {
    delta[k] = (target[k] > cur[k] ? 1 : -1) * scratch_stride_[k];
    wdelta[k] = (target[k] > cur[k] ? 1 : -1) * world_stride[k];
    if (d[k] > 0.0) {
      t_delta[k] = 1.0 / d[k];
      t_max[k] = (cur[k] + 1.0 - end_g[k]) * t_delta[k];
    } else if (d[k] < 0.0) {
      t_delta[k] = -1.0 / d[k];
      t_max[k] = (end_g[k] - cur[k]) * t_delta[k];
    } else {
      t_delta[k] = std::numeric_limits<double>::infinity();
      t_max[k] = std::numeric_limits<double>::infinity();
    }
  }
  int left[3] = {std::abs(target[0] - cur[0]), std::abs(target[1] - cur[1]), std::abs(target[2] - cur[2])};
  // Bounded: exactly the Manhattan distance in voxels.
  const int n = left[0] + left[1] + left[2];
  const int stop = cfg_.raycast_stop_traversals;
  for (int i = 0; i < n; ++i) {
    int a = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    // Floating-point ties at corners: never step along an axis that has arrived.
    if (left[a] == 0) a = left[0] > 0 ? 0 : (left[1] > 0 ? 1 : 2);
    --left[a];
    t_max[a] += t_delta[a];
    si += delta[a];
    wi += wdelta[a];
    ScratchVoxel& v = touch(si, wi);
    if (v.misses != 0xFFFF) ++v.misses;
    if (stop > 0 && v.misses > stop) return;
  }
}

void OccupancyMap::integrateDepthFrame(const DepthFrame& frame) {
  last_updated_ = 0;
  const Vec3 cam = frame.world_T_camera.translation();
  const Vec3 cam_g = (cam - origin_) / res_;
  for (int k = 0; k < 3; ++k)
    if (!(cam_g[k] >= 0.0) || cam_g[k] >= dims_[k]) return;  // camera outside the map: nothing to trace

  ++frame_id_;
  if (frame_id_ >= (1u << 31)) {  // wrapped: reset stamps so none can collide
    for (auto& v : scratch_) v = ScratchVoxel{};
    std::fill(hit_frame_.begin(), hit_frame_.end(), 0u);
    frame_id_ = 1;
  }
  for (int k = 0; k < 3; ++k) {
    const int c = static_cast<int>(std::floor(cam_g[k]));
    scratch_origin_[k] = std::clamp(c - scratch_dims_[k] / 2, 0, dims_[k] - scratch_dims_[k]);
  }
  touched_.clear();

  const CameraIntrinsics& in = frame.intrinsics;
  const Mat3 rot = frame.world_T_camera.rotation();
  // Rotation columns scaled to grid units: a pixel's grid point is cam_g + z * (a*c0 + b*c1 + c2).
  const Vec3 c0 = rot.col(0) / res_, c1 = rot.col(1) / res_, c2 = rot.col(2) / res_;
  const double max_len_g = cfg_.raycast_max_length_m / res_;
  const double free_depth = cfg_.raycast_max_length_m + 0.1;
  const Vec3 dims_d = dims_.cast<double>();
  const double eps = 1e-4;
  const int margin = cfg_.depth_filter_margin_px, skip = cfg_.depth_skip_pixel;

  for (int v = margin; v < in.height - margin; v += skip) {
    const double b = (v - in.cy) / in.fy;
    const Vec3 row_dir = b * c1 + c2;
    const float* depth_row = &frame.depth_m[static_cast<std::size_t>(v) * in.width];
    for (int u = margin; u < in.width - margin; u += skip) {
      const double dm = depth_row[u];
      double z;
      bool hit = true;
      if (dm <= 0.0 || dm > cfg_.depth_max_m) {
        z = free_depth;  // invalid or too far: a free ray
        hit = false;
      } else if (dm < cfg_.depth_min_m) {
        continue;
      } else {
        z = dm;
      }
      const double a = (u - in.cx) / in.fx;
      Vec3 ray = z * (a * c0 + row_dir);
      const double len = ray.norm();
      if (len > max_len_g) {
        ray *= max_len_g / len;
        hit = false;
      }
      Vec3 end_g = cam_g + ray;
      // Points outside the map are moved onto its boundary along the ray and count no hit.
      double t = 1.0;
      for (int k = 0; k < 3; ++k) {
        if (end_g[k] < eps) t = std::min(t, (eps - cam_g[k]) / ray[k]);
        else if (end_g[k] > dims_d[k] - eps) t = std::min(t, (dims_d[k] - eps - cam_g[k]) / ray[k]);
      }
      if (t < 1.0) {
        end_g = cam_g + std::max(0.0, t) * ray;
        hit = false;
      }
      castRay(cam_g, end_g, hit);
    }
  }
  applyUpdates(cam);
}

void OccupancyMap::applyUpdates(const Vec3& camera_pos) {
  // The local update box, in world voxel indices. Rays never leave the raycast sphere, so an
  // axis needs checking only where the box is narrower than the ray length.
  Index3 lo, hi;
  if (!indexRange(camera_pos - cfg_.local_update_range_m, camera_pos + cfg_.local_update_range_m, lo, hi))
    return;
  bool check[3];
  for (int k = 0; k < 3; ++k) check[k] = cfg_.local_update_range_m[k] < cfg_.raycast_max_length_m + 2.0 * res_;
  const int nx = dims_.x(), nxy = dims_.x() * dims_.y();
  for (const auto& [si, wi] : touched_) {
    if (check[2] || check[1] || check[0]) {
      const int z = wi / nxy, rem = wi - z * nxy, y = rem / nx, x = rem - y * nx;
      if ((check[2] && (z < lo.z() || z > hi.z())) || (check[1] && (y < lo.y() || y > hi.y())) ||
          (check[0] && (x < lo.x() || x > hi.x())))
        continue;
    }
    const ScratchVoxel& sv = scratch_[si];
    float& l = log_odds_[wi];
    const bool was_occupied = l >= occ_log_;
    if (l < min_log_) l = min_log_;  // unknown starts from the free clamp
    const bool hit = sv.hits > 0 && sv.hits >= sv.misses;
    if (hit) hit_frame_[wi] = frame_id_;
    l = std::clamp(l + (hit ? hit_log_ : miss_log_), min_log_, max_log_);
    const bool occupied = l >= occ_log_;
    // Incremental inflation: only voxels whose occupancy flipped touch their neighbourhood.
    if (occupied != was_occupied) {
      const int z = wi / nxy, rem = wi - z * nxy, y = rem / nx, x = rem - y * nx;
      changeInflation(Index3(x, y, z), occupied ? 1 : -1);
    }
    ++last_updated_;
  }
}

}  // namespace vigo
