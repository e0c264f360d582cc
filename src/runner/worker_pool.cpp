#include "runner/worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/config.h"
#include "sim/mujoco_support.h"

namespace vigo {

namespace {

// The protocol. Parent to worker: one task index per line ("-1" or end of file: stop).
// Worker to parent, per task, one frame: a header line "<kind> <length>\n", then exactly
// <length> bytes. Kind R: the payload; B, S, E: the message of an exception (bad input,
// simulator, other), after which the worker exits.
bool writeAll(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool readAll(int fd, char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t r = read(fd, data, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    data += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

[[noreturn]] void workerMain(const std::function<std::string(long)>& work, int in, int out) {
  FILE* fin = fdopen(in, "r");
  char buf[64];
  int code = 0;
  while (fin && fgets(buf, sizeof(buf), fin)) {
    const long task = std::strtol(buf, nullptr, 10);
    if (task < 0) break;
    char kind = 'R';
    std::string payload;
    try {
      payload = work(task);
    } catch (const ConfigError& e) {
      kind = 'B', payload = e.what();
    } catch (const std::invalid_argument& e) {
      kind = 'B', payload = e.what();
    } catch (const MujocoError& e) {
      kind = 'S', payload = e.what();
    } catch (const std::exception& e) {
      kind = 'E', payload = e.what();
    } catch (...) {
      kind = 'E', payload = "unknown exception";
    }
    const std::string header = std::string(1, kind) + " " + std::to_string(payload.size()) + "\n";
    if (!writeAll(out, header.data(), header.size()) ||
        !writeAll(out, payload.data(), payload.size()))
      code = 1;
    if (kind != 'R') code = 1;
    if (code) break;
  }
  _exit(code);
}

struct Worker {
  pid_t pid{-1};
  int to_child{-1}, from_child{-1};
  long task{-1};                                  // -1 = idle
  std::chrono::steady_clock::time_point started;  // of the task, for the timeout only
};

// What ended a worker process, from its wait status.
std::string deathCause(int status) {
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended (wait status " + std::to_string(status) + ")";
}

// One frame from a worker; false when the worker closed its end first (it died).
bool readFrame(int fd, char* kind, std::string* payload) {
  std::string header;
  char c = 0;
  while (header.size() < 32) {
    if (!readAll(fd, &c, 1)) return false;
    if (c == '\n') break;
    header += c;
  }
  char* end = nullptr;
  const unsigned long long n =
      header.size() > 2 ? std::strtoull(header.c_str() + 2, &end, 10) : 0ULL;
  if (c != '\n' || header.size() < 3 || header[1] != ' ' || !end || *end != '\0')
    throw std::runtime_error("worker process: malformed reply '" + header + "'");
  *kind = header[0];
  payload->assign(static_cast<std::size_t>(n), '\0');
  return n == 0 || readAll(fd, payload->data(), payload->size());
}

}  // namespace

void runInWorkers(const std::vector<long>& tasks, const std::function<std::string(long)>& work,
                  const std::function<void(long, std::string&&)>& on_result,
                  const std::function<void(long, const std::string&)>& on_lost,
                  const WorkerPoolOptions& options) {
  auto stopping = [&] { return options.should_stop && options.should_stop(); };
  if (tasks.empty()) return;
  if (options.jobs <= 0) {  // in this process
    for (const long t : tasks) {
      if (stopping()) throw std::runtime_error("interrupted");
      on_result(t, work(t));
    }
    return;
  }

  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(tasks.size())));
  std::vector<Worker> workers(jobs);
  auto spawn = [&](Worker& w) {
    int down[2], up[2];
    if (pipe(down) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    if (pipe(up) != 0) {
      close(down[0]), close(down[1]);
      throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    }
    std::fflush(nullptr);  // nothing buffered in the parent is written twice
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      close(down[1]);
      close(up[0]);
      for (const Worker& other : workers) {  // the other workers' pipes are not this one's
        if (other.to_child >= 0) close(other.to_child);
        if (other.from_child >= 0) close(other.from_child);
      }
      signal(SIGINT, SIG_IGN);  // the parent decides when to stop
      workerMain(work, down[0], up[1]);
    }
    close(down[0]);
    close(up[1]);
    w.pid = pid;
    w.to_child = down[1];
    w.from_child = up[0];
    w.task = -1;
  };
  auto send = [](Worker& w, long task) {
    const std::string s = std::to_string(task) + "\n";
    if (!writeAll(w.to_child, s.data(), s.size()))
      throw std::runtime_error("cannot send work to a worker process");
    w.task = task;
    w.started = std::chrono::steady_clock::now();
  };
  auto shutdown = [&](bool kill_them) {
    for (auto& w : workers) {
      if (w.to_child >= 0) close(w.to_child), w.to_child = -1;
      if (kill_them && w.pid > 0) kill(w.pid, SIGKILL);
    }
    for (auto& w : workers) {
      if (w.pid > 0) {
        while (waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
        }
        w.pid = -1;
      }
      if (w.from_child >= 0) close(w.from_child), w.from_child = -1;
    }
  };
  // A worker that died or hung: reaped, its task reported lost, a fresh one in its place.
  auto lose = [&](Worker& w, bool kill_it, const std::string& timeout_cause) {
    if (kill_it) kill(w.pid, SIGKILL);
    int status = 0;
    while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    const long t = w.task;
    close(w.to_child);
    close(w.from_child);
    w.pid = -1, w.to_child = -1, w.from_child = -1, w.task = -1;
    on_lost(t, timeout_cause.empty() ? deathCause(status) : timeout_cause);
    spawn(w);
  };

  std::size_t next = 0;
  bool interrupted = false;
  try {
    for (auto& w : workers) spawn(w);
    for (auto& w : workers)
      if (next < tasks.size()) send(w, tasks[next++]);
    while (true) {
      std::vector<pollfd> fds;
      for (auto& w : workers)
        if (w.task >= 0) fds.push_back(pollfd{w.from_child, POLLIN, 0});
      if (fds.empty()) break;
      const int rc = poll(fds.data(), fds.size(), 200);
      if (rc < 0 && errno != EINTR)
        throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      if (stopping()) {
        interrupted = true;
        break;
      }
      bool respawned = false;
      if (options.task_timeout_s > 0.0) {
        const auto now = std::chrono::steady_clock::now();
        for (auto& w : workers) {
          if (w.task < 0 ||
              std::chrono::duration<double>(now - w.started).count() <= options.task_timeout_s)
            continue;
          std::ostringstream cause;
          cause << "timed out after " << options.task_timeout_s << " s";
          lose(w, true, cause.str());
          respawned = true;
          if (next < tasks.size() && !stopping()) send(w, tasks[next++]);
        }
      }
      if (rc <= 0 || respawned) continue;  // a new worker's pipe may reuse a polled fd number
      for (auto& w : workers) {
        if (w.task < 0) continue;
        bool ready = false;
        for (const auto& f : fds)
          ready = ready || (f.fd == w.from_child && (f.revents & (POLLIN | POLLHUP | POLLERR)));
        if (!ready) continue;
        char kind = 0;
        std::string payload;
        if (!readFrame(w.from_child, &kind, &payload)) {  // died in the middle of its task
          lose(w, false, "");
          if (next < tasks.size() && !stopping()) send(w, tasks[next++]);
          continue;
        }
        if (kind == 'B') throw std::invalid_argument(payload);
        if (kind == 'S') throw MujocoError(payload);
        if (kind != 'R') throw std::runtime_error(payload);
        const long t = w.task;
        w.task = -1;
        on_result(t, std::move(payload));
        if (next < tasks.size() && !stopping()) send(w, tasks[next++]);
      }
    }
  } catch (...) {
    shutdown(true);
    throw;
  }
  shutdown(interrupted);
  if (interrupted) throw std::runtime_error("interrupted");
}

void runInWorkersInOrder(std::size_t count, const std::function<std::string(long)>& work,
                         const std::function<void(long, std::string&&)>& consume,
                         const std::function<std::string(long)>& describe,
                         const WorkerPoolOptions& options,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<long> tasks(count);
  for (std::size_t i = 0; i < count; ++i) tasks[i] = static_cast<long>(i);
  std::map<long, std::string> waiting;  // finished before an earlier task
  long next = 0;
  std::size_t finished = 0;
  runInWorkers(
      tasks, work,
      [&](long t, std::string&& payload) {
        if (progress) progress(++finished, count);
        if (t != next) {
          waiting.emplace(t, std::move(payload));
          return;
        }
        consume(next++, std::move(payload));
        for (auto it = waiting.find(next); it != waiting.end(); it = waiting.find(next)) {
          std::string p = std::move(it->second);
          waiting.erase(it);
          consume(next++, std::move(p));
        }
      },
      [&](long t, const std::string& cause) {
        throw std::runtime_error("the worker process running " + describe(t) + " " + cause +
                                 "; nothing written");
      },
      options);
}

}  // namespace vigo
