// The outcome tables of a benchmark (collision / freeze / success per method, like the paper's
// Table II, optionally per environment) in Markdown, CSV and JSON, and the CI baseline check.
//
// Every output has a fixed order and fixed precision, so the same results give the same bytes:
//   methods: ego, vigo_no_vision, vigo_no_rh, vigo, then any others in byte order;
//   environments: in byte order;
//   Markdown: percentages with 2 decimals, "31.67 % (133)";
//   CSV and JSON: rates as fractions of the episodes with 4 decimals (the same resolution).
#pragma once

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/episode_result.h"

namespace vigo {

struct OutcomeCounts {
  int episodes{0};
  int collision{0};
  int freeze{0};
  int success{0};
  void add(Outcome o);
  // Fractions of `episodes` (0 when there are none).
  double collisionRate() const;
  double freezeRate() const;
  double successRate() const;
};

struct MethodCounts {
  std::string method;
  OutcomeCounts counts;
};

struct EnvironmentCounts {
  std::string env;
  std::vector<MethodCounts> methods;  // table order
};

struct ResultsTable {
  std::vector<MethodCounts> methods;            // over all environments, table order
  std::vector<EnvironmentCounts> environments;  // empty unless computed per environment
  // The counts of a method over all environments, or nullptr.
  const OutcomeCounts* find(const std::string& method) const;
};

// True if method `a` comes before `b` in tables (the paper's order, then byte order).
bool methodBefore(const std::string& a, const std::string& b);

ResultsTable computeResultsTable(const std::vector<EpisodeResult>& results, bool by_env);

// What to print besides our counts.
struct TableOptions {
  // Markdown: three more columns with the paper's Table II cells as printed ("-" for methods
  // or environment rows the paper does not report). CSV: paper_episodes, paper_collision,
  // paper_freeze, paper_success count columns (empty when not reported). JSON: a "paper"
  // object {"episodes", "collision", "freeze", "success"} inside reported methods.
  bool with_paper{false};
};

// One cell: "31.67 % (133)".
std::string formatCell(int count, int episodes);

// "| method | collision | freeze | success |" (with environments: a leading "environment"
// column, rows of environment "all" first, then each environment).
std::string formatMarkdown(const ResultsTable& table, const TableOptions& options = {});
// Header "method,episodes,collision,freeze,success,collision_rate,freeze_rate,success_rate"
// (with environments: a leading "environment" column, "all" rows first).
std::string formatCsv(const ResultsTable& table, const TableOptions& options = {});
// {"methods": {NAME: {"episodes", "collision", "freeze", "success", "collision_rate",
//  "freeze_rate", "success_rate"}}} and, with environments, "environments": {ENV: {"methods":
// {...}}} alongside. Pretty-printed with 2 spaces and a final newline.
std::string formatJson(const ResultsTable& table, const TableOptions& options = {});

// A malformed baseline file: which file, which key, what is wrong.
class BaselineError : public std::runtime_error {
 public:
  BaselineError(const std::string& file, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

// The CI regression check. Baseline file (JSON; unknown keys are errors, so typos fail loudly):
//   {
//     "tolerance": 0.10,                    // optional, default 0.10: the allowed drop of a
//                                           // success rate below its baseline (a fraction)
//     "methods": {                          // optional: baseline success rates (fractions)
//       "ego":  {"success_rate": 0.66},
//       "vigo": {"success_rate": 0.92}
//     },
//     "require_vigo_beats_ego": true,       // optional, default false
//     "at_least": {"vigo_plus": "vigo"}     // optional: each method's success rate must be at
//                                           // least the other's (when both have episodes)
//   }
struct BaselineCheck {
  double tolerance{0.10};
  std::map<std::string, double> success_rate;  // method -> baseline success rate
  bool require_vigo_beats_ego{false};
  std::map<std::string, std::string> at_least;  // method -> the method it must not fall below

  static BaselineCheck parse(const std::string& json_text, const std::string& source_name);
  static BaselineCheck load(const std::filesystem::path& path);

  // Human-readable violations, empty when the results pass: a baseline method that has no
  // episodes or whose success rate is more than `tolerance` below its baseline (in table
  // order), then "vigo does not beat ego" when required and both are present, then each
  // `at_least` pair whose first method's success rate is below the second's.
  std::vector<std::string> violations(const ResultsTable& table) const;
};

}  // namespace vigo
