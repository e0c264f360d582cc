// The result of one episode: the deterministic fields (stored and compared across runs)
// and the timings (stored apart, never compared).
#pragma once

#include <cstdint>
#include <string>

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
};

struct EpisodeResult {
  EpisodeKey key;
  Outcome outcome{Outcome::Freeze};
  std::string reason;            // e.g. "goal reached", "contact with pillar_3", "time limit"
  double flight_time_s{0};       // simulated time until the outcome
  double path_length_m{0};
  double min_clearance_static_m{0};   // smallest distance of the drone box to static geometry
  double min_clearance_dynamic_m{0};  // ... to moving obstacles (large if none)
  int replans{0};
  int planner_failures{0};
  std::string digest;            // hex digest of the flown trajectory
  EpisodeTimings timings;
};

}  // namespace vigo
