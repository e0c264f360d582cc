#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "runner/track_eval.h"

namespace vigo::app {

void addTrackEvalCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "track-eval",
      "Fly a suite's episodes and compare every confirmed dynamic track with the true moving\n"
      "obstacle it belongs to (the paper's Table I): position, velocity and size errors, recall\n"
      "of the true obstacles in view, and static objects called dynamic");
  struct Opts {
    std::string suite, env, format{"md"}, method{"vigo"}, configs, samples;
    int runs{1}, first_run{0};
    int jobs{static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
    double obstacle_speed{0.0}, turn_rate{-1.0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("suite", o->suite, "Suite YAML file")->required();
  cmd->add_option("--env", o->env, "Only this environment (default: all)");
  cmd->add_option("--runs", o->runs, "Runs per environment")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--first-run", o->first_run,
                  "Index of the first run (as `vigo bench --first-run`: runs past the suite's "
                  "own are a held-out check)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs,
                  "Worker processes flying the episodes (the output is the same for any number)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--method", o->method, "Method whose perception is evaluated")
      ->capture_default_str();
  cmd->add_option("--format", o->format, "md or json")
      ->check(CLI::IsMember({"md", "json"}))
      ->capture_default_str();
  cmd->add_option("--configs", o->configs, "Directory of method configs");
  cmd->add_option(
      "--samples", o->samples,
      "Also write one CSV line per matched track sample (M), false dynamic sample (F), in-view\n"
      "true obstacle (V) and detected track (T) to this file, for breaking the errors down\n"
      "(columns: src/runner/track_eval.cpp)");
  cmd->add_option(
         "--obstacle-speed", o->obstacle_speed,
         "Every moving obstacle walks at this speed (m/s) instead of its environment's range")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option(
         "--turn-rate", o->turn_rate,
         "Every moving obstacle stops and turns in place at waypoints at this rate (rad/s; 0 =\n"
         "at once). The authors' simulator: --obstacle-speed 0.5 --turn-rate 0.8")
      ->check(CLI::Range(0.0, 100.0));
  *run = [=] {
    SuiteSpec suite = loadSuite(o->suite);
    for (EnvironmentSpec& env : suite.environments) {
      if (o->obstacle_speed > 0.0) setObstacleSpeed(env, o->obstacle_speed);
      if (o->turn_rate >= 0.0) setObstacleTurnRate(env, o->turn_rate);
    }
    EpisodeRunner runner(suite, configsDirFor(o->suite, o->configs));
    TrackEvalOptions opt;
    opt.method = o->method;
    opt.runs = o->runs;
    opt.first_run = o->first_run;
    opt.jobs = o->jobs;
    if (!o->env.empty()) opt.envs = {suite.environment(o->env).name};
    std::ofstream samples;
    if (!o->samples.empty()) {
      samples.open(o->samples);
      if (!samples) throw std::runtime_error("cannot write " + o->samples);
      samples << std::setprecision(5);
      opt.samples = &samples;
    }
    const TrackEvalReport rep = evaluateTracking(runner, opt);
    auto toJson = [](const TrackEvalResult& r) {
      nlohmann::ordered_json j;
      j["position_error_m"] = r.position_error_m;
      j["velocity_error_mps"] = r.velocity_error_mps;
      j["size_error_m"] = r.size_error_m;
      j["recall"] = r.recall;
      j["false_dynamic"] = r.false_dynamic;
      j["matched_samples"] = r.matched_samples;
      // The recall's counts, so that runs of single environments can be combined.
      j["in_view_samples"] = r.in_view_samples;
      j["in_view_matched"] = r.in_view_matched;
      return j;
    };
    if (o->format == "json") {
      nlohmann::ordered_json j = toJson(rep.total);
      j["episodes"] = rep.episodes;
      for (const auto& [env, r] : rep.per_env) j["environments"][env] = toJson(r);
      std::cout << j.dump() << "\n";
      return 0;
    }
    std::cout << "| environment | position error (m) | velocity error (m/s) | size error (m) | "
                 "recall | false dynamic |\n"
              << "|---|---|---|---|---|---|\n"
              << std::fixed;
    auto row = [](const std::string& name, const TrackEvalResult& r) {
      std::cout << "| " << name << " | " << std::setprecision(3) << r.position_error_m << " | "
                << r.velocity_error_mps << " | " << r.size_error_m << " | " << std::setprecision(2)
                << r.recall << " | " << r.false_dynamic << " |\n";
    };
    for (const auto& [env, r] : rep.per_env) row(env, r);
    row("all", rep.total);
    std::cout << "| paper (simulation) | 0.09 | 0.10 | 0.25 | | |\n";
    return 0;
  };
}

}  // namespace vigo::app
