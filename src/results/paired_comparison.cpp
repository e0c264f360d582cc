#include "results/paired_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

namespace vigo {

double mcnemarExactP(int only_a, int only_b) {
  const int n = only_a + only_b;
  if (n == 0) return 1.0;
  const int k = std::min(only_a, only_b);
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space (n may be in the thousands).
  const double log_half_n = n * std::log(0.5);
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                     log_half_n);
  return std::min(1.0, 2.0 * tail);
}

namespace {

// Environment, run, goal and the episode's seed (the same suite and seed give the same seeds).
using PairKey = std::tuple<std::string, int, int, std::uint64_t>;

std::map<PairKey, bool> successes(const std::vector<EpisodeResult>& episodes,
                                  const std::string& method, int first_run, int runs) {
  std::map<PairKey, bool> out;
  for (const EpisodeResult& r : episodes) {
    if (r.key.method != method || r.key.run < first_run) continue;
    if (runs >= 0 && r.key.run >= first_run + runs) continue;
    out[{r.key.env, r.key.run, r.key.goal, r.key.seed}] = r.outcome == Outcome::Success;
  }
  return out;
}

void count(PairedCounts& c, bool a, bool b) {
  ++c.pairs;
  c.success_a += a;
  c.success_b += b;
  c.only_a += a && !b;
  c.only_b += b && !a;
}

std::string percent(int k, int n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", n > 0 ? 100.0 * k / n : 0.0);
  return buf;
}

std::string pText(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}

nlohmann::ordered_json countsJson(const PairedCounts& c) {
  nlohmann::ordered_json j;
  j["env"] = c.env;
  j["pairs"] = c.pairs;
  j["success_a"] = c.success_a;
  j["success_b"] = c.success_b;
  j["only_a"] = c.only_a;
  j["only_b"] = c.only_b;
  j["p_value"] = c.p_value;
  return j;
}

}  // namespace

PairedComparison comparePaired(const std::vector<EpisodeResult>& a, const std::string& method_a,
                               const std::vector<EpisodeResult>& b, const std::string& method_b,
                               int first_run, int runs) {
  PairedComparison c;
  c.method_a = method_a;
  c.method_b = method_b;
  c.all.env = "all";
  const std::map<PairKey, bool> sa = successes(a, method_a, first_run, runs);
  const std::map<PairKey, bool> sb = successes(b, method_b, first_run, runs);
  std::map<std::string, PairedCounts> by_env;
  for (const auto& [key, success_a] : sa) {
    const auto it = sb.find(key);
    if (it == sb.end()) {
      ++c.unpaired_a;
      continue;
    }
    PairedCounts& e = by_env[std::get<0>(key)];
    e.env = std::get<0>(key);
    count(e, success_a, it->second);
    count(c.all, success_a, it->second);
  }
  for (const auto& [key, success_b] : sb) c.unpaired_b += sa.count(key) == 0;
  for (auto& [env, e] : by_env) {
    e.p_value = mcnemarExactP(e.only_a, e.only_b);
    c.per_env.push_back(e);
  }
  c.all.p_value = mcnemarExactP(c.all.only_a, c.all.only_b);
  return c;
}

std::string formatPairedMarkdown(const PairedComparison& c, const std::string& label_a,
                                 const std::string& label_b) {
  std::ostringstream s;
  s << "A: " << label_a << "\nB: " << label_b << "\n\n"
    << "| env | pairs | A success | B success | only A | only B | McNemar p |\n"
    << "|---|---|---|---|---|---|---|\n";
  const auto row = [&](const PairedCounts& e) {
    s << "| " << e.env << " | " << e.pairs << " | " << e.success_a << " ("
      << percent(e.success_a, e.pairs) << ") | " << e.success_b << " ("
      << percent(e.success_b, e.pairs) << ") | " << e.only_a << " | " << e.only_b << " | "
      << pText(e.p_value) << " |\n";
  };
  for (const PairedCounts& e : c.per_env) row(e);
  row(c.all);
  s << "\nPairs: the same environment, run and goal on both sides. McNemar p: the chance of a "
       "split of\nthe flips at least this uneven if neither side were better (exact, "
       "two-sided).\n";
  if (c.unpaired_a > 0 || c.unpaired_b > 0)
    s << "Left out, with no partner on the other side: " << c.unpaired_a << " episodes of A, "
      << c.unpaired_b << " of B.\n";
  return s.str();
}

std::string formatPairedJson(const PairedComparison& c) {
  nlohmann::ordered_json j;
  j["method_a"] = c.method_a;
  j["method_b"] = c.method_b;
  j["environments"] = nlohmann::json::array();
  for (const PairedCounts& e : c.per_env) j["environments"].push_back(countsJson(e));
  j["all"] = countsJson(c.all);
  j["unpaired_a"] = c.unpaired_a;
  j["unpaired_b"] = c.unpaired_b;
  return j.dump(2) + "\n";
}

}  // namespace vigo
