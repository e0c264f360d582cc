#include "perception/dynamic_obstacle_tracker.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace vigo {

DynamicObstacleTrackerConfig DynamicObstacleTrackerConfig::fromConfig(const ConfigNode& node) {
  DynamicObstacleTrackerConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"timestep_s",
                   "overlap_threshold",
                   "match_distance_m",
                   "kf_e_p",
                   "kf_e_q",
                   "kf_e_r",
                   "avg_velocity_history_size",
                   "velocity_window",
                   "turn_window",
                   "turn_gate_mps",
                   "turn_frames",
                   "history_size",
                   "box_history_size",
                   "max_missed_frames",
                   "reacquire_s",
                   "reacquire_speed_mps",
                   "provisional_segment_slope",
                   "vote_slope_frames",
                   "restart_slope_frames",
                   "report_largest_size",
                   "sticky_report",
                   "ground_thickness_m",
                   "latency_compensation_s",
                   "surface_offset_m",
                   "surface_offset_per_m2",
                   "change_frames",
                   "change_gate_mps",
                   "change_offset_ratio",
                   "change_base_frames",
                   "change_min_base_frames",
                   "change_time_min_frames",
                   "change_time_max_frames",
                   "size_tolerance_m",
                   "size_window"});
  c.timestep_s = node.getPositive("timestep_s", c.timestep_s);
  c.overlap_threshold = node.getInRange("overlap_threshold", 0.0, 1.0, c.overlap_threshold);
  c.match_distance_m = node.getNonNegative("match_distance_m", c.match_distance_m);
  c.kf_e_p = node.getPositive("kf_e_p", c.kf_e_p);
  c.kf_e_q = node.getPositive("kf_e_q", c.kf_e_q);
  c.kf_e_r = node.getPositive("kf_e_r", c.kf_e_r);
  c.avg_velocity_history_size =
      node.getIntInRange("avg_velocity_history_size", 1, 10000, c.avg_velocity_history_size);
  c.velocity_window = node.getIntInRange("velocity_window", 1, 1000, c.velocity_window);
  c.history_size = node.getIntInRange("history_size", 1, 10000, c.history_size);
  c.turn_window = node.getIntInRange("turn_window", 0, c.history_size, c.turn_window);
  if (c.turn_window == 1) node.at("turn_window").fail("expected 0 (off) or at least 2");
  c.turn_gate_mps = node.getPositive("turn_gate_mps", c.turn_gate_mps);
  c.turn_frames = node.getIntInRange("turn_frames", 1, 10000, c.turn_frames);
  if (c.velocity_window > c.history_size + 1)
    node.fail("velocity_window must not exceed history_size + 1");
  c.box_history_size = node.getIntInRange("box_history_size", 1, 100000, c.box_history_size);
  c.max_missed_frames = node.getIntInRange("max_missed_frames", 0, 1000, c.max_missed_frames);
  c.reacquire_s = node.getNonNegative("reacquire_s", c.reacquire_s);
  c.reacquire_speed_mps = node.getNonNegative("reacquire_speed_mps", c.reacquire_speed_mps);
  c.provisional_segment_slope =
      node.getBool("provisional_segment_slope", c.provisional_segment_slope);
  c.vote_slope_frames =
      node.getIntInRange("vote_slope_frames", 0, c.history_size, c.vote_slope_frames);
  if (c.vote_slope_frames == 1) node.at("vote_slope_frames").fail("expected 0 (off) or at least 2");
  c.restart_slope_frames =
      node.getIntInRange("restart_slope_frames", 0, c.history_size, c.restart_slope_frames);
  if (c.restart_slope_frames == 1)
    node.at("restart_slope_frames").fail("expected 0 (off) or at least 2");
  c.report_largest_size = node.getBool("report_largest_size", c.report_largest_size);
  c.sticky_report = node.getBool("sticky_report", c.sticky_report);
  c.ground_thickness_m = node.getDouble("ground_thickness_m", c.ground_thickness_m);
  c.latency_compensation_s =
      node.getNonNegative("latency_compensation_s", c.latency_compensation_s);
  c.surface_offset_m = node.getNonNegative("surface_offset_m", c.surface_offset_m);
  c.surface_offset_per_m2 = node.getNonNegative("surface_offset_per_m2", c.surface_offset_per_m2);
  c.change_frames = node.getIntInRange("change_frames", 0, c.history_size, c.change_frames);
  if (c.change_frames == 1) node.at("change_frames").fail("expected 0 (off) or at least 2");
  c.change_gate_mps = node.getPositive("change_gate_mps", c.change_gate_mps);
  c.change_offset_ratio = node.getNonNegative("change_offset_ratio", c.change_offset_ratio);
  c.change_base_frames =
      node.getIntInRange("change_base_frames", 2, c.history_size, c.change_base_frames);
  c.change_min_base_frames = node.getIntInRange("change_min_base_frames", 2, c.change_base_frames,
                                                c.change_min_base_frames);
  c.change_time_min_frames = node.getDouble("change_time_min_frames", c.change_time_min_frames);
  c.change_time_max_frames = node.getDouble("change_time_max_frames", c.change_time_max_frames);
  if (c.change_time_max_frames < c.change_time_min_frames)
    node.at("change_time_max_frames").fail("expected at least change_time_min_frames");
  if (c.change_frames > 0 && c.change_base_frames + c.change_frames > c.history_size)
    node.fail("change_base_frames + change_frames must not exceed history_size");
  c.size_tolerance_m = node.getNonNegative("size_tolerance_m", c.size_tolerance_m);
  c.size_window = node.getIntInRange("size_window", 0, c.history_size - 1, c.size_window);
  return c;
}

DynamicObstacleTracker::DynamicObstacleTracker(const DynamicObstacleTrackerConfig& tracker_config,
                                               const DynamicObstacleFilterConfig& filter_config)
    : cfg_(tracker_config), filter_(filter_config) {}

// Overlapping footprints (both overlap ratios above the threshold) or close centres. Paper
// fix: the released code multiplied the y-overlap by itself in the second ratio; we use x*y.
bool DynamicObstacleTracker::associates(const Box3& a, const Box3& b) const {
  const Vec2 d = (a.center - b.center).head<2>();
  if (d.norm() < cfg_.match_distance_m) return true;
  const double ox = std::min(a.max().x(), b.max().x()) - std::max(a.min().x(), b.min().x());
  const double oy = std::min(a.max().y(), b.max().y()) - std::max(a.min().y(), b.min().y());
  if (ox <= 0.0 || oy <= 0.0) return false;
  const double overlap = ox * oy;
  const double area_a = a.size.x() * a.size.y(), area_b = b.size.x() * b.size.y();
  return area_a > 0.0 && area_b > 0.0 && overlap / area_a > cfg_.overlap_threshold &&
         overlap / area_b > cfg_.overlap_threshold;
}

namespace {

// Least-squares slope of points against their times, accumulated one point at a time (zero if
// fewer than two points or all at one time).
struct SlopeFit {
  int n{0};
  double st{0.0}, stt{0.0};
  Vec2 sp{Vec2::Zero()}, stp{Vec2::Zero()};
  void add(double t, const Vec2& p) {
    ++n;
    st += t;
    stt += t * t;
    sp += p;
    stp += t * p;
  }
  Vec2 slope() const {
    const double den = n * stt - st * st;
    if (n < 2 || den <= 1e-12) return Vec2::Zero();
    return (n * stp - st * sp) / den;
  }
};

// Slope of the last `last` stored centres, on times relative to the first of them (better
// conditioned).
Vec2 recentSlope(const Track& t, int last) {
  const int size = static_cast<int>(t.centers.size());
  const int first = std::max(0, size - last);
  SlopeFit fit;
  for (int i = first; i < size; ++i)
    fit.add(t.center_times[i] - t.center_times[first], t.centers[i]);
  return fit.slope();
}

// Slope of the new centre and the last `window - 1` stored ones.
Vec2 windowVelocity(const Track& t, const Vec2& c, double time_s, int window) {
  const int size = static_cast<int>(t.centers.size());
  SlopeFit fit;
  fit.add(time_s, c);
  for (int i = size - std::min(window - 1, size); i < size; ++i)
    fit.add(t.center_times[i], t.centers[i]);
  return fit.slope();
}

double median(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2 == 1) return v[m];
  return 0.5 * (v[m] + *std::max_element(v.begin(), v.begin() + m));
}

// Median footprint size (x, y) of measured boxes [first, last).
Vec2 medianSize(const std::deque<Box3>& boxes, int first, int last) {
  std::vector<double> x, y;
  for (int i = first; i < last; ++i) {
    x.push_back(boxes[i].size.x());
    y.push_back(boxes[i].size.y());
  }
  return Vec2(median(std::move(x)), median(std::move(y)));
}

bool sizeWithin(const Box3& b, const Vec2& size, double tolerance) {
  return std::abs(b.size.x() - size.x()) <= tolerance &&
         std::abs(b.size.y() - size.y()) <= tolerance;
}

}  // namespace

void DynamicObstacleTracker::seedVelocity(Track& t, const Vec2& v) const {
  t.kf.setVelocity(v.x(), v.y());
  for (Vec2& h : t.velocities) h = v;
  t.mean_velocity = v;
  t.turn_count = 0;
}

void DynamicObstacleTracker::restartVelocity(Track& t, const Vec2& v) const {
  seedVelocity(t, v);
  ++t.restarts;
  t.since_restart = 0;
}

bool DynamicObstacleTracker::detectChange(const Track& t, Vec2* velocity) const {
  const int k = cfg_.change_frames;
  const int size = static_cast<int>(t.centers.size());
  const int segment = std::min(size, t.segment_frames);
  if (k < 2 || segment < cfg_.change_min_base_frames + k) return false;
  const int last_base = size - k;  // one past the last fitted centre
  const int first_base = std::max(size - segment, last_base - cfg_.change_base_frames);
  // The line through the segment's fitted centres.
  const double t0 = t.center_times[first_base];
  SlopeFit fit;
  for (int i = first_base; i < last_base; ++i) fit.add(t.center_times[i] - t0, t.centers[i]);
  const Vec2 mean = fit.sp / fit.n;
  const double mean_t = fit.st / fit.n;
  const Vec2 slope = fit.slope();
  const auto line = [&](double time_s) { return Vec2(mean + slope * (time_s - t0 - mean_t)); };
  // Residuals of the last k centres, r_j = a + b j.
  std::vector<Vec2> r;
  for (int i = last_base; i < size; ++i) r.push_back(t.centers[i] - line(t.center_times[i]));
  const double jm = 0.5 * (k + 1);
  double den = 0.0;
  Vec2 b = Vec2::Zero(), rm = Vec2::Zero();
  for (int j = 1; j <= k; ++j) {
    den += (j - jm) * (j - jm);
    b += (j - jm) * r[j - 1];
    rm += r[j - 1];
  }
  b /= den;
  const Vec2 a = rm / k - b * jm;
  const double step = (t.center_times[size - 1] - t.center_times[last_base - 1]) / k;
  if (step <= 0.0 || b.norm() / step <= cfg_.change_gate_mps) return false;
  // The residuals grow from zero at frame j0 = -a.b / |b|^2 (after the last fitted centre),
  // along b: the change happened then.
  const Vec2 dir = b.normalized();
  const double j0 = -a.dot(dir) / b.norm();
  const double across = std::abs(a.x() * dir.y() - a.y() * dir.x());
  if (j0 < cfg_.change_time_min_frames || j0 > cfg_.change_time_max_frames ||
      across >= cfg_.change_offset_ratio * b.norm())
    return false;
  for (int j = 1; j < k; ++j)
    if (r[j].dot(dir) <= r[j - 1].dot(dir)) return false;
  // The footprint is steady: a change of its size moves the centre without a turn (tested
  // last, as the costliest; measured_boxes runs parallel to centers).
  const Vec2 ref = medianSize(t.measured_boxes, size - segment, size - k);
  for (int i = size - k - 1; i < size; ++i)
    if (!sizeWithin(t.measured_boxes[i], ref, cfg_.size_tolerance_m)) return false;
  // The new velocity: the slope of the last k centres through the knot, the fitted line's
  // point at the change time.
  const double tk = t.center_times[last_base - 1] + j0 * step;
  const Vec2 knot = line(tk);
  Vec2 num = Vec2::Zero();
  double d2 = 0.0;
  for (int i = last_base; i < size; ++i) {
    const double dt = t.center_times[i] - tk;
    num += dt * (t.centers[i] - knot);
    d2 += dt * dt;
  }
  if (d2 <= 1e-12) return false;
  *velocity = num / d2;
  return true;
}

// The last measured footprint's size differs from the median of the size_window before it.
bool DynamicObstacleTracker::sizeJumped(const Track& t) const {
  const int mb = static_cast<int>(t.measured_boxes.size());
  const int previous = std::min(mb - 1, cfg_.size_window);
  if (cfg_.size_window <= 0 || previous < 4) return false;
  const Vec2 ref = medianSize(t.measured_boxes, mb - 1 - previous, mb - 1);
  return !sizeWithin(t.measured_boxes.back(), ref, cfg_.size_tolerance_m);
}

void DynamicObstacleTracker::push(Track& t, const Box3& measured, double time_s,
                                  const Vec2& offset) {
  t.centers.push_back(measured.center.head<2>());
  t.center_times.push_back(time_s);
  while (static_cast<int>(t.centers.size()) > cfg_.history_size) {
    t.centers.pop_front();
    t.center_times.pop_front();
  }
  t.velocities.push_back(t.kf.state().tail<2>());
  while (static_cast<int>(t.velocities.size()) > cfg_.avg_velocity_history_size)
    t.velocities.pop_front();
  Vec2 sum = Vec2::Zero();
  for (const Vec2& v : t.velocities) sum += v;
  t.mean_velocity = sum / static_cast<double>(t.velocities.size());
  t.measured_boxes.push_back(measured);
  while (static_cast<int>(t.measured_boxes.size()) > cfg_.history_size)
    t.measured_boxes.pop_front();
  // The region cleaner clears where the voxels were made: the depth points, before the
  // surface offset moved the centre behind them.
  Box3 seen = t.box;
  seen.center.head<2>() -= offset;
  t.box_history.push_back(seen);
  while (static_cast<int>(t.box_history.size()) > cfg_.box_history_size) t.box_history.pop_front();
}

void DynamicObstacleTracker::update(const std::vector<Box3>& measured_boxes, double time_s,
                                    const Vec3& camera_position, const std::vector<ViewCut>* cuts) {
  camera_xy_ = camera_position.head<2>();
  // The near-side bias: each measured centre moves away from the camera by the offset at its
  // distance.
  std::vector<Box3> boxes = measured_boxes;
  std::vector<Vec2> offsets(boxes.size(), Vec2::Zero());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Vec2 ray = boxes[i].center.head<2>() - camera_xy_;
    const double d = ray.norm();
    if (d > 1e-9)
      offsets[i] = (cfg_.surface_offset_m + cfg_.surface_offset_per_m2 * d * d) / d * ray;
    boxes[i].center.head<2>() += offsets[i];
  }
  double dt = cfg_.timestep_s;
  if (have_time_ && time_s - last_time_s_ > 0.0) dt = time_s - last_time_s_;
  have_time_ = true;
  last_time_s_ = time_s;

  // Candidate pairs, nearest first; each track and each box is used at most once (the
  // released code let several boxes pick the same previous box).
  std::vector<std::tuple<double, int, int>> pairs;
  for (int ti = 0; ti < static_cast<int>(tracks_.size()); ++ti)
    for (int bi = 0; bi < static_cast<int>(boxes.size()); ++bi)
      if (associates(tracks_[ti].box, boxes[bi]))
        pairs.emplace_back((tracks_[ti].box.center - boxes[bi].center).head<2>().norm(), ti, bi);
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> box_of_track(tracks_.size(), -1);
  std::vector<bool> box_used(boxes.size(), false);
  for (const auto& [d, ti, bi] : pairs) {
    if (box_of_track[ti] >= 0 || box_used[bi]) continue;
    box_of_track[ti] = bi;
    box_used[bi] = true;
  }

  std::vector<Track> kept;
  kept.reserve(tracks_.size() + boxes.size());
  std::erase_if(lost_,
                [&](const Track& t) { return time_s - t.center_times.back() > cfg_.reacquire_s; });
  // Where the view cuts each box (none given: every box inside the view).
  const std::vector<ViewCut> inside(cuts != nullptr ? 0 : boxes.size());
  const std::vector<ViewCut>& cut_of = cuts != nullptr ? *cuts : inside;
  for (int ti = 0; ti < static_cast<int>(tracks_.size()); ++ti) {
    Track& t = tracks_[ti];
    const Vec2 prev = t.kf.state().head<2>();
    t.kf.predict(dt);
    const int bi = box_of_track[ti];
    if (bi < 0) {
      if (++t.missed > cfg_.max_missed_frames) {  // track death
        if (cfg_.reacquire_s > 0.0 && (t.vote.dynamic || t.vote.provisional)) {
          t.lost_s = time_s;
          lost_.push_back(std::move(t));
        }
        continue;
      }
      t.box.center.head<2>() = t.kf.state().head<2>();
      kept.push_back(std::move(t));
      continue;
    }
    updateMatched(t, boxes[bi], time_s, dt, prev, offsets[bi], cut_of[bi]);
    kept.push_back(std::move(t));
  }
  if (!lost_.empty()) reacquire(boxes, time_s, offsets, cut_of, box_used, kept);
  // Track birth: new tracks start at rest.
  for (int bi = 0; bi < static_cast<int>(boxes.size()); ++bi) {
    if (box_used[bi]) continue;
    Track t;
    t.id = next_id_++;
    ConstantVelocityKalmanFilter::Vec4 s;
    s << boxes[bi].center.x(), boxes[bi].center.y(), 0.0, 0.0;
    t.kf.init(s, cfg_.kf_e_p, cfg_.kf_e_q, cfg_.kf_e_r);
    t.box = boxes[bi];
    t.age = 1;
    push(t, boxes[bi], time_s, offsets[bi]);
    kept.push_back(std::move(t));
  }
  tracks_ = std::move(kept);
}

void DynamicObstacleTracker::reacquire(const std::vector<Box3>& boxes, double time_s,
                                       const std::vector<Vec2>& offsets,
                                       const std::vector<ViewCut>& cuts,
                                       std::vector<bool>& box_used, std::vector<Track>& kept) {
  // Candidate pairs, nearest first, each lost track and each box used at most once.
  std::vector<std::tuple<double, int, int>> pairs;
  for (int li = 0; li < static_cast<int>(lost_.size()); ++li) {
    const Track& t = lost_[li];
    if (t.lost_s >= time_s) continue;  // died in this frame: no box was near it
    const double unseen_s = time_s - t.center_times.back();
    const Vec2 walked = t.centers.back() + unseen_s * t.reported_velocity;
    const double gate = cfg_.match_distance_m + cfg_.reacquire_speed_mps * unseen_s;
    for (int bi = 0; bi < static_cast<int>(boxes.size()); ++bi) {
      if (box_used[bi]) continue;
      const double d = (boxes[bi].center.head<2>() - walked).norm();
      if (d <= gate && filter_.isPersonShaped(boxes[bi], cuts[bi])) pairs.emplace_back(d, li, bi);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> resumed(lost_.size(), false);
  for (const auto& [d, li, bi] : pairs) {
    if (resumed[li] || box_used[bi]) continue;
    resumed[li] = true;
    box_used[bi] = true;
    Track& t = lost_[li];
    // The filter was predicted up to the frame the track died in; it coasts on from there.
    const double dt = time_s - t.lost_s;
    const Vec2 prev = t.kf.state().head<2>();
    t.kf.predict(dt);
    ++t.reacquired;
    updateMatched(t, boxes[bi], time_s, dt, prev, offsets[bi], cuts[bi]);
    kept.push_back(std::move(t));
  }
  for (int li = static_cast<int>(lost_.size()) - 1; li >= 0; --li)
    if (resumed[li]) lost_.erase(lost_.begin() + li);
}

void DynamicObstacleTracker::updateMatched(Track& t, const Box3& m, double time_s, double dt,
                                           const Vec2& prev, const Vec2& offset,
                                           const ViewCut& cut) {
  // Velocity observation: displacement from the previous filtered position over dt
  // (released), or the slope of the recent measured centres.
  Vec2 vel((m.center.x() - prev.x()) / dt, (m.center.y() - prev.y()) / dt);
  if (cfg_.velocity_window > 1 && !t.centers.empty())
    vel = windowVelocity(t, m.center.head<2>(), time_s, cfg_.velocity_window);
  ConstantVelocityKalmanFilter::Vec4 z;
  z << m.center.x(), m.center.y(), vel.x(), vel.y();
  t.kf.update(z);
  t.box = m;
  t.box.center.head<2>() = t.kf.state().head<2>();
  t.missed = 0;
  ++t.age;
  push(t, m, time_s, offset);
  ++t.segment_frames;
  bool restarted = false;
  // Change detector: a turn seen in the last few centres restarts the velocity and the segment.
  Vec2 changed;
  if (detectChange(t, &changed)) {
    restartVelocity(t, changed);
    t.segment_frames = cfg_.change_frames;
    restarted = true;
  }
  // Velocity-consistency gate: a turn restarts the velocity from the recent slope.
  if (cfg_.turn_window >= 2 && t.age >= cfg_.turn_window) {
    const Vec2 recent = recentSlope(t, cfg_.turn_window);
    t.turn_count = (recent - t.mean_velocity).norm() > cfg_.turn_gate_mps ? t.turn_count + 1 : 0;
    if (t.turn_count >= cfg_.turn_frames) {
      restartVelocity(t, recent);
      restarted = true;
    }
  }
  if (!restarted && t.since_restart >= 0 && ++t.since_restart == cfg_.restart_slope_frames) {
    // restart_slope_frames: the restart's estimate came from centres that straddle the turn,
    // and the mean of the filter's velocities would refill from it; the centres measured
    // since give the new motion (the restart counts once).
    seedVelocity(t, recentSlope(t, t.since_restart + 1));
    t.since_restart = -1;
    restarted = true;
  }
  if (restarted || !sizeJumped(t)) t.reported_velocity = t.mean_velocity;
  t.cut_by_view = filter_.atImageBorder(cut);
  filter_.classify(lastVoteSpeed(t), t.centers, t.box, t.vote, &t.measured_boxes, cut);
  if (t.vote.dynamic) t.confirmed_once = true;
  if (t.vote.dynamic || t.vote.provisional) t.reported_once = true;
}

double DynamicObstacleTracker::lastVoteSpeed(const Track& t) const {
  const double mean = t.mean_velocity.norm();
  if (cfg_.vote_slope_frames < 2 || static_cast<int>(t.centers.size()) < cfg_.vote_slope_frames)
    return mean;
  return std::max(mean, recentSlope(t, cfg_.vote_slope_frames).norm());
}

std::vector<DynamicObstacle> DynamicObstacleTracker::sideCutMovers() const {
  std::vector<DynamicObstacle> out;
  for (const Track& t : tracks_) {
    if (t.missed > 0 || !t.cut_by_view || t.age < kSideCutMinAge) continue;
    if (t.vote.dynamic || t.vote.provisional) continue;
    if (!(t.mean_velocity.norm() > filter_.config().velocity_threshold_mps)) continue;
    DynamicObstacle o;
    o.id = t.id;
    o.position = t.box.center;
    o.velocity = Vec3(t.mean_velocity.x(), t.mean_velocity.y(), 0.0);
    o.size = t.box.size;
    out.push_back(o);
  }
  return out;
}

std::vector<DynamicObstacle> DynamicObstacleTracker::dynamicObstacles() const {
  std::vector<DynamicObstacle> out;
  for (const Track& t : tracks_) {
    const bool sticky = cfg_.sticky_report && t.reported_once;
    if (!t.vote.dynamic && !t.vote.provisional && !sticky) continue;
    DynamicObstacle o;
    o.id = t.id;
    // A provisional track is young: its filter velocity is still converging from rest, so
    // it moves at the least-squares slope of its measured centres (at most history_size, or
    // since the last turn the change detector found).
    const int size = static_cast<int>(t.centers.size());
    const int fitted =
        cfg_.provisional_segment_slope ? std::min(size, std::max(2, t.segment_frames)) : size;
    const bool filtered = t.vote.dynamic || (sticky && t.confirmed_once);
    const Vec2 v = filtered ? t.reported_velocity : recentSlope(t, fitted);
    const Vec2 c = t.box.center.head<2>() + cfg_.latency_compensation_s * v;
    Vec3 size_m = t.box.size;
    if (cfg_.report_largest_size)
      for (const Box3& b : t.measured_boxes) size_m = size_m.cwiseMax(b.size);
    o.position = Vec3(c.x(), c.y(), 0.5 * size_m.z() + cfg_.ground_thickness_m);
    o.velocity = Vec3(v.x(), v.y(), 0.0);
    o.size = size_m;
    out.push_back(o);
  }
  return out;
}

}  // namespace vigo
