#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "results/paired_comparison.h"

namespace vigo {
namespace {

EpisodeResult result(const std::string& method, const std::string& env, int run, int goal,
                     Outcome outcome, std::uint64_t seed = 0) {
  EpisodeResult r;
  r.key = EpisodeKey{method, env, run, goal, seed};
  r.outcome = outcome;
  return r;
}

// Exact binomial tails by hand: 5 flips all one way, p = 2 / 2^5; 2 against 10 of 12,
// p = 2 (1 + 12 + 66) / 4096; an even split and no flips at all are no evidence.
TEST(PairedComparison, McNemarExactPValues) {
  EXPECT_NEAR(mcnemarExactP(0, 5), 0.0625, 1e-12);
  EXPECT_NEAR(mcnemarExactP(5, 0), 0.0625, 1e-12);
  EXPECT_NEAR(mcnemarExactP(2, 10), 2.0 * 79.0 / 4096.0, 1e-12);
  EXPECT_DOUBLE_EQ(mcnemarExactP(7, 7), 1.0);
  EXPECT_DOUBLE_EQ(mcnemarExactP(0, 0), 1.0);
  // Large counts stay finite and ordered: 40 against 60 is weaker evidence than 30 against 70.
  const double p1 = mcnemarExactP(40, 60), p2 = mcnemarExactP(30, 70);
  EXPECT_GT(p1, p2);
  EXPECT_GT(p2, 0.0);
  EXPECT_LT(p1, 0.07);
}

// Pairs by environment, run, goal and seed; runs outside the window and episodes without a
// partner (another seed, a missing goal) are left out and counted.
TEST(PairedComparison, CountsFlipsPerEnvironment) {
  const std::vector<EpisodeResult> a{
      result("base", "forest", 0, 1, Outcome::Success),
      result("base", "forest", 0, 2, Outcome::Collision),
      result("base", "forest", 1, 1, Outcome::Success),
      result("base", "hall", 0, 1, Outcome::Success),
      result("base", "hall", 0, 2, Outcome::Success),
      result("base", "hall", 0, 3, Outcome::Success, 99),  // another seed: no partner
      result("other", "hall", 0, 1, Outcome::Collision),   // another method: ignored
  };
  const std::vector<EpisodeResult> b{
      result("var", "forest", 0, 1, Outcome::Success),
      result("var", "forest", 0, 2, Outcome::Success),
      result("var", "forest", 1, 1, Outcome::Freeze),
      result("var", "hall", 0, 1, Outcome::Collision),
      result("var", "hall", 0, 2, Outcome::Success),
      result("var", "hall", 0, 3, Outcome::Success),
      result("var", "hall", 0, 4, Outcome::Success),
  };
  const PairedComparison c = comparePaired(a, "base", b, "var");
  ASSERT_EQ(c.per_env.size(), 2u);
  EXPECT_EQ(c.per_env[0].env, "forest");
  EXPECT_EQ(c.per_env[0].pairs, 3);
  EXPECT_EQ(c.per_env[0].success_a, 2);
  EXPECT_EQ(c.per_env[0].success_b, 2);
  EXPECT_EQ(c.per_env[0].only_a, 1);
  EXPECT_EQ(c.per_env[0].only_b, 1);
  EXPECT_EQ(c.per_env[1].env, "hall");
  EXPECT_EQ(c.per_env[1].pairs, 2);
  EXPECT_EQ(c.per_env[1].only_a, 1);
  EXPECT_EQ(c.per_env[1].only_b, 0);
  EXPECT_EQ(c.all.pairs, 5);
  EXPECT_EQ(c.all.success_a, 4);
  EXPECT_EQ(c.all.success_b, 3);
  EXPECT_EQ(c.all.only_a, 2);
  EXPECT_EQ(c.all.only_b, 1);
  EXPECT_DOUBLE_EQ(c.all.p_value, 1.0);
  EXPECT_EQ(c.unpaired_a, 1);
  EXPECT_EQ(c.unpaired_b, 2);
  // Run 1 alone: one pair, flown by A only.
  const PairedComparison r1 = comparePaired(a, "base", b, "var", 1, 1);
  EXPECT_EQ(r1.all.pairs, 1);
  EXPECT_EQ(r1.all.only_a, 1);
  EXPECT_EQ(r1.unpaired_b, 0);
  const nlohmann::json j = nlohmann::json::parse(formatPairedJson(c));
  EXPECT_EQ(j["all"]["only_a"], 2);
  EXPECT_EQ(j["environments"][1]["env"], "hall");
  const std::string md = formatPairedMarkdown(c, "A.sqlite (base)", "B.sqlite (var)");
  EXPECT_NE(md.find("| all | 5 | 4 (80.00 %) | 3 (60.00 %) | 2 | 1 | 1.000 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("1 episodes of A, 2 of B"), std::string::npos) << md;
}

}  // namespace
}  // namespace vigo
