// Recording planning problems from a suite's episodes, and replaying them with a fresh
// planner (the replanning benchmarks bench_planning and bench_ego, and their tests).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "planning/ego_planner.h"
#include "planning/planning_problem.h"
#include "planning/vigo_planner.h"
#include "runner/episode_runner.h"

namespace vigo {

struct RecordOptions {
  std::string method{"vigo"};     // a method whose planner is ViGO (type: vigo)
  std::vector<std::string> envs;  // empty = all of the suite's
  int runs{1};                    // runs 0 .. runs-1
  int goal{0};                    // only this goal index (0 = every goal)
  int every{10};                  // keep every k-th planning call of an episode (first included)
  // Worker processes flying the episodes (0: this process). The problems are kept in episode
  // order, so the set is the same for any number.
  int jobs{0};
};

// Flies the episodes and keeps the selected planning calls of the method's ViGO planner:
// the state it planned from, the goal, the moving obstacles it was given, a voxel-exact copy
// of the occupancy map, and what it produced. Throws ConfigError when the method's planner
// is not ViGO or its perception has no occupancy map. `progress` (may be empty) is called
// after each episode with (done, total); with workers, in the order they finish.
ProblemSet recordProblems(const EpisodeRunner& runner, const RecordOptions& options,
                          const std::function<void(int, int)>& progress = {});

// One planning call of a fresh planner on a recorded problem.
struct ReplayResult {
  bool success{false};
  double wall_ms{0.0};
  int reguide_iterations{0};  // ViGO only
  ControlPoints control_points;
};

// ViGO: a new VigoPlanner, reset at the recorded start and ticked once at the recorded time,
// plans from the recorded start state exactly as the episode's planner did.
ReplayResult replayVigo(const RecordedProblem& problem, const VigoPlannerConfig& config);

// EGO-style: one reboundReplan from the recorded start state toward EGO's own local target
// on the straight reference from the start to the goal (polynomial initial curve, as its
// GEN_NEW_TRAJ state does; there is no previous trajectory to start from).
ReplayResult replayEgo(const RecordedProblem& problem, const EgoPlannerConfig& config);

}  // namespace vigo
