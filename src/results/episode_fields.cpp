#include "results/episode_fields.h"

#include <cmath>
#include <cstdio>

namespace vigo {

namespace {

FieldValue toValue(const std::string& v) { return v; }
FieldValue toValue(int v) { return static_cast<std::int64_t>(v); }
FieldValue toValue(bool v) { return static_cast<std::int64_t>(v ? 1 : 0); }
FieldValue toValue(double v) { return v; }
FieldValue toValue(std::uint64_t v) { return v; }
FieldValue toValue(Outcome v) { return static_cast<std::int64_t>(v); }
FieldValue toValue(EndEvent v) { return static_cast<std::int64_t>(v); }

void fromValue(const FieldValue& v, std::string& out) { out = std::get<std::string>(v); }
void fromValue(const FieldValue& v, int& out) { out = static_cast<int>(std::get<std::int64_t>(v)); }
void fromValue(const FieldValue& v, bool& out) { out = std::get<std::int64_t>(v) != 0; }
void fromValue(const FieldValue& v, double& out) { out = std::get<double>(v); }
void fromValue(const FieldValue& v, std::uint64_t& out) { out = std::get<std::uint64_t>(v); }
void fromValue(const FieldValue& v, Outcome& out) {
  out = static_cast<Outcome>(std::get<std::int64_t>(v));
}
void fromValue(const FieldValue& v, EndEvent& out) {
  out = static_cast<EndEvent>(std::get<std::int64_t>(v));
}

// A column reading and writing the member reached by the chain of member pointers Ms.
template <typename R, auto... Ms>
constexpr Column<R> column(const char* name, FieldKind kind, int since = 1) {
  return {name, kind, since, [](const R& r) -> FieldValue { return toValue((r.*....*Ms)); },
          [](R& r, const FieldValue& v) { fromValue(v, (r.*....*Ms)); }};
}

using K = FieldKind;
using R = EpisodeResult;
using F = EpisodeFacts;
using M = MoverFacts;
using T = EpisodeTimings;

const Column<R> kEpisodeColumns[] = {
    column<R, &R::key, &EpisodeKey::env>("env", K::Text),
    column<R, &R::key, &EpisodeKey::method>("method", K::Text),
    column<R, &R::key, &EpisodeKey::run>("run", K::Integer),
    column<R, &R::key, &EpisodeKey::goal>("goal", K::Integer),
    column<R, &R::key, &EpisodeKey::seed>("seed", K::Seed),
    column<R, &R::outcome>("outcome", K::Outcome),
    column<R, &R::reason>("reason", K::Text),
    column<R, &R::flight_time_s>("flight_time_s", K::Real),
    column<R, &R::path_length_m>("path_length_m", K::Real),
    column<R, &R::min_clearance_static_m>("min_clearance_static_m", K::Real),
    column<R, &R::min_clearance_dynamic_m>("min_clearance_dynamic_m", K::Real),
    column<R, &R::replans>("replans", K::Integer),
    column<R, &R::planner_failures>("planner_failures", K::Integer),
    column<R, &R::digest>("digest", K::Text),
};

const Column<F> kFactColumns[] = {
    column<F, &F::end>("end_event", K::EndEvent, 2),
    column<F, &F::contact_mover>("contact_mover", K::Index, 2),
    column<F, &F::hold_start_s>("hold_start_s", K::Real, 2),
    column<F, &F::hold_mover>("hold_mover", K::Index, 2),
    column<F, &F::hold_mover_clearance_m>("hold_mover_clearance_m", K::Real, 2),
};

const Column<M> kMoverColumns[] = {
    column<M, &M::name>("name", K::Text, 2),
    column<M, &M::first_in_view_s>("first_in_view_s", K::Real, 2),
    column<M, &M::last_in_view_s>("last_in_view_s", K::Real, 2),
    column<M, &M::first_dynamic_s>("first_dynamic_s", K::Real, 2),
    column<M, &M::last_dynamic_s>("last_dynamic_s", K::Real, 2),
    column<M, &M::in_view_last_frame>("in_view_last_frame", K::Flag, 2),
    column<M, &M::dynamic_last_frame>("dynamic_last_frame", K::Flag, 2),
};

const Column<T> kTimingColumns[] = {
    column<T, &T::render_ms>("render_ms", K::Real),
    column<T, &T::perception_ms>("perception_ms", K::Real),
    column<T, &T::planning_ms>("planning_ms", K::Real),
    column<T, &T::physics_ms>("physics_ms", K::Real),
    column<T, &T::wall_ms>("wall_ms", K::Real),
    column<T, &T::frames>("frames", K::Integer),
    column<T, &T::plan_median_ms>("plan_median_ms", K::Real),
    column<T, &T::plan_p99_ms>("plan_p99_ms", K::Real),
    column<T, &T::facts_ms>("facts_ms", K::Real, 2),
};

nlohmann::ordered_json valueToJson(FieldKind kind, const FieldValue& v) {
  switch (kind) {
    case K::Text:
      return std::get<std::string>(v);
    case K::Integer:
    case K::Index:
      return std::get<std::int64_t>(v);
    case K::Real: {
      const double x = std::get<double>(v);
      return std::isnan(x) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(x);
    }
    case K::Seed:
      return std::get<std::uint64_t>(v);
    case K::Outcome:
      return outcomeName(static_cast<Outcome>(std::get<std::int64_t>(v)));
    case K::EndEvent:
      return endEventName(static_cast<EndEvent>(std::get<std::int64_t>(v)));
    case K::Flag:
      return std::get<std::int64_t>(v) != 0;
  }
  return nullptr;
}

FieldValue jsonToValue(FieldKind kind, const nlohmann::json& j) {
  switch (kind) {
    case K::Text:
      return j.get<std::string>();
    case K::Integer:
    case K::Index:
      return j.get<std::int64_t>();
    case K::Real:
      return j.is_null() ? kNever : j.get<double>();
    case K::Seed:
      return j.get<std::uint64_t>();
    case K::Outcome:
      return static_cast<std::int64_t>(outcomeFromName(j.get<std::string>()));
    case K::EndEvent:
      return static_cast<std::int64_t>(endEventFromName(j.get<std::string>()));
    case K::Flag:
      return static_cast<std::int64_t>(j.get<bool>() ? 1 : 0);
  }
  return std::int64_t{0};
}

template <typename Rec>
void writeColumns(nlohmann::ordered_json& j, std::span<const Column<Rec>> columns, const Rec& r) {
  for (const auto& c : columns) j[c.name] = valueToJson(c.kind, c.get(r));
}

template <typename Rec>
void readColumns(const nlohmann::json& j, std::span<const Column<Rec>> columns, Rec& r) {
  for (const auto& c : columns) c.set(r, jsonToValue(c.kind, j.at(c.name)));
}

template <typename Rec>
std::string columnsDifference(std::span<const Column<Rec>> columns, const Rec& a, const Rec& b,
                              const std::string& prefix = "") {
  for (const auto& c : columns) {
    const FieldValue x = c.get(a), y = c.get(b);
    if (!sameField(c.kind, x, y))
      return prefix + c.name + " (" + fieldText(c.kind, x) + " vs " + fieldText(c.kind, y) + ")";
  }
  return {};
}

}  // namespace

std::span<const Column<EpisodeResult>> episodeColumns() { return kEpisodeColumns; }
std::span<const Column<EpisodeFacts>> factColumns() { return kFactColumns; }
std::span<const Column<MoverFacts>> moverColumns() { return kMoverColumns; }
std::span<const Column<EpisodeTimings>> timingColumns() { return kTimingColumns; }

std::string fieldText(FieldKind kind, const FieldValue& v) {
  switch (kind) {
    case K::Text:
      return "'" + std::get<std::string>(v) + "'";
    case K::Integer:
    case K::Index:
    case K::Flag:
      return std::to_string(std::get<std::int64_t>(v));
    case K::Real: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", std::get<double>(v));
      return buf;
    }
    case K::Seed:
      return std::to_string(std::get<std::uint64_t>(v));
    case K::Outcome:
      return std::string("'") + outcomeName(static_cast<Outcome>(std::get<std::int64_t>(v))) + "'";
    case K::EndEvent:
      return std::string("'") + endEventName(static_cast<EndEvent>(std::get<std::int64_t>(v))) +
             "'";
  }
  return {};
}

bool sameField(FieldKind kind, const FieldValue& a, const FieldValue& b) {
  if (kind == K::Real) {
    const double x = std::get<double>(a), y = std::get<double>(b);
    return x == y || (std::isnan(x) && std::isnan(y));
  }
  return a == b;
}

std::string deterministicDifference(const EpisodeResult& a, const EpisodeResult& b) {
  if (std::string d = columnsDifference(episodeColumns(), a, b); !d.empty()) return d;
  // The failure facts (deterministic too).
  const EpisodeFacts& fa = a.facts;
  const EpisodeFacts& fb = b.facts;
  if (fa.recorded != fb.recorded)
    return std::string("facts (") + (fa.recorded ? "recorded" : "not recorded") + " vs " +
           (fb.recorded ? "recorded" : "not recorded") + ")";
  if (!fa.recorded) return {};
  if (std::string d = columnsDifference(factColumns(), fa, fb); !d.empty()) return d;
  if (fa.movers.size() != fb.movers.size())
    return "number of movers (" + std::to_string(fa.movers.size()) + " vs " +
           std::to_string(fb.movers.size()) + ")";
  for (std::size_t i = 0; i < fa.movers.size(); ++i) {
    const std::string d = columnsDifference(moverColumns(), fa.movers[i], fb.movers[i],
                                            "movers[" + std::to_string(i) + "].");
    if (!d.empty()) return d;
  }
  return {};
}

nlohmann::ordered_json factsToJson(const EpisodeFacts& f) {
  nlohmann::ordered_json j;
  if (!f.recorded) return j;  // null: unknown
  writeColumns(j, factColumns(), f);
  j["movers"] = nlohmann::ordered_json::array();
  for (const MoverFacts& m : f.movers) {
    nlohmann::ordered_json o;
    writeColumns(o, moverColumns(), m);
    j["movers"].push_back(o);
  }
  return j;
}

EpisodeFacts factsFromJson(const nlohmann::json& j) {
  EpisodeFacts f;
  if (j.is_null()) return f;
  f.recorded = true;
  readColumns(j, factColumns(), f);
  for (const auto& o : j.at("movers")) {
    MoverFacts m;
    readColumns(o, moverColumns(), m);
    f.movers.push_back(std::move(m));
  }
  return f;
}

void to_json(nlohmann::ordered_json& j, const EpisodeResult& r) {
  j = nlohmann::ordered_json::object();
  writeColumns(j, episodeColumns(), r);
  j["facts"] = factsToJson(r.facts);
  nlohmann::ordered_json t = nlohmann::ordered_json::object();
  writeColumns(t, timingColumns(), r.timings);
  j["timings"] = t;
}

void from_json(const nlohmann::json& j, EpisodeResult& r) {
  r = EpisodeResult{};
  readColumns(j, episodeColumns(), r);
  if (j.contains("facts")) r.facts = factsFromJson(j.at("facts"));
  if (j.contains("timings")) readColumns(j.at("timings"), timingColumns(), r.timings);
}

}  // namespace vigo
