// vigo: the ViGO bench command line.
#include <iostream>
#include <map>

#include "app/commands.h"
#include "core/config.h"
#include "sim/mujoco_support.h"

int main(int argc, char** argv) {
  CLI::App app{
      "ViGO bench: a deterministic headless simulator and benchmark of vision-aided UAV "
      "navigation among static and moving obstacles (ViGO, ICRA 2023).\n"
      "Every result is a function of the suite file, the method configs and the seed."};
  app.require_subcommand(1);
  std::map<std::string, vigo::app::Runner> runners;
  vigo::app::addCheckCommand(app, &runners["check"]);
  vigo::app::addRenderCommand(app, &runners["render"]);
  vigo::app::addEpisodeCommand(app, &runners["episode"]);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto* sub : app.get_subcommands()) return runners.at(sub->get_name())();
  } catch (const vigo::ConfigError& e) {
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
