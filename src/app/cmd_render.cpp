#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "core/rng.h"
#include "sensors/depth_camera.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo::app {

namespace {
std::vector<double> parseNumbers(const std::string& text, std::size_t n, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(what + ": '" + item + "' is not a number");
    }
  }
  if (v.size() != n)
    throw std::invalid_argument(what + ": expected " + std::to_string(n) +
                                " comma-separated numbers");
  return v;
}
}  // namespace

void addRenderCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "render",
      "Render one depth frame at a pose and write it as a 16-bit PNG (millimetres, 0 = invalid)");
  struct Opts {
    std::string suite, env, pose, out, noise;
    int run{0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("suite", o->suite, "Suite YAML file")->required();
  cmd->add_option("--env", o->env, "Environment name")->required();
  cmd->add_option(
         "--pose", o->pose,
         "Drone body pose x,y,z,yaw (m, m, m, rad); the camera sits at the suite's camera offset")
      ->required();
  cmd->add_option("--out", o->out, "Output PNG file")->required();
  cmd->add_option("--run", o->run,
                  "Run index: moving obstacles are placed as at time 0 of this run")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--noise", o->noise, "Override the suite's noise model: none or d435i")
      ->check(CLI::IsMember({"none", "d435i"}));
  *run = [=] {
    const std::vector<double> p = parseNumbers(o->pose, 4, "--pose");
    const SuiteSpec s = loadSuite(o->suite);
    const EnvironmentSpec& env = s.environment(o->env);
    CameraSpec cam = s.camera;
    if (!o->noise.empty()) cam.noise = o->noise == "d435i";
    const Vec3 pos(p[0], p[1], p[2]);
    auto movers = instantiateMovingObstacles(env, runSeed(s.seed, env.name, o->run), env.goals[0],
                                             s.episode.start_clearance_m, s.episode.time_limit_s);
    World world(env, std::move(movers), cam, s.episode, pos, p[3]);
    world.setVehiclePose(pos, p[3]);
    world.placeMovers(0.0);
    world.updateKinematics();
    DepthCamera camera(world, cam, deriveSeed(runSeed(s.seed, env.name, o->run), "render_noise"));
    DepthFrame frame;
    camera.render(&frame);
    writeDepthPng(frame, o->out);
    std::cout << "wrote " << o->out << " (" << frame.intrinsics.width << "x"
              << frame.intrinsics.height << ")\n";
    return 0;
  };
}

}  // namespace vigo::app
