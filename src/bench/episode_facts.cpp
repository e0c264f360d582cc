#include "bench/episode_facts.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "bench/visibility.h"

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

double boxClearance(const Vec3& point, const DynamicObstacle& o) {
  const Vec3 q = (point - o.position).cwiseAbs() - 0.5 * o.size;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

FactsRecorder::FactsRecorder(const std::vector<std::string>& mover_names) {
  facts_.recorded = true;
  facts_.movers.resize(mover_names.size());
  for (std::size_t i = 0; i < mover_names.size(); ++i) facts_.movers[i].name = mover_names[i];
}

void FactsRecorder::addFrame(const DepthFrame& frame, const std::vector<DynamicObstacle>& truth,
                             const std::vector<DynamicObstacle>& dynamic) {
  const std::size_t n = std::min(truth.size(), facts_.movers.size());
  const std::vector<bool> visible = obstaclesVisible(frame, truth);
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

void FactsRecorder::holdBegan(double t, const Vec3& drone, const std::vector<DynamicObstacle>& truth) {
  facts_.hold_start_s = t;
  facts_.hold_mover = -1;
  facts_.hold_mover_clearance_m = kNever;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double c = boxClearance(drone, truth[i]);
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

namespace {
nlohmann::ordered_json timeOrNull(double v) {
  return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}
double timeFrom(const nlohmann::json& j, const char* key) {
  const auto& v = j.at(key);
  return v.is_null() ? kNever : v.get<double>();
}
}  // namespace

nlohmann::ordered_json factsToJson(const EpisodeFacts& f) {
  nlohmann::ordered_json j;
  if (!f.recorded) return j;  // null: unknown
  j["end_event"] = endEventName(f.end);
  j["contact_mover"] = f.contact_mover;
  j["hold_start_s"] = timeOrNull(f.hold_start_s);
  j["hold_mover"] = f.hold_mover;
  j["hold_mover_clearance_m"] = timeOrNull(f.hold_mover_clearance_m);
  j["movers"] = nlohmann::ordered_json::array();
  for (const MoverFacts& m : f.movers) {
    nlohmann::ordered_json o;
    o["name"] = m.name;
    o["first_in_view_s"] = timeOrNull(m.first_in_view_s);
    o["last_in_view_s"] = timeOrNull(m.last_in_view_s);
    o["first_dynamic_s"] = timeOrNull(m.first_dynamic_s);
    o["last_dynamic_s"] = timeOrNull(m.last_dynamic_s);
    o["in_view_last_frame"] = m.in_view_last_frame;
    o["dynamic_last_frame"] = m.dynamic_last_frame;
    j["movers"].push_back(o);
  }
  return j;
}

EpisodeFacts factsFromJson(const nlohmann::json& j) {
  EpisodeFacts f;
  if (j.is_null()) return f;
  f.recorded = true;
  f.end = endEventFromName(j.at("end_event").get<std::string>());
  f.contact_mover = j.at("contact_mover").get<int>();
  f.hold_start_s = timeFrom(j, "hold_start_s");
  f.hold_mover = j.at("hold_mover").get<int>();
  f.hold_mover_clearance_m = timeFrom(j, "hold_mover_clearance_m");
  for (const auto& o : j.at("movers")) {
    MoverFacts m;
    m.name = o.at("name").get<std::string>();
    m.first_in_view_s = timeFrom(o, "first_in_view_s");
    m.last_in_view_s = timeFrom(o, "last_in_view_s");
    m.first_dynamic_s = timeFrom(o, "first_dynamic_s");
    m.last_dynamic_s = timeFrom(o, "last_dynamic_s");
    m.in_view_last_frame = o.at("in_view_last_frame").get<bool>();
    m.dynamic_last_frame = o.at("dynamic_last_frame").get<bool>();
    f.movers.push_back(std::move(m));
  }
  return f;
}

}  // namespace vigo
