#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "app/commands.h"
#include "results/paired_comparison.h"
#include "results/result_store.h"

namespace vigo::app {

namespace fs = std::filesystem;

namespace {

std::set<std::string> methodNames(const ResultStore& store) {
  std::set<std::string> names;
  for (const auto& m : store.methods()) names.insert(m.name);
  return names;
}

// The pairs of method names to compare (A's name, B's name).
std::vector<std::pair<std::string, std::string>> methodPairs(const std::string& methods,
                                                             const std::string& db_a,
                                                             const std::set<std::string>& in_a,
                                                             const std::string& db_b,
                                                             const std::set<std::string>& in_b) {
  std::vector<std::pair<std::string, std::string>> pairs;
  if (!methods.empty()) {
    const std::vector<std::string> names = splitList(methods);
    if (names.empty() || names.size() > 2)
      throw std::invalid_argument("--methods: expected NAME or NAME_A,NAME_B, got '" + methods +
                                  "'");
    pairs.emplace_back(names.front(), names.back());
  } else {
    for (const auto& n : in_a)
      if (in_b.count(n)) pairs.emplace_back(n, n);
    if (pairs.empty() && in_a.size() == 1 && in_b.size() == 1)
      pairs.emplace_back(*in_a.begin(), *in_b.begin());
    if (pairs.empty())
      throw std::invalid_argument("no method of the same name in both databases (" + db_a + ": " +
                                  joined(in_a) + "; " + db_b + ": " + joined(in_b) +
                                  "): name them with --methods A_NAME,B_NAME");
  }
  for (const auto& [ma, mb] : pairs) {
    if (!in_a.count(ma))
      throw std::invalid_argument(db_a + ": unknown method '" + ma +
                                  "' (methods in it: " + joined(in_a) + ")");
    if (!in_b.count(mb))
      throw std::invalid_argument(db_b + ": unknown method '" + mb +
                                  "' (methods in it: " + joined(in_b) + ")");
  }
  return pairs;
}

}  // namespace

void addCompareCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "compare",
      "Compare two methods, or two versions of one, on the same episodes: pairs of the same\n"
      "environment, run and goal from two results databases (or one), the trajectories only one\n"
      "side flies, and McNemar's exact test of whether the difference is more than the flips\n"
      "that any two close variants show:\n"
      "  vigo compare old.sqlite new.sqlite                       (every method in both)\n"
      "  vigo compare base.sqlite var.sqlite --methods vigo_plus,vp_variant");
  struct Opts {
    std::string a, b, methods, format{"md"};
    int first_run{0}, runs{-1};
    double fail_if_worse{0.0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("a", o->a, "Results database A (the reference)")->required();
  cmd->add_option("b", o->b, "Results database B (the candidate; may be A itself)")->required();
  cmd->add_option("--methods", o->methods,
                  "NAME (the same method on both sides) or NAME_A,NAME_B (default: every method "
                  "name found in both; with one method on each side, those two)");
  cmd->add_option("--first-run", o->first_run, "Only runs from this one on")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--runs", o->runs, "Only this many runs from --first-run (default: all)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--format", o->format, "md or json")
      ->check(CLI::IsMember({"md", "json"}))
      ->capture_default_str();
  cmd->add_option("--fail-if-worse", o->fail_if_worse,
                  "Exit 4 when B flies fewer trajectories than A with a McNemar p below this "
                  "level (for example 0.05): a regression check that ignores the flips of noise")
      ->check(CLI::Range(0.0, 1.0));
  *run = [=] {
    for (const std::string& db : {o->a, o->b})
      if (!fs::exists(db)) throw std::invalid_argument(db + ": no such database");
    const ResultStore a = ResultStore::openReadOnly(o->a);
    const ResultStore b = ResultStore::openReadOnly(o->b);
    // Pairs mean the same people and noise only within one suite and seed (each pair's
    // episode seeds must match too); the methods and the code version may differ: comparing
    // them is what this is for. (The stored suite digest covers the methods' settings.)
    const ExperimentInfo ia = a.experiment(), ib = b.experiment();
    std::string differs;
    if (ia.suite_name != ib.suite_name)
      differs = "suite_name ('" + ia.suite_name + "' vs '" + ib.suite_name + "')";
    else if (ia.seed != ib.seed)
      differs = "seed (" + std::to_string(ia.seed) + " vs " + std::to_string(ib.seed) + ")";
    if (!differs.empty())
      throw std::invalid_argument(o->a + " and " + o->b + ": different " + differs +
                                  ", so their episodes are not the same trajectories and "
                                  "cannot be paired");
    const auto pairs = methodPairs(o->methods, o->a, methodNames(a), o->b, methodNames(b));
    const std::vector<EpisodeResult> ea = a.episodes(false), eb = b.episodes(false);
    nlohmann::ordered_json all = nlohmann::json::array();
    std::vector<std::string> worse;
    for (const auto& [ma, mb] : pairs) {
      const PairedComparison c = comparePaired(ea, ma, eb, mb, o->first_run, o->runs);
      if (c.all.pairs == 0)
        throw std::invalid_argument("no episode of " + ma + " in " + o->a + " has a partner of " +
                                    mb + " in " + o->b + " (the same environment, run and goal)");
      if (o->format == "json")
        all.push_back(nlohmann::ordered_json::parse(formatPairedJson(c)));
      else
        std::cout << formatPairedMarkdown(c, o->a + " (" + ma + ")", o->b + " (" + mb + ")")
                  << "\n";
      if (o->fail_if_worse > 0.0 && c.all.success_b < c.all.success_a &&
          c.all.p_value < o->fail_if_worse)
        worse.push_back(
            mb + ": " + std::to_string(c.all.success_b) + " of " + std::to_string(c.all.pairs) +
            " against " + ma + "'s " + std::to_string(c.all.success_a) + " (only A " +
            std::to_string(c.all.only_a) + ", only B " + std::to_string(c.all.only_b) + ")");
    }
    if (o->format == "json") std::cout << all.dump(2) << "\n";
    if (!worse.empty()) {
      std::cerr << "vigo: B is worse than A beyond the noise (McNemar p < " << o->fail_if_worse
                << "):\n";
      for (const auto& w : worse) std::cerr << "  - " << w << "\n";
      return 4;
    }
    return 0;
  };
}

}  // namespace vigo::app
