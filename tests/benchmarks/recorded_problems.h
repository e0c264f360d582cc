// Shared by the replanning benchmarks: the --problems=FILE argument (a file written by
// `vigo record-problems`), and the percentiles reported as counters.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "runner/problem_file.h"

namespace vigo::benchtools {

// Removes every `flag`VALUE argument (flag like "--problems=") from argv (Google Benchmark
// rejects unknown flags) and returns the last VALUE, or "" when absent.
inline std::string takeArgument(int* argc, char** argv, const char* flag) {
  std::string value;
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0)
      value = argv[i] + std::strlen(flag);
    else
      argv[out++] = argv[i];
  }
  *argc = out;
  return value;
}

// --problems=FILE: a file written by `vigo record-problems`.
inline std::string takeProblemsArgument(int* argc, char** argv) {
  return takeArgument(argc, argv, "--problems=");
}

// Loads the problem file; on a bad file prints the error and exits 2 (bad input).
inline ProblemSet loadProblemsOrExit(const std::string& path) {
  try {
    ProblemSet set = readProblemSet(path);
    std::cerr << path << ": " << set.problems.size() << " recorded planning problems ("
              << set.description << ")\n";
    return set;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    std::exit(2);
  }
}

// Nearest-rank quantile of an unsorted sample.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1,
                    static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}

inline void reportTimes(benchmark::State& state, const std::vector<double>& ms) {
  double sum = 0.0;
  for (double v : ms) sum += v;
  state.counters["mean_ms"] =
      ms.empty() ? 0.0 : sum / static_cast<double>(ms.size());  // EGO-Planner reports means
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["max_ms"] = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
}

// The main() of a replanning benchmark: with --problems=FILE, registers `name` running `run` on
// the loaded problems (3 passes per repetition), then runs the benchmarks as Google Benchmark does.
inline int recordedBenchmarkMain(int argc, char** argv, const char* name,
                                 void (*run)(benchmark::State&, const ProblemSet*)) {
  const std::string path = takeProblemsArgument(&argc, argv);
  static ProblemSet set;
  if (!path.empty()) {
    set = loadProblemsOrExit(path);
    benchmark::RegisterBenchmark(name, run, &set)->Iterations(3)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace vigo::benchtools
