// The result of one episode: the deterministic fields (stored and compared across runs)
// and the timings (stored apart, never compared).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace vigo {

// Mutually exclusive outcomes (DESIGN.md section 7). Values are stored in the database.
enum class Outcome : int { Success = 0, Collision = 1, Freeze = 2 };
const char* outcomeName(Outcome o);
Outcome outcomeFromName(const std::string& name);  // throws std::invalid_argument

// Which episode: (environment, method, run, goal) plus the seed derived from the suite.
struct EpisodeKey {
  std::string method;
  std::string env;
  int run{0};
  int goal{1};  // trajectory i flies from goal i-1 to goal i (goal 0 is the start)
  std::uint64_t seed{0};
};

// Wall-clock costs of one episode (milliseconds). Not deterministic; stored apart.
struct EpisodeTimings {
  double render_ms{0};      // total depth rendering (scene update + render + read + convert)
  double perception_ms{0};  // total perception
  double planning_ms{0};    // total planner ticks
  double physics_ms{0};     // total physics + controller
  double wall_ms{0};        // whole episode
  int frames{0};            // depth frames rendered
  double plan_median_ms{0};
  double plan_p99_ms{0};
  double facts_ms{0};  // total recording of the failure facts (EpisodeFacts)
};

// What ended the episode (stored; `vigo failures` classifies from it). Values are stored.
enum class EndEvent : int {
  GoalReached = 0,    // success
  StaticContact = 1,  // collision with static geometry (walls, boxes, pillars, trees, floor)
  MovingContact = 2,  // collision with a moving obstacle (a person)
  NoPathTimeout = 3,  // freeze: held position without a valid trajectory past the freeze timeout
  TimeLimit = 4,      // freeze: the time limit ran out
};
const char* endEventName(EndEvent e);
EndEvent endEventFromName(const std::string& name);  // throws std::invalid_argument

constexpr double kNever = std::numeric_limits<double>::quiet_NaN();  // "never" / "none" below

// What perception knew of one moving obstacle during the episode, against the ground truth:
// "in view" is obstaclesVisible() (bench/visibility.h) on the rendered frame, "dynamic" that a
// perception output obstacle (what the planner gets) matched it, one to one, nearest first,
// with centres within 1 m horizontally. Times are frame times (s); NaN = never.
struct MoverFacts {
  std::string name;
  double first_in_view_s{kNever}, last_in_view_s{kNever};
  double first_dynamic_s{kNever}, last_dynamic_s{kNever};
  bool in_view_last_frame{false};  // in the last perception frame of the episode
  bool dynamic_last_frame{false};  // ... (for a collision: the last frame before the contact)
};

// The facts behind a failure, recorded during the episode (deterministic, like every field
// but the timings; not part of the trajectory digest).
struct EpisodeFacts {
  bool recorded{false};  // false: read from a database that predates them (unknown)
  EndEvent end{EndEvent::TimeLimit};
  int contact_mover{-1};  // index of the moving obstacle hit (MovingContact), else -1
  // The hold (no valid trajectory) in progress at the end, if any: when it began, and the
  // nearest moving obstacle then (index, clearance of the drone's position to its box, m).
  double hold_start_s{kNever};
  int hold_mover{-1};
  double hold_mover_clearance_m{kNever};
  std::vector<MoverFacts> movers;  // one per moving obstacle of the environment, in order
};

struct EpisodeResult {
  EpisodeKey key;
  Outcome outcome{Outcome::Freeze};
  std::string reason;       // e.g. "goal reached", "contact with pillar_3", "time limit"
  double flight_time_s{0};  // simulated time until the outcome
  double path_length_m{0};
  double min_clearance_static_m{0};   // smallest distance of the drone box to static geometry
  double min_clearance_dynamic_m{0};  // ... to moving obstacles (large if none)
  int replans{0};
  int planner_failures{0};
  std::string digest;  // hex digest of the flown trajectory
  EpisodeFacts facts;  // what perception knew; what ended the episode
  EpisodeTimings timings;
};

}  // namespace vigo
