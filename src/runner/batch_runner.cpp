#include "runner/batch_runner.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "results/code_version.h"
#include "results/episode_fields.h"
#include "runner/method_registry.h"
#include "runner/worker_pool.h"

namespace vigo {

std::vector<EpisodeTask> planEpisodes(const SuiteSpec& suite,
                                      const std::vector<std::string>& methods, int runs,
                                      int shard_index, int shard_count, int first_run) {
  std::vector<EpisodeTask> all;
  for (const auto& env : suite.environments)
    for (int run = first_run; run < first_run + runs; ++run)
      for (int goal = 1; goal <= env.numTrajectories(); ++goal)
        for (const auto& m : methods) all.push_back(EpisodeTask{m, env.name, run, goal});
  std::vector<EpisodeTask> mine;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shard_count)) == shard_index - 1)
      mine.push_back(all[i]);
  return mine;
}

BatchEta::BatchEta(const std::vector<EpisodeTask>& remaining) {
  for (const EpisodeTask& t : remaining) ++left_[{t.env, t.method}];
}

void BatchEta::finished(const std::string& env, const std::string& method, double wall_ms) {
  auto it = left_.find({env, method});
  if (it != left_.end() && it->second > 0) --it->second;
  for (Stat* s : {&by_pair_[{env, method}], &by_method_[method], &by_env_[env], &all_}) {
    s->sum_ms += wall_ms;
    ++s->count;
  }
}

double BatchEta::secondsLeft(int jobs) const {
  if (all_.count == 0) return 0.0;
  double ms = 0.0;
  long episodes = 0;
  for (const auto& [key, n] : left_) {
    if (n <= 0) continue;
    double mean = -1.0;
    if (auto p = by_pair_.find(key); p != by_pair_.end()) mean = p->second.mean();
    if (mean < 0)
      if (auto m = by_method_.find(key.second); m != by_method_.end()) mean = m->second.mean();
    if (mean < 0)
      if (auto e = by_env_.find(key.first); e != by_env_.end()) mean = e->second.mean();
    if (mean < 0) mean = all_.mean();
    ms += n * mean;
    episodes += n;
  }
  const long workers = std::max<long>(1, std::min<long>(jobs, episodes));
  return ms / 1000.0 / static_cast<double>(workers);
}

std::string serializeResult(const EpisodeResult& r) { return nlohmann::ordered_json(r).dump(); }

EpisodeResult deserializeResult(const std::string& line) {
  return nlohmann::json::parse(line).get<EpisodeResult>();
}

std::string experimentDigest(const SuiteSpec& suite,
                             const std::vector<std::string>& method_settings) {
  TrajectoryDigest d;  // FNV-1a over bytes, reused for text
  auto addText = [&](const std::string& s) {
    for (char c : s) d.add(static_cast<double>(static_cast<unsigned char>(c)));
  };
  auto addFile = [&](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    addText(path.substr(path.find_last_of('/') + 1));
    addText(ss.str());
  };
  addFile(suite.file);
  for (const auto& e : suite.environments) addFile(e.file);
  for (const auto& m : method_settings) addText(m);
  return d.hex();
}

Experiment assembleExperiment(const EpisodeRunner& runner, const std::vector<std::string>& methods,
                              const std::string& name, const std::string& host,
                              const std::string& config_text) {
  Experiment e;
  e.methods = methods;
  std::vector<std::string> settings;
  for (const auto& m : methods) {
    e.specs.push_back(runner.method(m));
    // A bad key of a method is an error now, before the database is opened, not at its first
    // episode.
    if (!runner.suite().environments.empty())
      validateMethod(e.specs.back(), runner.suite().environments.front().bounds());
    settings.push_back(m + "\n" + e.specs.back().settings());
  }
  e.info.suite_name = name;
  e.info.suite_digest = experimentDigest(runner.suite(), settings);
  e.info.seed = runner.suite().seed;
  e.info.code_version = codeVersion();
  e.info.host = host;
  e.info.config_text = config_text;
  return e;
}

ResultStore openExperimentStore(const std::string& db, const Experiment& experiment) {
  ResultStore store = ResultStore::createOrOpen(db, experiment.info);
  for (std::size_t i = 0; i < experiment.methods.size(); ++i)
    store.registerMethod(experiment.methods[i], experiment.specs[i].settings());
  return store;
}

void crashTestHooks(const EpisodeTask& t) {
  auto hooked = [&](const char* variable) {
    const char* v = std::getenv(variable);
    return v && std::string(v) == t.method + "/" + t.env + "/" + std::to_string(t.run) + "/" +
                                      std::to_string(t.goal);
  };
  if (hooked("VIGO_TEST_CRASH_EPISODE")) std::raise(SIGSEGV);
  while (hooked("VIGO_TEST_HANG_EPISODE")) pause();
}

std::size_t runBatch(const EpisodeRunner& runner, const std::vector<EpisodeTask>& tasks,
                     ResultStore& store, const BatchOptions& options) {
  const std::set<EpisodeId> done = store.completedEpisodes();
  std::vector<long> todo;
  BatchProgress progress;
  progress.total = tasks.size();
  std::map<EpisodeId, Outcome> stored;
  for (const auto& r : store.episodes(false)) stored[episodeId(r.key)] = r.outcome;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const EpisodeId id{tasks[i].method, tasks[i].env, tasks[i].run, tasks[i].goal};
    if (done.count(id)) {
      ++progress.done;
      const Outcome o = stored[id];
      progress.success += o == Outcome::Success;
      progress.collision += o == Outcome::Collision;
      progress.freeze += o == Outcome::Freeze;
    } else {
      todo.push_back(static_cast<long>(i));
    }
  }
  if (todo.empty()) return 0;

  // In a worker: one episode, as one line of text.
  auto work = [&](long i) {
    const EpisodeTask& t = tasks[i];
    crashTestHooks(t);
    try {
      return serializeResult(runner.run(t.env, t.method, t.run, t.goal));
    } catch (const std::exception& e) {
      std::string msg = e.what();
      for (char& c : msg)
        if (c == '\n') c = ' ';
      throw std::runtime_error("episode failed: " + t.method + "/" + t.env + "/run " +
                               std::to_string(t.run) + "/goal " + std::to_string(t.goal) + ": " +
                               msg);
    }
  };
  std::size_t ran = 0;
  WorkerPoolOptions pool;
  pool.jobs = std::max(1, options.jobs);
  pool.should_stop = options.should_stop;
  pool.task_timeout_s = options.episode_timeout_s;
  runInWorkers(
      todo, work,
      [&](long, std::string&& line) {
        const EpisodeResult r = deserializeResult(line);
        store.addEpisode(r);
        ++ran;
        ++progress.done;
        progress.success += r.outcome == Outcome::Success;
        progress.collision += r.outcome == Outcome::Collision;
        progress.freeze += r.outcome == Outcome::Freeze;
        if (options.on_result) options.on_result(progress, r);
      },
      // A worker that died or hung costs only its episode: recorded as lost, the rest goes on.
      [&](long i, const std::string& cause) {
        const EpisodeTask& t = tasks[i];
        store.recordLost(EpisodeId{t.method, t.env, t.run, t.goal}, cause);
      },
      pool);
  return ran;
}

}  // namespace vigo
