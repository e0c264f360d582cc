#include "results/episode_json.h"

#include <cmath>

namespace vigo {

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
