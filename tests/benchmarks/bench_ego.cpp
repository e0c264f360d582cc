// Replanning cost of the EGO-style planner (one reboundReplan: polynomial init, fit, pairs,
// rebound optimization, refine) on synthetic planning problems with fixed seeds: random
// pillar fields and a corridor with pillars, a 7.5 m local target at cruise speed. Reports
// the median and 99th percentile wall time per plan as counters (EGO-Planner reports
// 0.81 ms per plan, Table III of its paper). With --problems=FILE (written by
// `vigo record-problems`) also on the recorded planning problems that bench_planning times
// ViGO on: one reboundReplan from each recorded start state toward EGO's own local target.
//   build/tests/benchmarks/bench_ego --problems=FILE --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "../planning/grid_map.h"
#include "core/rng.h"
#include "planning/ego_planner.h"
#include "recorded_problems.h"
#include "runner/problem_recorder.h"

namespace vigo {
namespace {

using testing::GridMap;

struct Problem {
  std::unique_ptr<GridMap> map;
  BsplineState start;
  Vec3 target{Vec3::Zero()};
  Vec3 target_velocity{Vec3::Zero()};
};

// Pillars (radius 0.15-0.35 m) in a 10 x 8 m box ahead of the start, `density` per m^2 (0.25-0.4
// here), none within 1 m of the start or the target.
Problem pillarField(std::uint64_t seed, double density) {
  Problem p;
  p.map = std::make_unique<GridMap>(Vec3(-2, -5, 0), Vec3(14, 10, 3), 0.1, 0.25);
  p.start.position = Vec3(0, 0, 1);
  p.start.velocity = Vec3(1.0, 0, 0);
  p.target = Vec3(7.5, 0, 1);
  p.target_velocity = Vec3(1.5, 0, 0);
  Rng rng(seed);
  const int count = static_cast<int>(density * 10.0 * 8.0);
  for (int k = 0; k < count; ++k) {
    const Vec2 c(rng.uniform(0.5, 10.5), rng.uniform(-4.0, 4.0));
    if ((c - p.start.position.head<2>()).norm() < 1.0 || (c - p.target.head<2>()).norm() < 1.0)
      continue;
    p.map->addCylinder(c, rng.uniform(0.15, 0.35), 0.0, 3.0);
  }
  return p;
}

// A 3 m wide corridor with pillars and boxes at seeded positions along it.
Problem corridor(std::uint64_t seed) {
  Problem p;
  p.map = std::make_unique<GridMap>(Vec3(-2, -2.5, 0), Vec3(14, 5, 3), 0.1, 0.25);
  p.map->addBox(Box3{Vec3(5, 1.6, 1.25), Vec3(14, 0.2, 2.5)});
  p.map->addBox(Box3{Vec3(5, -1.6, 1.25), Vec3(14, 0.2, 2.5)});
  p.start.position = Vec3(0, 0, 1);
  p.start.velocity = Vec3(1.0, 0, 0);
  p.target = Vec3(7.5, 0, 1);
  p.target_velocity = Vec3(1.5, 0, 0);
  Rng rng(seed);
  for (int k = 0; k < 4; ++k) {
    const double x = 1.5 + 1.5 * k + rng.uniform(-0.3, 0.3);
    const double y = rng.uniform(-0.8, 0.8);
    if (k % 2 == 0)
      p.map->addCylinder(Vec2(x, y), rng.uniform(0.2, 0.35), 0.0, 2.5);
    else
      p.map->addBox(Box3{Vec3(x, y, 0.9), Vec3(0.6, 0.6, 1.8)});
  }
  return p;
}

EgoPlannerConfig egoConfig() {
  return EgoPlannerConfig::fromConfig(
      loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/ego.yaml").at("planner"));
}

void runProblems(benchmark::State& state, const std::vector<Problem>& problems) {
  const EgoPlannerConfig cfg = egoConfig();
  const EgoPlannerManager manager(cfg);
  std::vector<double> ms;
  int successes = 0, plans = 0;
  for (auto _ : state) {
    for (const Problem& p : problems) {
      const EgoMapView map(*p.map, cfg.virtual_ground_m, cfg.virtual_ceil_m);
      const EgoReplanResult r = manager.reboundReplan(
          p.start, p.target, p.target_velocity, EgoInitMode::kPolynomial, nullptr, 0.0, 0, 0, map);
      benchmark::DoNotOptimize(r.success);
      ms.push_back(r.wall_ms);
      successes += r.success ? 1 : 0;
      ++plans;
    }
  }
  benchtools::reportTimes(state, ms);
  state.counters["success"] = plans > 0 ? static_cast<double>(successes) / plans : 0.0;
  state.counters["plans"] = plans;
}

void BM_EgoReplanPillarField(benchmark::State& state) {
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    problems.push_back(pillarField(seed, 0.25 + 0.05 * (seed % 4)));
  runProblems(state, problems);
}
BENCHMARK(BM_EgoReplanPillarField)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_EgoReplanCorridor(benchmark::State& state) {
  std::vector<Problem> problems;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) problems.push_back(corridor(seed));
  runProblems(state, problems);
}
BENCHMARK(BM_EgoReplanCorridor)->Unit(benchmark::kMillisecond)->Iterations(5);

void recordedReplan(benchmark::State& state, const ProblemSet* set) {
  const EgoPlannerConfig cfg = egoConfig();
  std::vector<double> ms;
  int successes = 0, plans = 0;
  for (auto _ : state) {
    for (const RecordedProblem& p : set->problems) {
      const ReplayResult r = replayEgo(p, cfg);
      benchmark::DoNotOptimize(r.success);
      ms.push_back(r.wall_ms);
      successes += r.success ? 1 : 0;
      ++plans;
    }
  }
  benchtools::reportTimes(state, ms);
  state.counters["success"] = plans > 0 ? static_cast<double>(successes) / plans : 0.0;
  state.counters["plans"] = plans;
  state.counters["problems"] = static_cast<double>(set->problems.size());
}

}  // namespace
}  // namespace vigo

int main(int argc, char** argv) {
  return vigo::benchtools::recordedBenchmarkMain(argc, argv, "BM_EgoReplanRecorded",
                                                 vigo::recordedReplan);
}
