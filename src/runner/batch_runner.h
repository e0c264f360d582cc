// The benchmark's batch: the ordered list of episodes of a suite, split into shards, run by a
// pool of worker processes (runner/worker_pool.h, one OSMesa context each) and written to the
// results store by the parent alone, one episode per transaction. Results never depend on the
// number of workers or on sharding: each episode is a pure function of its key.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "results/episode_result.h"
#include "results/result_store.h"
#include "runner/episode_runner.h"
#include "sim/scenario.h"

namespace vigo {

struct EpisodeTask {
  std::string method, env;
  int run{0}, goal{1};
};

// Every episode of the suite in a fixed order (environment, run, goal, method), runs
// first_run .. first_run + runs - 1; shard K of N (1-based) keeps the tasks whose index is K-1
// modulo N.
std::vector<EpisodeTask> planEpisodes(const SuiteSpec& suite,
                                      const std::vector<std::string>& methods, int runs,
                                      int shard_index, int shard_count, int first_run = 0);

struct BatchProgress {
  std::size_t done{0}, total{0};
  std::size_t success{0}, collision{0}, freeze{0};
};

// The time left of a batch, for the progress line only (never in a decision): the expected
// duration of every episode not yet finished, from the mean wall time of the finished ones of
// the same environment and method (else of the method, else of the environment, else of
// all), shared among the worker processes. The suite runs environment by environment, and
// episodes differ in length by environment and method, so the mean rate of the episodes so
// far is a poor guide to the rest.
class BatchEta {
 public:
  explicit BatchEta(const std::vector<EpisodeTask>& remaining);
  void finished(const std::string& env, const std::string& method, double wall_ms);
  // Seconds left with `jobs` workers; 0 when nothing has finished yet or nothing is left.
  double secondsLeft(int jobs) const;

 private:
  struct Stat {
    double sum_ms{0.0};
    long count{0};
    double mean() const { return count > 0 ? sum_ms / count : -1.0; }
  };
  std::map<std::pair<std::string, std::string>, long> left_;  // (env, method) -> episodes left
  std::map<std::pair<std::string, std::string>, Stat> by_pair_;
  std::map<std::string, Stat> by_method_, by_env_;
  Stat all_;
};

struct BatchOptions {
  int jobs{1};
  // Called after each stored episode (progress display).
  std::function<void(const BatchProgress&, const EpisodeResult&)> on_result;
  // Polled between episodes; returning true stops the batch (Ctrl-C).
  std::function<bool()> should_stop;
  // Seconds of wall clock after which an episode's worker is killed and the episode recorded
  // as lost (0: never). Only to give up on a hang: no result depends on it.
  double episode_timeout_s{0.0};
};

// Runs the tasks that are not yet in the store. Returns the number of episodes run. A worker
// that dies (a signal) or passes the episode timeout costs only its episode: it is recorded in
// the store's lost episodes (ResultStore::lostEpisodes), a fresh worker starts, and the rest
// runs. Throws std::runtime_error if an episode reports an error (the store keeps every
// episode finished before).
std::size_t runBatch(const EpisodeRunner& runner, const std::vector<EpisodeTask>& tasks,
                     ResultStore& store, const BatchOptions& options);

// Test hooks (tests/app): in a worker, the episode named "method/env/run/goal" in
// VIGO_TEST_CRASH_EPISODE makes its worker die of SIGSEGV, the one in VIGO_TEST_HANG_EPISODE
// makes it hang; nothing else reads them. Called by every command that runs episodes in
// worker processes (bench, track-eval, record-problems) before it runs the episode.
void crashTestHooks(const EpisodeTask& t);

// Lossless text form of a result, used between workers and the parent.
std::string serializeResult(const EpisodeResult& r);
EpisodeResult deserializeResult(const std::string& line);

// Digest of the inputs that define an experiment: the suite and environment files and the
// resolved method settings.
std::string experimentDigest(const SuiteSpec& suite,
                             const std::vector<std::string>& method_settings);

// One benchmark run of `methods` on the runner's suite: its identity (the suite and method
// digest, the seed, the code version) and the methods as the runner resolves them (sweep
// overrides included). `name`, `host` and `config_text` are the caller's.
struct Experiment {
  ExperimentInfo info;
  std::vector<std::string> methods;
  std::vector<MethodSpec> specs;  // parallel to methods
};
Experiment assembleExperiment(const EpisodeRunner& runner, const std::vector<std::string>& methods,
                              const std::string& name, const std::string& host,
                              const std::string& config_text);
// Creates (or, for a resume, opens) the experiment's database and registers its methods.
ResultStore openExperimentStore(const std::string& db, const Experiment& experiment);

}  // namespace vigo
