#include "runner/batch_runner.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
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

namespace vigo {

std::vector<EpisodeTask> planEpisodes(const SuiteSpec& suite,
                                      const std::vector<std::string>& methods, int runs,
                                      int shard_index, int shard_count) {
  std::vector<EpisodeTask> all;
  for (const auto& env : suite.environments)
    for (int run = 0; run < runs; ++run)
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

namespace {

// A worker process: reads task indices (one per line) on `in`, writes one result line per
// task on `out`; "ERROR <message>" on failure.
// Test hooks (tests/app/test_lost_episodes.cpp): the episode named "method/env/run/goal" in
// VIGO_TEST_CRASH_EPISODE makes its worker die of SIGSEGV, the one in VIGO_TEST_HANG_EPISODE
// makes it hang; nothing else reads them.
bool isHookedEpisode(const char* variable, const EpisodeTask& t) {
  const char* v = std::getenv(variable);
  return v && std::string(v) == t.method + "/" + t.env + "/" + std::to_string(t.run) + "/" +
                                    std::to_string(t.goal);
}

[[noreturn]] void workerMain(const EpisodeRunner& runner, const std::vector<EpisodeTask>& tasks,
                             int in, int out) {
  FILE* fin = fdopen(in, "r");
  FILE* fout = fdopen(out, "w");
  char buf[64];
  int code = 0;
  while (fin && fgets(buf, sizeof(buf), fin)) {
    const long idx = std::strtol(buf, nullptr, 10);
    if (idx < 0 || idx >= static_cast<long>(tasks.size())) break;
    const EpisodeTask& t = tasks[idx];
    if (isHookedEpisode("VIGO_TEST_CRASH_EPISODE", t)) std::raise(SIGSEGV);
    while (isHookedEpisode("VIGO_TEST_HANG_EPISODE", t)) pause();
    std::string line;
    try {
      line = serializeResult(runner.run(t.env, t.method, t.run, t.goal));
    } catch (const std::exception& e) {
      std::string msg = e.what();
      for (char& c : msg)
        if (c == '\n') c = ' ';
      line = "ERROR " + t.method + "/" + t.env + "/run " + std::to_string(t.run) + "/goal " +
             std::to_string(t.goal) + ": " + msg;
      code = 1;
    }
    std::fprintf(fout, "%s\n", line.c_str());
    std::fflush(fout);
    if (code) break;
  }
  std::fflush(fout);
  _exit(code);
}

struct Worker {
  pid_t pid{-1};
  int to_child{-1};
  FILE* from_child{nullptr};
  int from_fd{-1};
  long task{-1};                                  // -1 = idle
  std::chrono::steady_clock::time_point started;  // of the task, for --episode-timeout only
};

// What ended a worker process, from its wait status.
std::string deathCause(int status) {
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended (wait status " + std::to_string(status) + ")";
}

}  // namespace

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

  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<Worker> workers(jobs);
  // Start a worker. The parent never renders, so children inherit no GL state.
  auto spawn = [&](Worker& w) {
    int down[2], up[2];
    if (pipe(down) != 0 || pipe(up) != 0)
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      close(down[1]);
      close(up[0]);
      signal(SIGINT, SIG_IGN);  // the parent decides when to stop
      workerMain(runner, tasks, down[0], up[1]);
    }
    close(down[0]);
    close(up[1]);
    w.pid = pid;
    w.to_child = down[1];
    w.from_fd = up[0];
    w.from_child = fdopen(up[0], "r");
    w.task = -1;
  };
  for (auto& w : workers) spawn(w);
  auto send = [](Worker& w, long task) {
    const std::string s = std::to_string(task) + "\n";
    if (write(w.to_child, s.data(), s.size()) != static_cast<ssize_t>(s.size()))
      throw std::runtime_error("cannot send work to a worker process");
    w.task = task;
    w.started = std::chrono::steady_clock::now();
  };
  // A worker that died or hung: its episode is recorded as lost (the rest of the batch goes
  // on), and a fresh worker takes its place. The wall clock decides only when to give up.
  auto lose = [&](Worker& w, bool kill_it, const std::string& timeout_cause) {
    if (kill_it) kill(w.pid, SIGKILL);
    int status = 0;
    while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    const EpisodeTask& t = tasks[w.task];
    store.recordLost(EpisodeId{t.method, t.env, t.run, t.goal},
                     timeout_cause.empty() ? deathCause(status) : timeout_cause);
    close(w.to_child);
    fclose(w.from_child);
    w.pid = -1, w.to_child = -1, w.from_child = nullptr, w.task = -1;
    spawn(w);
  };
  auto shutdown = [&](bool kill_them) {
    for (auto& w : workers) {
      if (w.to_child >= 0) close(w.to_child), w.to_child = -1;
      if (kill_them && w.pid > 0) kill(w.pid, SIGKILL);
    }
    for (auto& w : workers) {
      if (w.pid > 0) waitpid(w.pid, nullptr, 0), w.pid = -1;
      if (w.from_child) fclose(w.from_child), w.from_child = nullptr;
    }
  };

  std::size_t next = 0, ran = 0;
  std::string failure;
  try {
    for (auto& w : workers)
      if (next < todo.size()) send(w, todo[next++]);
    while (true) {
      std::vector<pollfd> fds;
      for (auto& w : workers)
        if (w.task >= 0) fds.push_back(pollfd{w.from_fd, POLLIN, 0});
      if (fds.empty()) break;
      const int rc = poll(fds.data(), fds.size(), 200);
      if (rc < 0 && errno != EINTR)
        throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      if (options.should_stop && options.should_stop()) {
        failure = "interrupted";
        break;
      }
      bool respawned = false;
      if (options.episode_timeout_s > 0.0) {
        const auto now = std::chrono::steady_clock::now();
        for (auto& w : workers) {
          if (w.task < 0 ||
              std::chrono::duration<double>(now - w.started).count() <= options.episode_timeout_s)
            continue;
          std::ostringstream cause;
          cause << "timed out after " << options.episode_timeout_s << " s";
          lose(w, true, cause.str());
          respawned = true;
          if (next < todo.size() && !(options.should_stop && options.should_stop()))
            send(w, todo[next++]);
        }
      }
      if (rc <= 0 || respawned) continue;  // a new worker's pipe may reuse a polled fd number
      for (auto& w : workers) {
        if (w.task < 0) continue;
        bool ready = false;
        for (const auto& f : fds)
          ready = ready || (f.fd == w.from_fd && (f.revents & (POLLIN | POLLHUP)));
        if (!ready) continue;
        char* line = nullptr;
        size_t cap = 0;
        const ssize_t n = getline(&line, &cap, w.from_child);
        std::string text = n > 0 ? std::string(line, static_cast<std::size_t>(n)) : std::string();
        std::free(line);
        if (n <= 0) {  // the worker died in the middle of its episode
          lose(w, false, "");
          if (next < todo.size() && !(options.should_stop && options.should_stop()))
            send(w, todo[next++]);
          continue;
        }
        if (!text.empty() && text.back() == '\n') text.pop_back();
        if (text.rfind("ERROR ", 0) == 0)
          throw std::runtime_error("episode failed: " + text.substr(6));
        const EpisodeResult r = deserializeResult(text);
        store.addEpisode(r);
        ++ran;
        ++progress.done;
        progress.success += r.outcome == Outcome::Success;
        progress.collision += r.outcome == Outcome::Collision;
        progress.freeze += r.outcome == Outcome::Freeze;
        if (options.on_result) options.on_result(progress, r);
        w.task = -1;
        if (next < todo.size() && !(options.should_stop && options.should_stop()))
          send(w, todo[next++]);
      }
    }
  } catch (...) {
    shutdown(true);
    throw;
  }
  shutdown(!failure.empty());
  if (!failure.empty()) throw std::runtime_error(failure);
  return ran;
}

}  // namespace vigo
