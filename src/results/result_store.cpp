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
#include <span>
#include <string_view>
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

// The schema, created in one transaction together with the enums and the experiment. The
// episode tables take their columns from the column tables (results/episode_fields.h).
const char* const kFixedSchemaSql = R"sql(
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
)sql";

// Episodes whose worker process crashed or passed --episode-timeout: recorded so that the run
// can finish the rest and say which are missing; --resume retries them, and storing one
// deletes its row. Added to version-2 files when they are opened for writing (a reader of a
// file without the table sees no lost episodes), so it needs no new schema version.
const char* const kLostSql = R"sql(
CREATE TABLE IF NOT EXISTS lost_episodes (
  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
  method TEXT NOT NULL,
  env TEXT NOT NULL,
  run INTEGER NOT NULL,
  goal INTEGER NOT NULL,
  cause TEXT NOT NULL,
  UNIQUE (experiment_id, method, env, run, goal)
);
)sql";
// The method is stored as a reference to the methods table, not as a column of its own.
bool isMethod(const char* column) { return std::string_view(column) == "method"; }

// A column's SQL type. `nullable`: a column of a group that may be absent as a whole (the
// facts, the timings), so that NULL means "not recorded".
std::string sqlType(const char* name, FieldKind kind, bool nullable) {
  switch (kind) {
    case FieldKind::Text:
    case FieldKind::Seed:
      return "TEXT NOT NULL";
    case FieldKind::Integer:
      return nullable ? "INTEGER" : "INTEGER NOT NULL";
    case FieldKind::Real:
      return "REAL";
    case FieldKind::Outcome:
      return std::string("INTEGER NOT NULL CHECK (") + name + " IN (0, 1, 2))";
    case FieldKind::EndEvent:
      return std::string("INTEGER CHECK (") + name + " IS NULL OR " + name + " IN (0, 1, 2, 3, 4))";
    case FieldKind::Index:
      return "INTEGER";
    case FieldKind::Flag:
      return "INTEGER NOT NULL";
  }
  return "";
}

template <typename Rec>
void addColumnsSql(std::string& sql, std::span<const Column<Rec>> columns, bool nullable) {
  for (const auto& c : columns)
    if (!isMethod(c.name))
      sql += std::string("  ") + c.name + " " + sqlType(c.name, c.kind, nullable) + ",\n";
}

std::string schemaSql() {
  std::string sql = kFixedSchemaSql;
  sql +=
      "CREATE TABLE episodes (\n"
      "  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
      "  experiment_id INTEGER NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,\n"
      "  method_id INTEGER NOT NULL REFERENCES methods(id) ON DELETE CASCADE,\n";
  addColumnsSql(sql, episodeColumns(), false);
  addColumnsSql(sql, factColumns(), true);
  sql += "  UNIQUE (experiment_id, method_id, env, run, goal)\n);\n";
  sql +=
      "CREATE TABLE episode_movers (\n"
      "  episode_id INTEGER NOT NULL REFERENCES episodes(id) ON DELETE CASCADE,\n"
      "  mover INTEGER NOT NULL,\n";
  addColumnsSql(sql, moverColumns(), false);
  sql += "  PRIMARY KEY (episode_id, mover)\n);\n";
  sql +=
      "CREATE TABLE timings (\n"
      "  episode_id INTEGER PRIMARY KEY REFERENCES episodes(id) ON DELETE CASCADE,\n";
  addColumnsSql(sql, timingColumns(), true);
  sql.erase(sql.size() - 2, 1);  // the last comma
  sql += ");\n";
  // The view for the sqlite3 shell: the enums by name.
  sql += "CREATE VIEW episodes_readable AS\n  SELECT e.id, m.name AS method";
  auto viewColumns = [&](auto columns) {
    for (const auto& c : columns) {
      if (isMethod(c.name)) continue;
      if (c.kind == FieldKind::Outcome)
        sql += std::string(", n.description AS ") + c.name;
      else if (c.kind == FieldKind::EndEvent)
        sql += std::string(", x.description AS ") + c.name;
      else
        sql += std::string(", e.") + c.name;
    }
  };
  viewColumns(episodeColumns());
  viewColumns(factColumns());
  sql +=
      "\n  FROM episodes e JOIN methods m ON m.id = e.method_id\n"
      "  LEFT JOIN enums n ON n.name = 'outcome' AND n.value = e.outcome\n"
      "  LEFT JOIN enums x ON x.name = 'end_event' AND x.value = e.end_event;\n";
  return sql;
}

const char* const kRequiredTables[] = {"experiments", "methods", "enums", "episodes", "timings"};
const char* const kRequiredTablesV2[] = {"episode_movers"};

// Where each group of columns sits in a row of episodeSelect().
struct SelectLayout {
  int facts{0};        // first fact column
  int has_timings{0};  // 1 when the episode has a timings row
  int timings{0};      // first timing column
  int id{0};           // episodes.id
};
SelectLayout selectLayout() {
  SelectLayout l;
  l.facts = static_cast<int>(episodeColumns().size());
  l.has_timings = l.facts + static_cast<int>(factColumns().size());
  l.timings = l.has_timings + 1;
  l.id = l.timings + static_cast<int>(timingColumns().size());
  return l;
}

// A column list for a SELECT; columns newer than the file's schema version read as NULL.
template <typename Rec>
void addSelectColumns(std::string& sql, std::span<const Column<Rec>> columns, const char* table,
                      std::int64_t schema_version) {
  for (const auto& c : columns) {
    if (isMethod(c.name))
      sql += "m.name, ";
    else if (c.since > schema_version)
      sql += "NULL, ";
    else
      sql += std::string(table) + "." + c.name + ", ";
  }
}

// Episode columns in the order readEpisode() expects (selectLayout()); the key lookup and the
// listing share it.
std::string episodeSelect(std::int64_t schema_version) {
  std::string sql = "SELECT ";
  addSelectColumns(sql, episodeColumns(), "e", schema_version);
  addSelectColumns(sql, factColumns(), "e", schema_version);
  sql += "t.episode_id IS NOT NULL, ";
  addSelectColumns(sql, timingColumns(), "t", schema_version);
  return sql +
         "e.id FROM episodes e JOIN methods m ON m.id = e.method_id "
         "LEFT JOIN timings t ON t.episode_id = e.id ";
}

std::uint64_t parseSeed(const fs::path& file, const std::string& text, const std::string& where) {
  try {
    std::size_t used = 0;
    unsigned long long v = std::stoull(text, &used, 10);
    if (used == text.size() && !text.empty() && text[0] != '-') return v;
  } catch (const std::exception&) {
  }
  fail(file, "damaged: seed " + inQuotes(text) + " of " + where + " is not an unsigned integer");
}

// One column of a row into its field. `where` names the row in the message of a damaged value.
template <typename Rec>
void readColumn(const Statement& s, int i, const Column<Rec>& c, Rec& rec, const fs::path& file,
                const std::string& where) {
  switch (c.kind) {
    case FieldKind::Text:
      c.set(rec, s.text(i));
      return;
    case FieldKind::Integer:
      c.set(rec, s.int64(i));
      return;
    case FieldKind::Real:
      c.set(rec, s.real(i));
      return;
    case FieldKind::Seed:
      c.set(rec, parseSeed(file, s.text(i), where));
      return;
    case FieldKind::Index:
      c.set(rec, s.isNull(i) ? std::int64_t{-1} : s.int64(i));
      return;
    case FieldKind::Flag:
      c.set(rec, std::int64_t{s.int64(i) != 0 ? 1 : 0});
      return;
    case FieldKind::Outcome:
    case FieldKind::EndEvent: {
      const std::int64_t v = s.int64(i);
      const std::int64_t max = c.kind == FieldKind::Outcome ? 2 : 4;
      if (v < 0 || v > max)
        fail(file,
             std::string("damaged: ") + c.name + " value " + std::to_string(v) + " of " + where);
      c.set(rec, v);
      return;
    }
  }
}

// The columns of a row from `first` on; those newer than the file keep their defaults.
template <typename Rec>
void readColumns(const Statement& s, int first, std::span<const Column<Rec>> columns, Rec& rec,
                 const fs::path& file, std::int64_t schema_version, const std::string& where) {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k].since <= schema_version)
      readColumn(s, first + static_cast<int>(k), columns[k], rec, file, where);
}

EpisodeResult readEpisode(const Statement& s, const fs::path& file, std::int64_t schema_version,
                          bool include_timings) {
  const SelectLayout l = selectLayout();
  EpisodeResult r;
  // The key columns come first, so that a damaged value later in the row can name the episode.
  std::string where = "episode";
  const auto columns = episodeColumns();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    readColumn(s, static_cast<int>(k), columns[k], r, file, where);
    where = "episode " + toString(episodeId(r.key));
  }
  if (include_timings && s.integer(l.has_timings) != 0)
    readColumns(s, l.timings, timingColumns(), r.timings, file, schema_version, where);
  // The facts: NULL in their first column = not recorded (a version 1 file, or an episode
  // merged from one). The movers' rows are read apart (readMovers).
  if (!s.isNull(l.facts)) {
    r.facts.recorded = true;
    readColumns(s, l.facts, factColumns(), r.facts, file, schema_version, where);
  }
  return r;
}

// Binds one field to parameter i of an INSERT; NaN and index -1 are left NULL.
template <typename Rec>
void bindColumn(Statement& s, int i, const Column<Rec>& c, const Rec& rec) {
  const FieldValue v = c.get(rec);
  switch (c.kind) {
    case FieldKind::Text:
      s.bind(i, std::get<std::string>(v));
      return;
    case FieldKind::Seed:
      s.bind(i, std::to_string(std::get<std::uint64_t>(v)));
      return;
    case FieldKind::Real:
      s.bind(i, std::get<double>(v));
      return;  // NaN is stored as NULL
    case FieldKind::Index:
      if (std::get<std::int64_t>(v) >= 0) s.bind(i, std::get<std::int64_t>(v));
      return;
    case FieldKind::Integer:
    case FieldKind::Flag:
    case FieldKind::Outcome:
    case FieldKind::EndEvent:
      s.bind(i, std::get<std::int64_t>(v));
      return;
  }
}

// The names of columns to insert (the method is inserted as method_id, by the caller).
template <typename Rec>
void addNames(std::vector<std::string>& names, std::span<const Column<Rec>> columns) {
  for (const auto& c : columns)
    if (!isMethod(c.name)) names.push_back(c.name);
}

// "INSERT INTO table(names...) VALUES (?, ...)".
std::string insertSql(const char* table, const std::vector<std::string>& names) {
  std::string sql = std::string("INSERT INTO ") + table + "(", values;
  for (std::size_t i = 0; i < names.size(); ++i) {
    sql += (i ? ", " : "") + names[i];
    values += i ? ", ?" : "?";
  }
  return sql + ") VALUES (" + values + ")";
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
    if (user_version >= 2)
      required.insert(required.end(), std::begin(kRequiredTablesV2), std::end(kRequiredTablesV2));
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
    exec(db, path, schemaSql().c_str());
    exec(db, path, kLostSql);
    {
      Statement s(db, path, "INSERT INTO enums(name, value, description) VALUES ('outcome', ?, ?)");
      for (Outcome o : {Outcome::Success, Outcome::Collision, Outcome::Freeze}) {
        s.bind(1, static_cast<int>(o)).bind(2, std::string(outcomeName(o))).run();
        s.reset();
      }
    }
    {
      Statement s(db, path,
                  "INSERT INTO enums(name, value, description) VALUES ('end_event', ?, ?)");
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
    std::string sql = "SELECT episode_id, mover, ";
    addSelectColumns(sql, moverColumns(), "episode_movers", schema_version);
    sql.erase(sql.size() - 2);  // the last ", "
    sql += one ? " FROM episode_movers WHERE episode_id = ? ORDER BY mover"
               : " FROM episode_movers ORDER BY episode_id, mover";
    Statement s(db, path, sql.c_str());
    if (one) s.bind(1, ids[0]);
    while (s.step()) {
      auto it = index.find(s.int64(0));
      if (it == index.end()) continue;
      EpisodeResult& r = results[it->second];
      const std::string where = "episode " + toString(episodeId(r.key));
      if (s.integer(1) != static_cast<int>(r.facts.movers.size()))
        fail(path, "damaged: mover rows of " + where + " are not numbered 0, 1, ...");
      MoverFacts m;
      readColumns(s, 2, moverColumns(), m, path, schema_version, where);
      r.facts.movers.push_back(std::move(m));
    }
  }

  bool hasLostTable() {
    Statement s(db, path,
                "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'lost_episodes'");
    return s.step();
  }

  // Only on a writable store, which always has the table (made when it was opened).
  void forgetLost(const EpisodeId& id) {
    Statement s(db, path,
                "DELETE FROM lost_episodes WHERE experiment_id = ? AND method = ? AND env = ? AND "
                "run = ? AND goal = ?");
    s.bind(1, experiment_id)
        .bind(2, id.method)
        .bind(3, id.env)
        .bind(4, id.run)
        .bind(5, id.goal)
        .run();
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
        std::vector<EpisodeResult> stored{readEpisode(s, path, schema_version, false)};
        readMovers(stored, {s.int64(selectLayout().id)});
        std::string diff = deterministicDifference(stored[0], r);
        if (diff.empty()) return false;
        fail(path, "episode " + toString(episodeId(r.key)) + " is already stored and differs in " +
                       diff + " (stored vs new)");
      }
    }
    // The statements keep a pointer to their text, for their error messages.
    std::vector<std::string> names{"experiment_id", "method_id"};
    addNames(names, episodeColumns());
    addNames(names, factColumns());
    const std::string sql = insertSql("episodes", names);
    Statement e(db, path, sql.c_str());
    e.bind(1, experiment_id).bind(2, *method);
    int param = 3;
    for (const auto& c : episodeColumns())
      if (!isMethod(c.name)) bindColumn(e, param++, c, r);
    // Facts not recorded (an episode merged from a version 1 file) stay NULL: unknown.
    const EpisodeFacts& f = r.facts;
    for (const auto& c : factColumns()) {
      if (f.recorded) bindColumn(e, param, c, f);
      ++param;
    }
    e.run();
    std::int64_t episode_id = sqlite3_last_insert_rowid(db);
    if (f.recorded && !f.movers.empty()) {
      std::vector<std::string> mover_names{"episode_id", "mover"};
      addNames(mover_names, moverColumns());
      const std::string mover_sql = insertSql("episode_movers", mover_names);
      Statement ms(db, path, mover_sql.c_str());
      for (std::size_t i = 0; i < f.movers.size(); ++i) {
        ms.bind(1, episode_id).bind(2, static_cast<int>(i));
        int k = 3;
        for (const auto& c : moverColumns()) bindColumn(ms, k++, c, f.movers[i]);
        ms.run();
        ms.reset();
      }
    }
    std::vector<std::string> timing_names{"episode_id"};
    addNames(timing_names, timingColumns());
    const std::string timing_sql = insertSql("timings", timing_names);
    Statement ts(db, path, timing_sql.c_str());
    ts.bind(1, episode_id);
    int k = 2;
    for (const auto& c : timingColumns()) bindColumn(ts, k++, c, r.timings);
    ts.run();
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
  if (kind == FileKind::Ours && writable) exec(impl->db, path, kLostSql);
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
  for (const auto& r : results) {
    added += impl_->insertEpisode(r) ? 1 : 0;
    impl_->forgetLost(episodeId(r.key));
  }
  tx.commit();
  return added;
}

std::vector<EpisodeResult> ResultStore::episodes(bool include_timings) const {
  // BINARY collation on names: the same order as std::string comparison of EpisodeId.
  const std::string sql = episodeSelect(impl_->schema_version) +
                          "WHERE e.experiment_id = ? ORDER BY m.name, e.env, e.run, e.goal";
  Statement s(impl_->db, impl_->path, sql.c_str());
  s.bind(1, impl_->experiment_id);
  std::vector<EpisodeResult> out;
  std::vector<std::int64_t> ids;
  while (s.step()) {
    out.push_back(readEpisode(s, impl_->path, impl_->schema_version, include_timings));
    ids.push_back(s.int64(selectLayout().id));
  }
  impl_->readMovers(out, ids);
  return out;
}

void ResultStore::recordLost(const EpisodeId& id, const std::string& cause) {
  impl_->requireWritable();
  Transaction tx(impl_->db, impl_->path);
  Statement s(impl_->db, impl_->path,
              "INSERT OR REPLACE INTO lost_episodes(experiment_id, method, env, run, goal, cause) "
              "VALUES (?, ?, ?, ?, ?, ?)");
  s.bind(1, impl_->experiment_id)
      .bind(2, id.method)
      .bind(3, id.env)
      .bind(4, id.run)
      .bind(5, id.goal);
  s.bind(6, cause).run();
  tx.commit();
}

std::vector<LostEpisode> ResultStore::lostEpisodes() const {
  std::vector<LostEpisode> out;
  if (!impl_->hasLostTable()) return out;
  Statement s(impl_->db, impl_->path,
              "SELECT method, env, run, goal, cause FROM lost_episodes WHERE experiment_id = ? "
              "ORDER BY method, env, run, goal");
  s.bind(1, impl_->experiment_id);
  while (s.step())
    out.push_back(
        LostEpisode{EpisodeId{s.text(0), s.text(1), s.integer(2), s.integer(3)}, s.text(4)});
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
