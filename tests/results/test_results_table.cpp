#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "results/paper_reference.h"
#include "results/results_table.h"

namespace vigo {
namespace {

// Suite names match `ctest -R results_table` (ctest names tests "suite.test").

EpisodeResult result(const std::string& method, const std::string& env, int run, Outcome outcome) {
  EpisodeResult r;
  r.key = EpisodeKey{method, env, run, 1, 0};
  r.outcome = outcome;
  return r;
}

// A hand-made benchmark: ego 1/1/2 of 4, vigo 0/1/2 of 3, vigo_no_rh 1/0/0 of 1, and a method
// the paper does not know, alpha 0/0/1 of 1. Listed out of table order on purpose.
std::vector<EpisodeResult> handMade() {
  return {
      result("vigo", "forest", 0, Outcome::Success),
      result("alpha", "warehouse", 0, Outcome::Success),
      result("ego", "forest", 0, Outcome::Collision),
      result("ego", "forest", 1, Outcome::Success),
      result("vigo", "warehouse", 0, Outcome::Freeze),
      result("ego", "warehouse", 0, Outcome::Freeze),
      result("vigo_no_rh", "forest", 0, Outcome::Collision),
      result("ego", "warehouse", 1, Outcome::Success),
      result("vigo", "forest", 1, Outcome::Success),
  };
}

TEST(results_table, CountsInTableOrder) {
  ResultsTable t = computeResultsTable(handMade(), false);
  ASSERT_EQ(t.methods.size(), 4u);
  EXPECT_EQ(t.methods[0].method, "ego");
  EXPECT_EQ(t.methods[1].method, "vigo_no_rh");
  EXPECT_EQ(t.methods[2].method, "vigo");
  EXPECT_EQ(t.methods[3].method, "alpha");
  EXPECT_TRUE(t.environments.empty());
  ASSERT_NE(t.find("vigo"), nullptr);
  EXPECT_EQ(t.find("vigo")->episodes, 3);
  EXPECT_DOUBLE_EQ(t.find("vigo")->successRate(), 2.0 / 3.0);
  EXPECT_EQ(t.find("nope"), nullptr);
  EXPECT_TRUE(methodBefore("vigo", "aaa"));
  EXPECT_TRUE(methodBefore("ego", "vigo_no_vision"));
  EXPECT_TRUE(methodBefore("vigo_no_vision", "vigo_no_rh"));
  EXPECT_TRUE(methodBefore("aaa", "bbb"));
}

TEST(results_table, Markdown) {
  EXPECT_EQ(formatMarkdown(computeResultsTable(handMade(), false)),
            "| method | collision | freeze | success |\n"
            "|---|---|---|---|\n"
            "| ego | 25.00 % (1) | 25.00 % (1) | 50.00 % (2) |\n"
            "| vigo_no_rh | 100.00 % (1) | 0.00 % (0) | 0.00 % (0) |\n"
            "| vigo | 0.00 % (0) | 33.33 % (1) | 66.67 % (2) |\n"
            "| alpha | 0.00 % (0) | 0.00 % (0) | 100.00 % (1) |\n");
}

TEST(results_table, MarkdownByEnvironmentWithPaperColumns) {
  EXPECT_EQ(formatMarkdown(computeResultsTable(handMade(), true), TableOptions{true}),
            "| environment | method | collision | freeze | success | paper collision | paper "
            "freeze | paper success |\n"
            "|---|---|---|---|---|---|---|---|\n"
            "| all | ego | 25.00 % (1) | 25.00 % (1) | 50.00 % (2) | 31.67 % (133) | 2.14 % (9) | "
            "66.19 % (278) |\n"
            "| all | vigo_no_rh | 100.00 % (1) | 0.00 % (0) | 0.00 % (0) | 7.14 % (30) | 4.76 % "
            "(20) | 88.10 % (370) |\n"
            "| all | vigo | 0.00 % (0) | 33.33 % (1) | 66.67 % (2) | 1.43 % (6) | 5.95 % (25) | "
            "92.62 % (389) |\n"
            "| all | alpha | 0.00 % (0) | 0.00 % (0) | 100.00 % (1) | - | - | - |\n"
            "| forest | ego | 50.00 % (1) | 0.00 % (0) | 50.00 % (1) | - | - | - |\n"
            "| forest | vigo_no_rh | 100.00 % (1) | 0.00 % (0) | 0.00 % (0) | - | - | - |\n"
            "| forest | vigo | 0.00 % (0) | 0.00 % (0) | 100.00 % (2) | - | - | - |\n"
            "| warehouse | ego | 0.00 % (0) | 50.00 % (1) | 50.00 % (1) | - | - | - |\n"
            "| warehouse | vigo | 0.00 % (0) | 100.00 % (1) | 0.00 % (0) | - | - | - |\n"
            "| warehouse | alpha | 0.00 % (0) | 0.00 % (0) | 100.00 % (1) | - | - | - |\n");
}

TEST(results_table, Csv) {
  EXPECT_EQ(formatCsv(computeResultsTable(handMade(), false)),
            "method,episodes,collision,freeze,success,collision_rate,freeze_rate,success_rate\n"
            "ego,4,1,1,2,0.2500,0.2500,0.5000\n"
            "vigo_no_rh,1,1,0,0,1.0000,0.0000,0.0000\n"
            "vigo,3,0,1,2,0.0000,0.3333,0.6667\n"
            "alpha,1,0,0,1,0.0000,0.0000,1.0000\n");
  EXPECT_EQ(formatCsv(computeResultsTable(handMade(), true), TableOptions{true}),
            "environment,method,episodes,collision,freeze,success,collision_rate,freeze_rate,"
            "success_rate,"
            "paper_episodes,paper_collision,paper_freeze,paper_success\n"
            "all,ego,4,1,1,2,0.2500,0.2500,0.5000,420,133,9,278\n"
            "all,vigo_no_rh,1,1,0,0,1.0000,0.0000,0.0000,420,30,20,370\n"
            "all,vigo,3,0,1,2,0.0000,0.3333,0.6667,420,6,25,389\n"
            "all,alpha,1,0,0,1,0.0000,0.0000,1.0000,,,,\n"
            "forest,ego,2,1,0,1,0.5000,0.0000,0.5000,,,,\n"
            "forest,vigo_no_rh,1,1,0,0,1.0000,0.0000,0.0000,,,,\n"
            "forest,vigo,2,0,0,2,0.0000,0.0000,1.0000,,,,\n"
            "warehouse,ego,2,0,1,1,0.0000,0.5000,0.5000,,,,\n"
            "warehouse,vigo,1,0,1,0,0.0000,1.0000,0.0000,,,,\n"
            "warehouse,alpha,1,0,0,1,0.0000,0.0000,1.0000,,,,\n");
}

TEST(results_table, Json) {
  std::vector<EpisodeResult> two = {result("vigo", "forest", 0, Outcome::Success),
                                    result("vigo", "forest", 1, Outcome::Freeze),
                                    result("vigo", "forest", 2, Outcome::Success),
                                    result("ego", "forest", 0, Outcome::Collision)};
  EXPECT_EQ(formatJson(computeResultsTable(two, false)),
            R"({
  "methods": {
    "ego": {
      "episodes": 1,
      "collision": 1,
      "freeze": 0,
      "success": 0,
      "collision_rate": 1.0,
      "freeze_rate": 0.0,
      "success_rate": 0.0
    },
    "vigo": {
      "episodes": 3,
      "collision": 0,
      "freeze": 1,
      "success": 2,
      "collision_rate": 0.0,
      "freeze_rate": 0.3333,
      "success_rate": 0.6667
    }
  }
}
)");
}

TEST(results_table, JsonByEnvironmentHasEnvironmentsAlongside) {
  nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(formatJson(computeResultsTable(handMade(), true)));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j.begin().key(), "methods");
  EXPECT_EQ(j["methods"]["ego"]["episodes"], 4);
  std::vector<std::string> order;
  for (const auto& [k, v] : j["methods"].items()) order.push_back(k);
  EXPECT_EQ(order, (std::vector<std::string>{"ego", "vigo_no_rh", "vigo", "alpha"}));
  EXPECT_EQ(j["environments"]["forest"]["methods"]["vigo"]["success"], 2);
  EXPECT_EQ(j["environments"]["warehouse"]["methods"]["vigo"]["freeze_rate"], 1.0);
  EXPECT_FALSE(j["environments"]["forest"]["methods"].contains("alpha"));
  EXPECT_EQ(
      j["environments"]["warehouse"]["methods"]["ego"].dump(),
      R"({"episodes":2,"collision":0,"freeze":1,"success":1,"collision_rate":0.0,"freeze_rate":0.5,"success_rate":0.5})");
}

TEST(results_table, PaperCountsReproduceThePrintedCells) {
  for (const PaperTableRow& p : paperTableII()) {
    EXPECT_EQ(p.collision + p.freeze + p.success, p.episodes) << p.method;
    EXPECT_EQ(formatCell(p.collision, p.episodes),
              p.collision_text + " (" + std::to_string(p.collision) + ")");
    EXPECT_EQ(formatCell(p.freeze, p.episodes),
              p.freeze_text + " (" + std::to_string(p.freeze) + ")");
    if (p.method != "vigo_no_vision") {
      EXPECT_EQ(formatCell(p.success, p.episodes),
                p.success_text + " (" + std::to_string(p.success) + ")");
    }
  }
  // The one cell of the paper that does not follow from its count.
  EXPECT_EQ(formatCell(271, 420), "64.52 % (271)");
  EXPECT_EQ(paperTableIIRow("vigo_no_vision")->success_text, "64.53 %");
  // The paper's simulated ViGO used the authors' ground-truth detector: vigo_fake's reference.
  EXPECT_EQ(paperTableIIRow("vigo_fake"), paperTableIIRow("vigo"));
  EXPECT_EQ(paperTableIIRow("vigo_plus"), nullptr);
  // Ties round half up in integers, independent of printf.
  EXPECT_EQ(formatCell(1, 800), "0.13 % (1)");
  EXPECT_EQ(formatCell(0, 0), "0.00 % (0)");
}

TEST(results_table_baseline, ParsesTheDocumentedShape) {
  BaselineCheck b = BaselineCheck::parse(
      R"({"tolerance": 0.05, "methods": {"vigo": {"success_rate": 0.9}}, "require_vigo_beats_ego": true})",
      "b.json");
  EXPECT_DOUBLE_EQ(b.tolerance, 0.05);
  EXPECT_DOUBLE_EQ(b.success_rate.at("vigo"), 0.9);
  EXPECT_TRUE(b.require_vigo_beats_ego);
  BaselineCheck d = BaselineCheck::parse("{}", "d.json");
  EXPECT_DOUBLE_EQ(d.tolerance, 0.10);
  EXPECT_FALSE(d.require_vigo_beats_ego);

  EXPECT_THROW(BaselineCheck::parse(R"({"tolerence": 0.1})", "x.json"), BaselineError);
  EXPECT_THROW(BaselineCheck::parse(R"({"methods": {"vigo": {"success": 0.9}}})", "x.json"),
               BaselineError);
  EXPECT_THROW(BaselineCheck::parse(R"({"methods": {"vigo": {"success_rate": 90}}})", "x.json"),
               BaselineError);
  EXPECT_THROW(BaselineCheck::parse("{not json", "x.json"), BaselineError);
  try {
    BaselineCheck::parse(R"({"methods": {"vigo": {"success_rate": "high"}}})", "x.json");
    FAIL();
  } catch (const BaselineError& e) {
    EXPECT_EQ(e.file(), "x.json");
    EXPECT_EQ(e.key(), "methods.vigo.success_rate");
  }
  EXPECT_THROW(BaselineCheck::load("/nonexistent-dir/baseline.json"), BaselineError);
}

std::vector<EpisodeResult> withSuccesses(const std::string& method, int success, int episodes) {
  std::vector<EpisodeResult> out;
  for (int i = 0; i < episodes; ++i)
    out.push_back(result(method, "forest", i, i < success ? Outcome::Success : Outcome::Collision));
  return out;
}

TEST(results_table_baseline, FlagsADropAndVigoNotBeatingEgo) {
  BaselineCheck b = BaselineCheck::parse(
      R"({"tolerance": 0.10, "methods": {"vigo": {"success_rate": 0.90}, "ego": {"success_rate": 0.60},
          "vigo_no_rh": {"success_rate": 0.5}}, "require_vigo_beats_ego": true})",
      "b.json");
  // vigo 70 % (20 points down), ego 70 % (up): both violations, vigo_no_rh missing.
  std::vector<EpisodeResult> results = withSuccesses("vigo", 7, 10);
  for (auto& r : withSuccesses("ego", 7, 10)) results.push_back(r);
  std::vector<std::string> v = b.violations(computeResultsTable(results, false));
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], "vigo_no_rh: in the baseline (success rate 50.00 %) but has no episodes");
  EXPECT_EQ(v[1],
            "vigo: success rate 70.00 % is 20.00 points below the baseline 90.00 % (tolerance "
            "10.00 points)");
  EXPECT_EQ(v[2], "vigo does not beat ego: success rate 70.00 % vs ego 70.00 %");

  // Exactly at the tolerance passes; vigo above ego passes.
  b.success_rate.erase("vigo_no_rh");
  results = withSuccesses("vigo", 8, 10);
  for (auto& r : withSuccesses("ego", 7, 10)) results.push_back(r);
  EXPECT_TRUE(b.violations(computeResultsTable(results, false)).empty());

  // at_least: vigo_plus 60 % below vigo 70 % is a violation; at or above it is not.
  BaselineCheck floor = BaselineCheck::parse(R"({"at_least": {"vigo_plus": "vigo"}})", "f.json");
  std::vector<EpisodeResult> both = withSuccesses("vigo", 7, 10);
  for (auto& r : withSuccesses("vigo_plus", 6, 10)) both.push_back(r);
  v = floor.violations(computeResultsTable(both, false));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], "vigo_plus falls below vigo: success rate 60.00 % vs vigo 70.00 %");
  both = withSuccesses("vigo", 7, 10);
  for (auto& r : withSuccesses("vigo_plus", 7, 10)) both.push_back(r);
  EXPECT_TRUE(floor.violations(computeResultsTable(both, false)).empty());
  EXPECT_THROW(BaselineCheck::parse(R"({"at_least": {"vigo_plus": 1}})", "x.json"), BaselineError);
  EXPECT_THROW(BaselineCheck::parse(R"({"at_least": ["vigo"]})", "x.json"), BaselineError);

  // Only one of the two present: no comparison.
  BaselineCheck only = BaselineCheck::parse(R"({"require_vigo_beats_ego": true})", "o.json");
  EXPECT_TRUE(only.violations(computeResultsTable(withSuccesses("vigo", 0, 3), false)).empty());
}

}  // namespace
}  // namespace vigo
