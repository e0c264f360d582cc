// Subcommands of the `vigo` program. Each registers its options on the CLI11 app and
// returns the process exit code when run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace vigo::app {

using Runner = std::function<int()>;

// Each adds a subcommand and returns a pointer to the function that runs it.
void addCheckCommand(CLI::App& app, Runner* run);
void addRenderCommand(CLI::App& app, Runner* run);
void addEpisodeCommand(CLI::App& app, Runner* run);
void addBenchCommand(CLI::App& app, Runner* run);
void addTableCommand(CLI::App& app, Runner* run);
void addCompareCommand(CLI::App& app, Runner* run);
void addFailuresCommand(CLI::App& app, Runner* run);
void addMergeCommand(CLI::App& app, Runner* run);
void addTrackEvalCommand(CLI::App& app, Runner* run);
void addSweepCommand(CLI::App& app, Runner* run);
void addRecordProblemsCommand(CLI::App& app, Runner* run);
void addReportCommand(CLI::App& app, Runner* run);

// Suite path and configs directory, shared by several commands.
std::string configsDirFor(const std::string& suite_file, const std::string& override_dir);

// {a, b} -> "a, b" (sorted, as the set is); "none" when empty. For error messages.
std::string joined(const std::set<std::string>& names);

// "a,b,,c" -> {a, b, c}: a comma-separated list of names, empty items left out.
std::vector<std::string> splitList(const std::string& s);

}  // namespace vigo::app
