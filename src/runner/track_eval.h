// Evaluation of the dynamic-obstacle tracking against the simulator's ground truth
// (the paper's Table I): fly episodes and compare every confirmed dynamic track per frame.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "perception/track_evaluator.h"
#include "runner/episode_runner.h"
#include "runner/visibility.h"  // obstaclesInView

namespace vigo {

struct TrackEvalOptions {
  std::string method{"vigo"};
  std::vector<std::string> envs;  // empty = all of the suite's
  int runs{1};
  int first_run{0};             // runs first_run .. first_run + runs - 1
  double visible_range_m{5.0};  // true obstacles farther than this count as not in view
  // Optional: one CSV line per matched track sample and per in-view true obstacle (for
  // breaking the errors down); null = none.
  std::ostream* samples{nullptr};
  // Worker processes flying the episodes (0: this process). The report and the samples are
  // the same bytes for any number: each episode's evaluation and samples are pooled and
  // written in episode order.
  int jobs{0};
};

struct TrackEvalReport {
  TrackEvalResult total;
  std::vector<std::pair<std::string, TrackEvalResult>> per_env;
  int episodes{0};
};

TrackEvalReport evaluateTracking(const EpisodeRunner& runner, const TrackEvalOptions& options);

}  // namespace vigo
