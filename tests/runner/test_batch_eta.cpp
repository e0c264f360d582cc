// The progress line's time left: the expected duration of the episodes left, per environment
// and method from the finished ones, shared among the workers.
#include <gtest/gtest.h>

#include "runner/batch_runner.h"

namespace vigo {

TEST(BatchEta, ExpectsEachEpisodeToTakeAsLongAsFinishedOnesOfItsKind) {
  std::vector<EpisodeTask> tasks;
  for (const char* env : {"corridor", "forest"})
    for (int goal = 1; goal <= 3; ++goal)
      for (const char* m : {"ego", "vigo"}) tasks.push_back(EpisodeTask{m, env, 0, goal});
  BatchEta eta(tasks);
  EXPECT_EQ(eta.secondsLeft(2), 0.0);  // nothing known yet
  eta.finished("corridor", "ego", 1000.0);
  eta.finished("corridor", "vigo", 3000.0);
  // Left: corridor 2 ego (1 s each) + 2 vigo (3 s); forest by method: 3 ego (1 s), 3 vigo (3 s).
  EXPECT_DOUBLE_EQ(eta.secondsLeft(1), 2 * 1.0 + 2 * 3.0 + 3 * 1.0 + 3 * 3.0);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(2), (2 * 1.0 + 2 * 3.0 + 3 * 1.0 + 3 * 3.0) / 2);
  eta.finished("forest", "vigo", 5000.0);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(1), 2 * 1.0 + 2 * 3.0 + 3 * 1.0 + 2 * 5.0);
}

TEST(BatchEta, NoMoreWorkersThanEpisodesLeft) {
  BatchEta eta({EpisodeTask{"vigo", "hall", 0, 1}, EpisodeTask{"vigo", "hall", 0, 2}});
  eta.finished("hall", "vigo", 4000.0);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(8), 4.0);  // one episode left runs on one worker
  eta.finished("hall", "vigo", 4000.0);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(8), 0.0);
}

}  // namespace vigo
