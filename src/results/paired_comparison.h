// Paired comparison of two methods on the same episodes: which trajectories one flies and the
// other does not. Two methods (or two versions of one method) that fly the same suite with
// the same seed meet the same people on every (environment, run, goal), so the difference of
// their success counts is judged on the discordant pairs alone (McNemar's test), not on two
// independent rates: close variants differ by 10-20 flips in both directions on 420
// trajectories, and only the balance of the flips says whether one is better.
#pragma once

#include <string>
#include <vector>

#include "results/episode_result.h"

namespace vigo {

// Successes and flips of one group of pairs (one environment, or all).
struct PairedCounts {
  std::string env;  // "all" for the whole comparison
  int pairs{0};
  int success_a{0}, success_b{0};
  int only_a{0}, only_b{0};  // flown by one side only
  double p_value{1.0};       // McNemar's exact two-sided test on only_a and only_b
};

struct PairedComparison {
  std::string method_a, method_b;
  std::vector<PairedCounts> per_env;  // by environment name
  PairedCounts all;
  int unpaired_a{0}, unpaired_b{0};  // episodes with no partner on the other side
};

// Exact two-sided McNemar p-value: the probability, with only_a + only_b discordant pairs
// each going either way with probability 1/2, of a split at least as uneven as observed.
// 1 when there is no discordant pair.
double mcnemarExactP(int only_a, int only_b);

// Pairs the episodes of method_a in `a` with those of method_b in `b` by (environment, run,
// goal) and the episode's seed, keeping runs first_run .. first_run + runs - 1 (runs < 0:
// every run from first_run). An episode without a partner counts as unpaired.
PairedComparison comparePaired(const std::vector<EpisodeResult>& a, const std::string& method_a,
                               const std::vector<EpisodeResult>& b, const std::string& method_b,
                               int first_run = 0, int runs = -1);

std::string formatPairedMarkdown(const PairedComparison& c, const std::string& label_a,
                                 const std::string& label_b);
std::string formatPairedJson(const PairedComparison& c);

}  // namespace vigo
