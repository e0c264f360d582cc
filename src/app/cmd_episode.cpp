#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "results/episode_fields.h"
#include "runner/episode_runner.h"
#include "sensors/depth_camera.h"
#include "sim/scenario.h"
#include "viz/episode_map.h"
#include "viz/episode_video.h"

namespace vigo::app {

namespace fs = std::filesystem;

void addEpisodeCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "episode", "Fly one trajectory (goal G-1 -> goal G of run R) and print its outcome as JSON");
  struct Opts {
    std::string suite, env, method{"vigo"}, dump, configs, video, map;
    int goal{1}, run{0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("suite", o->suite, "Suite YAML file")->required();
  cmd->add_option("--env", o->env, "Environment name")->required();
  cmd->add_option("--goal", o->goal, "Goal index G (1..7): the drone flies from goal G-1 to goal G")
      ->required();
  cmd->add_option("--run", o->run, "Run index (seeds the moving obstacles and the noise)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--method", o->method, "Method name: configs/<name>.yaml")->capture_default_str();
  cmd->add_option("--configs", o->configs,
                  "Directory of method configs (default: configs/ beside scenarios/)");
  cmd->add_option(
      "--dump", o->dump,
      "Write depth frames (16-bit PNG, mm) and the flown trajectory (CSV) to this directory");
  cmd->add_option("--video", o->video,
                  "Write an MP4 of the episode: chase view beside the depth image with boxes, "
                  "tracks, cones, trajectory and guide points");
  cmd->add_option("--map", o->map,
                  "Write a top-down PNG of the episode: obstacles, people's paths, trajectory "
                  "coloured by speed, goals, outcome");
  *run = [=] {
    const SuiteSpec s = loadSuite(o->suite);
    EpisodeRunner runner(s, configsDirFor(o->suite, o->configs));
    EpisodeOptions opts;
    EpisodeTrace trace;
    if (!o->dump.empty()) {
      fs::create_directories(o->dump);
      opts.trace = &trace;
      const std::string dir = o->dump;
      opts.on_frame = [dir](int i, const DepthFrame& f) {
        std::ostringstream name;
        name << dir << "/depth_" << std::setw(5) << std::setfill('0') << i << ".png";
        writeDepthPng(f, name.str());
      };
    }
    VideoStyle vs;
    vs.title = o->env + " | " + o->method + " | run " + std::to_string(o->run) + " | goal " +
               std::to_string(o->goal);
    EpisodeVideoWriter video(vs);
    if (!o->video.empty()) {
      video.open(o->video);
      opts.on_view = video.onView();
    }
    if (!o->map.empty()) opts.trace = &trace;
    const EpisodeResult r = runner.run(o->env, o->method, o->run, o->goal, opts);
    video.close();
    if (!o->map.empty()) {
      const EnvironmentSpec& env = s.environment(o->env);
      const auto movers =
          instantiateMovingObstacles(env, runSeed(s.seed, o->env, o->run), env.goals[o->goal - 1],
                                     s.episode.start_clearance_m, s.episode.time_limit_s);
      writeEpisodeMap(env, movers, trace, r, o->map);
    }
    if (!o->dump.empty()) {
      std::ofstream csv(o->dump + "/trajectory.csv");
      csv << "t,x,y,z,vx,vy,vz,yaw,sx,sy,sz,holding\n" << std::setprecision(9);
      for (const auto& p : trace.samples)
        csv << p.t << "," << p.position.x() << "," << p.position.y() << "," << p.position.z() << ","
            << p.velocity.x() << "," << p.velocity.y() << "," << p.velocity.z() << "," << p.yaw
            << "," << p.setpoint.x() << "," << p.setpoint.y() << "," << p.setpoint.z() << ","
            << p.holding << "\n";
      if (!csv) throw std::runtime_error(o->dump + "/trajectory.csv: cannot write");
    }
    // The episode's fields as everywhere (results/episode_fields.h), and the speed.
    nlohmann::ordered_json j = r;
    j["timings"]["sim_seconds_per_wall_second"] =
        r.timings.wall_ms > 0 ? r.flight_time_s / (r.timings.wall_ms / 1000.0) : 0.0;
    std::cout << j.dump() << "\n";
    return 0;
  };
}

}  // namespace vigo::app
