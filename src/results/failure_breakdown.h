// The failure breakdown of a benchmark (`vigo failures`): every collision and freeze gets
// exactly one class, decided from the facts recorded during the episode (EpisodeFacts), never
// from a re-run. The facts are stored raw; the classes are decided here, so they can be
// refined without running anything again.
//
// Classes, in the order they are decided (so they are mutually exclusive and exhaustive):
//   a collision with a moving obstacle (a person), by what perception knew of that person:
//     tracked           among the dynamic obstacles in the last perception frame before the
//                       contact (a planning failure: the planner knew and still hit it);
//     lost              among the dynamic obstacles at some frame, but not in the last one
//                       (it left the view or its track died);
//     seen_unconfirmed  never among the dynamic obstacles, but in the camera's view at some
//                       frame (every person a map-only method hits and saw lands here);
//     unseen            never in view, never among the dynamic obstacles;
//   static                    a collision with static geometry (walls, boxes, pillars, trees,
//                             the floor);
//   freeze_blocked_by_person  held position without a valid trajectory past the freeze
//                             timeout, and a moving obstacle was within the person radius
//                             (default 3 m, clearance of the drone to its box) when the hold began;
//   freeze_static             the same freeze with no moving obstacle that near;
//   freeze_time_limit         the time limit ran out;
//   unknown                   the facts were not recorded (a database of schema version 1) or
//                             contradict the outcome.
// Successes have no class.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "results/episode_result.h"

namespace vigo {

enum class FailureClass {
  Unseen,
  SeenUnconfirmed,
  Lost,
  Tracked,
  Static,
  FreezeBlockedByPerson,
  FreezeStatic,
  FreezeTimeLimit,
  Unknown,
};

// Every class, in the order of the breakdown's columns.
const std::vector<FailureClass>& allFailureClasses();
const char* failureClassName(FailureClass c);
// One line: what the class means (for --help and the JSON).
const char* failureClassDescription(FailureClass c);

struct FailureOptions {
  double person_radius_m{
      3.0};  // freeze_blocked_by_person: a moving obstacle this near at the hold's start
};

// The class of one episode; nullopt for a success.
std::optional<FailureClass> classifyEpisode(const EpisodeResult& r,
                                            const FailureOptions& options = {});

// The facts behind the class in one line, e.g. "person_2: among the dynamic obstacles 3.43-4.10
// s, not in the last frame (lost 0.83 s before the contact; out of view then)".
std::string failureFactsText(const EpisodeResult& r, FailureClass c);

// `vigo episode SUITE --env E --goal G --run R --method M`.
std::string replayCommand(const std::string& suite_file, const EpisodeKey& key);

struct FailureBreakdown {
  struct MethodRow {
    std::string method;
    int episodes{0};
    int success{0};
    std::vector<int> counts;  // parallel to allFailureClasses()
  };
  struct Failure {
    EpisodeResult episode;
    FailureClass cls{FailureClass::Unknown};
  };
  std::vector<MethodRow> methods;  // table order (methodBefore)
  std::vector<Failure> failures;   // by class, then (method in table order, env, run, goal)
  FailureOptions options;
};

FailureBreakdown computeFailureBreakdown(const std::vector<EpisodeResult>& episodes,
                                         const FailureOptions& options = {});

// Where the breakdown came from, for its header and replay commands.
struct FailureSource {
  std::string db;  // the database file
  std::string suite_name;
  std::string suite_file;  // as `vigo bench` was given it (experiments.config)
};

// Markdown: a header, the per-method counts ("2.86 % (12)" of the method's episodes), then one
// section per class that has episodes: method, env, run, goal, flight time, facts, replay.
std::string formatFailuresMarkdown(const FailureBreakdown& b, const FailureSource& source);
// JSON: {"db", "suite", "suite_file", "person_radius_m", "classes": [{"name", "description"}],
//  "methods": [{"method", "episodes", "success", "counts": {CLASS: n}, "shares": {CLASS: f}}],
//  "failures": {CLASS: [{"method", "env", "run", "goal", "flight_time_s", "reason", "facts"
//  (text), "recorded" (the episode's raw facts, null if unknown), "replay"}]}}. Pretty-printed.
std::string formatFailuresJson(const FailureBreakdown& b, const FailureSource& source);

// The suite file from an experiment's config text ("suite: PATH" line), or "" if none.
std::string suiteFileFromConfig(const std::string& config_text);

}  // namespace vigo
