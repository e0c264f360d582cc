#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "app/commands.h"
#include "results/paired_comparison.h"
#include "results/result_store.h"

namespace vigo::app {

namespace fs = std::filesystem;

namespace {

// One side of the comparison: one database, or several of the same suite and seed whose
// episodes are pooled (for example held-out runs flown in separate windows).
struct Side {
  std::string label;  // as given on the command line
  std::set<std::string> methods;
  std::vector<EpisodeResult> episodes;
  ExperimentInfo experiment;
  std::string first_db;
};

Side loadSide(const std::string& list) {
  Side side;
  side.label = list;
  const std::vector<std::string> dbs = splitList(list);
  if (dbs.empty()) throw std::invalid_argument("expected a results database, got '" + list + "'");
  // Where each (method, environment, run, goal) came from: the pooled databases must not fly
  // the same episode twice, or it would count twice.
  std::map<std::tuple<std::string, std::string, int, int>, std::string> origin;
  for (const std::string& db : dbs) {
    if (!fs::exists(db)) throw std::invalid_argument(db + ": no such database");
    const ResultStore store = ResultStore::openReadOnly(db);
    const ExperimentInfo info = store.experiment();
    if (side.first_db.empty()) {
      side.first_db = db;
      side.experiment = info;
    } else if (info.suite_name != side.experiment.suite_name || info.seed != side.experiment.seed) {
      throw std::invalid_argument(db + " and " + side.first_db +
                                  ": different suite or seed, so their episodes cannot be pooled");
    }
    for (const auto& m : store.methods()) side.methods.insert(m.name);
    for (EpisodeResult& r : store.episodes(false)) {
      const auto key = std::make_tuple(r.key.method, r.key.env, r.key.run, r.key.goal);
      const auto [it, fresh] = origin.emplace(key, db);
      if (!fresh)
        throw std::invalid_argument(db + " and " + it->second + " both hold " + r.key.method +
                                    ", " + r.key.env + ", run " + std::to_string(r.key.run) +
                                    ", goal " + std::to_string(r.key.goal) +
                                    ": pooled databases must hold different episodes");
      side.episodes.push_back(std::move(r));
    }
  }
  return side;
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
      "  vigo compare base.sqlite var.sqlite --methods vigo_plus,vp_variant\n"
      "Either side may pool several databases of the same suite and seed, comma-separated\n"
      "(runs flown in separate windows):\n"
      "  vigo compare base_20.sqlite,base_60.sqlite var_20_99.sqlite --methods vigo_plus,vp_x");
  struct Opts {
    std::string a, b, methods, format{"md"};
    int first_run{0}, runs{-1};
    double fail_if_worse{0.0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("a", o->a,
                  "Results database A (the reference), or several of the same suite and seed, "
                  "comma-separated, whose episodes are pooled")
      ->required();
  cmd->add_option("b", o->b,
                  "Results database B (the candidate; may be A itself), or several, as A")
      ->required();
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
    const Side a = loadSide(o->a), b = loadSide(o->b);
    // Pairs mean the same people and noise only within one suite and seed (each pair's
    // episode seeds must match too); the methods and the code version may differ: comparing
    // them is what this is for. (The stored suite digest covers the methods' settings.)
    const ExperimentInfo &ia = a.experiment, &ib = b.experiment;
    std::string differs;
    if (ia.suite_name != ib.suite_name)
      differs = "suite_name ('" + ia.suite_name + "' vs '" + ib.suite_name + "')";
    else if (ia.seed != ib.seed)
      differs = "seed (" + std::to_string(ia.seed) + " vs " + std::to_string(ib.seed) + ")";
    if (!differs.empty())
      throw std::invalid_argument(o->a + " and " + o->b + ": different " + differs +
                                  ", so their episodes are not the same trajectories and "
                                  "cannot be paired");
    const auto pairs = methodPairs(o->methods, o->a, a.methods, o->b, b.methods);
    const std::vector<EpisodeResult>&ea = a.episodes, &eb = b.episodes;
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
