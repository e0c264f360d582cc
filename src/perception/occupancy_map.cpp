#include "perception/occupancy_map.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vigo {

namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

// Lengths in metres are at most this (so that every length / resolution is a voxel count).
constexpr double kMaxLengthM = 1000.0;

Vec3 positiveVec3(const ConfigNode& node, const std::string& key, const Vec3& fallback,
                  bool allow_zero) {
  if (!node.has(key)) return fallback;
  const Vec3 v = node.getVec3(key);
  for (int k = 0; k < 3; ++k) {
    if (v[k] < 0.0 || (!allow_zero && v[k] == 0.0))
      node.at(key).fail(allow_zero ? "expected three numbers >= 0"
                                   : "expected three positive numbers");
    if (v[k] > kMaxLengthM) node.at(key).fail("expected three numbers <= 1000");
  }
  return v;
}

// Everything the end point of a pixel's ray depends on, for one row of the image.
struct RayEndParams {
  double depth_min, depth_max, free_depth;
  double max_len_g, short_sq_g, eps;
  double cg[3], hi_g[3];
  double rd[3];  // the row's direction part b c1 + c2
  int nx1, ny1, nz1;
};

// Kinds of sampled pixels.
enum : std::uint8_t { kRayNone = 0, kRayHit = 1, kRayMiss = 2, kRaySlow = 3 };

// The end point of one pixel's ray in grid units and its voxel (the released map's rules):
// an invalid or too distant depth is a free ray of free_depth, a too near one no ray; the ray
// is clipped to the raycast length (then it counts no hit); an end outside the map moves onto
// its boundary along the ray and counts no hit. Scalars, with the operations of the Eigen
// expressions ray = z * (a c0 + row_dir), end = cam + ray.
inline std::uint8_t rayEndScalar(double dm, const Vec3& cd, const RayEndParams& p, double end[3],
                                 int v[3]) {
  double z;
  bool hit = true;
  if (dm <= 0.0 || dm > p.depth_max) {
    z = p.free_depth;  // invalid or too far: a free ray
    hit = false;
  } else if (dm < p.depth_min) {
    return kRayNone;
  } else {
    z = dm;
  }
  double r[3] = {z * (cd.x() + p.rd[0]), z * (cd.y() + p.rd[1]), z * (cd.z() + p.rd[2])};
  // Below short_sq_g (the margin is far above rounding) a ray is surely not longer than
  // max_len_g, so its exact length, ray.norm(), is needed only near and beyond the limit.
  if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > p.short_sq_g) {
    const double len = Vec3(r[0], r[1], r[2]).norm();
    if (len > p.max_len_g) {
      const double f = p.max_len_g / len;
      for (double& rk : r) rk *= f;
      hit = false;
    }
  }
  for (int k = 0; k < 3; ++k) end[k] = p.cg[k] + r[k];
  // Points outside the map are moved onto its boundary along the ray and count no hit.
  if (end[0] < p.eps || end[1] < p.eps || end[2] < p.eps || end[0] > p.hi_g[0] ||
      end[1] > p.hi_g[1] || end[2] > p.hi_g[2]) {
    double t = 1.0;
    for (int k = 0; k < 3; ++k) {
      if (end[k] < p.eps)
        t = std::min(t, (p.eps - p.cg[k]) / r[k]);
      else if (end[k] > p.hi_g[k])
        t = std::min(t, (p.hi_g[k] - p.cg[k]) / r[k]);
    }
    if (t < 1.0) {
      const double tc = std::max(0.0, t);
      for (int k = 0; k < 3; ++k) end[k] = p.cg[k] + tc * r[k];
      hit = false;
    }
  }
  // Both points are inside the grid (non-negative), so truncation is floor.
  v[0] = std::min(static_cast<int>(end[0]), p.nx1);
  v[1] = std::min(static_cast<int>(end[1]), p.ny1);
  v[2] = std::min(static_cast<int>(end[2]), p.nz1);
  return hit ? kRayHit : kRayMiss;
}

// One axis of rayEndScalar's boundary step: t = std::min(t, (bound - cg) / r) where the end
// leaves the map on that side (std::min(t, x) = x < t ? x : t = minpd(x, t)); lanes that
// leave on neither side compare +inf.
__attribute__((target("avx2"))) inline __m256d leaveAxisT(__m256d lo, __m256d up, __m256d cg,
                                                          __m256d hi, __m256d r, __m256d eps,
                                                          __m256d inf, __m256d t) {
  const int any_lo = _mm256_movemask_pd(lo), any_up = _mm256_movemask_pd(up);
  if ((any_lo | any_up) == 0) return t;  // no lane leaves on this axis (the common case)
  __m256d x = inf;
  if (any_up) x = _mm256_blendv_pd(x, _mm256_div_pd(_mm256_sub_pd(hi, cg), r), up);
  if (any_lo) x = _mm256_blendv_pd(x, _mm256_div_pd(_mm256_sub_pd(eps, cg), r), lo);
  return _mm256_min_pd(x, t);
}

// rayEndScalar for four pixels at a time, with the same IEEE operations in the same order (no
// FMA; Eigen's norm is sqrt((x x + y y) + z z)). The last n % 4 pixels are marked kRaySlow
// and left to rayEndScalar.
__attribute__((target("avx2"))) void rayEndsAvx2(const float* depth, int n, const double* cdx,
                                                 const double* cdy, const double* cdz,
                                                 const RayEndParams& p, double* ex, double* ey,
                                                 double* ez, int* vx, int* vy, int* vz,
                                                 std::uint8_t* kind) {
  const __m256d zero = _mm256_setzero_pd(), dmin = _mm256_set1_pd(p.depth_min);
  const __m256d dmax = _mm256_set1_pd(p.depth_max), freed = _mm256_set1_pd(p.free_depth);
  const __m256d short_sq = _mm256_set1_pd(p.short_sq_g), max_len = _mm256_set1_pd(p.max_len_g);
  const __m256d eps = _mm256_set1_pd(p.eps);
  const __m256d rd0 = _mm256_set1_pd(p.rd[0]), rd1 = _mm256_set1_pd(p.rd[1]),
                rd2 = _mm256_set1_pd(p.rd[2]);
  const __m256d cg0 = _mm256_set1_pd(p.cg[0]), cg1 = _mm256_set1_pd(p.cg[1]),
                cg2 = _mm256_set1_pd(p.cg[2]);
  const __m256d hi0 = _mm256_set1_pd(p.hi_g[0]), hi1 = _mm256_set1_pd(p.hi_g[1]),
                hi2 = _mm256_set1_pd(p.hi_g[2]);
  const __m128i nx1 = _mm_set1_epi32(p.nx1), ny1 = _mm_set1_epi32(p.ny1),
                nz1 = _mm_set1_epi32(p.nz1);
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    const __m256d dm = _mm256_cvtps_pd(_mm_loadu_ps(depth + j));
    const __m256d is_free =
        _mm256_or_pd(_mm256_cmp_pd(dm, zero, _CMP_LE_OQ), _mm256_cmp_pd(dm, dmax, _CMP_GT_OQ));
    const __m256d is_near = _mm256_andnot_pd(is_free, _mm256_cmp_pd(dm, dmin, _CMP_LT_OQ));
    const __m256d z = _mm256_blendv_pd(dm, freed, is_free);
    __m256d r0 = _mm256_mul_pd(z, _mm256_add_pd(_mm256_loadu_pd(cdx + j), rd0));
    __m256d r1 = _mm256_mul_pd(z, _mm256_add_pd(_mm256_loadu_pd(cdy + j), rd1));
    __m256d r2 = _mm256_mul_pd(z, _mm256_add_pd(_mm256_loadu_pd(cdz + j), rd2));
    const __m256d sq = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(r0, r0), _mm256_mul_pd(r1, r1)),
                                     _mm256_mul_pd(r2, r2));
    const __m256d is_long = _mm256_cmp_pd(sq, short_sq, _CMP_GT_OQ);
    __m256d clip = _mm256_setzero_pd();
    if (_mm256_movemask_pd(is_long)) {  // the exact length only where it may matter
      const __m256d len = _mm256_sqrt_pd(sq);
      clip = _mm256_and_pd(is_long, _mm256_cmp_pd(len, max_len, _CMP_GT_OQ));
      const __m256d f = _mm256_div_pd(max_len, len);
      r0 = _mm256_blendv_pd(r0, _mm256_mul_pd(r0, f), clip);
      r1 = _mm256_blendv_pd(r1, _mm256_mul_pd(r1, f), clip);
      r2 = _mm256_blendv_pd(r2, _mm256_mul_pd(r2, f), clip);
    }
    __m256d e0 = _mm256_add_pd(cg0, r0), e1 = _mm256_add_pd(cg1, r1), e2 = _mm256_add_pd(cg2, r2);
    const __m256d lo0 = _mm256_cmp_pd(e0, eps, _CMP_LT_OQ),
                  lo1 = _mm256_cmp_pd(e1, eps, _CMP_LT_OQ),
                  lo2 = _mm256_cmp_pd(e2, eps, _CMP_LT_OQ);
    const __m256d up0 = _mm256_cmp_pd(e0, hi0, _CMP_GT_OQ),
                  up1 = _mm256_cmp_pd(e1, hi1, _CMP_GT_OQ),
                  up2 = _mm256_cmp_pd(e2, hi2, _CMP_GT_OQ);
    const __m256d oob = _mm256_or_pd(_mm256_or_pd(_mm256_or_pd(lo0, lo1), _mm256_or_pd(lo2, up0)),
                                     _mm256_or_pd(up1, up2));
    __m256d moved = _mm256_setzero_pd();
    if (_mm256_movemask_pd(oob)) {
      // Onto the map's boundary along the ray: t = min(1, t per leaving axis), then
      // std::max(0, t) = 0 < t ? t : 0 = maxpd(t, 0).
      __m256d t = _mm256_set1_pd(1.0);
      const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
      t = leaveAxisT(lo0, up0, cg0, hi0, r0, eps, inf, t);
      t = leaveAxisT(lo1, up1, cg1, hi1, r1, eps, inf, t);
      t = leaveAxisT(lo2, up2, cg2, hi2, r2, eps, inf, t);
      moved = _mm256_and_pd(oob, _mm256_cmp_pd(t, _mm256_set1_pd(1.0), _CMP_LT_OQ));
      const __m256d tc = _mm256_max_pd(t, _mm256_setzero_pd());
      e0 = _mm256_blendv_pd(e0, _mm256_add_pd(cg0, _mm256_mul_pd(tc, r0)), moved);
      e1 = _mm256_blendv_pd(e1, _mm256_add_pd(cg1, _mm256_mul_pd(tc, r1)), moved);
      e2 = _mm256_blendv_pd(e2, _mm256_add_pd(cg2, _mm256_mul_pd(tc, r2)), moved);
    }
    _mm256_storeu_pd(ex + j, e0);
    _mm256_storeu_pd(ey + j, e1);
    _mm256_storeu_pd(ez + j, e2);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(vx + j),
                     _mm_min_epi32(_mm256_cvttpd_epi32(e0), nx1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(vy + j),
                     _mm_min_epi32(_mm256_cvttpd_epi32(e1), ny1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(vz + j),
                     _mm_min_epi32(_mm256_cvttpd_epi32(e2), nz1));
    // The kinds as bytes: none where too near, else miss where free, clipped or moved,
    // else hit.
    const __m256d miss = _mm256_or_pd(_mm256_or_pd(is_free, clip), moved);
    const __m256d kd =
        _mm256_blendv_pd(_mm256_blendv_pd(_mm256_set1_pd(kRayHit), _mm256_set1_pd(kRayMiss), miss),
                         _mm256_setzero_pd(), is_near);
    const __m128i k32 = _mm256_cvttpd_epi32(kd);
    const int k8 = _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packus_epi32(k32, k32), k32));
    std::memcpy(kind + j, &k8, 4);
  }
  for (; j < n; ++j) kind[j] = kRaySlow;
}

bool g_simd_allowed = true;

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && g_simd_allowed;
}

}  // namespace

void OccupancyMap::setSimdAllowed(bool allowed) { g_simd_allowed = allowed; }

OccupancyMapConfig OccupancyMapConfig::fromConfig(const ConfigNode& node) {
  OccupancyMapConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"resolution_m", "p_hit", "p_miss", "p_min", "p_max", "p_occ", "depth_min_m",
                   "depth_max_m", "raycast_max_length_m", "depth_filter_margin_px",
                   "depth_skip_pixel", "raycast_stop_traversals", "cycle_skip_offset",
                   "update_rate_hz", "local_update_range_m", "robot_size_m"});
  c.resolution_m = node.getInRange("resolution_m", 0.01, 10.0, c.resolution_m);
  c.p_hit = node.getInRange("p_hit", 0.5, 0.999, c.p_hit);
  c.p_miss = node.getInRange("p_miss", 0.001, 0.5, c.p_miss);
  c.p_min = node.getInRange("p_min", 0.001, 0.5, c.p_min);
  c.p_max = node.getInRange("p_max", 0.5, 0.999, c.p_max);
  c.p_occ = node.getInRange("p_occ", 0.5, 0.999, c.p_occ);
  if (c.p_occ > c.p_max) node.at("p_occ").fail("p_occ must not exceed p_max");
  if (c.p_hit == 0.5 || c.p_miss == 0.5) node.fail("p_hit and p_miss must differ from 0.5");
  c.depth_min_m = node.getNonNegative("depth_min_m", c.depth_min_m);
  c.depth_max_m = node.getInRange("depth_max_m", 0.0, kMaxLengthM, c.depth_max_m);
  if (c.depth_max_m <= c.depth_min_m) node.fail("depth_max_m must exceed depth_min_m");
  c.raycast_max_length_m = node.getPositive("raycast_max_length_m", c.raycast_max_length_m);
  if (c.raycast_max_length_m > kMaxLengthM)
    node.at("raycast_max_length_m").fail("expected a number <= 1000");
  c.depth_filter_margin_px =
      node.getIntInRange("depth_filter_margin_px", 0, 1000, c.depth_filter_margin_px);
  c.depth_skip_pixel = node.getIntInRange("depth_skip_pixel", 1, 1000, c.depth_skip_pixel);
  c.raycast_stop_traversals =
      node.getIntInRange("raycast_stop_traversals", 0, 1000, c.raycast_stop_traversals);
  c.cycle_skip_offset = node.getBool("cycle_skip_offset", c.cycle_skip_offset);
  c.update_rate_hz = node.getInRange("update_rate_hz", 0.0, 1000.0, c.update_rate_hz);
  c.local_update_range_m =
      positiveVec3(node, "local_update_range_m", c.local_update_range_m, false);
  c.robot_size_m = positiveVec3(node, "robot_size_m", c.robot_size_m, true);
  return c;
}

OccupancyMap::OccupancyMap(const OccupancyMapConfig& config, const Box3& world_bounds)
    : cfg_(config), bounds_(world_bounds), origin_(world_bounds.min()), res_(config.resolution_m) {
  double voxels = 1.0;
  for (int k = 0; k < 3; ++k)
    voxels *= std::max(1.0, std::ceil(world_bounds.size[k] / res_ - 1e-9));
  if (!(voxels <= kMaxVoxels)) {
    std::ostringstream s;
    s << "occupancy map: a world of " << world_bounds.size.x() << " x " << world_bounds.size.y()
      << " x " << world_bounds.size.z() << " m at resolution " << res_
      << " m (perception.occupancy_map.resolution_m) is " << voxels
      << " voxels; expected at most 2^25 = 33554432 (shrink the environment's bounds or coarsen "
      << "the resolution)";
    throw std::invalid_argument(s.str());
  }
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
  if (cfg_.record_free_times) free_time_.assign(n, -std::numeric_limits<float>::infinity());

  // Rays never leave a cube of half side raycast_max_length around the camera.
  const int r = static_cast<int>(std::ceil(cfg_.raycast_max_length_m / res_)) + 2;
  for (int k = 0; k < 3; ++k) scratch_dims_[k] = std::min(2 * r + 1, dims_[k]);
  scratch_stride_[1] = scratch_dims_.x();
  scratch_stride_[2] = scratch_dims_.x() * scratch_dims_.y();
  scratch_.assign(
      static_cast<std::size_t>(scratch_dims_.x()) * scratch_dims_.y() * scratch_dims_.z(),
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

bool OccupancyMap::indexRange(const Vec3& box_min, const Vec3& box_max, Index3& lo,
                              Index3& hi) const {
  // Voxels whose centre lies inside the box.
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, static_cast<int>(std::ceil((box_min[k] - origin_[k]) / res_ - 0.5)));
    hi[k] = std::min(dims_[k] - 1,
                     static_cast<int>(std::floor((box_max[k] - origin_[k]) / res_ - 0.5)));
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
  const int x0 = std::max(0, g.x() - inflate_.x()),
            x1 = std::min(dims_.x() - 1, g.x() + inflate_.x());
  const int y0 = std::max(0, g.y() - inflate_.y()),
            y1 = std::min(dims_.y() - 1, g.y() + inflate_.y());
  const int z0 = std::max(0, g.z() - inflate_.z()),
            z1 = std::min(dims_.z() - 1, g.z() + inflate_.z());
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

bool OccupancyMap::integrateDepthFrame(const DepthFrame& frame) {
  if (cfg_.update_rate_hz > 0.0) {
    // The tick at or before the frame; the small offset puts a frame that lands on a tick
    // (t = 0.1 s at 30 and 20 Hz) on it whatever the rounding of its time.
    const double tick = std::floor(frame.time_s * cfg_.update_rate_hz + 1e-6);
    if (tick == last_tick_ && frame.time_s != last_fused_time_s_) return false;
    last_tick_ = tick;
    last_fused_time_s_ = frame.time_s;
  }
  last_updated_ = 0;
  frame_time_s_ = static_cast<float>(frame.time_s);
  const Vec3 cam = frame.world_T_camera.translation();
  const Vec3 cam_g = (cam - origin_) / res_;
  for (int k = 0; k < 3; ++k)
    if (!(cam_g[k] >= 0.0) || cam_g[k] >= dims_[k])
      return true;  // camera outside the map: nothing to trace
  ++frame_id_;
  if (frame_id_ ==
      std::numeric_limits<std::uint32_t>::max()) {  // wrapped: reset so no stamp can collide
    std::fill(hit_frame_.begin(), hit_frame_.end(), 0u);
    frame_id_ = 1;
  }
  // The local update box, in world voxel indices (it holds the camera, so it meets the map).
  if (!indexRange(cam - cfg_.local_update_range_m, cam + cfg_.local_update_range_m, update_lo_,
                  update_hi_))
    return true;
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
  const int n_cols = static_cast<int>(column_dirs_.size());
  const bool avx2 = haveAvx2();
  if (avx2) {
    col_x_.resize(n_cols);
    col_y_.resize(n_cols);
    col_z_.resize(n_cols);
    for (int j = 0; j < n_cols; ++j) {
      col_x_[j] = column_dirs_[j].x();
      col_y_[j] = column_dirs_[j].y();
      col_z_[j] = column_dirs_[j].z();
    }
  }
  row_depth_.resize(n_cols);
  end_x_.resize(n_cols);
  end_y_.resize(n_cols);
  end_z_.resize(n_cols);
  voxel_x_.resize(n_cols);
  voxel_y_.resize(n_cols);
  voxel_z_.resize(n_cols);
  ray_kind_.resize(n_cols);

  RayEndParams p;
  p.max_len_g = cfg_.raycast_max_length_m / res_;
  p.short_sq_g = p.max_len_g * p.max_len_g * (1.0 - 1e-9);
  p.free_depth = cfg_.raycast_max_length_m + 0.1;
  p.depth_min = cfg_.depth_min_m;
  p.depth_max = cfg_.depth_max_m;
  p.eps = 1e-4;
  for (int k = 0; k < 3; ++k) {
    p.cg[k] = cam_g[k];
    p.hi_g[k] = dims_[k] - p.eps;
  }
  p.nx1 = dims_.x() - 1;
  p.ny1 = dims_.y() - 1;
  p.nz1 = dims_.z() - 1;
  const int s1 = scratch_stride_[1], s2 = scratch_stride_[2];
  const int so = scratch_origin_.x() + scratch_origin_.y() * s1 + scratch_origin_.z() * s2;
  ScratchVoxel* const scratch = scratch_.data();
  const Vec3* const column_dirs = column_dirs_.data();
  const int u_first = margin + du, v_first = margin + dv;
  const int n_rows = std::max(0, (in.height - margin - v_first + skip - 1) / skip);

  for (int kv = 0; kv < n_rows; ++kv) {
    const int v = v_first + (reverse_rows ? n_rows - 1 - kv : kv) * skip;
    const double b = (v - in.cy) / in.fy;
    const Vec3 row_dir = b * c1 + c2;
    p.rd[0] = row_dir.x(), p.rd[1] = row_dir.y(), p.rd[2] = row_dir.z();
    const float* depth_row = &frame.depth_m[static_cast<std::size_t>(v) * in.width];
    // First every pixel's ray end (independent of each other), then the counting and tracing
    // in the pixel order, which the early stop of the traversal depends on.
    float* const samples = row_depth_.data();
    for (int j = 0; j < n_cols; ++j) samples[j] = depth_row[u_first + j * skip];
    if (avx2)
      rayEndsAvx2(samples, n_cols, col_x_.data(), col_y_.data(), col_z_.data(), p, end_x_.data(),
                  end_y_.data(), end_z_.data(), voxel_x_.data(), voxel_y_.data(), voxel_z_.data(),
                  ray_kind_.data());
    else
      std::fill(ray_kind_.begin(), ray_kind_.end(), kRaySlow);
    // (Prefetching the scratch voxel of the ray 8 pixels ahead cost more than it saved: CI
    // suite, perception 0.89 -> 0.82 ms per frame without it.)
    for (int ku = 0; ku < n_cols; ++ku) {
      const int j = reverse_cols ? n_cols - 1 - ku : ku;
      std::uint8_t kind = ray_kind_[j];
      double end[3];
      int x, y, zi;
      if (kind == kRaySlow) {
        int vox[3];
        kind = rayEndScalar(samples[j], column_dirs[j], p, end, vox);
        x = vox[0], y = vox[1], zi = vox[2];
      } else {
        end[0] = end_x_[j], end[1] = end_y_[j], end[2] = end_z_[j];
        x = voxel_x_[j], y = voxel_y_[j], zi = voxel_z_[j];
      }
      if (kind == kRayNone) continue;
      // The end voxel counts a hit or a miss.
      const int si = x + y * s1 + zi * s2 - so;
      ScratchVoxel& e = scratch[si];
      if (e.empty()) listVoxel(si, x, y, zi);
      if (kind == kRayHit) {
        if (e.hits != ScratchVoxel::kMaxHits) ++e.hits;
      } else if (e.misses != ScratchVoxel::kMaxMisses) {
        ++e.misses;
      }
      // Several rays ending in one voxel: count each, trace only the first.
      if (e.ended) continue;
      e.ended = 1;
      traverseRay(p.cg, end, x, y, zi, si);
    }
  }
  applyUpdates();
  return true;
}

void OccupancyMap::applyUpdates() {
  const int nx = dims_.x(), nxy = dims_.x() * dims_.y();
  const std::size_t n = touched_.size();
  const bool record_free = !free_time_.empty();
  for (std::size_t i = 0; i < n; ++i) {
    // The world arrays are large and the touched voxels scattered: fetch ahead.
    if (i + 16 < n) __builtin_prefetch(log_odds_.data() + std::max(0, touched_[i + 16].second), 1);
    const auto [si, wi] = touched_[i];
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
    if (!hit && !occupied && record_free) free_time_[wi] = frame_time_s_;
    // Incremental inflation: only voxels whose occupancy flipped touch their neighbourhood.
    if (occupied != was_occupied) {
      const int z = wi / nxy, rem = wi - z * nxy, y = rem / nx, x = rem - y * nx;
      changeInflation(Index3(x, y, z), occupied ? 1 : -1);
    }
    ++last_updated_;
  }
}

}  // namespace vigo
