#include <algorithm>
#include <filesystem>
#include <iostream>
#include <thread>

#include "app/commands.h"
#include "runner/problem_file.h"
#include "runner/problem_recorder.h"

namespace vigo::app {

void addRecordProblemsCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "record-problems",
      "Fly a suite's episodes with a ViGO method and save its planning calls (start state, goal,\n"
      "moving obstacles, a voxel-exact copy of the occupancy map, and the plan it produced) to a\n"
      "problem file, for the replanning benchmarks:\n"
      "  vigo record-problems scenarios/ci.yaml --out build/paper_run0.problems\n"
      "  build/tests/benchmarks/bench_planning --problems=build/paper_run0.problems\n"
      "  build/tests/benchmarks/bench_ego --problems=build/paper_run0.problems\n"
      "The same suite, method and code give the same file, byte for byte");
  struct Opts {
    std::string suite, out, env, method{"vigo"}, configs;
    int runs{1}, every{10}, goal{0};
    int jobs{static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("suite", o->suite, "Suite YAML file")->required();
  cmd->add_option("--out", o->out, "Problem file to write (replaced only when complete)")
      ->required();
  cmd->add_option("--env", o->env, "Only this environment (default: all)");
  cmd->add_option("--goal", o->goal,
                  "Only this goal index G (flight G-1 -> G; default: every goal)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--runs", o->runs, "Runs per environment (0 .. N-1)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option(
         "--every", o->every,
         "Keep every k-th planning call of each episode (10 Hz replanning: 10 = once a second)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs,
                  "Worker processes flying the episodes (the file is the same for any number)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--method", o->method, "Method that flies (its planner must be ViGO)")
      ->capture_default_str();
  cmd->add_option("--configs", o->configs, "Directory of method configs");
  *run = [=] {
    const SuiteSpec suite = loadSuite(o->suite);
    EpisodeRunner runner(suite, configsDirFor(o->suite, o->configs));
    RecordOptions opt;
    opt.method = o->method;
    opt.runs = o->runs;
    opt.jobs = o->jobs;
    opt.every = o->every;
    opt.goal = o->goal;
    if (!o->env.empty()) opt.envs = {suite.environment(o->env).name};
    const ProblemSet set = recordProblems(runner, opt, [](int done, int total) {
      std::cerr << "\rrecord-problems: episode " << done << "/" << total << std::flush;
    });
    std::cerr << "\n";
    writeProblemSet(o->out, set);
    int ok = 0;
    for (const RecordedProblem& p : set.problems) ok += p.recorded_success ? 1 : 0;
    std::cout << "wrote " << set.problems.size() << " planning problems (" << ok
              << " planned successfully in the episodes) to " << o->out << " ("
              << std::filesystem::file_size(o->out) / 1024 << " KiB)\n";
    return 0;
  };
}

}  // namespace vigo::app
