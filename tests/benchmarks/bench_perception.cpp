// Cost per 640x480 depth frame of the perception stage on a synthetic corridor flight:
// walls, pillars and two walking people, camera flying forward at 1 m/s, stereo noise on.
// Each iteration is one frame; only processFrame is timed (manual time), the rendering is not.
// Counters: median_ms and p99_ms over the frames of one repetition.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "../perception/synthetic_scene.h"
#include "core/config.h"
#include "perception/perception_modes.h"

namespace vigo {
namespace {

constexpr int kFrames = 240;  // 8 s at 30 Hz

Box3 worldBounds() { return test::makeBox(Vec3(-2, -15, 0), Vec3(58, 15, 3)); }

std::vector<Box3> corridorAt(double t) {
  std::vector<Box3> s{test::makeBox(Vec3(-2, -15, -0.5), Vec3(58, 15, 0)),  // ground
                      test::makeBox(Vec3(-2, -2.8, 0), Vec3(58, -2.5, 3)),  // walls
                      test::makeBox(Vec3(-2, 2.5, 0), Vec3(58, 2.8, 3))};
  for (int i = 0; i < 8; ++i) {  // pillars, alternating sides
    const double x = 4.0 + 3.0 * i, y = (i % 2 == 0) ? 1.3 : -1.4;
    s.push_back(test::makeBox(Vec3(x, y - 0.2, 0), Vec3(x + 0.4, y + 0.2, 3)));
  }
  // Person 1 patrols across the corridor at 0.8 m/s; person 2 walks towards the camera.
  const double phase = std::fmod(0.8 * t, 7.2);
  const double y1 = -1.8 + (phase < 3.6 ? phase : 7.2 - phase);
  s.push_back(test::personBox(7.0, y1));
  s.push_back(test::personBox(14.0 - 0.8 * t, 0.3));
  return s;
}

ConfigNode perceptionConfig(const std::string& mode) {
  ConfigNode c = loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/perception.yaml");
  YAML::Node n = YAML::Clone(c.yaml());
  n["mode"] = mode;
  return ConfigNode(n, c.file(), "");
}

void runFlight(benchmark::State& state, const std::string& mode) {
  const auto perception = makePerception(perceptionConfig(mode), worldBounds());
  Rng rng(42);
  test::DepthNoise noise;
  noise.enabled = true;
  std::vector<double> ms;
  ms.reserve(kFrames);
  int i = 0;
  std::size_t dynamic_reports = 0;
  for (auto _ : state) {
    const double t = i / 30.0;
    const DepthFrame f =
        test::renderDepth(corridorAt(t), test::levelCameraPose(Vec3(t, 0.0, 1.0), 0.0), t,
                          test::d435Intrinsics(), noise, &rng);
    PerceptionInput in;
    in.frame = &f;
    const auto t0 = std::chrono::steady_clock::now();
    perception->processFrame(in);
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(s);
    ms.push_back(1e3 * s);
    dynamic_reports += perception->dynamicObstacles().size();
    ++i;
  }
  std::sort(ms.begin(), ms.end());
  const auto pct = [&ms](double q) {
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * (ms.size() - 1) + 0.5))];
  };
  state.counters["median_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = ms.back();
  state.counters["dyn_per_frame"] =
      static_cast<double>(dynamic_reports) / std::max<std::size_t>(1, ms.size());
}

void BM_VisionPipeline(benchmark::State& state) { runFlight(state, "vision"); }
void BM_MapOnly(benchmark::State& state) { runFlight(state, "map_only"); }

BENCHMARK(BM_VisionPipeline)
    ->Iterations(kFrames)
    ->Repetitions(5)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MapOnly)
    ->Iterations(kFrames)
    ->Repetitions(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vigo

BENCHMARK_MAIN();
