#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/commands.h"
#include "results/code_version.h"
#include "results/result_store.h"
#include "results/results_table.h"
#include "runner/batch_runner.h"
#include "runner/method_registry.h"
#include "runner/sweep.h"

namespace vigo::app {

namespace fs = std::filesystem;

void addSweepCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "sweep",
      "Vary one parameter over listed values (obstacle speed or count, forest density, or any\n"
      "method config key) and run the suite's benchmark for each value: one database and one\n"
      "table per value, and a JSON summary for tools/plot_sweep.py");
  struct Opts {
    std::string sweep, out, configs;
    int jobs{static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
    int first_run{0};
    bool resume{false};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("sweep", o->sweep, "Sweep YAML file (e.g. scenarios/sweeps/obstacle_speed.yaml)")
      ->required();
  cmd->add_option("--out", o->out, "Output directory (default: results/sweeps/<name>)");
  cmd->add_option("--jobs,-j", o->jobs, "Worker processes")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--first-run", o->first_run,
                  "Index of the first run (default 0), as `vigo bench --first-run`: each value "
                  "flies runs K .. K + runs - 1 of its suite, drawn from the same suite seed "
                  "(a held-out check of a sweep)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_flag("--resume", o->resume, "Continue the databases of an interrupted sweep");
  cmd->add_option("--configs", o->configs, "Directory of method configs");
  *run = [=] {
    const SweepSpec sweep = loadSweep(o->sweep);
    const SuiteSpec base = loadSuite(sweep.suite_file);
    const std::string configs = configsDirFor(sweep.suite_file, o->configs);
    const std::vector<std::string> methods = sweep.methods.empty() ? base.methods : sweep.methods;
    const int runs = sweep.runs > 0 ? sweep.runs : base.runs;
    const fs::path out =
        o->out.empty() ? fs::path("results") / "sweeps" / sweep.name : fs::path(o->out);
    fs::create_directories(out);
    nlohmann::ordered_json summary;
    summary["parameter"] = sweep.parameter == "config" ? sweep.config_key : sweep.parameter;
    summary["sweep"] = sweep.name;
    summary["values"] = nlohmann::json::array();
    summary["tables"] = nlohmann::json::array();
    std::vector<std::string> lost;
    for (std::size_t i = 0; i < sweep.values.size(); ++i) {
      const SuiteSpec suite = sweepSuite(base, sweep, i);
      EpisodeRunner runner(suite, configs);
      const YAML::Node over = sweepOverride(sweep, i);
      runner.setMethodOverride(over);
      const std::string value = sweepValueText(sweep, i);
      // first_run only when set, so that a sweep of the default runs keeps its provenance.
      const std::string first =
          o->first_run != 0 ? "first_run: " + std::to_string(o->first_run) + "\n" : "";
      const Experiment experiment = assembleExperiment(
          runner, methods, suite.name + "@" + sweep.name + "=" + value, "",
          "sweep: " + sweep.file + "\nparameter: " + summary["parameter"].get<std::string>() +
              "\nvalue: " + value + "\n" + first);
      const fs::path db = out / (sweep.name + "_" + std::to_string(i) + ".sqlite");
      if (fs::exists(db) && !o->resume)
        throw std::invalid_argument(
            db.string() + ": exists; pass --resume to finish the sweep, or choose another --out");
      ResultStore store = openExperimentStore(db.string(), experiment);
      BatchOptions opts;
      opts.jobs = o->jobs;
      runBatch(runner, planEpisodes(suite, methods, runs, 1, 1, o->first_run), store, opts);
      for (const auto& l : store.lostEpisodes())
        lost.push_back(db.string() + ": " + toString(l.id) + ": " + l.cause);
      const ResultsTable table = computeResultsTable(store.episodes(false), false);
      std::cout << "## " << summary["parameter"].get<std::string>() << " = " << value << "  ("
                << db.string() << ")\n\n"
                << formatMarkdown(table) << "\n";
      // The value as a JSON number when it is one, else as text.
      nlohmann::ordered_json t;
      const nlohmann::json number = nlohmann::json::parse(value, nullptr, false);
      t["value"] = number.is_number() ? number : nlohmann::json(value);
      t["methods"] = nlohmann::json::parse(formatJson(table))["methods"];
      summary["values"].push_back(t["value"]);
      summary["tables"].push_back(t);
    }
    const fs::path json = out / (sweep.name + ".json");
    std::ofstream(json) << summary.dump(2) << "\n";
    std::cout << "summary: " << json.string() << "\n";
    if (!lost.empty()) {  // crashed or hung episodes: missing from their tables
      std::cerr << "vigo: " << lost.size() << " episodes lost (--resume retries them):\n";
      for (const auto& l : lost) std::cerr << "  - " << l << "\n";
      return 5;
    }
    return 0;
  };
}

}  // namespace vigo::app
