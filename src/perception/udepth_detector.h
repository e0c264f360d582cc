// Region proposals from the depth image (paper Sec. III-A, first step): the u-depth map is a
// top view of the scene (column histograms of depth bins); line grouping finds object
// footprints in it; depth continuity recovers their vertical extent in the depth image.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/depth_image.h"
#include "core/types.h"

namespace vigo {

// Defaults are the authors' UVdetector constants (reference notes, section 1.2-1.4).
struct UDepthDetectorConfig {
  int row_downsample{4};     // depth bins = image rows / row_downsample
  int column_downsample{2};  // the code halves the image width (col_scale 0.5)
  double min_dist_m{0.01};
  double max_dist_m{8.0};      // ICRA-era constructor default
  int threshold_point{3};      // a cell is of interest if count >= threshold_point * row_downsample
  double threshold_line{2.0};  // a line needs sum > threshold_line * max cell
  int min_length_line{6};      // a line must be longer than this many u-map columns
  int min_box_area{25};        // u-map cells
  int blur_kernel_cols{5};
  int blur_kernel_bins{9};
  double blur_sigma{10.0};
  int depth_continuity_px{15};   // an accepted pixel needs this many in-range pixels below it
  double far_depth_factor{1.3};  // far = near + factor * extent (occluded depth)
  // Ours (drop_ground, off in the released code): pixels that see the world below
  // ground_height_m (the floor) are left out of the u-depth map. Without it the floor fills
  // the near depth bins of every column and the line grouping merges a person with the floor
  // into one over-wide box (then dropped). The authors' later detector drops points below its
  // ground_height (0.2 m) the same way.
  bool drop_ground{false};
  double ground_height_m{0.2};

  static UDepthDetectorConfig fromConfig(const ConfigNode& node);
};

// One proposal: a box in the depth image and its 3D box in the world.
struct RegionProposal {
  int u_min{0}, u_max{0}, v_min{0}, v_max{0};  // depth-image pixels, inclusive
  Box3 camera_box;                             // optical frame (x right, y down, z forward)
  Box3 world_box;                              // axis-aligned hull of the 8 transformed corners
};

class UDepthDetector {
 public:
  explicit UDepthDetector(const UDepthDetectorConfig& config) : cfg_(config) {}

  std::vector<RegionProposal> detect(const DepthFrame& frame);

  const UDepthDetectorConfig& config() const { return cfg_; }

 private:
  struct UBox {
    int col_min, col_max, bin_min, bin_max;  // inclusive, u-map coordinates
  };
  void buildUMap(const DepthFrame& frame);
  std::vector<UBox> groupLines() const;
  bool backProject(const DepthFrame& frame, const UBox& box, RegionProposal& out);

  UDepthDetectorConfig cfg_;
  int bins_{0}, cols_{0};
  double bin_width_m_{0.0};
  std::vector<float> umap_;  // bins_ x cols_, row-major (row = depth bin)
  std::vector<float> blurred_;
  std::vector<int> cell_scratch_, run_scratch_;  // per-column work arrays, kept between frames
};

}  // namespace vigo
