// Replanning cost of the ViGO planner. With --problems=FILE (written by `vigo record-problems`,
// e.g. from run 0 of the paper suite) on those recorded planning calls: every problem replayed
// by a fresh planner; the counters report the median and p99 wall time per replan, the mean
// number of re-guide iterations, the success rate and the share of replays whose outcome and
// trajectory match the episode's. Always also on a fixed synthetic set (pillar fields and
// corridors, 0-3 moving obstacles, fixed seeds).
//   build/tests/benchmarks/bench_planning --problems=FILE [--method=NAME] --benchmark_repetitions=5
// --method: the ViGO method of configs/ whose planner replays them (default vigo); use the
// method the problems were recorded with.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "../planning/grid_map.h"
#include "core/rng.h"
#include "planning/vigo_planner.h"
#include "recorded_problems.h"
#include "runner/method_registry.h"
#include "runner/problem_recorder.h"

namespace vigo {
namespace {

using testing::GridMap;

struct Problem {
  std::unique_ptr<GridMap> map;
  VehicleState start;
  Vec3 goal{Vec3::Zero()};
  std::vector<DynamicObstacle> obstacles;
};

std::vector<DynamicObstacle> walkers(Rng& rng, int count, double x_lo, double x_hi) {
  std::vector<DynamicObstacle> out;
  for (int i = 0; i < count; ++i) {
    DynamicObstacle o;
    o.id = i;
    o.position = Vec3(rng.uniform(x_lo, x_hi), rng.uniform(-3.0, 3.0), 0.9);
    const double heading = rng.uniform(-M_PI, M_PI), speed = rng.uniform(0.5, 1.5);
    o.velocity = Vec3(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    o.size = Vec3(0.5, 0.5, 1.8);
    out.push_back(o);
  }
  return out;
}

Problem pillarProblem(std::uint64_t seed, int movers) {
  Rng rng(seed);
  Problem p;
  p.map = std::make_unique<GridMap>(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  std::vector<std::pair<Vec2, double>> placed;
  for (int tries = 0; tries < 2000 && placed.size() < 20; ++tries) {
    const Vec2 c(rng.uniform(1.5, 9.0), rng.uniform(-4.0, 4.0));
    const double r = rng.uniform(0.15, 0.35);
    bool ok = c.norm() > 1.5;
    for (const auto& q : placed) ok = ok && (c - q.first).norm() > r + q.second + 1.2;
    if (!ok) continue;
    placed.emplace_back(c, r);
    p.map->addCylinder(c, r, 0.0, 3.0);
  }
  p.start.position = Vec3(0, 0, 1);
  p.start.velocity = Vec3(rng.uniform(0.0, 1.2), rng.uniform(-0.3, 0.3), 0.0);
  p.goal = Vec3(15, rng.uniform(-2, 2), 1);
  p.obstacles = walkers(rng, movers, 2.0, 7.0);
  return p;
}

Problem corridorProblem(std::uint64_t seed, int movers) {
  Rng rng(seed);
  Problem p;
  p.map = std::make_unique<GridMap>(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  p.map->addBox(Box3{Vec3(8, 2.6, 1.5), Vec3(22, 0.2, 3)});
  p.map->addBox(Box3{Vec3(8, -2.6, 1.5), Vec3(22, 0.2, 3)});
  for (int i = 0; i < 4; ++i) {
    const double x = 2.0 + 2.0 * i + rng.uniform(-0.3, 0.3);
    const double side = (i % 2 == 0) ? 1.0 : -1.0;
    p.map->addBox(Box3{Vec3(x, side * rng.uniform(0.8, 1.6), 1.0), Vec3(0.6, 1.6, 2.0)});
  }
  p.start.position = Vec3(0, 0, 1);
  p.start.velocity = Vec3(rng.uniform(0.0, 1.2), 0.0, 0.0);
  p.goal = Vec3(16, 0, 1);
  p.obstacles = walkers(rng, movers, 2.0, 6.0);
  for (DynamicObstacle& o : p.obstacles) o.position.y() = rng.uniform(-1.5, 1.5);
  return p;
}

const std::vector<Problem>& problems() {
  static const std::vector<Problem> set = [] {
    std::vector<Problem> v;
    for (std::uint64_t s = 0; s < 24; ++s)
      v.push_back(pillarProblem(1000 + s, static_cast<int>(s % 4)));
    for (std::uint64_t s = 0; s < 16; ++s)
      v.push_back(corridorProblem(2000 + s, static_cast<int>(s % 4)));
    return v;
  }();
  return set;
}

// The planner that replays the problems: that of --method=NAME (default vigo), a ViGO method
// of configs/ with its base: chain, read once in main (record and replay with the same
// method, or same_as_episode says little).
VigoPlannerConfig g_config;

const VigoPlannerConfig& vigoConfig() { return g_config; }

void recordedReplan(benchmark::State& state, const ProblemSet* set) {
  const VigoPlannerConfig config = vigoConfig();
  std::vector<double> ms;
  double reguides = 0.0;
  int successes = 0, agree = 0, plans = 0;
  for (auto _ : state) {
    for (const RecordedProblem& p : set->problems) {
      const ReplayResult r = replayVigo(p, config);
      benchmark::DoNotOptimize(r.success);
      ms.push_back(r.wall_ms);
      reguides += r.reguide_iterations;
      successes += r.success ? 1 : 0;
      agree += (r.success == p.recorded_success &&
                (!r.success || r.control_points == p.recorded_control_points))
                   ? 1
                   : 0;
      ++plans;
    }
  }
  benchtools::reportTimes(state, ms);
  state.counters["mean_reguide_iters"] = plans > 0 ? reguides / plans : 0.0;
  state.counters["success_rate"] = plans > 0 ? static_cast<double>(successes) / plans : 0.0;
  state.counters["same_as_episode"] = plans > 0 ? static_cast<double>(agree) / plans : 0.0;
  state.counters["problems"] = static_cast<double>(set->problems.size());
}

void BM_VigoReplanSynthetic(benchmark::State& state) {
  const VigoPlannerConfig config = vigoConfig();
  const auto& set = problems();
  std::vector<double> ms;
  double reguides = 0.0;
  int successes = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const Problem& p = set[k++ % set.size()];
    VigoPlanner planner(config);
    planner.reset(p.start, p.goal);
    PlannerInput in;
    in.time_s = 0.0;
    in.state = p.start;
    in.map = p.map.get();
    in.obstacles = p.obstacles;
    in.goal = p.goal;
    planner.tick(in);
    benchmark::DoNotOptimize(planner.setpoint(0.05));
    ms.push_back(planner.lastPlan().wall_ms);
    reguides += planner.lastPlan().reguide_iterations;
    successes += planner.lastPlan().success ? 1 : 0;
  }
  benchtools::reportTimes(state, ms);
  state.counters["mean_reguide_iters"] = reguides / static_cast<double>(ms.size());
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(ms.size());
  state.counters["problems"] = static_cast<double>(set.size());
}
BENCHMARK(BM_VigoReplanSynthetic)->Iterations(400)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vigo

int main(int argc, char** argv) {
  std::string method = vigo::benchtools::takeArgument(&argc, argv, "--method=");
  if (method.empty()) method = "vigo";
  try {
    const vigo::MethodSpec m = vigo::loadMethod(method, std::string(VIGO_SOURCE_DIR) + "/configs");
    const vigo::ConfigNode planner = m.node().at("planner");
    if (planner.getString("type", "") != "vigo") {
      std::cerr << "error: --method=" << method << ": not a ViGO method (planner.type)\n";
      return 2;
    }
    vigo::g_config = vigo::VigoPlannerConfig::fromConfig(planner);
  } catch (const std::exception& e) {
    std::cerr << "error: --method=" << method << ": " << e.what() << "\n";
    return 2;
  }
  return vigo::benchtools::recordedBenchmarkMain(argc, argv, "BM_VigoReplanRecorded",
                                                 vigo::recordedReplan);
}
