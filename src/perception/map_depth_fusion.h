// Map-depth fusion (paper Sec. III-A, second step): a u-depth proposal gives only a rough box;
// the occupancy map inside the inflated proposal gives its position and footprint.
#pragma once

#include <vector>

#include "core/config.h"
#include "core/depth_image.h"
#include "core/types.h"
#include "perception/dynamic_region_cleaner.h"
#include "perception/occupancy_map.h"
#include "perception/udepth_detector.h"

namespace vigo {

// Defaults from the ICRA-era mapRefine (reference notes, section 2); the options of ours are off.
struct MapDepthFusionConfig {
  double raw_box_width_limit_upper_m{1.3};   // drop a proposal wider than this in x AND y
  double raw_box_height_limit_upper_m{2.0};  // taller proposals are clamped ...
  double raw_box_height_clamp_m{1.9};        // ... to this height
  double inflate_coefficient{1.15};          // search region = proposal enlarged by this
  double map_refine_floor_m{0.2};            // search from this height up (skips the ground)
  // How the square footprint is made from the voxel hull: "mean" of the x/y extents (the
  // released code) or "max" (ours). A depth camera sees only the near faces of an object, so the
  // extent along the view is underestimated; "max" is the better footprint for people, and
  // the hull is grown away from the camera to that square.
  bool square_footprint_max{false};
  // Which voxels give the footprint. "map" (released code): every occupied voxel and every
  // voxel the dynamic cleaning ever freed. Both remember the past: a moving person's trail
  // (occupied voxels not yet seen through, and the cleaned ones forever) stretches the hull
  // behind the person, so the box lags and grows along the walking direction. "observed"
  // (ours): the same voxels, but only those the current depth frame hits, i.e. the map's
  // voxels where the depth image shows something now.
  // "hit" (ours): the voxels the current depth frame hits, occupied or not yet (the map's
  // newest evidence). The map turns a voxel occupied only after several hits (from the free
  // clamp, 4 at the default probabilities), so with "observed" the voxels a walking person has
  // just entered are missing: the box's leading edge lags by ~4 frames while its trailing edge
  // is exact (the person leaves the voxels it is no longer seen in), and the box lags and
  // shrinks along the walking direction (-0.065 m along it on average in the paper suite).
  // Single-frame hits are noisier; column_min_fraction trims the noise.
  enum class Voxels { Map, Observed, Hit };
  Voxels voxels{Voxels::Map};
  // Ours: the footprint hull through the centres of the outermost voxels instead of their
  // outer faces. A surface lies anywhere in the voxel it hits, so the outer faces put every
  // edge half a voxel (0.05 m) outside the object on average, the near edge towards the
  // camera and the size one voxel too large; the centres are unbiased.
  bool hull_through_centres{false};
  // Ours: footprint columns holding fewer voxels than this fraction of the fullest column of
  // their part are left out of the hull. Stereo depth noise (sigma ~ z^2) spreads the hits of
  // a surface over several voxel layers along the view; the sparse layers in front of it made
  // the hull's near edge, and so the box, ~2 sigma too close to the camera (-0.07 m on
  // average in the paper suite). A surface's own columns are full height, its noise layers
  // sparse. The part's top is trimmed the same way: its highest voxel layer holding at least
  // this fraction of the columns of its fullest layer (rays rising to an object's top edge
  // scatter noise hits into the layer above it). 0: off (released).
  double column_min_fraction{0.0};
  // Ours: split each proposal into the connected groups of its voxel columns (footprint
  // cells with at most component_gap_voxels empty cells between them are connected) and fuse
  // each group alone. A u-depth box often holds a person together with the wall or tree
  // behind it (their depth bins touch in the blurred u-map); the released code then dropped
  // the whole box (wider than the limit) or fused the pair into one box that is not
  // person-shaped. Parts cut by the edge of the search region (pieces of walls and of other
  // objects) are dropped; parts of a too-wide proposal must be within the width limit. Each
  // part's height runs to its own highest voxel.
  bool split_components{false};
  int component_gap_voxels{1};
  // Ours: where the footprint's position comes from once the voxels have found the object.
  // "voxels" (released): the voxel hull, quantised to the map's 0.1 m (its centre jumps by
  // half a voxel from frame to frame) and lagging behind a walking person (a voxel becomes
  // occupied only after several hits). "points": the current frame's depth points of the
  // proposal's pixels that fall inside the fused box (grown by point_margin_m around its
  // footprint), their x and y extents taken between the point_trim_fraction and 1 -
  // point_trim_fraction quantiles (stereo noise and stray background points stay out), and
  // squared like the hull. Boxes with fewer than point_min_count such points keep the hull.
  bool footprint_from_points{false};
  int point_skip_px{2};
  double point_margin_m{0.1};
  double point_trim_fraction{0.05};
  int point_min_count{20};
  // Ours: the completion of a box the image's side cuts. A person walking into the view from
  // beyond its left or right edge (or out of it) shows only a sliver of itself, 0.1-0.2 m for
  // its first frames; the sliver's centre lies beside the person's and moves at about half its
  // speed while the person enters (the cut edge stays at the view's side), so the track's
  // velocity, the shape test and the planner's circle are all wrong exactly while the person
  // comes in. The edge the image does not cut is the person's own and moves with it. A box
  // whose own footprint (at its centre height) reaches within side_cut_margin_px of the left
  // or right edge of the image (not both), and which is narrower than side_cut_width_m (a
  // person's shoulder width), is grown to that width past the cut edge, out of the view, and
  // away from the camera along the view, keeping its uncut edge and its near edge. A static object
  // cut by the side keeps a still uncut edge, so its grown box stays still too. 0: off.
  double side_cut_width_m{0.0};
  int side_cut_margin_px{8};
  // Ours: the completion only where the box's uncut edge is a silhouette: on at least half of
  // the rows sampled, the first valid pixel within side_cut_edge_gap_px beyond the box's
  // innermost pixel is at least side_cut_edge_jump_m farther (or there is none). A wall seen
  // at a grazing angle at the view's side has no such edge: its piece ends where the detector
  // cut the surface, which continues into the image, and that end slides with the camera. 0:
  // no edge test. Measured and not kept in vigo_plus (0.5 m, with the edge test at 0.3 m): 364
  // of 420 on crowd.yaml against 381, 710 against 723 on its held-out runs 20-59; 366 without
  // the edge test (results/vigo_plus.md).
  double side_cut_edge_jump_m{0.0};
  int side_cut_edge_gap_px{6};
  // Ours: the completion only for a box whose moved-in fraction (moved_in_window_s, measured
  // on the sliver before it is grown) reaches this: a person walking in stood in free space a
  // moment ago, a wall's end never did. 0: no such test. Measured and not kept in vigo_plus
  // (0.5, with side_cut_width_m 0.5): crowd runs 0-59, 1104 of 1260 against 1125.
  double side_cut_moved_in_fraction{0.0};
  // Ours: the evidence that a box moved in. Of the voxels inside a fused box that the current
  // frame hits, the fraction that a ray passed through and left free within the last
  // moved_in_window_s seconds (OccupancyMap::lastFreeTime): something now stands where the
  // camera saw empty space a moment ago. A static surface has ~0 (rays end at it, and a few
  // noisy rays that overshoot it do not make a saturated voxel free); a person walking into
  // seen space has most of its voxels freed less than a second before it arrived. It needs no
  // track history and no shape, so it holds for the sliver of a person that the image's side
  // cuts. 0: not measured (the map then keeps no free times). Measured only for boxes whose
  // centre lies within moved_in_max_range_m of the camera (horizontally): beyond it the
  // stereo noise (sigma = subpixel / (fx baseline) z^2 = 0.0041 z^2 for the D435i model,
  // half a 0.1 m voxel at 3.5 m) scatters a static surface's hits over several voxel layers,
  // and the layers in front of it are hit and freed by turns.
  double moved_in_window_s{0.0};
  double moved_in_max_range_m{3.5};
  // Ours: the sides of a box that an occluder cuts. A person half hidden behind a pillar, a
  // tree or another person shows only the part beside the occluder, 0.15-0.3 m of its 0.5 m,
  // and the shape test's lower width bounds call it no person for as long as it stays there
  // (crowd.yaml corridor goal 1, runs 9 and 11: 0.7 s in full view, 4 m away, every frame).
  // A side of the box's proposal is occluded when, on at least half of the rows sampled, the
  // first valid pixel within kOccluderGapPx beyond the box's outermost pixel on that side is
  // at least occluder_jump_m nearer than it: something in front hides what continues there.
  // Such a side is, for the shape test, a cut like the image's top or bottom: the widths are
  // only lower bounds (ViewCut::occluded_left / occluded_right; the border gate and the
  // side-cut completion do not read it). 0: off.
  double occluder_jump_m{0.0};
  static constexpr int kOccluderGapPx = 4;

  static MapDepthFusionConfig fromConfig(const ConfigNode& node);
};

struct FusedObstacle {
  Box3 box;  // refined world box
  RegionProposal proposal;
  // moved_in_window_s: the voxels inside the box the current frame hits, and of those the
  // ones freed within the window (both 0 when not measured).
  int hit_voxels{0};
  int moved_in_voxels{0};
  // occluder_jump_m: a nearer surface borders the box's proposal on that side.
  bool occluded_left{false};
  bool occluded_right{false};
  double movedInFraction() const {
    return hit_voxels > 0 ? static_cast<double>(moved_in_voxels) / hit_voxels : 0.0;
  }
};

class MapDepthFusion {
 public:
  explicit MapDepthFusion(const MapDepthFusionConfig& config) : cfg_(config) {}

  // Refine each proposal from the occupied (or previously cleaned) voxels inside it; a
  // proposal with none is dropped. `cleaner` may be null.
  std::vector<FusedObstacle> refine(const std::vector<RegionProposal>& proposals,
                                    const OccupancyMap& map, const DynamicRegionCleaner* cleaner,
                                    const Vec3& camera_position) const;

  // The footprint from the frame's depth points (footprint_from_points; a no-op when off).
  void refineFootprints(std::vector<FusedObstacle>& fused, const DepthFrame& frame) const;
  // The completion of boxes the image's side cuts (side_cut_width_m; a no-op when off).
  void completeSideCuts(std::vector<FusedObstacle>& fused, const DepthFrame& frame) const;
  // The sides an occluder cuts (occluder_jump_m; a no-op when off).
  void markOccludedSides(std::vector<FusedObstacle>& fused, const DepthFrame& frame) const;
  // The moved-in evidence of each box at `time_s` (moved_in_window_s; a no-op when off).
  void measureMovedIn(std::vector<FusedObstacle>& fused, const OccupancyMap& map,
                      const Vec3& camera_position, double time_s) const;

  const MapDepthFusionConfig& config() const { return cfg_; }

 private:
  // The region whose depth points belong to fused box `b`: its footprint grown by
  // point_margin_m, from map_refine_floor_m (or its bottom) to its top.
  void pointRegion(const Box3& b, Vec3& lo, Vec3& hi) const;
  // Whether the uncut edge of a box the image's side cuts is a silhouette
  // (side_cut_edge_jump_m).
  bool uncutEdgeIsSilhouette(const FusedObstacle& f, const DepthFrame& frame, bool left_cut) const;
  // Whether the left (or the right) side of fused box `f` is occluded (occluder_jump_m).
  bool sideIsOccluded(const FusedObstacle& f, const DepthFrame& frame, bool left) const;
  // Per sampled row of `f`'s proposal (every 4th): the depth of the last pixel inside its point
  // region met scanning from column u_from to u_to by `step` (+1 or -1), and of the first valid
  // pixel within gap_px beyond it (0: none, or the image's side first). Rows without such a
  // pixel are left out.
  struct EdgeRow {
    double edge_d{0.0};
    double beyond_d{0.0};
  };
  std::vector<EdgeRow> edgeRows(const FusedObstacle& f, const DepthFrame& frame, int u_from,
                                int u_to, int step, int gap_px) const;
  void squareFootprint(double x0, double x1, double y0, double y1, const Vec3& camera_position,
                       Box3& box) const;
  MapDepthFusionConfig cfg_;
};

}  // namespace vigo
