#include "runner/problem_recorder.h"

#include <chrono>
#include <stdexcept>

#include "results/code_version.h"
#include "runner/batch_runner.h"  // EpisodeTask, crashTestHooks
#include "runner/problem_file.h"
#include "runner/worker_pool.h"

namespace vigo {

ProblemSet recordProblems(const EpisodeRunner& runner, const RecordOptions& options,
                          const std::function<void(int, int)>& progress) {
  if (options.every < 1) throw std::invalid_argument("record: --every must be at least 1");
  const SuiteSpec& suite = runner.suite();
  std::vector<std::string> envs = options.envs;
  if (envs.empty())
    for (const auto& e : suite.environments) envs.push_back(e.name);
  int total = 0;
  for (const auto& name : envs) {
    const int goals = suite.environment(name).numTrajectories();
    if (options.goal > goals)
      throw std::invalid_argument("record: environment '" + name + "' has goals 1.." +
                                  std::to_string(goals) + ", not " + std::to_string(options.goal));
    total += options.runs * (options.goal > 0 ? 1 : goals);
  }

  // The method must fly ViGO's planner on an occupancy map. With obstacle memory, what is
  // recorded is the obstacle list the call planned against (lastPlan().obstacles).
  const MethodSpec method = runner.method(options.method);
  const ConfigNode planner_cfg = method.node().at("planner");
  if (planner_cfg.getString("type") != "vigo")
    throw ConfigError(
        method.file, 0, "planner.type",
        "record-problems records the planning calls of a ViGO planner (type: vigo), not '" +
            planner_cfg.getString("type") + "'");
  const std::string mode = method.node().at("perception").getString("mode");
  if (mode != "vision" && mode != "map_only")
    throw ConfigError(
        method.file, 0, "perception.mode",
        "record-problems needs an occupancy map (vision or map_only), not '" + mode + "'");

  std::vector<EpisodeTask> tasks;  // in the order their problems are kept
  for (const auto& name : envs) {
    const EnvironmentSpec& env = suite.environment(name);
    for (int run = 0; run < options.runs; ++run)
      for (int goal = 1; goal <= env.numTrajectories(); ++goal)
        if (options.goal == 0 || goal == options.goal)
          tasks.push_back(EpisodeTask{options.method, name, run, goal});
  }

  // One episode (in a worker): its selected planning calls, in the problem file's layout.
  auto work = [&](long i) {
    const EpisodeTask& t = tasks[i];
    crashTestHooks(t);
    std::vector<RecordedProblem> problems;
    int seen_replans = 0;
    int calls = 0;
    EpisodeOptions eo;
    eo.on_planner_tick = [&](const PlannerInput& in, const Planner& planner,
                             const Perception& perception) {
      if (planner.stats().replans == seen_replans) return;  // no planning call this tick
      seen_replans = planner.stats().replans;
      if (calls++ % options.every != 0) return;
      const PlannerDiagnostics planned = planner.diagnostics();
      if (!planned.last_call)
        throw std::logic_error("record-problems: the planner does not report its planning calls");
      const PlannerDiagnostics::Call& call = *planned.last_call;
      const std::optional<PerceptionDiagnostics::Grid> grid = perception.diagnostics().map_grid;
      if (!grid) throw std::logic_error("record-problems: the static map is not an occupancy map");
      RecordedProblem p;
      p.env = t.env;
      p.run = t.run;
      p.goal_index = t.goal;
      p.time_s = in.time_s;
      p.start = call.start;
      p.start_yaw = call.start_yaw;
      p.goal = in.goal;
      p.obstacles = call.obstacles;
      p.map = snapshotMap(*in.map, grid->origin, grid->dims);
      p.recorded_success = call.success;
      if (p.recorded_success && call.trajectory.cols() > 0)
        p.recorded_control_points = call.trajectory;
      problems.push_back(std::move(p));
    };
    runner.run(t.env, t.method, t.run, t.goal, eo);
    return encodeProblems(problems);
  };

  ProblemSet set;
  set.description = "suite " + suite.file + ", method " + options.method + ", every " +
                    std::to_string(options.every) + " planning calls, code " + codeVersion();
  WorkerPoolOptions workers;
  workers.jobs = options.jobs;
  runInWorkersInOrder(
      tasks.size(), work,
      [&](long, std::string&& payload) {  // in episode order
        for (RecordedProblem& p : decodeProblems(payload)) set.problems.push_back(std::move(p));
      },
      [&](long i) {
        const EpisodeTask& t = tasks[i];
        return "episode " + t.env + " run " + std::to_string(t.run) + " goal " +
               std::to_string(t.goal) + " (method " + t.method + ")";
      },
      workers,
      [&](std::size_t done, std::size_t) {
        if (progress) progress(static_cast<int>(done), total);
      });
  return set;
}

namespace {

VehicleState startState(const RecordedProblem& problem) {
  VehicleState s;
  s.time_s = problem.time_s;
  s.position = problem.start.position;
  s.velocity = problem.start.velocity;
  s.acceleration = problem.start.acceleration;
  s.attitude = Quat(Eigen::AngleAxisd(problem.start_yaw, Vec3::UnitZ()));
  return s;
}

}  // namespace

ReplayResult replayVigo(const RecordedProblem& problem, const VigoPlannerConfig& config) {
  VigoPlanner planner(config);
  const VehicleState start = startState(problem);
  planner.reset(start, problem.goal);
  PlannerInput in;
  in.time_s = problem.time_s;
  in.state = start;
  in.map = &problem.map;
  in.obstacles = problem.obstacles;
  in.goal = problem.goal;
  planner.tick(in);
  ReplayResult r;
  r.success = planner.lastPlan().success;
  r.wall_ms = planner.lastPlan().wall_ms;
  r.reguide_iterations = planner.lastPlan().reguide_iterations;
  if (r.success && planner.trajectory()) r.control_points = planner.trajectory()->controlPoints();
  return r;
}

ReplayResult replayEgo(const RecordedProblem& problem, const EgoPlannerConfig& config) {
  const EgoPlannerManager manager(config);
  const EgoMapView map(problem.map, config.virtual_ground_m, config.virtual_ceil_m);
  BsplineState start = problem.start;
  Vec3 goal = problem.goal;
  goal.z() = config.flight_height_m;  // EGO flies its goals at the fixed height
  Vec3 target, velocity;
  egoLocalTarget(start.position, goal, 0.0, start.position, config, &target, &velocity);
  const EgoReplanResult res = manager.reboundReplan(
      start, target, velocity, EgoInitMode::kPolynomial, nullptr, 0.0, 0, 0, map);
  ReplayResult r;
  r.success = res.success;
  r.wall_ms = res.wall_ms;
  if (res.success) r.control_points = res.optimizer.trajectory.controlPoints();
  return r;
}

}  // namespace vigo
