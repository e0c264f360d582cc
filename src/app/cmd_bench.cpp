#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/commands.h"
#include "results/code_version.h"
#include "results/result_store.h"
#include "results/results_table.h"
#include "runner/batch_runner.h"
#include "runner/method_registry.h"

namespace vigo::app {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_interrupted{false};
void onSigint(int) { g_interrupted = true; }

std::string hostName() {
  char buf[256] = {0};
  gethostname(buf, sizeof(buf) - 1);
  return buf;
}

std::string formatDuration(double s) {
  std::ostringstream o;
  const long t = static_cast<long>(s + 0.5);
  o << t / 3600 << ":" << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ":" << std::setw(2)
    << t % 60;
  return o.str();
}
}  // namespace

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void addBenchCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Run a benchmark suite for several methods into a SQLite database and print Table II.\n"
      "Episodes run in worker processes; each finished episode is committed at once, so an\n"
      "interrupted run loses nothing and --resume finishes only the missing episodes.");
  struct Opts {
    std::string suite{"scenarios/paper.yaml"}, methods, db, shard{"1/1"}, check, configs;
    int runs{-1}, first_run{0};
    double episode_timeout_s{0.0};
    int jobs{static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
    bool resume{false}, quiet{false};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("suite", o->suite, "Suite YAML file")->capture_default_str();
  cmd->add_option("--methods", o->methods,
                  "Comma-separated method names (default: the suite's methods)");
  cmd->add_option("--runs", o->runs, "Number of runs (default: the suite's)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--first-run", o->first_run,
                  "Index of the first run (default 0). Runs past the suite's own are drawn "
                  "from the same suite seed: `--first-run 20 --runs 40` on a 20-run suite "
                  "flies 40 runs that no choice made on the suite has seen (a held-out check)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", o->jobs, "Worker processes")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--db", o->db, "Results database (default: results/<suite>.sqlite)");
  cmd->add_option("--shard", o->shard, "Run only shard K of N (K/N, 1-based), for job arrays")
      ->capture_default_str();
  cmd->add_flag("--resume", o->resume,
                "Continue an existing database: run only the missing episodes");
  cmd->add_option("--check", o->check,
                  "Baseline JSON: exit 4 if a success rate regresses beyond its tolerance");
  cmd->add_option("--configs", o->configs,
                  "Directory of method configs (default: configs/ beside scenarios/)");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress line");
  cmd->add_option(
         "--episode-timeout", o->episode_timeout_s,
         "Seconds of wall clock after which an episode is given up as hung (0: never). An "
         "episode that hangs or whose worker dies is recorded as lost, a fresh worker runs "
         "the rest, and vigo exits 5 naming them; --resume retries them")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            try {
              std::size_t used = 0;
              const double x = std::stod(v, &used);
              if (used == v.size() && x >= 0.0 && x <= 604800.0) return "";
            } catch (const std::exception&) {
            }
            return "expected seconds from 0 (never) to 604800 (a week), got " + v;
          },
          "SECONDS"))
      ->capture_default_str();
  *run = [=] {
    const SuiteSpec suite = loadSuite(o->suite);
    const std::string configs = configsDirFor(o->suite, o->configs);
    const std::vector<std::string> methods =
        o->methods.empty() ? suite.methods : splitList(o->methods);
    if (methods.empty())
      throw std::invalid_argument("no methods: the suite names none and --methods is empty");
    int shard_k = 1, shard_n = 1;
    if (std::sscanf(o->shard.c_str(), "%d/%d", &shard_k, &shard_n) != 2 || shard_n < 1 ||
        shard_k < 1 || shard_k > shard_n)
      throw std::invalid_argument("--shard: expected K/N with 1 <= K <= N, got '" + o->shard + "'");
    const int runs = o->runs > 0 ? o->runs : suite.runs;

    EpisodeRunner runner(suite, configs);
    std::ostringstream cfg;
    cfg << "suite: " << suite.file << "\nruns: " << runs;
    // Only when set, so that a database of the default runs keeps its provenance (and resumes).
    if (o->first_run != 0) cfg << "\nfirst_run: " << o->first_run;
    cfg << "\nshard: " << o->shard << "\nmethods:";
    for (const auto& m : methods) cfg << " " << m;
    cfg << "\n";
    const Experiment experiment =
        assembleExperiment(runner, methods, suite.name, hostName(), cfg.str());

    const std::string db =
        o->db.empty() ? (fs::path("results") / (suite.name + ".sqlite")).string() : o->db;
    if (fs::exists(db) && !o->resume)
      throw std::invalid_argument(
          db + ": database exists; pass --resume to finish it, or choose another --db");
    if (!fs::exists(db) && fs::path(db).has_parent_path() &&
        !fs::is_directory(fs::path(db).parent_path()))
      throw std::invalid_argument(db + ": directory " + fs::path(db).parent_path().string() +
                                  " does not exist");
    ResultStore store = openExperimentStore(db, experiment);

    const std::vector<EpisodeTask> tasks =
        planEpisodes(suite, methods, runs, shard_k, shard_n, o->first_run);
    BatchOptions opts;
    opts.jobs = o->jobs;
    opts.episode_timeout_s = o->episode_timeout_s;
    const auto t0 = std::chrono::steady_clock::now();  // progress display only
    const bool tty = isatty(2);
    auto last_print = t0;
    // The time left from the expected duration of the episodes left (display only).
    std::vector<EpisodeTask> remaining;
    {
      const std::set<EpisodeId> done = store.completedEpisodes();
      for (const EpisodeTask& t : tasks)
        if (!done.count(EpisodeId{t.method, t.env, t.run, t.goal})) remaining.push_back(t);
    }
    BatchEta eta(remaining);
    opts.on_result = [&](const BatchProgress& p, const EpisodeResult& r) {
      eta.finished(r.key.env, r.key.method, r.timings.wall_ms);
      if (o->quiet) return;
      const auto now = std::chrono::steady_clock::now();
      const double el = std::chrono::duration<double>(now - t0).count();
      if (!tty && p.done != p.total &&
          std::chrono::duration<double>(now - last_print).count() < 10.0)
        return;
      last_print = now;
      const double left = eta.secondsLeft(o->jobs);
      std::cerr << (tty ? "\r" : "") << "[" << p.done << "/" << p.total << "] success " << p.success
                << "  collision " << p.collision << "  freeze " << p.freeze << "  elapsed "
                << formatDuration(el) << "  left " << formatDuration(left) << (tty ? "   " : "\n")
                << std::flush;
    };
    g_interrupted = false;
    struct sigaction sa {};
    sa.sa_handler = onSigint;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    opts.should_stop = [] { return g_interrupted.load(); };
    try {
      runBatch(runner, tasks, store, opts);
    } catch (const std::exception& e) {
      if (tty && !o->quiet) std::cerr << "\n";
      if (g_interrupted) {
        std::cerr << "vigo: interrupted; " << store.episodeCount() << " episodes are safe in " << db
                  << "; finish with --resume\n";
        return 130;
      }
      throw;
    }
    if (tty && !o->quiet) std::cerr << "\n";
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ResultsTable table = computeResultsTable(store.episodes(false), false);
    std::cout << "suite " << suite.name << ", " << store.episodeCount() << " episodes in " << db
              << " (" << formatDuration(wall) << " wall)\n\n"
              << formatMarkdown(table, TableOptions{suite.name == "paper"}) << "\n";
    if (!o->check.empty()) {
      const BaselineCheck baseline = BaselineCheck::load(o->check);
      const auto violations = baseline.violations(table);
      if (!violations.empty()) {
        std::cerr << "vigo: regression against " << o->check << ":\n";
        for (const auto& v : violations) std::cerr << "  - " << v << "\n";
        return 4;
      }
      std::cout << "\nbaseline " << o->check << ": ok\n";
    }
    const std::vector<LostEpisode> lost = store.lostEpisodes();
    if (!lost.empty()) {
      std::cerr << "vigo: " << lost.size() << " episode" << (lost.size() == 1 ? "" : "s")
                << " lost (not in the table; --resume retries them):\n";
      for (const auto& l : lost) std::cerr << "  - " << toString(l.id) << ": " << l.cause << "\n";
      return 5;
    }
    return 0;
  };
}

void addTableCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "table", "Print Table II (collision, freeze and success rates) from a results database");
  struct Opts {
    std::string db, by, format{"md"};
    bool paper{false};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--db", o->db, "Results database")->required();
  cmd->add_option("--by", o->by, "Also break the table down by: env")
      ->check(CLI::IsMember({"env"}));
  cmd->add_option("--format", o->format, "md, csv or json")
      ->check(CLI::IsMember({"md", "csv", "json"}))
      ->capture_default_str();
  cmd->add_flag("--paper", o->paper, "Print the paper's figures beside ours");
  *run = [=] {
    if (!fs::exists(o->db)) throw std::invalid_argument(o->db + ": no such database");
    const ResultStore store = ResultStore::openReadOnly(o->db);
    const ResultsTable table = computeResultsTable(store.episodes(false), o->by == "env");
    const TableOptions topt{o->paper};
    std::cout << (o->format == "csv"    ? formatCsv(table, topt)
                  : o->format == "json" ? formatJson(table, topt)
                                        : formatMarkdown(table, topt));
    // Episodes lost to a crash or a timeout are missing from the rates: say how many.
    const std::vector<LostEpisode> lost = store.lostEpisodes();
    if (!lost.empty()) {
      std::ostringstream note;
      note << lost.size() << " episode" << (lost.size() == 1 ? " is" : "s are")
           << " missing (crashed or timed out; vigo bench --resume retries them):";
      for (const auto& l : lost) note << " " << toString(l.id) << " (" << l.cause << ");";
      (o->format == "md" ? std::cout : std::cerr)
          << (o->format == "md" ? "\n" : "vigo table: ") << note.str() << "\n";
    }
    return 0;
  };
}

void addMergeCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand("merge",
                                 "Merge shard databases of one experiment into one (refuses "
                                 "different suites, seeds or code versions)");
  auto out = std::make_shared<std::string>();
  auto ins = std::make_shared<std::vector<std::string>>();
  cmd->add_option("out", *out, "Output database")->required();
  cmd->add_option("inputs", *ins, "Shard databases")->required();
  *run = [=] {
    std::vector<fs::path> paths(ins->begin(), ins->end());
    const MergeSummary s = mergeStores(*out, paths);
    std::cout << "merged " << s.inputs << " databases into " << *out << ": " << s.added
              << " episodes added, " << s.identical_skipped << " identical duplicates skipped, "
              << s.total << " in all\n";
    return 0;
  };
}

}  // namespace vigo::app
