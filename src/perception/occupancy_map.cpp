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
                   "depth_skip_pixel", "raycast_stop_traversals", "cycle_skip_offset", "local_update_range_m", "robot_size_m"});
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
  c.cycle_skip_offset = node.getBool("cycle_skip_offset", c.cycle_skip_offset);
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

// A voxel's first count this frame lists it for applyUpdates, with its world index if it
// lies inside the local update box (-1 otherwise: its counts still stop rays, but it is not
// updated). The scratch grid is all zero between frames (applyUpdates resets what it lists).
void OccupancyMap::listVoxel(int si, int x, int y, int z) {
  const bool inside = x >= update_lo_.x() && x <= update_hi_.x() && y >= update_lo_.y() &&
                      y <= update_hi_.y() && z >= update_lo_.z() && z <= update_hi_.z();
  touched_.emplace_back(si, inside ? (z * dims_.y() + y) * dims_.x() + x : -1);
}

// Amanatides-Woo traversal from the ray end voxel (already counted) back to the camera
// voxel, on flat scratch indices. The scratch window holds every voxel within
// raycast_max_length of the camera, so no step can leave it. Members are read into locals
// once, so that the loop keeps everything in registers.
void OccupancyMap::traverseRay(const double cam_g[3], const double end_g[3], int x, int y, int z,
                               int si) {
  const int target[3] = {camera_voxel_.x(), camera_voxel_.y(), camera_voxel_.z()};
  const int cur[3] = {x, y, z};
  int delta[3], step[3];
  double t_max[3], t_delta[3];
  for (int k = 0; k < 3; ++k) {
    const double d = cam_g[k] - end_g[k];
    step[k] = target[k] > cur[k] ? 1 : -1;
    delta[k] = step[k] * scratch_stride_[k];
    if (d > 0.0) {
      t_delta[k] = 1.0 / d;
      t_max[k] = (cur[k] + 1.0 - end_g[k]) * t_delta[k];
    } else if (d < 0.0) {
      t_delta[k] = -1.0 / d;
      t_max[k] = (end_g[k] - cur[k]) * t_delta[k];
    } else {
      t_delta[k] = std::numeric_limits<double>::infinity();
      t_max[k] = std::numeric_limits<double>::infinity();
    }
  }
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  int lx = std::abs(target[0] - x), ly = std::abs(target[1] - y), lz = std::abs(target[2] - z);
  // Bounded: exactly the Manhattan distance in voxels.
  const int n = lx + ly + lz;
  const int stop = cfg_.raycast_stop_traversals;
  ScratchVoxel* const scratch = scratch_.data();
  for (int i = 0; i < n; ++i) {
    int a = (tx < ty) ? (tx < tz ? 0 : 2) : (ty < tz ? 1 : 2);
    // Floating-point ties at corners: never step along an axis that has arrived.
    if ((a == 0 && lx == 0) || (a == 1 && ly == 0) || (a == 2 && lz == 0))
      a = lx > 0 ? 0 : (ly > 0 ? 1 : 2);
    if (a == 0) {
      --lx;
      tx += t_delta[0];
      si += delta[0];
      x += step[0];
    } else if (a == 1) {
      --ly;
      ty += t_delta[1];
      si += delta[1];
      y += step[1];
    } else {
      --lz;
      tz += t_delta[2];
      si += delta[2];
      z += step[2];
    }
    ScratchVoxel& v = scratch[si];
    if (v.empty()) listVoxel(si, x, y, z);
    if (v.misses != ScratchVoxel::kMaxMisses) ++v.misses;
    if (stop > 0 && v.misses > stop) return;
  }
}

void OccupancyMap::integrateDepthFrame(const DepthFrame& frame) {
  last_updated_ = 0;
  const Vec3 cam = frame.world_T_camera.translation();
  const Vec3 cam_g = (cam - origin_) / res_;
  for (int k = 0; k < 3; ++k)
    if (!(cam_g[k] >= 0.0) || cam_g[k] >= dims_[k])
      return;  // camera outside the map: nothing to trace
  ++frame_id_;
  if (frame_id_ ==
      std::numeric_limits<std::uint32_t>::max()) {  // wrapped: reset so no stamp can collide
    std::fill(hit_frame_.begin(), hit_frame_.end(), 0u);
    frame_id_ = 1;
  }
  // The local update box, in world voxel indices (it holds the camera, so it meets the map).
  if (!indexRange(cam - cfg_.local_update_range_m, cam + cfg_.local_update_range_m, update_lo_,
                  update_hi_))
    return;
  for (int k = 0; k < 3; ++k) {
    const int c = static_cast<int>(std::floor(cam_g[k]));
    scratch_origin_[k] = std::clamp(c - scratch_dims_[k] / 2, 0, dims_[k] - scratch_dims_[k]);
    camera_voxel_[k] = static_cast<int>(cam_g[k]);  // non-negative: truncation is floor
  }
  touched_.clear();

  const CameraIntrinsics& in = frame.intrinsics;
  const Mat3 rot = frame.world_T_camera.rotation();
  // Rotation columns scaled to grid units: a pixel's grid point is cam_g + z * (a*c0 + b*c1 + c2).
  const Vec3 c0 = rot.col(0) / res_, c1 = rot.col(1) / res_, c2 = rot.col(2) / res_;
  // The column part a*c0 of every sampled pixel's direction, once per frame.
  const int margin = cfg_.depth_filter_margin_px, skip = cfg_.depth_skip_pixel;
  // With cycle_skip_offset, the pixel grid's offset this frame: (0,0), (1,1), (0,1), (1,0) for
  // a skip of 2; in general every (du, dv) once per skip^2 frames, both changing between most
  // frames. Between those cycles the rows and the columns are traced in one of the four
  // orders (the early stop cuts short the rays traced last), so that the cycle of a still
  // camera repeats after 4 skip^2 frames.
  int du = 0, dv = 0;
  bool reverse_rows = false, reverse_cols = false;
  if (cfg_.cycle_skip_offset) {
    const auto n = static_cast<std::uint32_t>(skip * skip);
    const int phase = static_cast<int>(frame_id_ % n);
    const int order = static_cast<int>((frame_id_ / n) % 4u);
    du = phase % skip;
    dv = (phase / skip + phase) % skip;
    reverse_rows = (order & 1) != 0;
    reverse_cols = (order & 2) != 0;
  }
  column_dirs_.clear();
  for (int u = margin + du; u < in.width - margin; u += skip)
    column_dirs_.push_back(((u - in.cx) / in.fx) * c0);

  // Everything the pixel loop reads, in locals (stores into the scratch grid and the voxel
  // list cannot then force reloads).
  const double max_len_g = cfg_.raycast_max_length_m / res_;
  // Below this squared length (the margin is far above rounding) a ray is surely not longer
  // than max_len_g, so its exact length, ray.norm(), is needed only near and beyond the limit.
  const double short_sq_g = max_len_g * max_len_g * (1.0 - 1e-9);
  const double free_depth = cfg_.raycast_max_length_m + 0.1;
  const double depth_min = cfg_.depth_min_m, depth_max = cfg_.depth_max_m;
  const double eps = 1e-4;
  const double cg[3] = {cam_g.x(), cam_g.y(), cam_g.z()};
  const double hi_g[3] = {dims_.x() - eps, dims_.y() - eps, dims_.z() - eps};
  const int nx1 = dims_.x() - 1, ny1 = dims_.y() - 1, nz1 = dims_.z() - 1;
  const int s1 = scratch_stride_[1], s2 = scratch_stride_[2];
  const int so = scratch_origin_.x() + scratch_origin_.y() * s1 + scratch_origin_.z() * s2;
  ScratchVoxel* const scratch = scratch_.data();
  const Vec3* const column_dirs = column_dirs_.data();
  const int u_first = margin + du, v_first = margin + dv;
  const int n_cols = static_cast<int>(column_dirs_.size());
  const int n_rows = std::max(0, (in.height - margin - v_first + skip - 1) / skip);

  for (int kv = 0; kv < n_rows; ++kv) {
    const int v = v_first + (reverse_rows ? n_rows - 1 - kv : kv) * skip;
    const double b = (v - in.cy) / in.fy;
    const Vec3 row_dir = b * c1 + c2;
    const double rd[3] = {row_dir.x(), row_dir.y(), row_dir.z()};
    const float* depth_row = &frame.depth_m[static_cast<std::size_t>(v) * in.width];
    for (int ku = 0; ku < n_cols; ++ku) {
      const int j = reverse_cols ? n_cols - 1 - ku : ku;
      const double dm = depth_row[u_first + j * skip];
      double z;
      bool hit = true;
      if (dm <= 0.0 || dm > depth_max) {
        z = free_depth;  // invalid or too far: a free ray
        hit = false;
      } else if (dm < depth_min) {
        continue;
      } else {
        z = dm;
      }
      // Scalars, with the operations of the Eigen expressions ray = z * (a c0 + row_dir),
      // clipped to the raycast length, end = cam + ray.
      const Vec3& cd = column_dirs[j];
      double r[3] = {z * (cd.x() + rd[0]), z * (cd.y() + rd[1]), z * (cd.z() + rd[2])};
      if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > short_sq_g) {
        const double len = Vec3(r[0], r[1], r[2]).norm();
        if (len > max_len_g) {
          const double f = max_len_g / len;
          for (double& rk : r) rk *= f;
          hit = false;
        }
      }
      double end[3] = {cg[0] + r[0], cg[1] + r[1], cg[2] + r[2]};
      // Points outside the map are moved onto its boundary along the ray and count no hit.
      if (end[0] < eps || end[1] < eps || end[2] < eps || end[0] > hi_g[0] || end[1] > hi_g[1] ||
          end[2] > hi_g[2]) {
        double t = 1.0;
        for (int k = 0; k < 3; ++k) {
          if (end[k] < eps)
            t = std::min(t, (eps - cg[k]) / r[k]);
          else if (end[k] > hi_g[k])
            t = std::min(t, (hi_g[k] - cg[k]) / r[k]);
        }
        if (t < 1.0) {
          const double tc = std::max(0.0, t);
          for (int k = 0; k < 3; ++k) end[k] = cg[k] + tc * r[k];
          hit = false;
        }
      }
      // The end voxel counts a hit or a miss. Both points are inside the grid (non-negative),
      // so truncation is floor.
      const int x = std::min(static_cast<int>(end[0]), nx1);
      const int y = std::min(static_cast<int>(end[1]), ny1);
      const int zi = std::min(static_cast<int>(end[2]), nz1);
      const int si = x + y * s1 + zi * s2 - so;
      ScratchVoxel& e = scratch[si];
      if (e.empty()) listVoxel(si, x, y, zi);
      if (hit) {
        if (e.hits != ScratchVoxel::kMaxHits) ++e.hits;
      } else if (e.misses != ScratchVoxel::kMaxMisses) {
        ++e.misses;
      }
      // Several rays ending in one voxel: count each, trace only the first.
      if (e.ended) continue;
      e.ended = 1;
      traverseRay(cg, end, x, y, zi, si);
    }
  }
  applyUpdates();
}

void OccupancyMap::applyUpdates() {
  const int nx = dims_.x(), nxy = dims_.x() * dims_.y();
  for (const auto& [si, wi] : touched_) {
    const ScratchVoxel sv = scratch_[si];
    scratch_[si] = ScratchVoxel{};  // the scratch grid is all zero between frames
    if (wi < 0) continue;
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
