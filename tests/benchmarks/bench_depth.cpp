// Depth frame cost: scene update + render + read + conversion to metres at 640x480, in each
// environment of the paper suite, from the start pose of each trajectory in turn.
#include <benchmark/benchmark.h>

#include "sensors/depth_camera.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace {

void BM_DepthFrame(benchmark::State& state, const std::string& env_name, bool noise) {
  using namespace vigo;
  SuiteSpec s = loadSuite(std::string(VIGO_SOURCE_DIR) + "/scenarios/paper.yaml");
  s.camera.noise = noise;
  const EnvironmentSpec& env = s.environment(env_name);
  auto movers =
      instantiateMovingObstacles(env, runSeed(s.seed, env.name, 0), env.goals[0], 1.5, 40);
  World world(env, std::move(movers), s.camera, s.episode, env.goals[0], 0.0);
  DepthCamera cam(world, s.camera, 1);
  DepthFrame frame;
  int i = 0;
  for (auto _ : state) {
    // Walk through the trajectory start poses, looking at the next goal.
    const int g = i % env.numTrajectories();
    const Vec3 a = env.goals[g], b = env.goals[g + 1];
    world.setVehiclePose(a, std::atan2(b.y() - a.y(), b.x() - a.x()));
    world.placeMovers(0.1 * i);
    world.updateKinematics();
    cam.render(&frame);
    benchmark::DoNotOptimize(frame.depth_m.data());
    ++i;
  }
}

BENCHMARK_CAPTURE(BM_DepthFrame, corridor, "corridor", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DepthFrame, forest, "forest", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DepthFrame, hall, "hall", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DepthFrame, corridor_noise, "corridor", true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
