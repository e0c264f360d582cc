// A pool of forked worker processes that runs a list of tasks, each a pure function of its
// index that returns a payload of bytes; the parent alone collects the payloads. `vigo bench`
// (runBatch), `vigo track-eval` and `vigo record-problems` run their episodes on it. Every
// worker is a fresh process (its own OSMesa context); the parent never renders, so children
// inherit no GL state.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace vigo {

struct WorkerPoolOptions {
  // Worker processes (at most one per task). 0: run every task in this process, in order,
  // without forking (for library callers and tests; exceptions keep their types).
  int jobs{1};
  // Polled between tasks; returning true stops the pool (workers killed) and throws
  // std::runtime_error("interrupted").
  std::function<bool()> should_stop;
  // Seconds of wall clock after which a task's worker is killed and the task reported lost
  // (0: never). Only to give up on a hang: no result depends on it.
  double task_timeout_s{0.0};
};

// Runs work(t) for every t of `tasks` (indices into the caller's own list), work in a worker
// process. In the parent, as each task finishes (in completion order):
//   on_result(t, payload) with the bytes work(t) returned (any bytes: they travel in a
//     length-prefixed frame);
//   on_lost(t, cause) when the worker running t died (a signal, an exit) or passed the
//     timeout; cause says which ("killed by signal 11 (Segmentation fault)"). A fresh worker
//     replaces it and the rest runs, unless on_lost throws, which ends the pool.
// An exception thrown by work(t) ends the pool: the parent throws std::invalid_argument
// (bad input, exit code 2: from std::invalid_argument or ConfigError), MujocoError
// (simulator, 3) or std::runtime_error (anything else) with the same message. Exceptions of
// the callbacks end the pool too (every worker killed and reaped) and propagate.
void runInWorkers(const std::vector<long>& tasks, const std::function<std::string(long)>& work,
                  const std::function<void(long, std::string&&)>& on_result,
                  const std::function<void(long, const std::string&)>& on_lost,
                  const WorkerPoolOptions& options);

// Tasks 0 .. count-1 with their payloads consumed in task order (one finished early waits for
// those before it), so that whatever the parent accumulates from them is accumulated in the
// same order for any number of workers. A lost worker is an error: std::runtime_error naming
// describe(t) and the cause. `progress` (may be empty) is called with (finished, count) as
// each task finishes.
void runInWorkersInOrder(std::size_t count, const std::function<std::string(long)>& work,
                         const std::function<void(long, std::string&&)>& consume,
                         const std::function<std::string(long)>& describe,
                         const WorkerPoolOptions& options,
                         const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace vigo
