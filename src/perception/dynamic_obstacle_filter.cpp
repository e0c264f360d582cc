#include "perception/dynamic_obstacle_filter.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace vigo {

DynamicObstacleFilterConfig DynamicObstacleFilterConfig::fromConfig(const ConfigNode& node) {
  DynamicObstacleFilterConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"velocity_threshold_mps",
                   "continuity_thresh",
                   "continuity_filter_history_size",
                   "continuity_filter_interval",
                   "vote_history_size",
                   "dynamic_thresh",
                   "static_thresh",
                   "min_votes_dynamic",
                   "provisional_votes",
                   "provisional_ignores_border",
                   "provisional_hold_votes",
                   "edge_consistency_thresh",
                   "edge_consistency_frames",
                   "edge_consistency_min_frames",
                   "size_ratio_lower",
                   "size_ratio_upper",
                   "fused_box_width_limit_lower_m",
                   "fused_box_width_limit_upper_m",
                   "height_limit_lower_m",
                   "height_limit_upper_m",
                   "lowest_point_limit_m",
                   "image_border_px",
                   "view_cut_margin_px",
                   "view_cut_sides",
                   "moved_in_min_fraction",
                   "moved_in_relief"});
  c.image_border_px = node.getIntInRange("image_border_px", 0, 10000, c.image_border_px);
  c.view_cut_margin_px = node.getIntInRange("view_cut_margin_px", 0, 10000, c.view_cut_margin_px);
  c.view_cut_sides = node.getBool("view_cut_sides", c.view_cut_sides);
  c.moved_in_min_fraction =
      node.getInRange("moved_in_min_fraction", 0.0, 1.0, c.moved_in_min_fraction);
  if (node.has("moved_in_relief")) {
    const std::string s = node.getString("moved_in_relief");
    if (s == "sides")
      c.moved_in_relief = MovedInRelief::Sides;
    else if (s == "shape")
      c.moved_in_relief = MovedInRelief::Shape;
    else
      node.at("moved_in_relief").fail("expected 'sides' or 'shape', got '" + s + "'");
  }
  c.velocity_threshold_mps =
      node.getNonNegative("velocity_threshold_mps", c.velocity_threshold_mps);
  c.continuity_thresh = node.getInRange("continuity_thresh", -1.0, 1.0, c.continuity_thresh);
  c.continuity_filter_history_size = node.getIntInRange("continuity_filter_history_size", 2, 10000,
                                                        c.continuity_filter_history_size);
  c.continuity_filter_interval =
      node.getIntInRange("continuity_filter_interval", 1, 10000, c.continuity_filter_interval);
  if (c.continuity_filter_interval + 2 > c.continuity_filter_history_size)
    node.fail("continuity_filter_history_size must exceed continuity_filter_interval + 1");
  c.vote_history_size = node.getIntInRange("vote_history_size", 1, 10000, c.vote_history_size);
  c.dynamic_thresh = node.getIntInRange("dynamic_thresh", 0, c.vote_history_size, c.dynamic_thresh);
  c.static_thresh = node.getIntInRange("static_thresh", 0, c.vote_history_size, c.static_thresh);
  c.min_votes_dynamic =
      node.getIntInRange("min_votes_dynamic", 1, c.vote_history_size, c.min_votes_dynamic);
  c.provisional_votes =
      node.getIntInRange("provisional_votes", 0, c.vote_history_size, c.provisional_votes);
  c.provisional_ignores_border =
      node.getBool("provisional_ignores_border", c.provisional_ignores_border);
  c.provisional_hold_votes = node.getIntInRange("provisional_hold_votes", 0, c.vote_history_size,
                                                c.provisional_hold_votes);
  c.edge_consistency_thresh =
      node.getInRange("edge_consistency_thresh", 0.0, 1.0, c.edge_consistency_thresh);
  c.edge_consistency_frames =
      node.getIntInRange("edge_consistency_frames", 1, 10000, c.edge_consistency_frames);
  c.edge_consistency_min_frames = node.getIntInRange(
      "edge_consistency_min_frames", 1, c.edge_consistency_frames, c.edge_consistency_min_frames);
  c.size_ratio_lower = node.getNonNegative("size_ratio_lower", c.size_ratio_lower);
  c.size_ratio_upper = node.getNonNegative("size_ratio_upper", c.size_ratio_upper);
  c.fused_box_width_limit_lower_m =
      node.getNonNegative("fused_box_width_limit_lower_m", c.fused_box_width_limit_lower_m);
  c.fused_box_width_limit_upper_m =
      node.getNonNegative("fused_box_width_limit_upper_m", c.fused_box_width_limit_upper_m);
  c.height_limit_lower_m = node.getNonNegative("height_limit_lower_m", c.height_limit_lower_m);
  c.height_limit_upper_m = node.getNonNegative("height_limit_upper_m", c.height_limit_upper_m);
  c.lowest_point_limit_m = node.getDouble("lowest_point_limit_m", c.lowest_point_limit_m);
  return c;
}

// The paper filters "using the history of object velocities"; we use the measured (unfiltered)
// box centres, because the Kalman-filtered ones turn a static object's jitter into a smooth,
// continuous drift (the released code used the filtered box corner).
double DynamicObstacleFilter::continuity(const std::deque<Vec2>& centers) const {
  const int n = cfg_.continuity_filter_history_size, k = cfg_.continuity_filter_interval;
  if (static_cast<int>(centers.size()) < n) return cfg_.continuity_thresh;
  const int base = static_cast<int>(centers.size()) - n;
  double sum = 0.0;
  int count = 0;
  for (int j = k; j + 1 < n; ++j) {
    const Vec2 a = centers[base + j] - centers[base + j - k];
    const Vec2 b = centers[base + j + 1] - centers[base + j + 1 - k];
    const double na = a.norm(), nb = b.norm();
    // No displacement is no evidence of motion.
    sum += (na > 1e-9 && nb > 1e-9) ? a.dot(b) / (na * nb) : 0.0;
    ++count;
  }
  return count > 0 ? sum / count : cfg_.continuity_thresh;
}

bool DynamicObstacleFilter::isPersonShaped(const Box3& box, const ViewCut& cut) const {
  const int m = cfg_.view_cut_margin_px;
  // A hidden part can only add to what is seen: a cut height is a lower bound.
  const bool cut_bottom = cut.bottom < m, cut_height = cut.top < m || cut_bottom;
  const bool side_relief =
      cfg_.view_cut_sides ||
      (cfg_.moved_in_relief == DynamicObstacleFilterConfig::MovedInRelief::Sides && movedIn(cut));
  const bool cut_width =
      (side_relief && std::min(cut.left, cut.right) < m) || cut.occluded_left || cut.occluded_right;
  const double wx = box.size.x(), wy = box.size.y(), h = box.size.z();
  if ((!cut_height && h < cfg_.height_limit_lower_m) || h > cfg_.height_limit_upper_m) return false;
  const double rx = wx / h, ry = wy / h;
  const auto ratio_fails = [&](double r) {
    return (!cut_width && r < cfg_.size_ratio_lower) || (!cut_height && r > cfg_.size_ratio_upper);
  };
  if (ratio_fails(rx) || ratio_fails(ry)) return false;
  if (!cut_width && wx < cfg_.fused_box_width_limit_lower_m &&
      wy < cfg_.fused_box_width_limit_lower_m)
    return false;
  if (wx > cfg_.fused_box_width_limit_upper_m && wy > cfg_.fused_box_width_limit_upper_m)
    return false;
  return cut_bottom || box.center.z() - 0.5 * h <= cfg_.lowest_point_limit_m;
}

double DynamicObstacleFilter::edgeConsistency(const std::deque<Box3>& boxes) const {
  const int k = std::min(cfg_.edge_consistency_frames, static_cast<int>(boxes.size()) - 1);
  if (k < cfg_.edge_consistency_min_frames) return 1.0;
  const Box3& a = boxes[boxes.size() - 1 - static_cast<std::size_t>(k)];
  const Box3& b = boxes.back();
  Vec2 shared = Vec2::Zero(), centre = Vec2::Zero();
  for (int i = 0; i < 2; ++i) {
    const double d_lo = b.min()[i] - a.min()[i], d_hi = b.max()[i] - a.max()[i];
    centre[i] = 0.5 * (d_lo + d_hi);
    if (d_lo * d_hi > 0.0) shared[i] = d_lo > 0.0 ? std::min(d_lo, d_hi) : std::max(d_lo, d_hi);
  }
  const double c = centre.norm();
  return c > 1e-9 ? std::min(1.0, shared.norm() / c) : 0.0;
}

void DynamicObstacleFilter::classify(double mean_speed_mps, const std::deque<Vec2>& centers,
                                     const Box3& box, DynamicVoteState& s,
                                     const std::deque<Box3>* measured_boxes,
                                     const ViewCut& cut) const {
  const bool edges_ok = cfg_.edge_consistency_thresh <= 0.0 || measured_boxes == nullptr ||
                        edgeConsistency(*measured_boxes) >= cfg_.edge_consistency_thresh;
  const bool shape_ok =
      (cfg_.moved_in_relief == DynamicObstacleFilterConfig::MovedInRelief::Shape && movedIn(cut)) ||
      isPersonShaped(box, cut);
  const bool moving = mean_speed_mps > cfg_.velocity_threshold_mps &&
                      continuity(centers) >= cfg_.continuity_thresh && shape_ok && edges_ok;
  const bool vote = s.force_dynamic || (!atImageBorder(cut) && moving);
  s.votes.push_back(vote ? 1 : 0);
  while (static_cast<int>(s.votes.size()) > cfg_.vote_history_size) s.votes.pop_front();
  const int sum = std::accumulate(s.votes.begin(), s.votes.end(), 0);
  if (static_cast<int>(s.votes.size()) == cfg_.vote_history_size && sum == cfg_.vote_history_size)
    s.force_dynamic = true;
  if (!s.force_dynamic && static_cast<int>(s.votes.size()) < cfg_.min_votes_dynamic)
    s.dynamic = false;
  else if (s.force_dynamic || sum >= cfg_.dynamic_thresh)
    s.dynamic = true;
  else if (sum <= cfg_.static_thresh)
    s.dynamic = false;
  else
    s.dynamic = vote;
  const int k = cfg_.provisional_votes;
  if (k == 0) return;
  const int hold = cfg_.provisional_hold_votes;
  if (cfg_.provisional_ignores_border) {
    s.loose_votes.push_back(vote || moving ? 1 : 0);
    while (static_cast<int>(s.loose_votes.size()) > std::max(k, hold)) s.loose_votes.pop_front();
  }
  const std::deque<int>& recent = cfg_.provisional_ignores_border ? s.loose_votes : s.votes;
  const int n = static_cast<int>(recent.size());
  const auto is_moving = [](int v) { return v == 1; };
  const bool reported = n >= k && std::all_of(recent.end() - k, recent.end(), is_moving);
  const bool held = hold > 0 && s.provisional &&
                    std::any_of(recent.end() - std::min(n, hold), recent.end(), is_moving);
  s.provisional = !s.dynamic && (reported || held);
}

}  // namespace vigo
