#include "perception/map_depth_fusion.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/order_statistics.h"

namespace vigo {

MapDepthFusionConfig MapDepthFusionConfig::fromConfig(const ConfigNode& node) {
  MapDepthFusionConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"raw_box_width_limit_upper_m",
                   "raw_box_height_limit_upper_m",
                   "raw_box_height_clamp_m",
                   "inflate_coefficient",
                   "map_refine_floor_m",
                   "square_footprint",
                   "voxels",
                   "split_components",
                   "component_gap_voxels",
                   "hull",
                   "column_min_fraction",
                   "footprint",
                   "point_skip_px",
                   "point_margin_m",
                   "point_trim_fraction",
                   "point_min_count",
                   "side_cut_width_m",
                   "side_cut_margin_px",
                   "side_cut_edge_jump_m",
                   "side_cut_edge_gap_px",
                   "moved_in_window_s",
                   "moved_in_max_range_m",
                   "occluder_jump_m",
                   "side_cut_moved_in_fraction"});
  if (node.has("footprint")) {
    const std::string s = node.getString("footprint");
    if (s == "points")
      c.footprint_from_points = true;
    else if (s == "voxels")
      c.footprint_from_points = false;
    else
      node.at("footprint").fail("expected 'voxels' or 'points', got '" + s + "'");
  }
  c.side_cut_width_m = node.getInRange("side_cut_width_m", 0.0, 5.0, c.side_cut_width_m);
  c.side_cut_margin_px = node.getIntInRange("side_cut_margin_px", 0, 10000, c.side_cut_margin_px);
  c.side_cut_edge_jump_m =
      node.getInRange("side_cut_edge_jump_m", 0.0, 100.0, c.side_cut_edge_jump_m);
  c.side_cut_edge_gap_px =
      node.getIntInRange("side_cut_edge_gap_px", 1, 1000, c.side_cut_edge_gap_px);
  c.moved_in_window_s = node.getInRange("moved_in_window_s", 0.0, 60.0, c.moved_in_window_s);
  c.moved_in_max_range_m = node.getNonNegative("moved_in_max_range_m", c.moved_in_max_range_m);
  c.occluder_jump_m = node.getInRange("occluder_jump_m", 0.0, 100.0, c.occluder_jump_m);
  c.side_cut_moved_in_fraction =
      node.getInRange("side_cut_moved_in_fraction", 0.0, 1.0, c.side_cut_moved_in_fraction);
  if (c.side_cut_moved_in_fraction > 0.0 && c.moved_in_window_s <= 0.0)
    node.at("side_cut_moved_in_fraction")
        .fail("needs moved_in_window_s > 0 (the evidence it reads)");
  c.point_skip_px = node.getIntInRange("point_skip_px", 1, 64, c.point_skip_px);
  c.point_margin_m = node.getNonNegative("point_margin_m", c.point_margin_m);
  c.point_trim_fraction = node.getInRange("point_trim_fraction", 0.0, 0.49, c.point_trim_fraction);
  c.point_min_count = node.getIntInRange("point_min_count", 2, 1000000, c.point_min_count);
  c.column_min_fraction = node.getInRange("column_min_fraction", 0.0, 1.0, c.column_min_fraction);
  c.raw_box_width_limit_upper_m =
      node.getPositive("raw_box_width_limit_upper_m", c.raw_box_width_limit_upper_m);
  c.raw_box_height_limit_upper_m =
      node.getPositive("raw_box_height_limit_upper_m", c.raw_box_height_limit_upper_m);
  c.raw_box_height_clamp_m = node.getPositive("raw_box_height_clamp_m", c.raw_box_height_clamp_m);
  c.inflate_coefficient = node.getInRange("inflate_coefficient", 0.1, 10.0, c.inflate_coefficient);
  c.map_refine_floor_m = node.getDouble("map_refine_floor_m", c.map_refine_floor_m);
  if (node.has("square_footprint")) {
    const std::string s = node.getString("square_footprint");
    if (s == "max")
      c.square_footprint_max = true;
    else if (s == "mean")
      c.square_footprint_max = false;
    else
      node.at("square_footprint").fail("expected 'mean' or 'max', got '" + s + "'");
  }
  c.split_components = node.getBool("split_components", c.split_components);
  c.component_gap_voxels =
      node.getIntInRange("component_gap_voxels", 0, 100, c.component_gap_voxels);
  if (node.has("voxels")) {
    const std::string s = node.getString("voxels");
    if (s == "observed")
      c.voxels = MapDepthFusionConfig::Voxels::Observed;
    else if (s == "map")
      c.voxels = MapDepthFusionConfig::Voxels::Map;
    else if (s == "hit")
      c.voxels = MapDepthFusionConfig::Voxels::Hit;
    else
      node.at("voxels").fail("expected 'map', 'observed' or 'hit', got '" + s + "'");
  }
  if (node.has("hull")) {
    const std::string s = node.getString("hull");
    if (s == "centres")
      c.hull_through_centres = true;
    else if (s == "faces")
      c.hull_through_centres = false;
    else
      node.at("hull").fail("expected 'faces' or 'centres', got '" + s + "'");
  }
  return c;
}

namespace {

// Connected components of the marked cells of a w x h grid (row-major), where two cells are
// neighbours within Chebyshev distance `reach`. Returns one label per cell (-1: unmarked) and
// the number of components, labelled in order of their first cell.
int labelComponents(const std::vector<std::uint8_t>& marked, int w, int h, int reach,
                    std::vector<int>& label) {
  label.assign(marked.size(), -1);
  std::vector<int> stack;
  int n = 0;
  for (int start = 0; start < w * h; ++start) {
    if (!marked[start] || label[start] >= 0) continue;
    label[start] = n;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c % w, cy = c / w;
      for (int y = std::max(0, cy - reach); y <= std::min(h - 1, cy + reach); ++y)
        for (int x = std::max(0, cx - reach); x <= std::min(w - 1, cx + reach); ++x) {
          const int i = y * w + x;
          if (marked[i] && label[i] < 0) {
            label[i] = n;
            stack.push_back(i);
          }
        }
    }
    ++n;
  }
  return n;
}

// The world point of pixel (u, v) at z-depth d.
Vec3 pixelPoint(const DepthFrame& frame, int u, int v, double d) {
  const CameraIntrinsics& in = frame.intrinsics;
  return frame.world_T_camera.translation() +
         frame.world_T_camera.linear() * Vec3((u - in.cx) * d / in.fx, (v - in.cy) * d / in.fy, d);
}

bool outside(const Vec3& q, const Vec3& lo, const Vec3& hi) {
  return (q.array() < lo.array()).any() || (q.array() > hi.array()).any();
}

}  // namespace

std::vector<FusedObstacle> MapDepthFusion::refine(const std::vector<RegionProposal>& proposals,
                                                  const OccupancyMap& map,
                                                  const DynamicRegionCleaner* cleaner,
                                                  const Vec3& camera_position) const {
  std::vector<FusedObstacle> out;
  const double half_res = 0.5 * map.resolution();
  // Half a voxel beyond the outermost voxel centres (their faces), or none.
  const double edge_pad = cfg_.hull_through_centres ? 0.0 : half_res;
  const MapDepthFusionConfig::Voxels voxels = cfg_.voxels;
  const bool trim = cfg_.column_min_fraction > 0.0;
  std::vector<std::uint8_t> marked;
  std::vector<int> label, top, count;
  std::vector<std::uint64_t>
      layers;  // per column: bit k = a voxel in layer lo.z + k (capped at 63)
  std::vector<int> layer_count, max_count;
  for (const RegionProposal& p : proposals) {
    Box3 raw = p.world_box;
    const bool too_wide = raw.size.x() > cfg_.raw_box_width_limit_upper_m &&
                          raw.size.y() > cfg_.raw_box_width_limit_upper_m;
    // Large planar structures (walls) are never people: drop them before touching the map.
    // With split_components they are split first (a person in front of a wall or a tree
    // often shares its u-depth box), and the width limit applies to each part.
    if (too_wide && !cfg_.split_components) continue;
    if (raw.size.z() > cfg_.raw_box_height_limit_upper_m)
      raw.size.z() = cfg_.raw_box_height_clamp_m;

    // Paper: the proposal is enlarged by the inflating factor (per axis). The released code
    // searched a square of side max(width) instead, which lets the proposal of a wall facing
    // the camera take in every obstacle standing in front of it.
    const Vec3 half = 0.5 * cfg_.inflate_coefficient * raw.size;
    const Vec3 search_min(raw.center.x() - half.x(), raw.center.y() - half.y(),
                          cfg_.map_refine_floor_m);
    const Vec3 search_max(raw.center.x() + half.x(), raw.center.y() + half.y(),
                          raw.center.z() + half.z());
    Index3 lo, hi;
    if (!map.indexRange(search_min, search_max, lo, hi)) continue;

    // The footprint columns that hold a voxel of the object (observed, and occupied or cleaned).
    const int w = hi.x() - lo.x() + 1, h = hi.y() - lo.y() + 1;
    marked.assign(static_cast<std::size_t>(w) * h, 0);
    top.assign(static_cast<std::size_t>(w) * h, lo.z());  // highest voxel of each column
    if (trim) {
      count.assign(static_cast<std::size_t>(w) * h, 0);  // voxels of each column
      layers.assign(static_cast<std::size_t>(w) * h, 0);
    }
    bool found = false;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const int li = map.linear(Index3(x, y, z));
          if (voxels != MapDepthFusionConfig::Voxels::Map && !map.hitInLastFrame(li)) continue;
          if (voxels != MapDepthFusionConfig::Voxels::Hit && !map.isOccupiedAt(li) &&
              !(cleaner != nullptr && cleaner->wasCleaned(li)))
            continue;
          const std::size_t ci = static_cast<std::size_t>(y - lo.y()) * w + (x - lo.x());
          marked[ci] = 1;
          top[ci] = z;  // z ascends
          if (trim) {
            ++count[ci];
            layers[ci] |= std::uint64_t{1} << std::min(z - lo.z(), 63);
          }
          found = true;
        }
    if (!found) continue;

    // One part (released: the whole proposal), or one per connected group of columns. A part
    // that reaches the edge of the search region continues outside it: it is a piece of
    // another object (a wall, the person next door), cut by the region. Such parts are
    // dropped when the proposal has other parts, and always in a too-wide proposal (whose
    // parts must also be within the width limit) ...
    const int parts = cfg_.split_components
                          ? labelComponents(marked, w, h, cfg_.component_gap_voxels + 1, label)
                          : 1;
    struct Part {
      double x0{1e300}, x1{-1e300}, y0{1e300}, y1{-1e300};
      int top_z{0}, columns{0};
      bool cut{false};
    };
    std::vector<Part> hulls(static_cast<std::size_t>(parts));
    for (Part& q : hulls) q.top_z = lo.z();
    // The fullest column of each part, for the sparse-column trim.
    if (trim) {
      max_count.assign(static_cast<std::size_t>(parts), 0);
      for (std::size_t i = 0; i < marked.size(); ++i)
        if (marked[i]) {
          int& m = max_count[static_cast<std::size_t>(parts > 1 ? label[i] : 0)];
          m = std::max(m, count[i]);
        }
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (!marked[i]) continue;
        const std::size_t pi = static_cast<std::size_t>(parts > 1 ? label[i] : 0);
        Part& q = hulls[pi];
        // Whether a part is cut by the region's edge counts all of its columns, trimmed or not.
        q.cut = q.cut || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        if (trim && count[i] < cfg_.column_min_fraction * max_count[pi]) continue;
        const Vec3 c = map.voxelCenter(Index3(lo.x() + x, lo.y() + y, lo.z()));
        q.x0 = std::min(q.x0, c.x() - edge_pad);
        q.x1 = std::max(q.x1, c.x() + edge_pad);
        q.y0 = std::min(q.y0, c.y() - edge_pad);
        q.y1 = std::max(q.y1, c.y() + edge_pad);
        q.top_z = std::max(q.top_z, top[i]);
        ++q.columns;
      }
    // The same trim for the top: the highest layer that holds at least column_min_fraction of
    // the fullest layer's columns (in kept columns) is the part's top. Depth noise along rays
    // that rise towards an object's top edge scatters sparse hits into the layer above it.
    if (trim) {
      const int nz = std::min(hi.z() - lo.z() + 1, 64);
      for (int part = 0; part < parts; ++part) {
        Part& q = hulls[static_cast<std::size_t>(part)];
        if (q.columns == 0) continue;
        layer_count.assign(static_cast<std::size_t>(nz), 0);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const std::size_t pi = static_cast<std::size_t>(parts > 1 ? label[i] : 0);
            if (!marked[i] || static_cast<int>(pi) != part ||
                count[i] < cfg_.column_min_fraction * max_count[pi])
              continue;
            for (int k = 0; k < nz; ++k)
              layer_count[static_cast<std::size_t>(k)] += (layers[i] >> k) & 1u;
          }
        const int full = *std::max_element(layer_count.begin(), layer_count.end());
        for (int k = nz - 1; k >= 0; --k)
          if (layer_count[static_cast<std::size_t>(k)] >= cfg_.column_min_fraction * full) {
            q.top_z = std::min(q.top_z, lo.z() + k);
            break;
          }
      }
    }
    // ... except that a proposal of normal width keeps its largest part if all are cut.
    const bool drop_cut = cfg_.split_components && (too_wide || parts > 1);
    int keep_cut = -1;
    if (drop_cut && !too_wide &&
        std::all_of(hulls.begin(), hulls.end(), [](const Part& q) { return q.cut; }))
      keep_cut = static_cast<int>(
          std::max_element(hulls.begin(), hulls.end(),
                           [](const Part& a, const Part& b) { return a.columns < b.columns; }) -
          hulls.begin());
    for (int part = 0; part < parts; ++part) {
      const Part& q = hulls[static_cast<std::size_t>(part)];
      if (drop_cut && q.cut && part != keep_cut) continue;
      double x0 = q.x0, x1 = q.x1, y0 = q.y0, y1 = q.y1;
      const int top_z = q.top_z;
      const double wx = x1 - x0, wy = y1 - y0;
      if (too_wide && wx > cfg_.raw_box_width_limit_upper_m &&
          wy > cfg_.raw_box_width_limit_upper_m)
        continue;
      // The vertical extent: the proposal's (clamped as released), except that with splitting
      // each part reaches from the proposal's bottom (not below the map: the depth-continuity
      // band often takes in floor pixels) to its own highest voxel, unclamped: a person in
      // front of a taller wall is not the wall's height, and a part taller than a person is a
      // structure.
      Box3 vertical = raw;
      if (cfg_.split_components) {
        const double bottom = std::max(p.world_box.min().z(), map.bounds().min().z());
        const double part_top = map.voxelCenter(Index3(lo.x(), lo.y(), top_z)).z() + half_res;
        vertical.center.z() = 0.5 * (bottom + part_top);
        vertical.size.z() = std::max(0.0, part_top - bottom);
      }
      FusedObstacle f;
      f.proposal = p;
      f.box.center.z() = vertical.center.z();
      f.box.size.z() = vertical.size.z();
      squareFootprint(x0, x1, y0, y1, camera_position, f.box);
      out.push_back(f);
    }
  }
  return out;
}

void MapDepthFusion::squareFootprint(double x0, double x1, double y0, double y1,
                                     const Vec3& camera_position, Box3& box) const {
  const double wx = x1 - x0, wy = y1 - y0;
  // "max": the unseen part of an object lies behind its visible surface, so the shorter side
  // grows away from the camera (the centre does not move as other faces come into view).
  // "mean": the released square of the mean extent, on the hull's centre.
  const double sq = cfg_.square_footprint_max ? std::max(wx, wy) : 0.5 * (wx + wy);
  if (cfg_.square_footprint_max) {
    if (camera_position.x() <= 0.5 * (x0 + x1))
      x1 = x0 + sq;
    else
      x0 = x1 - sq;
    if (camera_position.y() <= 0.5 * (y0 + y1))
      y1 = y0 + sq;
    else
      y0 = y1 - sq;
  }
  box.center.head<2>() = Vec2(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  box.size.head<2>() = Vec2(sq, sq);
}

void MapDepthFusion::refineFootprints(std::vector<FusedObstacle>& fused,
                                      const DepthFrame& frame) const {
  if (!cfg_.footprint_from_points) return;
  const CameraIntrinsics& in = frame.intrinsics;
  const Mat3 r = frame.world_T_camera.linear();
  const Vec3 cam = frame.world_T_camera.translation();
  const int step = cfg_.point_skip_px;
  std::vector<double> xs, ys;
  for (FusedObstacle& f : fused) {
    Vec3 lo, hi;
    pointRegion(f.box, lo, hi);
    xs.clear();
    ys.clear();
    // The proposal's pixels, within the image of the region (a part split off a wide
    // proposal covers a small share of it).
    const RegionProposal& p = f.proposal;
    int u0 = std::max(0, p.u_min), u1 = std::min(in.width - 1, p.u_max);
    int v0 = std::max(0, p.v_min), v1 = std::min(in.height - 1, p.v_max);
    double pu0 = 1e300, pu1 = -1e300, pv0 = 1e300, pv1 = -1e300, z0 = 1e300, z1 = -1e300;
    bool in_front = true;
    for (int k = 0; k < 8 && in_front; ++k) {
      const Vec3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                        (k & 4) ? hi.z() : lo.z());
      const Vec3 c = r.transpose() * (corner - cam);
      in_front = c.z() > 1e-3;
      z0 = std::min(z0, c.z());
      z1 = std::max(z1, c.z());
      pu0 = std::min(pu0, in.fx * c.x() / c.z() + in.cx);
      pu1 = std::max(pu1, in.fx * c.x() / c.z() + in.cx);
      pv0 = std::min(pv0, in.fy * c.y() / c.z() + in.cy);
      pv1 = std::max(pv1, in.fy * c.y() / c.z() + in.cy);
    }
    if (in_front) {  // on the proposal's own pixel grid, so the points do not depend on the cut
      const auto first = [step](int start, double from) {
        return from <= start
                   ? start
                   : start + (static_cast<int>(std::ceil(from)) - start + step - 1) / step * step;
      };
      u0 = first(u0, pu0);
      v0 = first(v0, pv0);
      u1 = std::min(u1, static_cast<int>(std::ceil(pu1)));
      v1 = std::min(v1, static_cast<int>(std::ceil(pv1)));
    }
    // Depth (optical z) outside the region's range rejects a pixel before its 3D test; so do
    // invalid depths (zero, NaN, infinite) when the region reaches behind the camera.
    if (!in_front) z0 = std::numeric_limits<double>::min(), z1 = std::numeric_limits<double>::max();
    for (int v = v0; v <= v1; v += step) {
      for (int u = u0; u <= u1; u += step) {
        const double d = frame.at(u, v);
        if (!(d >= z0 && d <= z1)) continue;
        const Vec3 q = pixelPoint(frame, u, v, d);
        if (outside(q, lo, hi)) continue;
        xs.push_back(q.x());
        ys.push_back(q.y());
      }
    }
    if (static_cast<int>(xs.size()) < cfg_.point_min_count) continue;
    // The two quantiles of each axis; the upper one is searched only above the lower one.
    const double t = cfg_.point_trim_fraction;
    const auto extent = [t](std::vector<double>& a, double& lo_q, double& hi_q) {
      const auto rank = [&a](double q) {
        return std::min(a.size() - 1, static_cast<std::size_t>(q * (a.size() - 1) + 0.5));
      };
      twoOrderStatistics(a, rank(t), rank(1.0 - t), lo_q, hi_q);
    };
    double x0, x1, y0, y1;
    extent(xs, x0, x1);
    extent(ys, y0, y1);
    squareFootprint(x0, x1, y0, y1, cam, f.box);
  }
}

void MapDepthFusion::pointRegion(const Box3& b, Vec3& lo, Vec3& hi) const {
  lo = Vec3(b.min().x() - cfg_.point_margin_m, b.min().y() - cfg_.point_margin_m,
            std::max(b.min().z(), cfg_.map_refine_floor_m));
  hi = Vec3(b.max().x() + cfg_.point_margin_m, b.max().y() + cfg_.point_margin_m, b.max().z());
}

std::vector<MapDepthFusion::EdgeRow> MapDepthFusion::edgeRows(const FusedObstacle& f,
                                                              const DepthFrame& frame, int u_from,
                                                              int u_to, int step,
                                                              int gap_px) const {
  const CameraIntrinsics& in = frame.intrinsics;
  Vec3 lo, hi;
  pointRegion(f.box, lo, hi);
  const int v0 = std::max(0, f.proposal.v_min), v1 = std::min(in.height - 1, f.proposal.v_max);
  std::vector<EdgeRow> rows;
  for (int v = v0; v <= v1; v += 4) {
    int edge = -1;
    EdgeRow row;
    for (int u = u_from; u != u_to + step; u += step) {
      const double d = frame.at(u, v);
      if (d > 0.0 && !outside(pixelPoint(frame, u, v, d), lo, hi)) {
        edge = u;
        row.edge_d = d;
      }
    }
    if (edge < 0) continue;
    for (int k = 1; k <= gap_px; ++k) {
      const int u = edge + k * step;
      if (u < 0 || u >= in.width) break;
      const double d = frame.at(u, v);
      if (d > 0.0) {
        row.beyond_d = d;
        break;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

bool MapDepthFusion::uncutEdgeIsSilhouette(const FusedObstacle& f, const DepthFrame& frame,
                                           bool left_cut) const {
  const int w = frame.intrinsics.width;
  // From the cut side inward, across the proposal's columns (it holds the box's pixels).
  const int u_from = left_cut ? 0 : w - 1;
  const int u_to = left_cut ? std::min(w - 1, f.proposal.u_max) : std::max(0, f.proposal.u_min);
  const auto rows = edgeRows(f, frame, u_from, u_to, left_cut ? 1 : -1, cfg_.side_cut_edge_gap_px);
  // Nothing valid beyond the edge is open space behind it.
  const auto edges = std::count_if(rows.begin(), rows.end(), [&](const EdgeRow& r) {
    return r.beyond_d <= 0.0 || r.beyond_d >= r.edge_d + cfg_.side_cut_edge_jump_m;
  });
  return !rows.empty() && 2 * static_cast<std::size_t>(edges) >= rows.size();
}

bool MapDepthFusion::sideIsOccluded(const FusedObstacle& f, const DepthFrame& frame,
                                    bool left) const {
  const int w = frame.intrinsics.width;
  // From the far side outward across the proposal's columns: the last pixel of the box met is
  // its outermost one on this side (nothing valid beyond it, or the image's side: no occluder).
  const int u_from = std::clamp(left ? f.proposal.u_max : f.proposal.u_min, 0, w - 1);
  const int u_to = std::clamp(left ? f.proposal.u_min : f.proposal.u_max, 0, w - 1);
  const auto rows =
      edgeRows(f, frame, u_from, u_to, left ? -1 : 1, MapDepthFusionConfig::kOccluderGapPx);
  const auto occluded = std::count_if(rows.begin(), rows.end(), [&](const EdgeRow& r) {
    return r.beyond_d > 0.0 && r.beyond_d <= r.edge_d - cfg_.occluder_jump_m;
  });
  return !rows.empty() && 2 * static_cast<std::size_t>(occluded) >= rows.size();
}

void MapDepthFusion::markOccludedSides(std::vector<FusedObstacle>& fused,
                                       const DepthFrame& frame) const {
  if (cfg_.occluder_jump_m <= 0.0) return;
  for (FusedObstacle& f : fused) {
    f.occluded_left = sideIsOccluded(f, frame, true);
    f.occluded_right = sideIsOccluded(f, frame, false);
  }
}

void MapDepthFusion::completeSideCuts(std::vector<FusedObstacle>& fused,
                                      const DepthFrame& frame) const {
  const double w = cfg_.side_cut_width_m;
  if (w <= 0.0) return;
  const Mat3 r = frame.world_T_camera.linear();
  // The image's right (optical x) and the view (optical z), level: the footprint is grown in
  // this frame, then boxed in the world's axes again.
  Vec2 right(r(0, 0), r(1, 0)), ahead(r(0, 2), r(1, 2));
  if (right.norm() < 1e-6 || ahead.norm() < 1e-6) return;
  right.normalize();
  ahead = (ahead - ahead.dot(right) * right).normalized();
  const CameraIntrinsics& in = frame.intrinsics;
  const Iso3 camera_T_world = frame.world_T_camera.inverse();
  const double m = cfg_.side_cut_margin_px, last_u = in.width - 1;
  for (FusedObstacle& f : fused) {
    Box3& b = f.box;
    // Where the box's own footprint (not its proposal's, which may hold other parts) lies in
    // the image's row, at its centre height.
    constexpr double kFar = std::numeric_limits<double>::infinity();
    double u_min = kFar, u_max = -kFar;
    for (const double dx : {-0.5, 0.5})
      for (const double dy : {-0.5, 0.5}) {
        const Vec3 q = camera_T_world * Vec3(b.center.x() + dx * b.size.x(),
                                             b.center.y() + dy * b.size.y(), b.center.z());
        const double u =
            q.z() > 1e-6 ? in.cx + in.fx * q.x() / q.z() : (q.x() < 0.0 ? -kFar : kFar);
        u_min = std::min(u_min, u);
        u_max = std::max(u_max, u);
      }
    const bool left_cut = u_min < m, right_cut = last_u - u_max < m;
    if (left_cut == right_cut) continue;
    if (cfg_.side_cut_edge_jump_m > 0.0 && !uncutEdgeIsSilhouette(f, frame, left_cut)) continue;
    if (cfg_.side_cut_moved_in_fraction > 0.0 &&
        f.movedInFraction() < cfg_.side_cut_moved_in_fraction)
      continue;
    const Vec2 c = b.center.head<2>(), h = 0.5 * b.size.head<2>();
    // The footprint's extents along the row and along the view.
    const double hr = std::abs(right.x()) * h.x() + std::abs(right.y()) * h.y();
    const double ha = std::abs(ahead.x()) * h.x() + std::abs(ahead.y()) * h.y();
    double r0 = c.dot(right) - hr, r1 = c.dot(right) + hr;
    double a0 = c.dot(ahead) - ha, a1 = c.dot(ahead) + ha;
    if (r1 - r0 >= w) continue;
    (left_cut ? r0 : r1) = left_cut ? r1 - w : r0 + w;  // past the cut edge
    a1 = std::max(a1, a0 + w);                          // away from the camera
    Vec2 lo = Vec2::Constant(kFar), hi = -lo;
    for (const double u : {r0, r1})
      for (const double v : {a0, a1}) {
        const Vec2 p = u * right + v * ahead;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    b.center.head<2>() = 0.5 * (lo + hi);
    b.size.head<2>() = hi - lo;
  }
}

void MapDepthFusion::measureMovedIn(std::vector<FusedObstacle>& fused, const OccupancyMap& map,
                                    const Vec3& camera_position, double time_s) const {
  if (cfg_.moved_in_window_s <= 0.0) return;
  const double since = time_s - cfg_.moved_in_window_s;
  for (FusedObstacle& f : fused) {
    f.hit_voxels = f.moved_in_voxels = 0;
    if ((f.box.center - camera_position).head<2>().norm() > cfg_.moved_in_max_range_m) continue;
    Index3 lo, hi;
    if (!map.indexRange(f.box.min(), f.box.max(), lo, hi)) continue;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const int li = map.linear(Index3(x, y, z));
          if (!map.hitInLastFrame(li)) continue;
          ++f.hit_voxels;
          if (map.lastFreeTime(li) >= since) ++f.moved_in_voxels;
        }
  }
}

}  // namespace vigo
