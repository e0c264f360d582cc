#include "perception/udepth_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vigo {

namespace {

struct UMapRow {
  float lo, hi, tz, ground, inv_bw, last_bin_f;
  int step, ncols;
};

// The u-map cell of every column of one image row (-1: left out), in a branch-free loop that
// the compiler vectorises: 8 columns at a time with AVX2 (no FMA: the same float operations,
// so the same cells), 4 otherwise.
#define VIGO_UMAP_ROW_CELLS_BODY                                                              \
  const float lo = p.lo, hi = p.hi, tz = p.tz, ground = p.ground, inv_bw = p.inv_bw;          \
  const float last_bin_f = p.last_bin_f;                                                      \
  const int step = p.step, ncols = p.ncols;                                                   \
  for (int c = 0; c < ncols; ++c) {                                                           \
    const float d = row[c * step];                                                            \
    /* Bitwise & (no short-circuit): the same tests, without branches. */                     \
    const bool keep = (d > lo) & (d < hi) & !(d * (a_u[c] + b_v) + tz < ground);              \
    /* min(last bin, trunc(x)) for a kept d (x > 0); clamped below so that any d converts. */ \
    const float x = (d - lo) * inv_bw;                                                        \
    const float xc = x < last_bin_f ? x : last_bin_f;                                         \
    const int b = static_cast<int>(xc > -1.0f ? xc : -1.0f);                                  \
    cell_of[c] = keep ? b * ncols + c : -1;                                                   \
  }

void umapRowCellsDefault(const float* __restrict row, const float* __restrict a_u, float b_v,
                         const UMapRow& p, int* __restrict cell_of) {
  VIGO_UMAP_ROW_CELLS_BODY
}

__attribute__((target("avx2"))) void umapRowCellsAvx2(const float* __restrict row,
                                                      const float* __restrict a_u, float b_v,
                                                      const UMapRow& p, int* __restrict cell_of) {
  VIGO_UMAP_ROW_CELLS_BODY
}
#undef VIGO_UMAP_ROW_CELLS_BODY

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

}  // namespace

UDepthDetectorConfig UDepthDetectorConfig::fromConfig(const ConfigNode& node) {
  UDepthDetectorConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"row_downsample", "column_downsample", "min_dist_m", "max_dist_m",
                   "threshold_point", "threshold_line", "min_length_line", "min_box_area",
                   "blur_kernel_cols", "blur_kernel_bins", "blur_sigma", "depth_continuity_px",
                   "far_depth_factor", "drop_ground", "ground_height_m"});
  c.row_downsample = node.getIntInRange("row_downsample", 1, 64, c.row_downsample);
  c.column_downsample = node.getIntInRange("column_downsample", 1, 16, c.column_downsample);
  c.min_dist_m = node.getNonNegative("min_dist_m", c.min_dist_m);
  c.max_dist_m = node.getPositive("max_dist_m", c.max_dist_m);
  if (c.max_dist_m <= c.min_dist_m) node.fail("max_dist_m must exceed min_dist_m");
  c.threshold_point = node.getIntInRange("threshold_point", 0, 10000, c.threshold_point);
  c.threshold_line = node.getNonNegative("threshold_line", c.threshold_line);
  c.min_length_line = node.getIntInRange("min_length_line", 0, 10000, c.min_length_line);
  c.min_box_area = node.getIntInRange("min_box_area", 0, 1000000, c.min_box_area);
  c.blur_kernel_cols = node.getIntInRange("blur_kernel_cols", 1, 99, c.blur_kernel_cols);
  c.blur_kernel_bins = node.getIntInRange("blur_kernel_bins", 1, 99, c.blur_kernel_bins);
  if (c.blur_kernel_cols % 2 == 0) node.at("blur_kernel_cols").fail("expected an odd kernel size");
  if (c.blur_kernel_bins % 2 == 0) node.at("blur_kernel_bins").fail("expected an odd kernel size");
  c.blur_sigma = node.getPositive("blur_sigma", c.blur_sigma);
  c.drop_ground = node.getBool("drop_ground", c.drop_ground);
  c.ground_height_m = node.getDouble("ground_height_m", c.ground_height_m);
  c.depth_continuity_px = node.getIntInRange("depth_continuity_px", 0, 1000, c.depth_continuity_px);
  c.far_depth_factor = node.getInRange("far_depth_factor", 1.0, 10.0, c.far_depth_factor);
  return c;
}

void UDepthDetector::buildUMap(const DepthFrame& frame) {
  const CameraIntrinsics& in = frame.intrinsics;
  bins_ = std::max(1, in.height / cfg_.row_downsample);
  cols_ = std::max(1, in.width / cfg_.column_downsample);
  bin_width_m_ = (cfg_.max_dist_m - cfg_.min_dist_m) / bins_;
  umap_.assign(static_cast<std::size_t>(bins_) * cols_, 0.0f);
  const float lo = static_cast<float>(cfg_.min_dist_m), hi = static_cast<float>(cfg_.max_dist_m);
  const float inv_bw = static_cast<float>(1.0 / bin_width_m_);
  // World height of a pixel's point: z = d * (a_u + b_v) + t_z, separable per column and row.
  const Mat3& r = frame.world_T_camera.linear();
  const float tz = static_cast<float>(frame.world_T_camera.translation().z());
  const float ground = cfg_.drop_ground ? static_cast<float>(cfg_.ground_height_m)
                                        : -std::numeric_limits<float>::infinity();
  std::vector<float> a_u(static_cast<std::size_t>(cols_));
  for (int c = 0; c < cols_; ++c)
    a_u[static_cast<std::size_t>(c)] =
        static_cast<float>(r(2, 0) * (c * cfg_.column_downsample - in.cx) / in.fx);
  // Per row, first the u-map cell of every column (-1: left out), in a branch-free loop that
  // the compiler vectorises; then the histogram increments.
  std::vector<int>& cell_of = cell_scratch_;
  cell_of.resize(static_cast<std::size_t>(cols_));
  const int step = cfg_.column_downsample, ncols = cols_;
  const float last_bin_f = static_cast<float>(bins_ - 1);
  const UMapRow row_params{lo, hi, tz, ground, inv_bw, last_bin_f, step, ncols};
  const auto cells = haveAvx2() ? umapRowCellsAvx2 : umapRowCellsDefault;
  for (int v = 0; v < in.height; ++v) {
    const float* row = &frame.depth_m[static_cast<std::size_t>(v) * in.width];
    const float b_v = static_cast<float>(r(2, 1) * (v - in.cy) / in.fy + r(2, 2));
    cells(row, a_u.data(), b_v, row_params, cell_of.data());
    for (int c = 0; c < ncols; ++c) {
      const int i = cell_of[static_cast<std::size_t>(c)];
      if (i < 0) continue;
      float& cell = umap_[static_cast<std::size_t>(i)];
      cell = std::min(255.0f, cell + 1.0f);  // the released map is 8-bit and saturates
    }
  }
  blurred_.resize(umap_.size());
  const cv::Mat src(bins_, cols_, CV_32F, umap_.data());
  cv::Mat dst(bins_, cols_, CV_32F, blurred_.data());
  cv::GaussianBlur(src, dst, cv::Size(cfg_.blur_kernel_cols, cfg_.blur_kernel_bins),
                   cfg_.blur_sigma, cfg_.blur_sigma);
}

// Runs of interesting cells in each u-map row become lines; lines overlapping in columns in
// consecutive rows belong to one object (union-find); each object is one u-map box.
std::vector<UDepthDetector::UBox> UDepthDetector::groupLines() const {
  struct Line {
    int bin, c0, c1;
  };
  std::vector<Line> lines;
  std::vector<int> parent;
  const auto root = [&parent](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  const float thresh = static_cast<float>(cfg_.threshold_point * cfg_.row_downsample);
  std::size_t prev_begin = 0, prev_end = 0;
  for (int b = 0; b < bins_; ++b) {
    const std::size_t row_begin = lines.size();
    const float* row = &blurred_[static_cast<std::size_t>(b) * cols_];
    int start = -1;
    float sum = 0.0f, mx = 0.0f;
    for (int c = 0; c <= cols_; ++c) {
      const bool on = c < cols_ && row[c] >= thresh;
      if (on) {
        if (start < 0) {
          start = c;
          sum = 0.0f;
          mx = 0.0f;
        }
        sum += row[c];
        mx = std::max(mx, row[c]);
        continue;
      }
      if (start >= 0) {
        const int len = c - start;
        if (len > cfg_.min_length_line && sum > cfg_.threshold_line * mx) {
          const int id = static_cast<int>(lines.size());
          lines.push_back({b, start, c - 1});
          parent.push_back(id);
          for (std::size_t p = prev_begin; p < prev_end; ++p) {
            if (lines[p].c0 <= c - 1 && start <= lines[p].c1) {
              const int ra = root(id), rb = root(static_cast<int>(p));
              if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
            }
          }
        }
        start = -1;
      }
    }
    prev_begin = row_begin;
    prev_end = lines.size();
  }

  std::vector<UBox> boxes;
  std::vector<int> box_of(lines.size(), -1);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int r = root(static_cast<int>(i));
    if (box_of[r] < 0) {
      box_of[r] = static_cast<int>(boxes.size());
      boxes.push_back({lines[i].c0, lines[i].c1, lines[i].bin, lines[i].bin});
    }
    UBox& bx = boxes[box_of[r]];
    bx.col_min = std::min(bx.col_min, lines[i].c0);
    bx.col_max = std::max(bx.col_max, lines[i].c1);
    bx.bin_min = std::min(bx.bin_min, lines[i].bin);
    bx.bin_max = std::max(bx.bin_max, lines[i].bin);
  }
  std::vector<UBox> kept;
  for (const UBox& bx : boxes) {
    const int area = (bx.col_max - bx.col_min + 1) * (bx.bin_max - bx.bin_min + 1);
    if (area >= cfg_.min_box_area) kept.push_back(bx);
  }
  return kept;
}

bool UDepthDetector::backProject(const DepthFrame& frame, const UBox& box, RegionProposal& out) {
  const CameraIntrinsics& in = frame.intrinsics;
  const double near = cfg_.min_dist_m + box.bin_min * bin_width_m_;
  const double extent = (box.bin_max - box.bin_min + 1) * bin_width_m_;
  const double far = near + cfg_.far_depth_factor * extent;
  const float lo = static_cast<float>(near), hi = static_cast<float>(far);
  const int u_min = box.col_min * cfg_.column_downsample;
  const int u_max = std::min(in.width - 1, (box.col_max + 1) * cfg_.column_downsample - 1);
  const int need = cfg_.depth_continuity_px + 1;
  int y_up = in.height, y_down = -1;
  // Depth continuity: a pixel in [near, far] counts only with `depth_continuity_px` in-range
  // pixels below it. The released code then ends the box at the last accepted pixel, 15 px
  // above the run's end; we take the run's end so the box reaches the object's bottom.
  // Rows from the bottom up, every column of the box at once (one run counter per column),
  // so that the image is read row by row. In a row, the longest accepted run gives the
  // lowest run end (v + run - 1), and any accepted pixel makes this row the top so far.
  const int ncols = box.col_max - box.col_min + 1, step = cfg_.column_downsample;
  std::vector<int>& run = run_scratch_;
  run.assign(static_cast<std::size_t>(ncols), 0);
  int* const runs = run.data();
  for (int v = in.height - 1; v >= 0; --v) {
    const float* row =
        &frame.depth_m[static_cast<std::size_t>(v) * in.width + static_cast<std::size_t>(u_min)];
    int longest = 0;
    for (int i = 0; i < ncols; ++i) {
      const float d = row[i * step];
      const int n = ((d >= lo) & (d <= hi)) ? runs[i] + 1 : 0;
      runs[i] = n;
      longest = std::max(longest, n >= need ? n : 0);
    }
    if (longest > 0) {
      y_up = v;
      y_down = std::max(y_down, v + longest - 1);
    }
  }
  if (y_down < y_up) return false;

  out.u_min = u_min;
  out.u_max = u_max;
  out.v_min = y_up;
  out.v_max = y_down;
  const double z = 0.5 * (near + far);
  const double uc = 0.5 * (u_min + u_max), vc = 0.5 * (y_up + y_down);
  out.camera_box.center = Vec3((uc - in.cx) * z / in.fx, (vc - in.cy) * z / in.fy, z);
  out.camera_box.size =
      Vec3((u_max - u_min + 1) * z / in.fx, (y_down - y_up + 1) * z / in.fy, far - near);

  // Transform all 8 corners and take the axis-aligned hull (the current detector's way; the
  // ICRA-era code only moved the centre, assuming a level camera).
  Vec3 wmin = Vec3::Constant(1e300), wmax = Vec3::Constant(-1e300);
  for (int k = 0; k < 8; ++k) {
    const Vec3 sgn((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    const Vec3 w =
        frame.world_T_camera * (out.camera_box.center + sgn.cwiseProduct(out.camera_box.size));
    wmin = wmin.cwiseMin(w);
    wmax = wmax.cwiseMax(w);
  }
  out.world_box.center = 0.5 * (wmin + wmax);
  out.world_box.size = wmax - wmin;
  return true;
}

std::vector<RegionProposal> UDepthDetector::detect(const DepthFrame& frame) {
  buildUMap(frame);
  std::vector<RegionProposal> out;
  for (const UBox& b : groupLines()) {
    RegionProposal p;
    if (backProject(frame, b, p)) out.push_back(p);
  }
  return out;
}

}  // namespace vigo
