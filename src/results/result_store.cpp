#include "results/result_store.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <optional>
#include <system_error>
#include <utility>

namespace vigo {

namespace fs = std::filesystem;

namespace {

// "VIGO" in ASCII: what marks a file as ours before any table is read.
constexpr std::int64_t kApplicationId = 0x5649474F;
// Bump when the schema changes; older files are then refused rather than misread.
// Version 2 added the failure facts (episodes.end_event ... hold_mover_clearance_m, the
// episode_movers table, timings.facts_ms). Version 1 files are still read (their facts are
// unknown) but never written: a resume or a merge into one is refused.
constexpr std::int64_t kSchemaVersion = 2;
constexpr std::int64_t kOldestReadableVersion = 1;

[[noreturn]] void fail(const fs::path& file, const std::string& reason) {
  throw StoreError(file, reason);
}

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

std::string realText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One prepared statement; every SQLite failure becomes a StoreError naming the file and the
// statement's purpose.
class Statement {
 public:
  Statement(sqlite3* db, const fs::path& file, const char* sql) : db_(db), file_(file), sql_(sql) {
    if (sqlite3_prepare_v2(db_, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      std::string msg = sqlite3_errmsg(db_);
      sqlite3_finalize(stmt_);
      fail(file_, msg);
    }
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  Statement& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(stmt_, i, v)); }
  Statement& bind(int i, int v) { return check(sqlite3_bind_int(stmt_, i, v)); }
  // NaN is stored as NULL by SQLite; column() turns NULL back into NaN.
  Statement& bind(int i, double v) { return check(sqlite3_bind_double(stmt_, i, v)); }
  Statement& bind(int i, const std::string& v) {
    return check(
        sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }

  // True while there is a row.
  bool step() {
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(file_, std::string(sqlite3_errmsg(db_)) + " (in: " + firstLine() + ")");
  }
  void run() {
    while (step()) {
    }
  }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  bool isNull(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
  std::int64_t int64(int i) const { return sqlite3_column_int64(stmt_, i); }
  int integer(int i) const { return sqlite3_column_int(stmt_, i); }
  double real(int i) const {
    return isNull(i) ? std::numeric_limits<double>::quiet_NaN() : sqlite3_column_double(stmt_, i);
  }
  std::string text(int i) const {
    const unsigned char* p = sqlite3_column_text(stmt_, i);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
             : std::string();
  }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK)
      fail(file_, std::string(sqlite3_errmsg(db_)) + " (binding: " + firstLine() + ")");
    return *this;
  }
  std::string firstLine() const {
    std::string s = sql_;
    std::size_t nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl) + " ...";
  }
  sqlite3* db_;
  const fs::path& file_;
  const char* sql_;
  sqlite3_stmt* stmt_{nullptr};
};

void exec(sqlite3* db, const fs::path& file, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    fail(file, msg);
  }
}

// BEGIN IMMEDIATE takes the write lock up front, so two writers wait for each other (busy
// timeout) instead of failing half-way; the destructor rolls back whatever was not committed.
class Transaction {
 public:
  Transaction(sqlite3* db, const fs::path& file) : db_(db), file_(file) {
    exec(db_, file_, "BEGIN IMMEDIATE");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (open_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec(db_, file_, "COMMIT");
    open_ = false;
  }

 private:
  sqlite3* db_;
  const fs::path& file_;
  bool open_{true};
};

// The whole schema, created in one transaction together with the enums and the experiment.
const char* const kSchemaSql = R"sql(
CREATE TABLE experiments (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  suite_name TEXT NOT NULL,
  suite_digest TEXT NOT NULL,
  seed TEXT NOT NULL,
  code_version TEXT NOT NULL,
  host TEXT NOT NULL,
  date TEXT NOT NULL,
  config TEXT NOT NULL
);
CREATE TABLE methods (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL UNIQUE,
  settings TEXT NOT NULL
);
CREATE TABLE enums (
  name TEXT NOT NULL,
  value INTEGER NOT NULL,
  description TEXT NOT NULL,
  PRIMARY KEY (name, value)
);
CREATE TABLE episodes (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  method_id INTEGER NOT NULL REFERENCES methods(id) ON DELETE CASCADE,
  env TEXT NOT NULL,
  run INTEGER NOT NULL,
  goal INTEGER NOT NULL,
  seed TEXT NOT NULL,
  outcome INTEGER NOT NULL CHECK (outcome IN (0, 1, 2)),
  reason TEXT NOT NULL,
  flight_time_s REAL,
  path_length_m REAL,
  min_clearance_static_m REAL,
  min_clearance_dynamic_m REAL,
  replans INTEGER NOT NULL,
  planner_failures INTEGER NOT NULL,
  digest TEXT NOT NULL,
  end_event INTEGER CHECK (end_event IS NULL OR end_event IN (0, 1, 2, 3, 4)),
  contact_mover INTEGER,
  hold_start_s REAL,
  hold_mover INTEGER,
  hold_mover_clearance_m REAL,
  UNIQUE (experiment_id, method_id, env, run, goal)
);
CREATE TABLE episode_movers (
  episode_id INTEGER NOT NULL REFERENCES episodes(id) ON DELETE CASCADE,
  mover INTEGER NOT NULL,
  name TEXT NOT NULL,
  first_in_view_s REAL,
  last_in_view_s REAL,
  first_dynamic_s REAL,
  last_dynamic_s REAL,
  in_view_last_frame INTEGER NOT NULL,
  dynamic_last_frame INTEGER NOT NULL,
  PRIMARY KEY (episode_id, mover)
);
CREATE TABLE timings (
  episode_id INTEGER PRIMARY KEY REFERENCES episodes(id) ON DELETE CASCADE,
  render_ms REAL,
  perception_ms REAL,
  planning_ms REAL,
  physics_ms REAL,
  wall_ms REAL,
  frames INTEGER,
  plan_median_ms REAL,
  plan_p99_ms REAL,
  facts_ms REAL
);
CREATE VIEW episodes_readable AS
  SELECT e.id, m.name AS method, e.env, e.run, e.goal, e.seed, n.description AS outcome,
         e.reason, e.flight_time_s, e.path_length_m, e.min_clearance_static_m,
         e.min_clearance_dynamic_m, e.replans, e.planner_failures, e.digest,
         x.description AS end_event, e.contact_mover, e.hold_start_s, e.hold_mover,
         e.hold_mover_clearance_m
  FROM episodes e JOIN methods m ON m.id = e.method_id
  LEFT JOIN enums n ON n.name = 'outcome' AND n.value = e.outcome
  LEFT JOIN enums x ON x.name = 'end_event' AND x.value = e.end_event;
)sql";

const char* const kRequiredTables[] = {"experiments", "methods", "enums", "episodes", "timings"};
const char* const kRequiredTablesV2[] = {"episode_movers"};

// Episode columns in the order readEpisode() expects; the key lookup and the listing share it.
// A version 1 file has no facts: NULLs stand for them.
std::string episodeSelect(std::int64_t schema_version) {
  return std::string(
             "SELECT m.name, e.env, e.run, e.goal, e.seed, e.outcome, e.reason, e.flight_time_s, "
             "e.path_length_m, e.min_clearance_static_m, e.min_clearance_dynamic_m, e.replans, "
             "e.planner_failures, e.digest, t.episode_id IS NOT NULL, t.render_ms, t.perception_ms, "
             "t.planning_ms, t.physics_ms, t.wall_ms, t.frames, t.plan_median_ms, t.plan_p99_ms, ") +
         (schema_version >= 2
              ? "e.end_event, e.contact_mover, e.hold_start_s, e.hold_mover, e.hold_mover_clearance_m, "
                "t.facts_ms, "
              : "NULL, NULL, NULL, NULL, NULL, NULL, ") +
         "e.id FROM episodes e JOIN methods m ON m.id = e.method_id "
         "LEFT JOIN timings t ON t.episode_id = e.id ";
}
constexpr int kEpisodeIdColumn = 29;

std::uint64_t parseSeed(const fs::path& file, const std::string& text, const std::string& where) {
  try {
    std::size_t used = 0;
    unsigned long long v = std::stoull(text, &used, 10);
    if (used == text.size() && !text.empty() && text[0] != '-') return v;
  } catch (const std::exception&) {
  }
  fail(file, "damaged: seed " + inQuotes(text) + " of " + where + " is not an unsigned integer");
}

EpisodeResult readEpisode(const Statement& s, const fs::path& file, bool include_timings) {
  EpisodeResult r;
  r.key.method = s.text(0);
  r.key.env = s.text(1);
  r.key.run = s.integer(2);
  r.key.goal = s.integer(3);
  r.key.seed = parseSeed(file, s.text(4), "episode " + toString(episodeId(r.key)));
  int outcome = s.integer(5);
  if (outcome < 0 || outcome > 2)
    fail(file, "damaged: outcome value " + std::to_string(outcome) + " of episode " +
                   toString(episodeId(r.key)));
  r.outcome = static_cast<Outcome>(outcome);
  r.reason = s.text(6);
  r.flight_time_s = s.real(7);
  r.path_length_m = s.real(8);
  r.min_clearance_static_m = s.real(9);
  r.min_clearance_dynamic_m = s.real(10);
  r.replans = s.integer(11);
  r.planner_failures = s.integer(12);
  r.digest = s.text(13);
  if (include_timings && s.integer(14) != 0) {
    r.timings.render_ms = s.real(15);
    r.timings.perception_ms = s.real(16);
    r.timings.planning_ms = s.real(17);
    r.timings.physics_ms = s.real(18);
    r.timings.wall_ms = s.real(19);
    r.timings.frames = s.integer(20);
    r.timings.plan_median_ms = s.real(21);
    r.timings.plan_p99_ms = s.real(22);
    r.timings.facts_ms = s.isNull(28) ? 0.0 : s.real(28);
  }
  // The facts: NULL end_event = not recorded (a version 1 file, or an episode merged from one).
  // The movers' rows are read apart (readMovers).
  if (!s.isNull(23)) {
    const int end = s.integer(23);
    if (end < 0 || end > 4)
      fail(file, "damaged: end_event value " + std::to_string(end) + " of episode " +
                     toString(episodeId(r.key)));
    r.facts.recorded = true;
    r.facts.end = static_cast<EndEvent>(end);
    r.facts.contact_mover = s.isNull(24) ? -1 : s.integer(24);
    r.facts.hold_start_s = s.real(25);
    r.facts.hold_mover = s.isNull(26) ? -1 : s.integer(26);
    r.facts.hold_mover_clearance_m = s.real(27);
  }
  return r;
}

std::string currentUtcDate() {
  // Metadata only: never compared, never part of a decision.
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

enum class FileKind { Empty, Ours };

// Decide what an opened file is using reads only, so that a refused file is never modified.
// For one of ours, `version` is its schema version (kOldestReadableVersion..kSchemaVersion).
FileKind inspect(sqlite3* db, const fs::path& file, std::int64_t* version = nullptr) {
  std::int64_t application_id = 0;
  try {
    // The first read of the header: random bytes fail here with "file is not a database".
    Statement s(db, file, "PRAGMA application_id");
    if (s.step()) application_id = s.int64(0);
  } catch (const StoreError&) {
    fail(file, std::string("not an SQLite database, or a damaged one (SQLite: ") +
                   sqlite3_errmsg(db) + ")");
  }
  std::int64_t user_version = 0;
  {
    Statement s(db, file, "PRAGMA user_version");
    if (s.step()) user_version = s.int64(0);
  }
  std::vector<std::string> objects;
  {
    Statement s(db, file,
                "SELECT name FROM sqlite_master WHERE name NOT LIKE 'sqlite_%' ORDER BY name");
    while (s.step()) objects.push_back(s.text(0));
  }

  if (application_id == kApplicationId) {
    if (user_version < kOldestReadableVersion || user_version > kSchemaVersion)
      fail(file, "ViGO bench database of schema version " + std::to_string(user_version) +
                     ", this program reads versions " + std::to_string(kOldestReadableVersion) +
                     " to " + std::to_string(kSchemaVersion));
    std::vector<const char*> required(std::begin(kRequiredTables), std::end(kRequiredTables));
    if (user_version >= 2) required.insert(required.end(), std::begin(kRequiredTablesV2), std::end(kRequiredTablesV2));
    for (const char* table : required) {
      bool found = false;
      for (const auto& o : objects) found = found || o == table;
      if (!found)
        fail(file, std::string("damaged ViGO bench database: table '") + table + "' is missing");
    }
    if (version) *version = user_version;
    return FileKind::Ours;
  }
  // A valid SQLite file with nothing in it (e.g. left by a creation that was killed before its
  // schema transaction committed) holds no data, so it may be initialised.
  if (application_id == 0 && user_version == 0 && objects.empty()) return FileKind::Empty;

  std::string list;
  for (const auto& o : objects) list += (list.empty() ? "" : ", ") + o;
  char id[32];
  std::snprintf(id, sizeof id, "0x%08" PRIx64, static_cast<std::uint64_t>(application_id));
  fail(file, std::string("not a ViGO bench database (application_id ") + id +
                 ", tables: " + (list.empty() ? "none" : list) + ")");
}

// Where the rollback journal of `path` is created.
fs::path directoryOf(const fs::path& path) {
  fs::path dir = path.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

sqlite3* openConnection(const fs::path& file, int flags, const std::string& action) {
  sqlite3* db = nullptr;
  int rc = sqlite3_open_v2(file.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close_v2(db);
    fail(file, "cannot " + action + " (" + msg + ")");
  }
  // Another process (a concurrent `vigo table`, a second shard writer) may hold the lock briefly.
  sqlite3_busy_timeout(db, 10000);
  return db;
}

}  // namespace

StoreError::StoreError(const fs::path& file, const std::string& reason)
    : std::runtime_error(file.string() + ": " + reason), file_(file), reason_(reason) {}

std::string experimentMismatch(const ExperimentInfo& a, const ExperimentInfo& b) {
  if (a.suite_name != b.suite_name)
    return "suite_name (" + inQuotes(a.suite_name) + " vs " + inQuotes(b.suite_name) + ")";
  if (a.suite_digest != b.suite_digest)
    return "suite_digest (" + inQuotes(a.suite_digest) + " vs " + inQuotes(b.suite_digest) + ")";
  if (a.code_version != b.code_version)
    return "code_version (" + inQuotes(a.code_version) + " vs " + inQuotes(b.code_version) + ")";
  if (a.seed != b.seed)
    return "seed (" + std::to_string(a.seed) + " vs " + std::to_string(b.seed) + ")";
  return {};
}

EpisodeId episodeId(const EpisodeKey& key) {
  return EpisodeId{key.method, key.env, key.run, key.goal};
}

std::string toString(const EpisodeId& id) {
  return id.method + "/" + id.env + "/run " + std::to_string(id.run) + "/goal " +
         std::to_string(id.goal);
}

std::string deterministicDifference(const EpisodeResult& a, const EpisodeResult& b) {
  auto text = [](const char* field, const std::string& x, const std::string& y) {
    return x == y ? std::string()
                  : std::string(field) + " (" + inQuotes(x) + " vs " + inQuotes(y) + ")";
  };
  auto integer = [](const char* field, long long x, long long y) {
    return x == y
               ? std::string()
               : std::string(field) + " (" + std::to_string(x) + " vs " + std::to_string(y) + ")";
  };
  // Stored doubles round-trip exactly, so equality is exact (NaN is stored as NULL and read back
  // as NaN, hence NaN equals NaN here).
  auto real = [](const char* field, double x, double y) {
    bool same = x == y || (std::isnan(x) && std::isnan(y));
    return same ? std::string()
                : std::string(field) + " (" + realText(x) + " vs " + realText(y) + ")";
  };
  for (const std::string& d :
       {text("method", a.key.method, b.key.method), text("env", a.key.env, b.key.env),
        integer("run", a.key.run, b.key.run), integer("goal", a.key.goal, b.key.goal),
        a.key.seed == b.key.seed
            ? std::string()
            : "seed (" + std::to_string(a.key.seed) + " vs " + std::to_string(b.key.seed) + ")",
        text("outcome", outcomeName(a.outcome), outcomeName(b.outcome)),
        text("reason", a.reason, b.reason), real("flight_time_s", a.flight_time_s, b.flight_time_s),
        real("path_length_m", a.path_length_m, b.path_length_m),
        real("min_clearance_static_m", a.min_clearance_static_m, b.min_clearance_static_m),
        real("min_clearance_dynamic_m", a.min_clearance_dynamic_m, b.min_clearance_dynamic_m),
        integer("replans", a.replans, b.replans),
        integer("planner_failures", a.planner_failures, b.planner_failures),
        text("digest", a.digest, b.digest)}) {
    if (!d.empty()) return d;
  }
  // The failure facts (deterministic too).
  const EpisodeFacts& fa = a.facts;
  const EpisodeFacts& fb = b.facts;
  if (fa.recorded != fb.recorded)
    return std::string("facts (") + (fa.recorded ? "recorded" : "not recorded") + " vs " +
           (fb.recorded ? "recorded" : "not recorded") + ")";
  if (!fa.recorded) return {};
  for (const std::string& d :
       {text("end_event", endEventName(fa.end), endEventName(fb.end)),
        integer("contact_mover", fa.contact_mover, fb.contact_mover),
        real("hold_start_s", fa.hold_start_s, fb.hold_start_s),
        integer("hold_mover", fa.hold_mover, fb.hold_mover),
        real("hold_mover_clearance_m", fa.hold_mover_clearance_m, fb.hold_mover_clearance_m),
        integer("number of movers", static_cast<long long>(fa.movers.size()),
                static_cast<long long>(fb.movers.size()))}) {
    if (!d.empty()) return d;
  }
  for (std::size_t i = 0; i < fa.movers.size(); ++i) {
    const MoverFacts& x = fa.movers[i];
    const MoverFacts& y = fb.movers[i];
    const std::string m = "movers[" + std::to_string(i) + "].";
    for (const std::string& d :
         {text((m + "name").c_str(), x.name, y.name),
          real((m + "first_in_view_s").c_str(), x.first_in_view_s, y.first_in_view_s),
          real((m + "last_in_view_s").c_str(), x.last_in_view_s, y.last_in_view_s),
          real((m + "first_dynamic_s").c_str(), x.first_dynamic_s, y.first_dynamic_s),
          real((m + "last_dynamic_s").c_str(), x.last_dynamic_s, y.last_dynamic_s),
          integer((m + "in_view_last_frame").c_str(), x.in_view_last_frame, y.in_view_last_frame),
          integer((m + "dynamic_last_frame").c_str(), x.dynamic_last_frame, y.dynamic_last_frame)}) {
      if (!d.empty()) return d;
    }
  }
  return {};
}

// One connection to one file. Not shared between threads: the runner writes from one thread.
struct ResultStore::Impl {
  fs::path path;
  sqlite3* db{nullptr};
  bool read_only{false};
  std::int64_t experiment_id{0};
  std::int64_t schema_version{kSchemaVersion};

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() { sqlite3_close_v2(db); }

  // Connection-level settings only: they never change the file.
  static void configure(Impl& impl);
  // Open an existing file and check that it is ours; `writable` opens it READWRITE, never CREATE.
  static std::unique_ptr<Impl> openExisting(const fs::path& path, bool writable);

  void requireWritable() const {
    if (read_only) fail(path, "opened read-only, cannot write");
  }

  ExperimentInfo readExperiment() {
    Statement s(db, path,
                "SELECT id, suite_name, suite_digest, seed, code_version, host, date, config FROM "
                "experiments");
    ExperimentInfo info;
    int rows = 0;
    while (s.step()) {
      ++rows;
      experiment_id = s.int64(0);
      info.suite_name = s.text(1);
      info.suite_digest = s.text(2);
      info.seed = parseSeed(path, s.text(3), "the experiment");
      info.code_version = s.text(4);
      info.host = s.text(5);
      info.date = s.text(6);
      info.config_text = s.text(7);
    }
    // One file, one benchmark run: resume and merge rely on it.
    if (rows != 1)
      fail(path,
           "damaged ViGO bench database: " + std::to_string(rows) + " experiment rows, expected 1");
    return info;
  }

  void initialise(const ExperimentInfo& info) {
    exec(db, path, kSchemaSql);
    {
      Statement s(db, path, "INSERT INTO enums(name, value, description) VALUES ('outcome', ?, ?)");
      for (Outcome o : {Outcome::Success, Outcome::Collision, Outcome::Freeze}) {
        s.bind(1, static_cast<int>(o)).bind(2, std::string(outcomeName(o))).run();
        s.reset();
      }
    }
    {
      Statement s(db, path, "INSERT INTO enums(name, value, description) VALUES ('end_event', ?, ?)");
      for (EndEvent e : {EndEvent::GoalReached, EndEvent::StaticContact, EndEvent::MovingContact,
                         EndEvent::NoPathTimeout, EndEvent::TimeLimit}) {
        s.bind(1, static_cast<int>(e)).bind(2, std::string(endEventName(e))).run();
        s.reset();
      }
    }
    Statement s(
        db, path,
        "INSERT INTO experiments(suite_name, suite_digest, seed, code_version, host, date, config) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, info.suite_name)
        .bind(2, info.suite_digest)
        .bind(3, std::to_string(info.seed))
        .bind(4, info.code_version)
        .bind(5, info.host)
        .bind(6, info.date.empty() ? currentUtcDate() : info.date)
        .bind(7, info.config_text)
        .run();
    // The markers go last, in the same transaction: a file carries them only with a full schema.
    exec(db, path, ("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
    exec(db, path, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
  }

  // The movers' facts of episodes read with episodeSelect(): `ids` parallel to `results`.
  void readMovers(std::vector<EpisodeResult>& results, const std::vector<std::int64_t>& ids) {
    if (schema_version < 2 || results.empty()) return;
    std::map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < ids.size(); ++i) index[ids[i]] = i;
    const bool one = ids.size() == 1;
    Statement s(db, path,
                one ? "SELECT episode_id, mover, name, first_in_view_s, last_in_view_s, first_dynamic_s, "
                      "last_dynamic_s, in_view_last_frame, dynamic_last_frame FROM episode_movers "
                      "WHERE episode_id = ? ORDER BY mover"
                    : "SELECT episode_id, mover, name, first_in_view_s, last_in_view_s, first_dynamic_s, "
                      "last_dynamic_s, in_view_last_frame, dynamic_last_frame FROM episode_movers "
                      "ORDER BY episode_id, mover");
    if (one) s.bind(1, ids[0]);
    while (s.step()) {
      auto it = index.find(s.int64(0));
      if (it == index.end()) continue;
      EpisodeResult& r = results[it->second];
      if (s.integer(1) != static_cast<int>(r.facts.movers.size()))
        fail(path, "damaged: mover rows of episode " + toString(episodeId(r.key)) + " are not numbered 0, 1, ...");
      MoverFacts m;
      m.name = s.text(2);
      m.first_in_view_s = s.real(3);
      m.last_in_view_s = s.real(4);
      m.first_dynamic_s = s.real(5);
      m.last_dynamic_s = s.real(6);
      m.in_view_last_frame = s.integer(7) != 0;
      m.dynamic_last_frame = s.integer(8) != 0;
      r.facts.movers.push_back(std::move(m));
    }
  }

  std::optional<std::int64_t> methodId(const std::string& name) {
    Statement s(db, path, "SELECT id FROM methods WHERE name = ?");
    s.bind(1, name);
    if (s.step()) return s.int64(0);
    return std::nullopt;
  }

  // Insert one episode with its timings, or confirm that an identical one is stored.
  bool insertEpisode(const EpisodeResult& r) {
    std::optional<std::int64_t> method = methodId(r.key.method);
    if (!method)
      fail(path, "episode " + toString(episodeId(r.key)) + ": method " + inQuotes(r.key.method) +
                     " is not registered");
    int outcome = static_cast<int>(r.outcome);
    if (outcome < 0 || outcome > 2)
      fail(path, "episode " + toString(episodeId(r.key)) + ": invalid outcome value " +
                     std::to_string(outcome));
    {
      const std::string sql = episodeSelect(schema_version) +
                              "WHERE e.experiment_id = ? AND e.method_id = ? AND e.env = ? AND "
                              "e.run = ? AND e.goal = ?";
      Statement s(db, path, sql.c_str());
      s.bind(1, experiment_id)
          .bind(2, *method)
          .bind(3, r.key.env)
          .bind(4, r.key.run)
          .bind(5, r.key.goal);
      if (s.step()) {
        std::vector<EpisodeResult> stored{readEpisode(s, path, false)};
        readMovers(stored, {s.int64(kEpisodeIdColumn)});
        std::string diff = deterministicDifference(stored[0], r);
        if (diff.empty()) return false;
        fail(path, "episode " + toString(episodeId(r.key)) + " is already stored and differs in " +
                       diff + " (stored vs new)");
      }
    }
    Statement e(
        db, path,
        "INSERT INTO episodes(experiment_id, method_id, env, run, goal, seed, outcome, reason, "
        "flight_time_s, path_length_m, min_clearance_static_m, min_clearance_dynamic_m, replans, "
        "planner_failures, digest, end_event, contact_mover, hold_start_s, hold_mover, "
        "hold_mover_clearance_m) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    e.bind(1, experiment_id)
        .bind(2, *method)
        .bind(3, r.key.env)
        .bind(4, r.key.run)
        .bind(5, r.key.goal)
        .bind(6, std::to_string(r.key.seed))
        .bind(7, outcome)
        .bind(8, r.reason)
        .bind(9, r.flight_time_s)
        .bind(10, r.path_length_m)
        .bind(11, r.min_clearance_static_m)
        .bind(12, r.min_clearance_dynamic_m)
        .bind(13, r.replans)
        .bind(14, r.planner_failures)
        .bind(15, r.digest);
    // Facts not recorded (an episode merged from a version 1 file) stay NULL: unknown.
    const EpisodeFacts& f = r.facts;
    if (f.recorded) {
      e.bind(16, static_cast<int>(f.end)).bind(18, f.hold_start_s).bind(20, f.hold_mover_clearance_m);
      if (f.contact_mover >= 0) e.bind(17, f.contact_mover);
      if (f.hold_mover >= 0) e.bind(19, f.hold_mover);
    }
    e.run();
    std::int64_t episode_id = sqlite3_last_insert_rowid(db);
    if (f.recorded && !f.movers.empty()) {
      Statement ms(db, path,
                   "INSERT INTO episode_movers(episode_id, mover, name, first_in_view_s, last_in_view_s, "
                   "first_dynamic_s, last_dynamic_s, in_view_last_frame, dynamic_last_frame) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
      for (std::size_t i = 0; i < f.movers.size(); ++i) {
        const MoverFacts& m = f.movers[i];
        ms.bind(1, episode_id)
            .bind(2, static_cast<int>(i))
            .bind(3, m.name)
            .bind(4, m.first_in_view_s)
            .bind(5, m.last_in_view_s)
            .bind(6, m.first_dynamic_s)
            .bind(7, m.last_dynamic_s)
            .bind(8, m.in_view_last_frame ? 1 : 0)
            .bind(9, m.dynamic_last_frame ? 1 : 0)
            .run();
        ms.reset();
      }
    }
    const EpisodeTimings& t = r.timings;
    Statement ts(db, path,
                 "INSERT INTO timings(episode_id, render_ms, perception_ms, planning_ms, "
                 "physics_ms, wall_ms, "
                 "frames, plan_median_ms, plan_p99_ms, facts_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    ts.bind(1, episode_id)
        .bind(2, t.render_ms)
        .bind(3, t.perception_ms)
        .bind(4, t.planning_ms)
        .bind(5, t.physics_ms)
        .bind(6, t.wall_ms)
        .bind(7, t.frames)
        .bind(8, t.plan_median_ms)
        .bind(9, t.plan_p99_ms)
        .bind(10, t.facts_ms)
        .run();
    return true;
  }
};

void ResultStore::Impl::configure(Impl& impl) {
  exec(impl.db, impl.path, "PRAGMA foreign_keys = ON");
  exec(impl.db, impl.path, "PRAGMA synchronous = FULL");
}

std::unique_ptr<ResultStore::Impl> ResultStore::Impl::openExisting(const fs::path& path,
                                                                   bool writable) {
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "no such file");
  if (fs::is_directory(st)) fail(path, "is a directory, not a database file");
  auto impl = std::make_unique<ResultStore::Impl>();
  impl->path = path;
  impl->read_only = !writable;
  impl->db = openConnection(path, writable ? SQLITE_OPEN_READWRITE : SQLITE_OPEN_READONLY,
                            writable ? "open for writing" : "open for reading");
  // SQLite silently falls back to read-only for a write-protected file; say so now, not at
  // the first episode.
  if (writable && sqlite3_db_readonly(impl->db, "main") == 1) fail(path, "file is not writable");
  if (writable && ::access(directoryOf(path).c_str(), W_OK) != 0)
    fail(path, "directory " + directoryOf(path).string() +
                   " is not writable (the rollback journal goes there)");
  const FileKind kind = inspect(impl->db, path, &impl->schema_version);
  if (kind == FileKind::Empty && !writable)
    fail(path, "empty database, no ViGO bench results in it");
  if (kind == FileKind::Ours && writable && impl->schema_version < kSchemaVersion)
    fail(path, "ViGO bench database of schema version " + std::to_string(impl->schema_version) +
                   ", made before the failure facts of version " + std::to_string(kSchemaVersion) +
                   ": this program reads it (vigo table, vigo failures with class 'unknown') "
                   "but does not add to it; run the benchmark into a new database");
  Impl::configure(*impl);
  return impl;
}

ResultStore::ResultStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::createOrOpen(const fs::path& path, const ExperimentInfo& info) {
  std::error_code ec;
  bool existed = fs::exists(path, ec);
  std::unique_ptr<Impl> impl;
  if (existed) {
    impl = Impl::openExisting(path, true);
  } else {
    fs::path dir = directoryOf(path);
    if (!fs::is_directory(dir, ec))
      fail(path, "cannot create the database: directory " + dir.string() + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
      fail(path, "cannot create the database: directory " + dir.string() + " is not writable");
    impl = std::make_unique<Impl>();
    impl->path = path;
    impl->db =
        openConnection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "create the database");
    if (sqlite3_db_readonly(impl->db, "main") == 1)
      fail(path, "cannot create the database: not writable");
    Impl::configure(*impl);
  }

  // From here the file is either ours or an empty SQLite database.
  exec(impl->db, path, "PRAGMA journal_mode = DELETE");
  if (inspect(impl->db, path) == FileKind::Empty) {
    Transaction tx(impl->db, path);
    // Another process may have initialised the file while we waited for the write lock.
    if (inspect(impl->db, path) == FileKind::Empty) {
      impl->initialise(info);
      tx.commit();
    }
  }

  ExperimentInfo stored = impl->readExperiment();
  std::string diff = experimentMismatch(stored, info);
  if (!diff.empty())
    fail(path,
         "cannot resume: the stored experiment differs in " + diff + " (stored vs requested)");
  return ResultStore(std::move(impl));
}

ResultStore ResultStore::openReadOnly(const fs::path& path) {
  auto impl = Impl::openExisting(path, false);
  impl->readExperiment();
  return ResultStore(std::move(impl));
}

const fs::path& ResultStore::path() const { return impl_->path; }

ExperimentInfo ResultStore::experiment() const { return impl_->readExperiment(); }

void ResultStore::registerMethod(const std::string& name, const std::string& settings_text) {
  impl_->requireWritable();
  if (name.empty()) fail(impl_->path, "a method needs a name");
  Transaction tx(impl_->db, impl_->path);
  {
    Statement s(impl_->db, impl_->path, "SELECT settings FROM methods WHERE name = ?");
    s.bind(1, name);
    if (s.step()) {
      if (s.text(0) == settings_text) return;
      fail(impl_->path,
           "method " + inQuotes(name) + " is already registered with different settings");
    }
  }
  Statement s(impl_->db, impl_->path, "INSERT INTO methods(name, settings) VALUES (?, ?)");
  s.bind(1, name).bind(2, settings_text).run();
  tx.commit();
}

std::vector<MethodInfo> ResultStore::methods() const {
  Statement s(impl_->db, impl_->path, "SELECT name, settings FROM methods ORDER BY name");
  std::vector<MethodInfo> out;
  while (s.step()) out.push_back(MethodInfo{s.text(0), s.text(1)});
  return out;
}

std::set<EpisodeId> ResultStore::completedEpisodes() const {
  Statement s(
      impl_->db, impl_->path,
      "SELECT m.name, e.env, e.run, e.goal FROM episodes e JOIN methods m ON m.id = e.method_id "
      "WHERE e.experiment_id = ?");
  s.bind(1, impl_->experiment_id);
  std::set<EpisodeId> out;
  while (s.step()) out.insert(EpisodeId{s.text(0), s.text(1), s.integer(2), s.integer(3)});
  return out;
}

bool ResultStore::addEpisode(const EpisodeResult& result) {
  return addEpisodesInOneTransaction({result}) == 1;
}

std::size_t ResultStore::addEpisodesInOneTransaction(const std::vector<EpisodeResult>& results) {
  impl_->requireWritable();
  Transaction tx(impl_->db, impl_->path);
  std::size_t added = 0;
  for (const auto& r : results) added += impl_->insertEpisode(r) ? 1 : 0;
  tx.commit();
  return added;
}

std::vector<EpisodeResult> ResultStore::episodes(bool include_timings) const {
  // BINARY collation on names: the same order as std::string comparison of EpisodeId.
  const std::string sql =
      episodeSelect(impl_->schema_version) + "WHERE e.experiment_id = ? ORDER BY m.name, e.env, e.run, e.goal";
  Statement s(impl_->db, impl_->path, sql.c_str());
  s.bind(1, impl_->experiment_id);
  std::vector<EpisodeResult> out;
  std::vector<std::int64_t> ids;
  while (s.step()) {
    out.push_back(readEpisode(s, impl_->path, include_timings));
    ids.push_back(s.int64(kEpisodeIdColumn));
  }
  impl_->readMovers(out, ids);
  return out;
}

std::size_t ResultStore::episodeCount() const {
  Statement s(impl_->db, impl_->path, "SELECT count(*) FROM episodes WHERE experiment_id = ?");
  s.bind(1, impl_->experiment_id);
  s.step();
  return static_cast<std::size_t>(s.int64(0));
}

struct MergeAccess {
  static std::size_t add(ResultStore& store, const std::vector<EpisodeResult>& results) {
    return store.addEpisodesInOneTransaction(results);
  }
};

MergeSummary mergeStores(const fs::path& out_path, const std::vector<fs::path>& in_paths) {
  if (in_paths.empty()) fail(out_path, "merge needs at least one input database");
  std::error_code ec;
  const bool out_exists = fs::exists(out_path, ec);

  // Read and check everything before the output is touched: a refused merge writes nothing.
  struct Shard {
    fs::path path;
    ExperimentInfo experiment;
  };
  std::vector<Shard> shards;
  std::map<std::string, std::pair<MethodInfo, fs::path>> methods;
  std::map<EpisodeId, std::pair<EpisodeResult, fs::path>> episodes;
  MergeSummary summary;
  summary.inputs = in_paths.size();
  for (const fs::path& in : in_paths) {
    if (out_exists && fs::equivalent(in, out_path, ec))
      fail(out_path, "the output is also an input (" + in.string() + ")");
    ResultStore store = ResultStore::openReadOnly(in);
    Shard shard{in, store.experiment()};
    if (!shards.empty()) {
      std::string diff = experimentMismatch(shards.front().experiment, shard.experiment);
      if (!diff.empty())
        fail(in, "cannot merge with " + shards.front().path.string() + ": different " + diff);
    }
    for (MethodInfo& m : store.methods()) {
      auto [it, inserted] = methods.try_emplace(m.name, m, in);
      if (!inserted && it->second.first.settings != m.settings)
        fail(in, "cannot merge with " + it->second.second.string() + ": method " +
                     inQuotes(m.name) + " has different settings");
    }
    for (EpisodeResult& r : store.episodes(true)) {
      EpisodeId id = episodeId(r.key);
      auto it = episodes.find(id);
      if (it == episodes.end()) {
        episodes.emplace(std::move(id), std::make_pair(std::move(r), in));
        continue;
      }
      std::string diff = deterministicDifference(it->second.first, r);
      if (!diff.empty())
        fail(in, "cannot merge with " + it->second.second.string() + ": episode " + toString(id) +
                     " differs in " + diff);
      ++summary.identical_skipped;
    }
    shards.push_back(std::move(shard));
  }

  const ExperimentInfo& experiment = shards.front().experiment;
  std::vector<EpisodeResult> to_add;
  if (out_exists) {
    // Append only to a compatible ViGO bench database; the same checks as between inputs.
    ResultStore existing = ResultStore::openReadOnly(out_path);
    std::string diff = experimentMismatch(existing.experiment(), experiment);
    if (!diff.empty())
      fail(out_path,
           "cannot merge " + shards.front().path.string() + " into it: different " + diff);
    for (const MethodInfo& m : existing.methods()) {
      auto it = methods.find(m.name);
      if (it != methods.end() && it->second.first.settings != m.settings)
        fail(out_path, "cannot merge " + it->second.second.string() + " into it: method " +
                           inQuotes(m.name) + " has different settings");
    }
    for (const EpisodeResult& r : existing.episodes(false)) {
      auto it = episodes.find(episodeId(r.key));
      if (it == episodes.end()) continue;
      std::string diff = deterministicDifference(r, it->second.first);
      if (!diff.empty())
        fail(out_path, "cannot merge " + it->second.second.string() + " into it: episode " +
                           toString(it->first) + " differs in " + diff);
      ++summary.identical_skipped;
      episodes.erase(it);
    }
  }
  to_add.reserve(episodes.size());
  for (auto& [id, entry] : episodes) to_add.push_back(std::move(entry.first));

  // The output experiment is the first input's (identical in every identifying field).
  ResultStore out = ResultStore::createOrOpen(out_path, experiment);
  for (const auto& [name, entry] : methods) out.registerMethod(name, entry.first.settings);
  summary.added = MergeAccess::add(out, to_add);
  summary.total = out.episodeCount();
  return summary;
}

}  // namespace vigo
