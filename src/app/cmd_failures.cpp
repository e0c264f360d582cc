#include <filesystem>
#include <iostream>
#include <set>

#include "app/commands.h"
#include "results/failure_breakdown.h"
#include "results/result_store.h"

namespace vigo::app {

namespace fs = std::filesystem;

namespace {
std::string classesHelp() {
  std::string s =
      "Classes (mutually exclusive: each collision and freeze gets exactly one, from facts "
      "recorded\n"
      "during the episode, never from a re-run). 'In view': a point of the person's box (its "
      "centre, or\n"
      "its left or right edge at the centre height) shows in the rendered depth frame, nothing "
      "nearer\n"
      "in front of it. 'Among the dynamic obstacles': one of perception's dynamic obstacles (what "
      "the\n"
      "planner gets) matched the person, one to one, nearest first, centres within 1 m "
      "horizontally.\n"
      "The person radius (--person-radius) is the clearance of the drone to the person's box.\n";
  for (FailureClass c : allFailureClasses())
    s += "  " + std::string(failureClassName(c)) + ": " + failureClassDescription(c) + "\n";
  return s + "Successes have no class. Each listed episode comes with the command that replays it.";
}

}  // namespace

std::string joined(const std::set<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

void addFailuresCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "failures",
      "Explain every collision and freeze of a results database: per method the count of each "
      "failure\n"
      "class, then per class the episodes with the facts behind it and the command to replay each");
  cmd->footer(classesHelp());
  struct Opts {
    std::string db, method, env, format{"md"};
    double person_radius_m{3.0};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--db", o->db, "Results database")->required();
  cmd->add_option("--method", o->method, "Only this method");
  cmd->add_option("--env", o->env, "Only this environment");
  cmd->add_option("--format", o->format, "md or json")
      ->check(CLI::IsMember({"md", "json"}))
      ->capture_default_str();
  cmd->add_option("--person-radius", o->person_radius_m,
                  "freeze_blocked_by_person: a moving obstacle within this clearance (m) of the "
                  "drone when the hold began")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  *run = [=] {
    if (!fs::exists(o->db)) throw std::invalid_argument(o->db + ": no such database");
    const ResultStore store = ResultStore::openReadOnly(o->db);
    std::vector<EpisodeResult> episodes = store.episodes(false);
    if (!o->method.empty()) {
      std::set<std::string> known;
      for (const auto& m : store.methods()) known.insert(m.name);
      if (!known.count(o->method))
        throw std::invalid_argument(o->db + ": unknown method '" + o->method +
                                    "' (methods in it: " + joined(known) + ")");
      std::erase_if(episodes, [&](const EpisodeResult& r) { return r.key.method != o->method; });
    }
    if (!o->env.empty()) {
      std::set<std::string> known;
      for (const auto& r : episodes) known.insert(r.key.env);
      if (!known.count(o->env))
        throw std::invalid_argument(o->db + ": no episodes of environment '" + o->env + "'" +
                                    (o->method.empty() ? "" : " for method '" + o->method + "'") +
                                    " (environments: " + joined(known) + ")");
      std::erase_if(episodes, [&](const EpisodeResult& r) { return r.key.env != o->env; });
    }
    const ExperimentInfo info = store.experiment();
    const FailureSource source{o->db, info.suite_name, suiteFileFromConfig(info.config_text)};
    const FailureBreakdown b =
        computeFailureBreakdown(episodes, FailureOptions{o->person_radius_m});
    std::cout << (o->format == "json" ? formatFailuresJson(b, source)
                                      : formatFailuresMarkdown(b, source));
    return 0;
  };
}

}  // namespace vigo::app
