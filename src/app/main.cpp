// vigo: the ViGO bench command line.
#include <malloc.h>

#include <iostream>
#include <map>

#include "app/commands.h"
#include "core/config.h"
#include "results/code_version.h"
#include "results/result_store.h"
#include "results/results_table.h"
#include "sim/mujoco_support.h"

int main(int argc, char** argv) {
  // An episode allocates its world-sized arrays (the occupancy map: tens of MB) and frees them
  // at its end. By default glibc returns such blocks to the system, so every episode of a
  // worker paid again for the fresh pages' faults (30 ms per forest episode, 6 % of its
  // time). Kept in the heap instead, the next episode reuses the same pages. Blocks above
  // 32 MB (glibc's bound for this setting) are still mapped apart.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  CLI::App app{
      "ViGO bench: a deterministic headless simulator and benchmark of vision-aided UAV "
      "navigation among static and moving obstacles (ViGO, ICRA 2023).\n"
      "Every result is a function of the suite file, the method configs and the seed."};
  // The code version that every results database records (project version + git commit).
  app.set_version_flag("--version", vigo::codeVersion());
  app.require_subcommand(1);
  std::map<std::string, vigo::app::Runner> runners;
  vigo::app::addCheckCommand(app, &runners["check"]);
  vigo::app::addRenderCommand(app, &runners["render"]);
  vigo::app::addEpisodeCommand(app, &runners["episode"]);
  vigo::app::addBenchCommand(app, &runners["bench"]);
  vigo::app::addTableCommand(app, &runners["table"]);
  vigo::app::addCompareCommand(app, &runners["compare"]);
  vigo::app::addFailuresCommand(app, &runners["failures"]);
  vigo::app::addMergeCommand(app, &runners["merge"]);
  vigo::app::addTrackEvalCommand(app, &runners["track-eval"]);
  vigo::app::addSweepCommand(app, &runners["sweep"]);
  vigo::app::addRecordProblemsCommand(app, &runners["record-problems"]);
  vigo::app::addReportCommand(app, &runners["report"]);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error is bad input (exit 2).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (auto* sub : app.get_subcommands()) return runners.at(sub->get_name())();
  } catch (const vigo::ConfigError& e) {
    std::cerr << "vigo: error: " << e.what() << "\n";
    return 2;
  } catch (const vigo::StoreError& e) {
    std::cerr << "vigo: results database error: " << e.what() << "\n";
    return 2;
  } catch (const vigo::BaselineError& e) {
    std::cerr << "vigo: baseline error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "vigo: error: " << e.what() << "\n";
    return 2;
  } catch (const vigo::MujocoError& e) {
    std::cerr << "vigo: simulator error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "vigo: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
