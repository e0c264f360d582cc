// The worker pool that bench, track-eval and record-problems share: any bytes reach the parent
// intact, payloads can be consumed in task order whatever order the workers finish in, a
// worker's exception keeps its kind (bad input, simulator, other), and a worker that dies is
// reported (the rest runs) or, in task order, an error naming the task, never a hang.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <map>
#include <stdexcept>

#include "core/config.h"
#include "planning/planning_problem.h"
#include "runner/problem_file.h"
#include "runner/worker_pool.h"
#include "sim/mujoco_support.h"

namespace vigo {

namespace {

// Every byte value, a length that differs per task, and text that looks like the protocol.
std::string payloadOf(long t) {
  std::string s = "R 12\n" + std::to_string(t) + "\n";
  for (int k = 0; k < 256; ++k) s += static_cast<char>(k);
  s += std::string(static_cast<std::size_t>(t) * 1000, static_cast<char>(t));
  return s;
}

WorkerPoolOptions withJobs(int jobs) {
  WorkerPoolOptions o;
  o.jobs = jobs;
  return o;
}

}  // namespace

TEST(WorkerPool, EveryPayloadReachesTheParentIntactForAnyNumberOfWorkers) {
  std::vector<long> tasks;
  for (long t = 0; t < 12; ++t) tasks.push_back(t);
  for (int jobs : {0, 1, 3}) {
    std::map<long, std::string> got;
    runInWorkers(
        tasks, payloadOf, [&](long t, std::string&& p) { got[t] = std::move(p); },
        [](long t, const std::string& cause) { FAIL() << t << " lost: " << cause; },
        withJobs(jobs));
    ASSERT_EQ(got.size(), tasks.size()) << jobs;
    for (long t : tasks) EXPECT_EQ(got[t], payloadOf(t)) << jobs << " " << t;
  }
}

TEST(WorkerPool, InOrderConsumesInTaskOrderWhateverOrderTheWorkersFinishIn) {
  const std::size_t n = 8;
  std::vector<long> order;
  std::size_t last_progress = 0;
  runInWorkersInOrder(
      n,
      [&](long t) {
        usleep(static_cast<useconds_t>((n - static_cast<std::size_t>(t)) * 20000));  // later first
        return payloadOf(t);
      },
      [&](long t, std::string&& p) {
        EXPECT_EQ(p, payloadOf(t));
        order.push_back(t);
      },
      [](long t) { return "task " + std::to_string(t); }, withJobs(3),
      [&](std::size_t done, std::size_t total) {
        EXPECT_EQ(total, n);
        EXPECT_EQ(done, last_progress + 1);
        last_progress = done;
      });
  EXPECT_EQ(order, (std::vector<long>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(last_progress, n);
}

TEST(WorkerPool, AnExceptionInAWorkerKeepsItsKindAndMessage) {
  const std::vector<long> tasks{0, 1, 2, 3};
  auto fails = [&](auto thrower) {
    return [thrower](long t) -> std::string {
      if (t == 2) thrower();
      return payloadOf(t);
    };
  };
  auto ignore = [](long, std::string&&) {};
  auto lost = [](long t, const std::string& cause) { FAIL() << t << " lost: " << cause; };
  try {
    runInWorkers(tasks, fails([] { throw ConfigError("m.yaml", 3, "planner.x", "bad value"); }),
                 ignore, lost, withJobs(2));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planner.x"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      runInWorkers(tasks, fails([] { throw MujocoError("no model"); }), ignore, lost, withJobs(2)),
      MujocoError);
  try {
    runInWorkers(tasks, fails([] { throw std::logic_error("line one\nline two"); }), ignore, lost,
                 withJobs(2));
    FAIL() << "no exception";
  } catch (const std::invalid_argument&) {
    FAIL() << "a logic error is not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "line one\nline two");
  }
}

TEST(WorkerPool, AWorkerThatDiesIsReportedAndTheRestRuns) {
  std::vector<long> tasks;
  for (long t = 0; t < 6; ++t) tasks.push_back(t);
  auto work = [](long t) {
    if (t == 2) raise(SIGSEGV);
    if (t == 4) _exit(7);
    return payloadOf(t);
  };
  std::map<long, std::string> got, lost;
  runInWorkers(
      tasks, work, [&](long t, std::string&& p) { got[t] = std::move(p); },
      [&](long t, const std::string& cause) { lost[t] = cause; }, withJobs(2));
  EXPECT_EQ(got.size(), 4u);
  for (long t : {0L, 1L, 3L, 5L}) EXPECT_EQ(got[t], payloadOf(t));
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_NE(lost[2].find("killed by signal 11"), std::string::npos) << lost[2];
  EXPECT_EQ(lost[4], "exited with status 7");

  // In task order a lost task is an error that names it. (One task dies here: with two, the
  // one whose death the pool sees first ends the run, and which that is depends on timing.)
  auto dies_once = [](long t) {
    if (t == 2) raise(SIGSEGV);
    return payloadOf(t);
  };
  try {
    runInWorkersInOrder(
        tasks.size(), dies_once, [](long, std::string&&) {},
        [](long t) { return "episode " + std::to_string(t); }, withJobs(2));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("episode 2 killed by signal 11"), std::string::npos)
        << e.what();
  }
}

TEST(WorkerPool, AHungWorkerIsGivenUpAfterTheTimeout) {
  WorkerPoolOptions o = withJobs(2);
  o.task_timeout_s = 0.5;
  std::map<long, std::string> got, lost;
  runInWorkers(
      {0, 1, 2},
      [](long t) {
        while (t == 1) pause();
        return payloadOf(t);
      },
      [&](long t, std::string&& p) { got[t] = std::move(p); },
      [&](long t, const std::string& cause) { lost[t] = cause; }, o);
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(lost[1], "timed out after 0.5 s");
}

TEST(WorkerPool, RecordedProblemsPassBetweenProcessesExactly) {
  RecordedProblem p;
  p.env = "crossing";
  p.run = 3;
  p.goal_index = 2;
  p.time_s = 1.0 / 3.0;
  p.start.position = Vec3(0.1, -0.2, 1.0 / 7.0);
  p.start_yaw = std::numeric_limits<double>::quiet_NaN();  // passes as it is between processes
  p.goal = Vec3(9, 0, 1);
  DynamicObstacle o;
  o.id = 4;
  o.position = Vec3(5, 1e-300, 1);
  p.obstacles = {o};
  p.recorded_success = true;
  p.recorded_control_points = ControlPoints::Random(3, 9);
  p.map = MapSnapshot(Vec3(-1, -2, 0), 0.1, Eigen::Vector3i(3, 2, 2),
                      {0, 1, 1, 2, 3, 3, 4, 4, 4, 0, 7, 7});
  const std::vector<RecordedProblem> two{p, RecordedProblem{p}};
  const std::string bytes = encodeProblems(two);
  const std::vector<RecordedProblem> back = decodeProblems(bytes);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(encodeProblems(back), bytes);
  EXPECT_TRUE(std::isnan(back[0].start_yaw));
  EXPECT_EQ(back[1].map.flags(), p.map.flags());
  EXPECT_EQ(decodeProblems(encodeProblems({})).size(), 0u);
  EXPECT_THROW(decodeProblems(bytes.substr(0, bytes.size() - 1)), std::invalid_argument);
}

}  // namespace vigo
