#include "runner/episode_facts.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/box.h"
#include "runner/visibility.h"

namespace vigo {

std::vector<int> matchDynamicToTruth(const std::vector<DynamicObstacle>& perceived,
                                     const std::vector<DynamicObstacle>& truth, double radius_m) {
  std::vector<int> match(truth.size(), -1);
  if (perceived.empty() || truth.empty()) return match;
  std::vector<std::tuple<double, int, int>> pairs;  // (distance, truth, perceived)
  for (std::size_t i = 0; i < truth.size(); ++i)
    for (std::size_t k = 0; k < perceived.size(); ++k) {
      const double d = (perceived[k].position - truth[i].position).head<2>().norm();
      if (d <= radius_m) pairs.emplace_back(d, static_cast<int>(i), static_cast<int>(k));
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> used(perceived.size(), false);
  for (const auto& [d, i, k] : pairs) {
    if (match[i] >= 0 || used[k]) continue;
    match[i] = k;
    used[k] = true;
  }
  return match;
}

FactsRecorder::FactsRecorder(const std::vector<std::string>& mover_names) {
  facts_.recorded = true;
  facts_.movers.resize(mover_names.size());
  for (std::size_t i = 0; i < mover_names.size(); ++i) facts_.movers[i].name = mover_names[i];
}

void FactsRecorder::addFrame(const DepthFrame& frame,
                             const std::vector<const DepthFrame*>& rig_frames,
                             const std::vector<DynamicObstacle>& truth,
                             const std::vector<DynamicObstacle>& dynamic) {
  const std::size_t n = std::min(truth.size(), facts_.movers.size());
  std::vector<bool> visible = obstaclesVisible(frame, truth);
  for (const DepthFrame* f : rig_frames) {
    const std::vector<bool> v = obstaclesVisible(*f, truth);
    for (std::size_t i = 0; i < visible.size(); ++i) visible[i] = visible[i] || v[i];
  }
  const std::vector<int> match = matchDynamicToTruth(dynamic, truth);
  const double t = frame.time_s;
  for (std::size_t i = 0; i < n; ++i) {
    MoverFacts& m = facts_.movers[i];
    m.in_view_last_frame = visible[i];
    m.dynamic_last_frame = match[i] >= 0;
    if (m.in_view_last_frame) {
      if (std::isnan(m.first_in_view_s)) m.first_in_view_s = t;
      m.last_in_view_s = t;
    }
    if (m.dynamic_last_frame) {
      if (std::isnan(m.first_dynamic_s)) m.first_dynamic_s = t;
      m.last_dynamic_s = t;
    }
  }
}

void FactsRecorder::holdBegan(double t, const Vec3& drone,
                              const std::vector<DynamicObstacle>& truth) {
  facts_.hold_start_s = t;
  facts_.hold_mover = -1;
  facts_.hold_mover_clearance_m = kNever;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double c = signedDistance(Box3{truth[i].position, truth[i].size}, drone);
    if (facts_.hold_mover < 0 || c < facts_.hold_mover_clearance_m) {
      facts_.hold_mover = static_cast<int>(i);
      facts_.hold_mover_clearance_m = c;
    }
  }
}

void FactsRecorder::holdEnded() {
  facts_.hold_start_s = kNever;
  facts_.hold_mover = -1;
  facts_.hold_mover_clearance_m = kNever;
}

void FactsRecorder::ended(EndEvent event, int contact_mover) {
  facts_.end = event;
  facts_.contact_mover = event == EndEvent::MovingContact ? contact_mover : -1;
}

}  // namespace vigo
