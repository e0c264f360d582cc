// vigo report: the static HTML report of results databases. The page is rendered by
// tools/report/report.py (Jinja2 and matplotlib for /usr/bin/python3), which the build copies
// beside this binary (report/); it asks this same binary for the tables, the failure
// breakdowns and the replayed maps, so that the page and the command line never disagree.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "app/commands.h"

namespace vigo::app {

namespace fs = std::filesystem;

namespace {

fs::path selfExecutable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the vigo binary (/proc/self/exe): " + ec.message());
  return p;
}

// The report script: report/report.py beside the binary (copied there by the build).
fs::path reportScript(const fs::path& exe) {
  const fs::path beside = exe.parent_path() / "report" / "report.py";
  if (!fs::exists(beside))
    throw std::runtime_error(beside.string() + ": the report script is missing (rebuild vigo)");
  return beside;
}

int runAndWait(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    execv(args[0], args.data());
    std::cerr << "vigo report: cannot run " << argv[0]
              << " (install python3; see tools/bootstrap.sh)\n";
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 1;
}

}  // namespace

void addReportCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "report",
      "Write a static HTML report of one or more results databases (no network, no server):\n"
      "Table II with the paper's figures and 95 % Wilson intervals, per environment, rate bars,\n"
      "flight time / path length / replanning time distributions, the failure breakdown with a\n"
      "top-down map of each failed episode and its replay command, and the provenance. With\n"
      "several databases, the tables side by side with the differences marked");
  cmd->footer(
      "Example:\n"
      "  vigo report --db results/paper.sqlite --out results/report\n"
      "  vigo report --db old.sqlite --db new.sqlite --label old --label new --out build/cmp\n"
      "Maps re-fly each failed episode (the same bytes as in the database); --maps-per-class\n"
      "bounds them per method and failure class. Open DIR/index.html in a browser.");
  struct Opts {
    std::vector<std::string> dbs, labels;
    std::string out, suite_root{"."};
    int maps_per_class{-1};
    int jobs{2};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--db", o->dbs,
                  "Results database (repeat for a comparison; the first is the base)")
      ->required();
  cmd->add_option("--label", o->labels, "A name per database, in order (default: the file names)");
  cmd->add_option("--out", o->out, "Output directory: index.html, plots/, maps/")->required();
  cmd->add_option("--maps-per-class", o->maps_per_class,
                  "At most this many maps per method and failure class (-1: all, 0: none)")
      ->check(CLI::Range(-1, 100000))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", o->jobs, "Episodes replayed at once for the maps")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--suite-root", o->suite_root,
                  "Directory the databases' suite paths are relative to (where `vigo bench` ran)")
      ->capture_default_str();
  *run = [=] {
    for (const auto& db : o->dbs)
      if (!fs::exists(db)) throw std::invalid_argument(db + ": no such database");
    if (!o->labels.empty() && o->labels.size() != o->dbs.size())
      throw std::invalid_argument("--label: " + std::to_string(o->labels.size()) + " labels for " +
                                  std::to_string(o->dbs.size()) + " databases");
    const fs::path exe = selfExecutable();
    std::vector<std::string> argv{"/usr/bin/python3",
                                  reportScript(exe).string(),
                                  "--vigo",
                                  exe.string(),
                                  "--out",
                                  o->out,
                                  "--maps-per-class",
                                  std::to_string(o->maps_per_class),
                                  "--jobs",
                                  std::to_string(o->jobs),
                                  "--suite-root",
                                  o->suite_root};
    for (const auto& db : o->dbs) argv.insert(argv.end(), {"--db", db});
    for (const auto& l : o->labels) argv.insert(argv.end(), {"--label", l});
    return runAndWait(argv);
  };
}

}  // namespace vigo::app
