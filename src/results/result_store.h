// The results store: one SQLite file per benchmark, laid out like OMPL's benchmark database
// (experiments, methods with their settings, episodes, enums) with the timings in a table of
// their own, because they are the only non-deterministic fields.
//
// Schema (version 2; PRAGMA application_id = 0x5649474F "VIGO", PRAGMA user_version = 2):
//   experiments(id, suite_name, suite_digest, seed, code_version, host, date, config)
//   methods(id, name UNIQUE, settings)
//   enums(name, value, description)            -- ('outcome', 0 success / 1 collision / 2 freeze),
//                                                 ('end_event', 0 goal_reached / 1 static_contact /
//                                                  2 moving_contact / 3 no_path_timeout / 4
//                                                  time_limit)
//   episodes(id, experiment_id, method_id, <episodeColumns()>, <factColumns()>,
//            UNIQUE(experiment_id, method_id, env, run, goal))
//   episode_movers(episode_id, mover, <moverColumns()>, PRIMARY KEY(episode_id, mover))
//                                               -- one row per moving obstacle (EpisodeFacts)
//   timings(episode_id, <timingColumns()>)
//   (the columns of each table are listed once, in results/episode_fields.h)
//   view episodes_readable: episodes joined with method, outcome and end event names, for the
//   sqlite3 shell.
// The failure facts (factColumns() and episode_movers) are NULL / absent when not recorded.
// Version 1 (no failure facts) is read, with the facts unknown, but never written to.
// Seeds are stored as decimal TEXT because SQLite integers are signed 64-bit.
//
// Durability: rollback journal with synchronous=FULL, and one transaction per episode (the
// episode row and its timings row together), so a kill -9 at any moment leaves either the
// whole episode or nothing. A rollback journal rather than WAL keeps the file self-contained:
// copying the .sqlite file alone never loses committed episodes.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "results/episode_fields.h"
#include "results/episode_result.h"

namespace vigo {

// Any failure of the store: which file, and why. The file is never modified by a refused open.
class StoreError : public std::runtime_error {
 public:
  StoreError(const std::filesystem::path& file, const std::string& reason);
  const std::filesystem::path& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  std::string reason_;
};

// What one benchmark run is. suite_name, suite_digest, seed and code_version identify it (a
// resume or a merge requires them equal); host, date and config_text are metadata.
struct ExperimentInfo {
  std::string suite_name;
  // Digest of the suite file, its environment files and the methods' settings.
  std::string suite_digest;
  std::uint64_t seed{0};  // suite seed
  std::string code_version;
  std::string host;
  std::string date;         // ISO 8601 UTC; filled with the current time at creation if empty
  std::string config_text;  // the full resolved configuration
};

// The first identifying field in which two experiments differ, as
// "code_version ('a' vs 'b')", or an empty string when they are compatible.
std::string experimentMismatch(const ExperimentInfo& a, const ExperimentInfo& b);

// The identity of an episode inside one experiment (the UNIQUE key of the episodes table).
struct EpisodeId {
  std::string method;
  std::string env;
  int run{0};
  int goal{0};
  auto operator<=>(const EpisodeId&) const = default;
};
EpisodeId episodeId(const EpisodeKey& key);
std::string toString(const EpisodeId& id);  // "method/env/run 3/goal 2"

struct LostEpisode {
  EpisodeId id;
  std::string cause;
};

struct MethodInfo {
  std::string name;
  std::string settings;  // the full resolved configuration of the method
  bool operator==(const MethodInfo&) const = default;
};

class ResultStore {
 public:
  // Create the file (schema, enums and experiment row in one transaction), or open an existing
  // ViGO bench database read-write for a resume; its experiment must match `info`
  // (experimentMismatch). Throws StoreError for an unwritable path, a corrupt or foreign file,
  // another schema version, or a different experiment; the existing file is left untouched.
  static ResultStore createOrOpen(const std::filesystem::path& path, const ExperimentInfo& info);
  // Open an existing ViGO bench database read-only (for tables and as a merge input).
  static ResultStore openReadOnly(const std::filesystem::path& path);

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  const std::filesystem::path& path() const;
  ExperimentInfo experiment() const;

  // Record a method and its settings. Registering the same name again with the same settings
  // is a no-op; with different settings it is a StoreError (one file, one set of settings).
  void registerMethod(const std::string& name, const std::string& settings_text);
  std::vector<MethodInfo> methods() const;  // ordered by name

  // Episodes already stored, for a resume to skip.
  std::set<EpisodeId> completedEpisodes() const;
  // Store one episode and its timings atomically. The method must be registered. Returns false
  // when the same episode with identical deterministic fields is already stored (nothing is
  // written); a stored episode with the same id but different fields is a StoreError.
  bool addEpisode(const EpisodeResult& result);
  // All episodes ordered by (method, env, run, goal); timings are zero unless requested.
  std::vector<EpisodeResult> episodes(bool include_timings) const;
  // Episodes whose worker crashed or timed out, with the cause ("killed by signal 11
  // (Segmentation fault)", "timed out after 600 s"); storing an episode forgets its entry.
  void recordLost(const EpisodeId& id, const std::string& cause);
  std::vector<LostEpisode> lostEpisodes() const;
  std::size_t episodeCount() const;

 private:
  struct Impl;
  explicit ResultStore(std::unique_ptr<Impl> impl);
  std::size_t addEpisodesInOneTransaction(const std::vector<EpisodeResult>& results);
  friend struct MergeAccess;
  std::unique_ptr<Impl> impl_;
};

struct MergeSummary {
  std::size_t inputs{0};
  std::size_t added{0};              // episodes written to the output
  std::size_t identical_skipped{0};  // duplicates (across inputs or already in the output)
  std::size_t total{0};              // episodes in the output afterwards
};

// Copy all episodes (with timings) and methods of shard databases into `out_path`, so that the
// output holds exactly what one unsharded run would have stored. Refuses (StoreError naming
// both files and the field) inputs of different suites, suite digests, code versions or seeds,
// methods registered with different settings, and duplicate episodes that differ; identical
// duplicates are kept once. An existing output is appended to only if it is a compatible ViGO
// bench database. Everything is checked before the output is created or written; the episodes
// are then written in one transaction, in (method, env, run, goal) order.
MergeSummary mergeStores(const std::filesystem::path& out_path,
                         const std::vector<std::filesystem::path>& in_paths);

}  // namespace vigo
