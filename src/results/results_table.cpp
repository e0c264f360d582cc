#include "results/results_table.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "results/paper_reference.h"

namespace vigo {

namespace {

using ordered_json = nlohmann::ordered_json;

// The paper's methods first, in the paper's row order.
const char* const kPaperOrder[] = {"ego", "vigo_no_vision", "vigo_no_rh", "vigo"};

int paperRank(const std::string& method) {
  int rank = 0;
  for (const char* m : kPaperOrder) {
    if (method == m) return rank;
    ++rank;
  }
  return rank;
}

// count / episodes in units of 1e-4, rounded half up in integers, so that the same counts give
// the same digits with any C library (printf rounding of ties is not portable).
long long basisPoints(int count, int episodes) {
  if (episodes <= 0) return 0;
  long long c = count;
  long long n = episodes;
  return (c * 20000 + n) / (2 * n);
}

std::string percentText(int count, int episodes) {
  long long bp = basisPoints(count, episodes);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%02lld %%", bp / 100, bp % 100);
  return buf;
}

std::string fractionText(int count, int episodes) {
  long long bp = basisPoints(count, episodes);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%04lld", bp / 10000, bp % 10000);
  return buf;
}

double fractionValue(int count, int episodes) {
  return std::strtod(fractionText(count, episodes).c_str(), nullptr);
}

std::string percent(double rate) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * rate);
  return buf;
}

std::vector<MethodCounts> sortedRows(const std::map<std::string, OutcomeCounts>& by_method) {
  std::vector<MethodCounts> rows;
  for (const auto& [name, counts] : by_method) rows.push_back(MethodCounts{name, counts});
  std::sort(rows.begin(), rows.end(), [](const MethodCounts& a, const MethodCounts& b) {
    return methodBefore(a.method, b.method);
  });
  return rows;
}

// The rows of one table: (environment label, method counts, whether the paper reports it).
struct Row {
  std::string env;
  const MethodCounts* m;
  bool overall;
};

std::vector<Row> tableRows(const ResultsTable& table) {
  std::vector<Row> rows;
  for (const auto& m : table.methods) rows.push_back(Row{"all", &m, true});
  for (const auto& e : table.environments)
    for (const auto& m : e.methods) rows.push_back(Row{e.env, &m, false});
  return rows;
}

ordered_json methodsJson(const std::vector<MethodCounts>& rows, bool with_paper) {
  ordered_json out = ordered_json::object();
  for (const auto& m : rows) {
    const OutcomeCounts& c = m.counts;
    ordered_json j = ordered_json::object();
    j["episodes"] = c.episodes;
    j["collision"] = c.collision;
    j["freeze"] = c.freeze;
    j["success"] = c.success;
    j["collision_rate"] = fractionValue(c.collision, c.episodes);
    j["freeze_rate"] = fractionValue(c.freeze, c.episodes);
    j["success_rate"] = fractionValue(c.success, c.episodes);
    if (with_paper) {
      if (const PaperTableRow* p = paperTableIIRow(m.method)) {
        j["paper"] = ordered_json{{"episodes", p->episodes},
                                  {"collision", p->collision},
                                  {"freeze", p->freeze},
                                  {"success", p->success}};
      }
    }
    out[m.method] = std::move(j);
  }
  return out;
}

}  // namespace

void OutcomeCounts::add(Outcome o) {
  ++episodes;
  switch (o) {
    case Outcome::Success:
      ++success;
      break;
    case Outcome::Collision:
      ++collision;
      break;
    case Outcome::Freeze:
      ++freeze;
      break;
  }
}

double OutcomeCounts::collisionRate() const {
  return episodes > 0 ? double(collision) / episodes : 0.0;
}
double OutcomeCounts::freezeRate() const { return episodes > 0 ? double(freeze) / episodes : 0.0; }
double OutcomeCounts::successRate() const {
  return episodes > 0 ? double(success) / episodes : 0.0;
}

const OutcomeCounts* ResultsTable::find(const std::string& method) const {
  for (const auto& m : methods)
    if (m.method == method) return &m.counts;
  return nullptr;
}

bool methodBefore(const std::string& a, const std::string& b) {
  int ra = paperRank(a);
  int rb = paperRank(b);
  if (ra != rb) return ra < rb;
  return a < b;
}

ResultsTable computeResultsTable(const std::vector<EpisodeResult>& results, bool by_env) {
  std::map<std::string, OutcomeCounts> overall;
  std::map<std::string, std::map<std::string, OutcomeCounts>> per_env;
  for (const auto& r : results) {
    overall[r.key.method].add(r.outcome);
    if (by_env) per_env[r.key.env][r.key.method].add(r.outcome);
  }
  ResultsTable table;
  table.methods = sortedRows(overall);
  for (const auto& [env, by_method] : per_env)
    table.environments.push_back(EnvironmentCounts{env, sortedRows(by_method)});
  return table;
}

std::string formatCell(int count, int episodes) {
  return percentText(count, episodes) + " (" + std::to_string(count) + ")";
}

std::string formatMarkdown(const ResultsTable& table, const TableOptions& options) {
  const bool by_env = !table.environments.empty();
  std::ostringstream out;
  out << "|" << (by_env ? " environment |" : "") << " method | collision | freeze | success |"
      << (options.with_paper ? " paper collision | paper freeze | paper success |" : "") << "\n";
  int columns = 4 + (by_env ? 1 : 0) + (options.with_paper ? 3 : 0);
  out << "|";
  for (int i = 0; i < columns; ++i) out << "---|";
  out << "\n";
  for (const Row& row : tableRows(table)) {
    const OutcomeCounts& c = row.m->counts;
    out << "|";
    if (by_env) out << " " << row.env << " |";
    out << " " << row.m->method << " | " << formatCell(c.collision, c.episodes) << " | "
        << formatCell(c.freeze, c.episodes) << " | " << formatCell(c.success, c.episodes) << " |";
    if (options.with_paper) {
      // The paper reports totals only, so environment rows get no paper cells.
      const PaperTableRow* p = row.overall ? paperTableIIRow(row.m->method) : nullptr;
      if (p) {
        out << " " << p->collision_text << " (" << p->collision << ") | " << p->freeze_text << " ("
            << p->freeze << ") | " << p->success_text << " (" << p->success << ") |";
      } else {
        out << " - | - | - |";
      }
    }
    out << "\n";
  }
  return out.str();
}

std::string formatCsv(const ResultsTable& table, const TableOptions& options) {
  const bool by_env = !table.environments.empty();
  std::ostringstream out;
  out << (by_env ? "environment," : "")
      << "method,episodes,collision,freeze,success,collision_rate,freeze_rate,success_rate"
      << (options.with_paper ? ",paper_episodes,paper_collision,paper_freeze,paper_success" : "")
      << "\n";
  for (const Row& row : tableRows(table)) {
    const OutcomeCounts& c = row.m->counts;
    if (by_env) out << row.env << ",";
    out << row.m->method << "," << c.episodes << "," << c.collision << "," << c.freeze << ","
        << c.success << "," << fractionText(c.collision, c.episodes) << ","
        << fractionText(c.freeze, c.episodes) << "," << fractionText(c.success, c.episodes);
    if (options.with_paper) {
      const PaperTableRow* p = row.overall ? paperTableIIRow(row.m->method) : nullptr;
      if (p)
        out << "," << p->episodes << "," << p->collision << "," << p->freeze << "," << p->success;
      else
        out << ",,,,";
    }
    out << "\n";
  }
  return out.str();
}

std::string formatJson(const ResultsTable& table, const TableOptions& options) {
  ordered_json root = ordered_json::object();
  root["methods"] = methodsJson(table.methods, options.with_paper);
  if (!table.environments.empty()) {
    ordered_json envs = ordered_json::object();
    for (const auto& e : table.environments)
      envs[e.env] = ordered_json{{"methods", methodsJson(e.methods, false)}};
    root["environments"] = std::move(envs);
  }
  return root.dump(2) + "\n";
}

BaselineError::BaselineError(const std::string& file, const std::string& key,
                             const std::string& what)
    : std::runtime_error(file + (key.empty() ? "" : ": " + key) + ": " + what),
      file_(file),
      key_(key) {}

BaselineCheck BaselineCheck::parse(const std::string& json_text, const std::string& source_name) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw BaselineError(source_name, "", std::string("invalid JSON: ") + e.what());
  }
  if (!root.is_object()) throw BaselineError(source_name, "", "expected a JSON object");

  auto rate = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number()) throw BaselineError(source_name, key, "expected a number");
    double x = v.get<double>();
    if (!(x >= 0.0 && x <= 1.0))
      throw BaselineError(source_name, key, "expected a fraction in [0, 1]");
    return x;
  };

  BaselineCheck check;
  for (const auto& [key, value] : root.items()) {
    if (key == "tolerance") {
      check.tolerance = rate(value, key);
    } else if (key == "require_vigo_beats_ego") {
      if (!value.is_boolean()) throw BaselineError(source_name, key, "expected true or false");
      check.require_vigo_beats_ego = value.get<bool>();
    } else if (key == "at_least") {
      if (!value.is_object())
        throw BaselineError(source_name, key, "expected an object of method: other method");
      for (const auto& [method, other] : value.items()) {
        if (!other.is_string())
          throw BaselineError(source_name, key + "." + method, "expected a method name");
        check.at_least[method] = other.get<std::string>();
      }
    } else if (key == "methods") {
      if (!value.is_object())
        throw BaselineError(source_name, key, "expected an object of methods");
      for (const auto& [method, entry] : value.items()) {
        const std::string where = "methods." + method;
        if (!entry.is_object()) throw BaselineError(source_name, where, "expected an object");
        for (const auto& [field, v] : entry.items()) {
          if (field != "success_rate")
            throw BaselineError(source_name, where + "." + field, "unknown key");
          check.success_rate[method] = rate(v, where + ".success_rate");
        }
        if (!check.success_rate.count(method))
          throw BaselineError(source_name, where, "missing key success_rate");
      }
    } else {
      throw BaselineError(
          source_name, key,
          "unknown key (expected tolerance, methods, require_vigo_beats_ego, at_least)");
    }
  }
  return check;
}

BaselineCheck BaselineCheck::load(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BaselineError(path.string(), "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

std::vector<std::string> BaselineCheck::violations(const ResultsTable& table) const {
  std::vector<std::string> out;
  std::vector<std::string> methods;
  for (const auto& [name, baseline] : success_rate) methods.push_back(name);
  std::sort(methods.begin(), methods.end(), methodBefore);

  // A little slack so that a rate exactly `tolerance` below its baseline passes despite
  // rounding in the subtraction.
  constexpr double kSlack = 1e-9;
  for (const std::string& name : methods) {
    double baseline = success_rate.at(name);
    const OutcomeCounts* c = table.find(name);
    if (!c || c->episodes == 0) {
      out.push_back(name + ": in the baseline (success rate " + percent(baseline) +
                    ") but has no episodes");
      continue;
    }
    double rate = c->successRate();
    if (rate < baseline - tolerance - kSlack) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f", 100.0 * (baseline - rate));
      char tol[64];
      std::snprintf(tol, sizeof tol, "%.2f", 100.0 * tolerance);
      out.push_back(name + ": success rate " + percent(rate) + " is " + buf +
                    " points below the baseline " + percent(baseline) + " (tolerance " +
                    std::string(tol) + " points)");
    }
  }
  if (require_vigo_beats_ego) {
    const OutcomeCounts* vigo = table.find("vigo");
    const OutcomeCounts* ego = table.find("ego");
    if (vigo && ego && vigo->episodes > 0 && ego->episodes > 0 &&
        !(vigo->successRate() > ego->successRate()))
      out.push_back("vigo does not beat ego: success rate " + percent(vigo->successRate()) +
                    " vs ego " + percent(ego->successRate()));
  }
  for (const auto& [name, other] : at_least) {
    const OutcomeCounts* a = table.find(name);
    const OutcomeCounts* b = table.find(other);
    if (a && b && a->episodes > 0 && b->episodes > 0 && a->successRate() < b->successRate())
      out.push_back(name + " falls below " + other + ": success rate " + percent(a->successRate()) +
                    " vs " + other + " " + percent(b->successRate()));
  }
  return out;
}

}  // namespace vigo
