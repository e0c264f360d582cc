#include "results/failure_breakdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "results/episode_fields.h"
#include "results/results_table.h"

namespace vigo {

namespace {
using ordered_json = nlohmann::ordered_json;

std::string fixed(double v, int decimals = 2) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
double rounded(double v) { return std::round(v * 1e4) / 1e4; }

const MoverFacts* contactMover(const EpisodeResult& r) {
  const EpisodeFacts& f = r.facts;
  if (f.contact_mover < 0 || f.contact_mover >= static_cast<int>(f.movers.size())) return nullptr;
  return &f.movers[static_cast<std::size_t>(f.contact_mover)];
}

std::string span(double a, double b) {
  return a == b ? fixed(a) + " s" : fixed(a) + "-" + fixed(b) + " s";
}

std::string holdText(const EpisodeFacts& f) {
  if (std::isnan(f.hold_start_s)) return "not holding at the end";
  std::string s = "held from " + fixed(f.hold_start_s) + " s; ";
  if (f.hold_mover < 0 || f.hold_mover >= static_cast<int>(f.movers.size()))
    return s + "no moving obstacle";
  return s + "nearest person " + f.movers[static_cast<std::size_t>(f.hold_mover)].name + " at " +
         fixed(f.hold_mover_clearance_m) + " m";
}
}  // namespace

const std::vector<FailureClass>& allFailureClasses() {
  static const std::vector<FailureClass> all{
      FailureClass::Unseen,       FailureClass::SeenUnconfirmed,
      FailureClass::Lost,         FailureClass::Tracked,
      FailureClass::Static,       FailureClass::FreezeBlockedByPerson,
      FailureClass::FreezeStatic, FailureClass::FreezeTimeLimit,
      FailureClass::Unknown};
  return all;
}

const char* failureClassName(FailureClass c) {
  switch (c) {
    case FailureClass::Unseen:
      return "unseen";
    case FailureClass::SeenUnconfirmed:
      return "seen_unconfirmed";
    case FailureClass::Lost:
      return "lost";
    case FailureClass::Tracked:
      return "tracked";
    case FailureClass::Static:
      return "static";
    case FailureClass::FreezeBlockedByPerson:
      return "freeze_blocked_by_person";
    case FailureClass::FreezeStatic:
      return "freeze_static";
    case FailureClass::FreezeTimeLimit:
      return "freeze_time_limit";
    case FailureClass::Unknown:
      return "unknown";
  }
  return "unknown";
}

const char* failureClassDescription(FailureClass c) {
  switch (c) {
    case FailureClass::Unseen:
      return "collision with a person who was never in the camera's view and never among "
             "perception's "
             "dynamic obstacles";
    case FailureClass::SeenUnconfirmed:
      return "collision with a person who was in view at some frame but never among the dynamic "
             "obstacles "
             "(every person a map-only method saw and hit)";
    case FailureClass::Lost:
      return "collision with a person who was among the dynamic obstacles at some frame, but not "
             "in the "
             "last frame before the contact (left the view, or the track died)";
    case FailureClass::Tracked:
      return "collision with a person who was among the dynamic obstacles in the last frame before "
             "the "
             "contact (a planning failure)";
    case FailureClass::Static:
      return "collision with static geometry (walls, boxes, pillars, trees, the floor)";
    case FailureClass::FreezeBlockedByPerson:
      return "no valid trajectory past the freeze timeout, a person within the person radius of "
             "the drone "
             "when the hold began";
    case FailureClass::FreezeStatic:
      return "no valid trajectory past the freeze timeout, no person within the person radius when "
             "the hold "
             "began";
    case FailureClass::FreezeTimeLimit:
      return "the time limit ran out";
    case FailureClass::Unknown:
      return "facts not recorded (a database of schema version 1), or inconsistent with the "
             "outcome";
  }
  return "";
}

std::optional<FailureClass> classifyEpisode(const EpisodeResult& r, const FailureOptions& options) {
  if (r.outcome == Outcome::Success) return std::nullopt;
  const EpisodeFacts& f = r.facts;
  if (!f.recorded) return FailureClass::Unknown;
  if (r.outcome == Outcome::Collision) {
    if (f.end == EndEvent::StaticContact) return FailureClass::Static;
    if (f.end != EndEvent::MovingContact) return FailureClass::Unknown;
    const MoverFacts* m = contactMover(r);
    if (m == nullptr) return FailureClass::Unknown;
    if (m->dynamic_last_frame) return FailureClass::Tracked;
    if (!std::isnan(m->first_dynamic_s)) return FailureClass::Lost;
    if (!std::isnan(m->first_in_view_s)) return FailureClass::SeenUnconfirmed;
    return FailureClass::Unseen;
  }
  // Freeze.
  if (f.end == EndEvent::TimeLimit) return FailureClass::FreezeTimeLimit;
  if (f.end != EndEvent::NoPathTimeout) return FailureClass::Unknown;
  const bool person_near = f.hold_mover >= 0 && !std::isnan(f.hold_mover_clearance_m) &&
                           f.hold_mover_clearance_m <= options.person_radius_m;
  return person_near ? FailureClass::FreezeBlockedByPerson : FailureClass::FreezeStatic;
}

std::string failureFactsText(const EpisodeResult& r, FailureClass c) {
  const EpisodeFacts& f = r.facts;
  const MoverFacts* m = contactMover(r);
  switch (c) {
    case FailureClass::Unseen:
      return m->name + ": never in view";
    case FailureClass::SeenUnconfirmed:
      return m->name + ": in view " + span(m->first_in_view_s, m->last_in_view_s) +
             (m->in_view_last_frame ? " (in view in the last frame)" : "") +
             ", never among the dynamic obstacles";
    case FailureClass::Lost:
      return m->name + ": among the dynamic obstacles " +
             span(m->first_dynamic_s, m->last_dynamic_s) + ", not in the last frame (lost " +
             fixed(r.flight_time_s - m->last_dynamic_s) + " s before the contact; " +
             (m->in_view_last_frame ? "in view" : "out of view") + " then)";
    case FailureClass::Tracked:
      return m->name + ": among the dynamic obstacles since " + fixed(m->first_dynamic_s) + " s" +
             (std::isnan(m->first_in_view_s)
                  ? ""
                  : " (first in view " + fixed(m->first_in_view_s) + " s)") +
             ", and in the last frame before the contact";
    case FailureClass::Static:
      return r.reason;
    case FailureClass::FreezeBlockedByPerson:
    case FailureClass::FreezeStatic:
      return holdText(f);
    case FailureClass::FreezeTimeLimit:
      return r.reason + (std::isnan(f.hold_start_s) ? "" : "; " + holdText(f));
    case FailureClass::Unknown:
      return f.recorded
                 ? "facts inconsistent with the outcome (" + std::string(outcomeName(r.outcome)) +
                       ", end event " + endEventName(f.end) + "): " + r.reason
                 : "facts not recorded (database of schema version 1): " + r.reason;
  }
  return {};
}

std::string replayCommand(const std::string& suite_file, const EpisodeKey& key) {
  return "vigo episode " + (suite_file.empty() ? std::string("SUITE.yaml") : suite_file) +
         " --env " + key.env + " --goal " + std::to_string(key.goal) + " --run " +
         std::to_string(key.run) + " --method " + key.method;
}

FailureBreakdown computeFailureBreakdown(const std::vector<EpisodeResult>& episodes,
                                         const FailureOptions& options) {
  FailureBreakdown b;
  b.options = options;
  const std::size_t n = allFailureClasses().size();
  std::map<std::string, std::size_t> row;
  for (const EpisodeResult& r : episodes) {
    auto it = row.find(r.key.method);
    if (it == row.end()) {
      it = row.emplace(r.key.method, b.methods.size()).first;
      b.methods.push_back(FailureBreakdown::MethodRow{r.key.method, 0, 0, std::vector<int>(n, 0)});
    }
    FailureBreakdown::MethodRow& m = b.methods[it->second];
    ++m.episodes;
    const std::optional<FailureClass> c = classifyEpisode(r, options);
    if (!c) {
      ++m.success;
      continue;
    }
    ++m.counts[static_cast<std::size_t>(*c)];
    b.failures.push_back(FailureBreakdown::Failure{r, *c});
  }
  std::sort(b.methods.begin(), b.methods.end(),
            [](const auto& x, const auto& y) { return methodBefore(x.method, y.method); });
  std::stable_sort(b.failures.begin(), b.failures.end(), [](const auto& x, const auto& y) {
    if (x.cls != y.cls) return x.cls < y.cls;
    const EpisodeKey& a = x.episode.key;
    const EpisodeKey& c = y.episode.key;
    if (a.method != c.method) return methodBefore(a.method, c.method);
    return std::tie(a.env, a.run, a.goal) < std::tie(c.env, c.run, c.goal);
  });
  return b;
}

std::string formatFailuresMarkdown(const FailureBreakdown& b, const FailureSource& source) {
  std::ostringstream o;
  o << "# Failures of " << source.db << " (suite " << source.suite_name
    << (source.suite_file.empty() ? "" : ", " + source.suite_file) << ")\n\n";
  o << "Every collision and freeze in exactly one class (`vigo failures --help` defines them); "
       "shares of the method's episodes. Person radius "
    << fixed(b.options.person_radius_m, 1) << " m.\n\n";
  o << "| method | episodes | success";
  for (FailureClass c : allFailureClasses()) o << " | " << failureClassName(c);
  o << " |\n|---|---|---";
  for (std::size_t i = 0; i < allFailureClasses().size(); ++i) o << "|---";
  o << "|\n";
  for (const auto& m : b.methods) {
    o << "| " << m.method << " | " << m.episodes << " | " << formatCell(m.success, m.episodes);
    for (int count : m.counts) o << " | " << formatCell(count, m.episodes);
    o << " |\n";
  }
  if (b.failures.empty()) {
    o << "\nNo collisions or freezes.\n";
    return o.str();
  }
  std::size_t i = 0;
  while (i < b.failures.size()) {
    const FailureClass c = b.failures[i].cls;
    std::size_t j = i;
    while (j < b.failures.size() && b.failures[j].cls == c) ++j;
    o << "\n## " << failureClassName(c) << " (" << (j - i) << ")\n\n"
      << failureClassDescription(c) << ".\n\n"
      << "| method | env | run | goal | t (s) | facts | replay |\n|---|---|---|---|---|---|---|\n";
    for (; i < j; ++i) {
      const EpisodeResult& r = b.failures[i].episode;
      o << "| " << r.key.method << " | " << r.key.env << " | " << r.key.run << " | " << r.key.goal
        << " | " << fixed(r.flight_time_s) << " | " << failureFactsText(r, c) << " | `"
        << replayCommand(source.suite_file, r.key) << "` |\n";
    }
  }
  return o.str();
}

std::string formatFailuresJson(const FailureBreakdown& b, const FailureSource& source) {
  ordered_json root;
  root["db"] = source.db;
  root["suite"] = source.suite_name;
  root["suite_file"] = source.suite_file;
  root["person_radius_m"] = b.options.person_radius_m;
  ordered_json classes = ordered_json::array();
  for (FailureClass c : allFailureClasses())
    classes.push_back(
        ordered_json{{"name", failureClassName(c)}, {"description", failureClassDescription(c)}});
  root["classes"] = std::move(classes);
  ordered_json methods = ordered_json::array();
  for (const auto& m : b.methods) {
    ordered_json counts = ordered_json::object(), shares = ordered_json::object();
    for (std::size_t k = 0; k < m.counts.size(); ++k) {
      const char* name = failureClassName(allFailureClasses()[k]);
      counts[name] = m.counts[k];
      shares[name] = m.episodes > 0 ? rounded(static_cast<double>(m.counts[k]) / m.episodes) : 0.0;
    }
    methods.push_back(ordered_json{{"method", m.method},
                                   {"episodes", m.episodes},
                                   {"success", m.success},
                                   {"counts", std::move(counts)},
                                   {"shares", std::move(shares)}});
  }
  root["methods"] = std::move(methods);
  ordered_json failures = ordered_json::object();
  for (FailureClass c : allFailureClasses()) {
    ordered_json list = ordered_json::array();
    for (const auto& f : b.failures) {
      if (f.cls != c) continue;
      const EpisodeResult& r = f.episode;
      list.push_back(ordered_json{{"method", r.key.method},
                                  {"env", r.key.env},
                                  {"run", r.key.run},
                                  {"goal", r.key.goal},
                                  {"flight_time_s", r.flight_time_s},
                                  {"reason", r.reason},
                                  {"facts", failureFactsText(r, c)},
                                  {"recorded", factsToJson(r.facts)},
                                  {"replay", replayCommand(source.suite_file, r.key)}});
    }
    if (!list.empty()) failures[failureClassName(c)] = std::move(list);
  }
  root["failures"] = std::move(failures);
  return root.dump(2) + "\n";
}

std::string suiteFileFromConfig(const std::string& config_text) {
  std::istringstream in(config_text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("suite: ", 0) == 0) return line.substr(7);
  return {};
}

}  // namespace vigo
