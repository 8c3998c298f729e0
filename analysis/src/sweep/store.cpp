// The results store: one SQLite file per sweep (see store.hpp).
//
// Schema, version 1 (kSchema below):
//   meta           (key, value): format = "sasmc results store", schema_version = "1", shard = "i/N"
//                  (the share of the sweep held, RunInfo::shard_*; absent in older stores: 0/1)
//   run            the one row (id = 1): sweep text and hash, seed (decimal text, it is a uint64),
//                  sasmc version, total samples, started/finished (ISO 8601 UTC), status
//   controllers    (pos, name): RunInfo::controllers in order
//   parameters     (pos, name): RunInfo::parameters in order
//   samples        (idx INTEGER PRIMARY KEY): the completed samples
//   sample_params  (sample, param = parameters.pos, value): one row per (sample, parameter)
//   results        (sample, controller, status, t_end, reason), PRIMARY KEY (sample, controller)
//   metrics        (sample, controller, name, ord, value), PRIMARY KEY (sample, controller, name);
//                  ord keeps the order in which a ResultRow listed its metrics
//
// Doubles. The value columns (sample_params.value, results.t_end, metrics.value) are declared
// without a type, so they have no type affinity, and a CHECK keeps them REAL or NULL. A column
// declared REAL would not be bit-exact: SQLite writes integral REAL values as integers on disk
// (an optimisation of REAL affinity), which turns -0.0 into +0.0. Without affinity the 8-byte
// IEEE value is stored as bound, so every double except NaN reads back with the same bits; NaN
// is stored as NULL and reads back as a quiet NaN.
//
// Crash safety. WAL journal, synchronous = NORMAL: a committed transaction survives the writer's
// death (kill -9); a power loss may lose the last transactions but never leaves part of one.
// write_batch is one BEGIN IMMEDIATE … COMMIT, so the file holds whole batches only.
#include "sasmc/analysis/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <unordered_set>
#include <utility>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc {

namespace {

constexpr const char* kFormat = "sasmc results store";
// 2: results.status may be 'failed_limit' ([limits], issue 15). Version 1 stores open as well
// (they hold no such row); new stores are written as version 2.
constexpr const char* kSchemaVersion = "2";

constexpr const char* kSchema = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
) WITHOUT ROWID;
CREATE TABLE run (
  id            INTEGER PRIMARY KEY CHECK (id = 1),
  sweep_text    TEXT NOT NULL,
  sweep_hash    TEXT NOT NULL,
  seed          TEXT NOT NULL,
  sasmc_version TEXT NOT NULL,
  n_samples     INTEGER NOT NULL CHECK (n_samples >= 0),
  started_at    TEXT NOT NULL,
  finished_at   TEXT NOT NULL DEFAULT '',
  status        TEXT NOT NULL CHECK (status IN ('running', 'complete', 'interrupted'))
);
CREATE TABLE controllers (
  pos  INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
);
CREATE TABLE parameters (
  pos  INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
);
CREATE TABLE samples (
  idx INTEGER PRIMARY KEY CHECK (idx >= 0)
);
CREATE TABLE sample_params (
  sample INTEGER NOT NULL REFERENCES samples (idx),
  param  INTEGER NOT NULL REFERENCES parameters (pos),
  value  CHECK (typeof(value) IN ('real', 'null')),
  PRIMARY KEY (sample, param)
) WITHOUT ROWID;
CREATE TABLE results (
  sample     INTEGER NOT NULL REFERENCES samples (idx),
  controller TEXT NOT NULL REFERENCES controllers (name),
  status     TEXT NOT NULL CHECK (status IN ('ok', 'diverged', 'failed', 'failed_limit')),
  t_end      CHECK (typeof(t_end) IN ('real', 'null')),
  reason     TEXT NOT NULL,
  PRIMARY KEY (sample, controller)
) WITHOUT ROWID;
CREATE TABLE metrics (
  sample     INTEGER NOT NULL,
  controller TEXT NOT NULL,
  name       TEXT NOT NULL,
  ord        INTEGER NOT NULL,
  value      CHECK (typeof(value) IN ('real', 'null')),
  PRIMARY KEY (sample, controller, name),
  FOREIGN KEY (sample, controller) REFERENCES results (sample, controller)
) WITHOUT ROWID;
)sql";

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

std::string store_field(const std::string& path) { return "results store " + in_quotes(path); }

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool one_of(const std::string& s, std::initializer_list<const char*> allowed) {
  return std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return s == a; });
}

// The store a member function works on; a moved-from store has none.
template <typename T>
T& live(const std::unique_ptr<T>& p) {
  if (!p) throw InputError("results store", "a moved-from ResultStore", "a store from ResultStore::create() or open()");
  return *p;
}

// Owning handles.
struct Db {
  sqlite3* p = nullptr;
  Db() = default;
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  ~Db() { sqlite3_close_v2(p); }
};

class Stmt {
 public:
  Stmt() = default;
  explicit Stmt(sqlite3_stmt* p) : p_(p) {}
  Stmt(Stmt&& o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
  Stmt& operator=(Stmt&& o) noexcept {
    if (this != &o) {
      sqlite3_finalize(p_);
      p_ = std::exchange(o.p_, nullptr);
    }
    return *this;
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() { sqlite3_finalize(p_); }
  sqlite3_stmt* get() const noexcept { return p_; }

 private:
  sqlite3_stmt* p_ = nullptr;
};

// Resets a (reused) statement when a use of it ends, also by an exception.
class Use {
 public:
  explicit Use(const Stmt& s) : s_(s.get()) {}
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;
  ~Use() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  sqlite3_stmt* operator*() const noexcept { return s_; }

 private:
  sqlite3_stmt* s_;
};

double column_double(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                  : sqlite3_column_double(s, i);
}

std::string column_text(sqlite3_stmt* s, int i) {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

std::string format_number(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// RFC 4180: a field with a comma, a double quote or a line break is quoted, quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// "-" is standard output (issue 15, item 7: `export --csv -`).
void write_file(const std::string& path, const std::string& what, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw InputError(what, "\"-\" (standard output)", "a standard output that can be written");
    return;
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw InputError(what, in_quotes(path), "a writable file path (" + std::string(std::strerror(errno)) + ")");
  f << text;
  f.close();
  if (!f) throw InputError(what, in_quotes(path), "a file that can be written completely");
}

}  // namespace

struct ResultStore::Impl {
  std::string path;
  Db db;  // declared before the statements: they are finalised first
  std::vector<std::string> controllers, parameters;
  long n_samples = 0;
  long shard_index = 0, shard_count = 1;
  std::string base_path, base_text;  // meta keys base_path, base_text (issue 15; absent in older stores)
  std::string math_path;             // meta key math_path (issue 16; absent in older stores)
  // Reused by every write_batch (prepared on the first one).
  Stmt has_sample, ins_sample, ins_param, ins_result, ins_metric;

  [[noreturn]] void fail(const std::string& problem, const std::string& expected) const {
    throw InputError(store_field(path), problem, expected);
  }
  [[noreturn]] void fail_sqlite(const std::string& what) const {
    fail(what + " failed: SQLite error " + in_quotes(db.p ? sqlite3_errmsg(db.p) : "out of memory"),
         "a readable and writable sasmc results store");
  }

  void exec(const char* sql, const std::string& what) {
    char* msg = nullptr;
    if (sqlite3_exec(db.p, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
      const std::string m = msg ? msg : sqlite3_errmsg(db.p);
      sqlite3_free(msg);
      fail(what + " failed: SQLite error " + in_quotes(m), "a readable and writable sasmc results store");
    }
  }
  Stmt prepare(const char* sql, const std::string& what) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v3(db.p, sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK) {
      sqlite3_finalize(s);
      fail_sqlite(what);
    }
    return Stmt(s);
  }
  // One step; true while there is a row.
  bool step(sqlite3_stmt* s, const std::string& what) const {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail_sqlite(what);
  }
  void run(sqlite3_stmt* s, const std::string& what) const {
    while (step(s, what)) {
    }
  }

  void bind(sqlite3_stmt* s, int i, const std::string& v, const std::string& what) const {
    if (sqlite3_bind_text64(s, i, v.data(), v.size(), SQLITE_STATIC, SQLITE_UTF8) != SQLITE_OK) fail_sqlite(what);
  }
  void bind(sqlite3_stmt* s, int i, long v, const std::string& what) const {
    if (sqlite3_bind_int64(s, i, static_cast<sqlite3_int64>(v)) != SQLITE_OK) fail_sqlite(what);
  }
  void bind(sqlite3_stmt* s, int i, double v, const std::string& what) const {
    const int rc = std::isnan(v) ? sqlite3_bind_null(s, i) : sqlite3_bind_double(s, i, v);
    if (rc != SQLITE_OK) fail_sqlite(what);
  }

  // Per connection: WAL (persistent in the file), NORMAL sync, foreign keys, a busy timeout so a
  // reader (summary while a sweep runs) and the writer wait for each other instead of failing.
  void configure() {
    sqlite3_extended_result_codes(db.p, 1);
    sqlite3_busy_timeout(db.p, 10000);
    {
      const Stmt s = prepare("PRAGMA journal_mode = WAL", "setting the WAL journal mode");
      if (!step(s.get(), "setting the WAL journal mode") || column_text(s.get(), 0) != "wal")
        fail("journal mode " + in_quotes(column_text(s.get(), 0)), "a file system that supports SQLite's WAL mode");
    }
    exec("PRAGMA synchronous = NORMAL", "setting synchronous = NORMAL");
    exec("PRAGMA foreign_keys = ON", "enabling foreign keys");
  }

  void load_run() {
    const std::string what = "reading the run";
    {
      const Stmt s = prepare("SELECT n_samples FROM run WHERE id = 1", what);
      if (!step(s.get(), what)) fail("no run row", "a sasmc results store with its run recorded");
      n_samples = static_cast<long>(sqlite3_column_int64(s.get(), 0));
    }
    auto names = [&](const char* sql) {
      std::vector<std::string> v;
      const Stmt s = prepare(sql, what);
      while (step(s.get(), what)) v.push_back(column_text(s.get(), 0));
      return v;
    };
    controllers = names("SELECT name FROM controllers ORDER BY pos");
    parameters = names("SELECT name FROM parameters ORDER BY pos");
    const auto shard = names("SELECT value FROM meta WHERE key = 'shard'");
    shard_index = 0;
    shard_count = 1;
    if (!shard.empty()) {
      long i = -1, n = 0;
      char tail = 0;
      if (std::sscanf(shard[0].c_str(), "%ld/%ld%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n)
        fail("meta.shard = " + in_quotes(shard[0]), "i/N with integers 0 <= i < N");
      shard_index = i;
      shard_count = n;
    }
  }

  // A transaction; rolled back unless committed.
  class Txn {
   public:
    Txn(Impl& s, const char* begin_sql) : s_(s) { s_.exec(begin_sql, "beginning a transaction"); }
    Txn(const Txn&) = delete;
    Txn& operator=(const Txn&) = delete;
    void commit() { s_.exec("COMMIT", "committing a transaction"); }
    ~Txn() {
      if (!sqlite3_get_autocommit(s_.db.p)) sqlite3_exec(s_.db.p, "ROLLBACK", nullptr, nullptr, nullptr);
    }

   private:
    Impl& s_;
  };

  void prepare_writes() {
    if (ins_metric.get()) return;
    const std::string what = "preparing the batch statements";
    has_sample = prepare("SELECT 1 FROM samples WHERE idx = ?1", what);
    ins_sample = prepare("INSERT INTO samples (idx) VALUES (?1)", what);
    ins_param = prepare("INSERT INTO sample_params (sample, param, value) VALUES (?1, ?2, ?3)", what);
    ins_result = prepare("INSERT INTO results (sample, controller, status, t_end, reason) VALUES (?1, ?2, ?3, ?4, ?5)",
                         what);
    ins_metric =
        prepare("INSERT INTO metrics (sample, controller, name, ord, value) VALUES (?1, ?2, ?3, ?4, ?5)", what);
  }

  bool sample_present(long idx) {
    const Use u(has_sample);
    const int rc = sqlite3_bind_int64(*u, 1, idx) == SQLITE_OK ? sqlite3_step(*u) : SQLITE_ERROR;
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail_sqlite("looking up sample " + std::to_string(idx));
    return rc == SQLITE_ROW;
  }

  // Readers without a transaction of their own (the callers hold one for a consistent snapshot).
  std::vector<SampleRow> read_samples() const {
    const std::string what = "reading the samples";
    const Stmt s = prepare(
        "SELECT s.idx, p.param, p.value FROM samples s LEFT JOIN sample_params p ON p.sample = s.idx "
        "ORDER BY s.idx, p.param",
        what);
    std::vector<SampleRow> rows;
    while (step(s.get(), what)) {
      const long idx = static_cast<long>(sqlite3_column_int64(s.get(), 0));
      if (rows.empty() || rows.back().index != idx) rows.push_back(SampleRow{idx, {}});
      if (sqlite3_column_type(s.get(), 1) != SQLITE_NULL) rows.back().params.push_back(column_double(s.get(), 2));
    }
    return rows;
  }

  std::vector<ResultRow> read_results() const {
    const std::string what = "reading the results";
    std::vector<ResultRow> rows;
    {
      const Stmt s = prepare(
          "SELECT r.sample, r.controller, r.status, r.t_end, r.reason FROM results r "
          "JOIN controllers c ON c.name = r.controller ORDER BY r.sample, c.pos",
          what);
      while (step(s.get(), what)) {
        ResultRow r;
        r.sample = static_cast<long>(sqlite3_column_int64(s.get(), 0));
        r.controller = column_text(s.get(), 1);
        r.status = column_text(s.get(), 2);
        r.t_end = column_double(s.get(), 3);
        r.reason = column_text(s.get(), 4);
        rows.push_back(std::move(r));
      }
    }
    // Metrics in the same (sample, controller) order: a merge.
    const Stmt s = prepare(
        "SELECT m.sample, m.controller, m.name, m.value FROM metrics m "
        "JOIN controllers c ON c.name = m.controller ORDER BY m.sample, c.pos, m.ord",
        what);
    std::size_t i = 0;
    while (step(s.get(), what)) {
      const long sample = static_cast<long>(sqlite3_column_int64(s.get(), 0));
      const std::string controller = column_text(s.get(), 1);
      while (i < rows.size() && !(rows[i].sample == sample && rows[i].controller == controller)) ++i;
      if (i == rows.size())
        fail("metrics of sample " + std::to_string(sample) + ", controller " + in_quotes(controller) +
                 " without a result",
             "a consistent sasmc results store");
      rows[i].metrics.emplace_back(column_text(s.get(), 2), column_double(s.get(), 3));
    }
    return rows;
  }

  RunInfo read_run_info() const {
    const std::string what = "reading the run";
    const Stmt s = prepare(
        "SELECT sweep_text, sweep_hash, seed, sasmc_version, n_samples, started_at, finished_at, status "
        "FROM run WHERE id = 1",
        what);
    if (!step(s.get(), what)) fail("no run row", "a sasmc results store with its run recorded");
    RunInfo info;
    info.sweep_text = column_text(s.get(), 0);
    info.sweep_hash = column_text(s.get(), 1);
    const std::string seed = column_text(s.get(), 2);
    char* end = nullptr;
    errno = 0;
    info.seed = std::strtoull(seed.c_str(), &end, 10);
    if (seed.empty() || *end != '\0' || errno == ERANGE)
      fail("run seed " + in_quotes(seed), "a 64-bit unsigned integer");
    info.sasmc_version = column_text(s.get(), 3);
    info.n_samples = static_cast<long>(sqlite3_column_int64(s.get(), 4));
    info.started_at = column_text(s.get(), 5);
    info.finished_at = column_text(s.get(), 6);
    info.status = column_text(s.get(), 7);
    info.controllers = controllers;
    info.parameters = parameters;
    info.shard_index = shard_index;
    info.shard_count = shard_count;
    info.base_path = base_path;
    info.base_text = base_text;
    info.math_path = math_path;
    info.base_hash = base_text.empty() && base_path.empty() ? std::string() : digest_hex(base_text);
    return info;
  }

  struct Snapshot {
    RunInfo info;
    std::vector<SampleRow> samples;
    std::vector<ResultRow> results;
  };
  Snapshot snapshot() {
    Txn t(*this, "BEGIN");
    Snapshot s{read_run_info(), read_samples(), read_results()};
    t.commit();
    return s;
  }
};

ResultStore::ResultStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::create(const std::string& path, const RunInfo& info) {
  auto bad = [&](const std::string& field, const std::string& value, const std::string& expected) {
    throw InputError(field, value, expected + " (creating results store " + in_quotes(path) + ")");
  };
  if (info.n_samples < 0) bad("n_samples", std::to_string(info.n_samples), "a number of samples >= 0");
  if (info.controllers.empty()) bad("controllers", "[]", "at least one controller");
  if (info.shard_count < 1 || info.shard_index < 0 || info.shard_index >= info.shard_count)
    bad("shard", std::to_string(info.shard_index) + "/" + std::to_string(info.shard_count),
        "i/N with integers 0 <= i < N");
  for (const auto* names : {&info.controllers, &info.parameters}) {
    std::set<std::string> seen;
    for (const auto& n : *names) {
      const char* what = names == &info.controllers ? "controller" : "parameter";
      if (n.empty()) bad(what, "\"\"", "a non-empty name");
      if (!seen.insert(n).second) bad(what, in_quotes(n), "names that are unique");
    }
  }

  // Atomic, exclusive creation: the schema and the run go into a file of this process's own, which
  // is then hard-linked to `path`; link() fails if anything exists there, also when another process
  // races us. A process killed at any moment leaves no store at `path` or a whole one (never an
  // empty file that a --resume could not open); at worst a stale PATH.creating-PID.
  auto exists_error = [&](int e) {
    return InputError(store_field(path), e == EEXIST ? "a file that already exists" : std::strerror(e),
                      "a path where no file exists yet, in an existing writable directory");
  };
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) throw exists_error(EEXIST);
  const std::string tmp = path + ".creating-" + std::to_string(::getpid());
  auto remove_tmp = [&] {
    for (const char* ext : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(tmp + ext, ec);
  };
  remove_tmp();
  auto impl = std::make_unique<Impl>();
  impl->path = path;  // for messages
  try {
    if (sqlite3_open_v2(tmp.c_str(), &impl->db.p, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
      impl->fail_sqlite("creating " + in_quotes(tmp));
    impl->configure();
    {
      Impl::Txn t(*impl, "BEGIN IMMEDIATE");
      impl->exec(kSchema, "creating the schema");
      const std::string what = "recording the run";
      {
        const Stmt s = impl->prepare("INSERT INTO meta (key, value) VALUES (?1, ?2)", what);
        const std::string shard = std::to_string(info.shard_index) + "/" + std::to_string(info.shard_count);
        for (const auto& [k, v] : {std::pair<std::string, std::string>{"format", kFormat},
                                   std::pair<std::string, std::string>{"schema_version", kSchemaVersion},
                                   std::pair<std::string, std::string>{"shard", shard},
                                   std::pair<std::string, std::string>{"base_path", info.base_path},
                                   std::pair<std::string, std::string>{"base_text", info.base_text},
                                   std::pair<std::string, std::string>{"math_path", info.math_path}}) {
          const Use u(s);
          impl->bind(*u, 1, k, what);
          impl->bind(*u, 2, v, what);
          impl->run(*u, what);
        }
      }
      {
        const Stmt s = impl->prepare(
            "INSERT INTO run (id, sweep_text, sweep_hash, seed, sasmc_version, n_samples, started_at, status) "
            "VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, 'running')",
            what);
        const std::string seed = std::to_string(info.seed), started = now_utc();
        impl->bind(s.get(), 1, info.sweep_text, what);
        impl->bind(s.get(), 2, info.sweep_hash, what);
        impl->bind(s.get(), 3, seed, what);
        impl->bind(s.get(), 4, info.sasmc_version, what);
        impl->bind(s.get(), 5, info.n_samples, what);
        impl->bind(s.get(), 6, started, what);
        impl->run(s.get(), what);
      }
      for (const auto& [table, names] : {std::pair{"controllers", &info.controllers},
                                         std::pair{"parameters", &info.parameters}}) {
        const Stmt s = impl->prepare(
            (std::string("INSERT INTO ") + table + " (pos, name) VALUES (?1, ?2)").c_str(), what);
        for (std::size_t i = 0; i < names->size(); ++i) {
          const Use u(s);
          impl->bind(*u, 1, static_cast<long>(i), what);
          impl->bind(*u, 2, (*names)[i], what);
          impl->run(*u, what);
        }
      }
      t.commit();
    }
    impl.reset();  // closed: the WAL is checkpointed into the file and removed
  } catch (...) {
    impl.reset();  // closes the connection before the files go
    remove_tmp();
    throw;
  }
  if (::link(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    remove_tmp();
    throw exists_error(e);
  }
  remove_tmp();
  // A WAL or shm file without its database is stale: it must not be replayed.
  std::filesystem::remove(path + "-wal", ec);
  std::filesystem::remove(path + "-shm", ec);
  return open(path);
}

ResultStore ResultStore::open(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    throw InputError(store_field(path), "missing (no such file)", "an existing sasmc results store");
  if (!std::filesystem::is_regular_file(st))
    throw InputError(store_field(path), "not a regular file", "a sasmc results store file");

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  if (sqlite3_open_v2(path.c_str(), &impl->db.p, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
    impl->fail_sqlite("opening");
  sqlite3_busy_timeout(impl->db.p, 10000);

  // Identify the file before changing anything in it (the pragmas below would convert any SQLite
  // database to WAL mode).
  std::map<std::string, std::string> meta;
  {
    sqlite3_stmt* s = nullptr;
    const bool ok = sqlite3_prepare_v2(impl->db.p, "SELECT key, value FROM meta", -1, &s, nullptr) == SQLITE_OK;
    const Stmt guard(s);
    int rc = SQLITE_ERROR;
    if (ok)
      while ((rc = sqlite3_step(s)) == SQLITE_ROW) meta[column_text(s, 0)] = column_text(s, 1);
    if (!ok || rc != SQLITE_DONE)
      impl->fail("not a sasmc results store (SQLite: " + std::string(sqlite3_errmsg(impl->db.p)) + ")",
                 "a results store written by sasmc");
  }
  if (meta["format"] != kFormat)
    impl->fail("not a sasmc results store (meta.format = " + in_quotes(meta["format"]) + ")",
               "a results store written by sasmc");
  if (meta["schema_version"] != kSchemaVersion && meta["schema_version"] != "1")
    impl->fail("schema version " + in_quotes(meta["schema_version"]),
               "schema version " + std::string(kSchemaVersion) + " (a store written by this sasmc version)");
  impl->base_path = meta["base_path"];
  impl->base_text = meta["base_text"];
  impl->math_path = meta["math_path"];
  impl->configure();
  impl->load_run();
  return ResultStore(std::move(impl));
}

RunInfo ResultStore::run_info() const { return live(impl_).read_run_info(); }

std::vector<long> ResultStore::completed_samples() const {
  const Impl& s = live(impl_);
  const std::string what = "reading the completed samples";
  const Stmt st = s.prepare("SELECT idx FROM samples ORDER BY idx", what);
  std::vector<long> v;
  while (s.step(st.get(), what)) v.push_back(static_cast<long>(sqlite3_column_int64(st.get(), 0)));
  return v;
}

namespace {

// Non-throwing binds for the hot path of write_batch: the message is built only on a failure.
bool bind_int(sqlite3_stmt* s, int i, long v) {
  return sqlite3_bind_int64(s, i, static_cast<sqlite3_int64>(v)) == SQLITE_OK;
}
bool bind_text(sqlite3_stmt* s, int i, const std::string& v) {
  return sqlite3_bind_text64(s, i, v.data(), v.size(), SQLITE_STATIC, SQLITE_UTF8) == SQLITE_OK;
}
bool bind_real(sqlite3_stmt* s, int i, double v) {
  return (std::isnan(v) ? sqlite3_bind_null(s, i) : sqlite3_bind_double(s, i, v)) == SQLITE_OK;
}
bool done(sqlite3_stmt* s) { return sqlite3_step(s) == SQLITE_DONE; }

std::string result_name(const ResultRow& r) {
  return "result (sample " + std::to_string(r.sample) + ", " + in_quotes(r.controller) + ")";
}

}  // namespace

void ResultStore::write_batch(const std::vector<SampleRow>& samples, const std::vector<ResultRow>& results) {
  Impl& s = live(impl_);
  if (samples.empty() && results.empty()) return;
  auto in_store = [&] { return "results store " + in_quotes(s.path); };

  // Everything that can be checked without the file, before the transaction.
  std::unordered_set<long> batch;
  batch.reserve(samples.size());
  for (const auto& r : samples) {
    if (r.index < 0 || r.index >= s.n_samples)
      throw InputError("sample", std::to_string(r.index),
                       "an index in [0, " + std::to_string(s.n_samples) + ") (" + in_store() + ")");
    if (r.index % s.shard_count != s.shard_index)
      throw InputError("sample", std::to_string(r.index),
                       "a sample of shard " + std::to_string(s.shard_index) + "/" + std::to_string(s.shard_count) +
                           " (index mod " + std::to_string(s.shard_count) + " = " + std::to_string(s.shard_index) +
                           ", " + in_store() + ")");
    if (!batch.insert(r.index).second)
      throw InputError("sample", std::to_string(r.index), "each sample once in a batch (" + in_store() + ")");
    if (r.params.size() != s.parameters.size())
      throw InputError("sample " + std::to_string(r.index) + " params", std::to_string(r.params.size()) + " values",
                       std::to_string(s.parameters.size()) + ", one per parameter (" + join(s.parameters) + ")");
  }
  std::set<std::pair<long, std::string>> keys;
  for (const auto& r : results) {
    if (std::find(s.controllers.begin(), s.controllers.end(), r.controller) == s.controllers.end())
      throw InputError(result_name(r) + " controller", in_quotes(r.controller),
                       "one of the run's controllers (" + join(s.controllers) + ")");
    if (!one_of(r.status, {"ok", "diverged", "failed", "failed_limit"}))
      throw InputError(result_name(r) + " status", in_quotes(r.status), "ok, diverged, failed or failed_limit");
    if (!keys.emplace(r.sample, r.controller).second)
      throw InputError(result_name(r), "listed twice", "one result per (sample, controller) in a batch");
    for (std::size_t i = 0; i < r.metrics.size(); ++i)
      for (std::size_t k = 0; k < i; ++k)
        if (r.metrics[i].first == r.metrics[k].first)
          throw InputError(result_name(r) + " metric", in_quotes(r.metrics[i].first), "each metric once");
  }

  s.prepare_writes();
  Impl::Txn t(s, "BEGIN IMMEDIATE");
  for (const auto& r : samples) {
    if (s.sample_present(r.index))
      throw InputError("sample", std::to_string(r.index), "a sample not yet in " + in_store());
    bool ok;
    {
      const Use u(s.ins_sample);
      ok = bind_int(*u, 1, r.index) && done(*u);
    }
    for (std::size_t i = 0; ok && i < r.params.size(); ++i) {
      const Use u(s.ins_param);
      ok = bind_int(*u, 1, r.index) && bind_int(*u, 2, static_cast<long>(i)) && bind_real(*u, 3, r.params[i]) &&
           done(*u);
    }
    if (!ok) s.fail_sqlite("writing sample " + std::to_string(r.index));
  }
  for (const auto& r : results) {
    if (!batch.count(r.sample) && !s.sample_present(r.sample))
      throw InputError("result sample", std::to_string(r.sample),
                       "a sample of the same batch or already in " + in_store());
    bool ok;
    {
      const Use u(s.ins_result);
      ok = bind_int(*u, 1, r.sample) && bind_text(*u, 2, r.controller) && bind_text(*u, 3, r.status) &&
           bind_real(*u, 4, r.t_end) && bind_text(*u, 5, r.reason) && done(*u);
    }
    for (std::size_t i = 0; ok && i < r.metrics.size(); ++i) {
      const Use u(s.ins_metric);
      ok = bind_int(*u, 1, r.sample) && bind_text(*u, 2, r.controller) && bind_text(*u, 3, r.metrics[i].first) &&
           bind_int(*u, 4, static_cast<long>(i)) && bind_real(*u, 5, r.metrics[i].second) && done(*u);
    }
    if (!ok) s.fail_sqlite("writing " + result_name(r));
  }
  t.commit();
}

void ResultStore::set_status(const std::string& status) {
  Impl& s = live(impl_);
  if (!one_of(status, {"running", "complete", "interrupted"}))
    throw InputError("run status", in_quotes(status), "running, complete or interrupted (results store " +
                                                       in_quotes(s.path) + ")");
  const std::string what = "setting the run status";
  const Stmt st = s.prepare(status == "complete" ? "UPDATE run SET status = ?1, finished_at = ?2 WHERE id = 1"
                                                 : "UPDATE run SET status = ?1 WHERE id = 1",
                            what);
  const std::string finished = now_utc();
  s.bind(st.get(), 1, status, what);
  if (status == "complete") s.bind(st.get(), 2, finished, what);
  s.run(st.get(), what);
}

void ResultStore::write_estimate_points(const std::vector<EstimatePoint>& points) {
  Impl& s = live(impl_);
  const std::string what = "writing the estimator's points";
  s.exec("CREATE TABLE IF NOT EXISTS estimate_points (sample INTEGER PRIMARY KEY REFERENCES samples (idx), "
         "stage INTEGER NOT NULL, weight REAL NOT NULL, y REAL)",
         what);
  s.exec("BEGIN IMMEDIATE", what);
  try {
    const Stmt st = s.prepare("INSERT OR REPLACE INTO estimate_points (sample, stage, weight, y) VALUES (?1, ?2, ?3, ?4)", what);
    for (const auto& p : points) {
      sqlite3_reset(st.get());
      s.bind(st.get(), 1, p.sample, what);
      s.bind(st.get(), 2, static_cast<long>(p.stage), what);
      s.bind(st.get(), 3, p.weight, what);
      s.bind(st.get(), 4, p.y, what);
      s.run(st.get(), what);
    }
    s.exec("COMMIT", what);
  } catch (...) {
    sqlite3_exec(s.db.p, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<ResultStore::EstimatePoint> ResultStore::estimate_points() const {
  Impl& s = live(impl_);
  const std::string what = "reading the estimator's points";
  std::vector<EstimatePoint> out;
  {
    const Stmt t = s.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'estimate_points'", what);
    if (!s.step(t.get(), what) || sqlite3_column_int64(t.get(), 0) == 0) return out;
  }
  const Stmt st = s.prepare("SELECT sample, stage, weight, y FROM estimate_points ORDER BY sample", what);
  while (s.step(st.get(), what)) {
    EstimatePoint p;
    p.sample = static_cast<long>(sqlite3_column_int64(st.get(), 0));
    p.stage = static_cast<int>(sqlite3_column_int64(st.get(), 1));
    p.weight = sqlite3_column_double(st.get(), 2);
    p.y = sqlite3_column_type(st.get(), 3) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                           : sqlite3_column_double(st.get(), 3);
    out.push_back(p);
  }
  return out;
}

void ResultStore::set_meta(const std::string& key, const std::string& value) {
  Impl& s = live(impl_);
  const std::string what = "writing meta." + key;
  const Stmt st = s.prepare("INSERT OR REPLACE INTO meta (key, value) VALUES (?1, ?2)", what);
  s.bind(st.get(), 1, key, what);
  s.bind(st.get(), 2, value, what);
  s.run(st.get(), what);
}

std::string ResultStore::meta(const std::string& key) const {
  Impl& s = live(impl_);
  const std::string what = "reading meta." + key;
  const Stmt st = s.prepare("SELECT value FROM meta WHERE key = ?1", what);
  s.bind(st.get(), 1, key, what);
  if (!s.step(st.get(), what)) return {};
  const auto* t = sqlite3_column_text(st.get(), 0);
  return t ? reinterpret_cast<const char*>(t) : "";
}

void ResultStore::append_store(const std::string& path) {
  Impl& s = live(impl_);
  const std::string what = "copying the samples of " + in_quotes(path);
  {
    const Stmt a = s.prepare("ATTACH DATABASE ?1 AS src", what);
    s.bind(a.get(), 1, path, what);
    s.run(a.get(), what);
  }
  struct Detach {
    Impl& s;
    ~Detach() { sqlite3_exec(s.db.p, "DETACH DATABASE src", nullptr, nullptr, nullptr); }
  } detach{s};
  {
    // Column for column: the value columns have no affinity, so each value is copied as stored.
    Impl::Txn t(s, "BEGIN IMMEDIATE");
    s.exec("INSERT INTO main.samples (idx) SELECT idx FROM src.samples ORDER BY idx", what);
    s.exec("INSERT INTO main.sample_params (sample, param, value) "
           "SELECT sample, param, value FROM src.sample_params ORDER BY sample, param",
           what);
    s.exec("INSERT INTO main.results (sample, controller, status, t_end, reason) "
           "SELECT sample, controller, status, t_end, reason FROM src.results ORDER BY sample, controller",
           what);
    s.exec("INSERT INTO main.metrics (sample, controller, name, ord, value) "
           "SELECT sample, controller, name, ord, value FROM src.metrics ORDER BY sample, controller, name",
           what);
    t.commit();
  }
}

std::vector<SampleRow> ResultStore::samples() const { return live(impl_).read_samples(); }

std::vector<ResultRow> ResultStore::results() const {
  Impl& s = live(impl_);
  Impl::Txn t(s, "BEGIN");  // one snapshot for the two queries
  auto rows = s.read_results();
  t.commit();
  return rows;
}

namespace {

// The sample row of a result (both sorted by sample).
const SampleRow* find_sample(const std::vector<SampleRow>& samples, long idx) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), idx,
                                   [](const SampleRow& r, long i) { return r.index < i; });
  return it != samples.end() && it->index == idx ? &*it : nullptr;
}

}  // namespace

void ResultStore::export_csv(const std::string& path) const {
  const auto snap = live(impl_).snapshot();
  std::set<std::string> metric_names;
  for (const auto& r : snap.results)
    for (const auto& m : r.metrics) metric_names.insert(m.first);

  std::string out = "sample";
  for (const auto& p : snap.info.parameters) out += "," + csv_field(p);
  out += ",controller,status,t_end,reason";
  for (const auto& m : metric_names) out += "," + csv_field(m);
  out += "\n";
  for (const auto& r : snap.results) {
    out += std::to_string(r.sample);
    const SampleRow* sr = find_sample(snap.samples, r.sample);
    for (std::size_t i = 0; i < snap.info.parameters.size(); ++i)
      out += "," + (sr && i < sr->params.size() ? format_number(sr->params[i]) : std::string());
    out += "," + csv_field(r.controller) + "," + csv_field(r.status) + "," + format_number(r.t_end) + "," +
           csv_field(r.reason);
    for (const auto& name : metric_names) {
      out += ",";
      for (const auto& m : r.metrics)
        if (m.first == name) out += format_number(m.second);
    }
    out += "\n";
  }
  write_file(path, "CSV export", out);
}

void ResultStore::export_json(const std::string& path) const {
  using nlohmann::json;
  const auto snap = live(impl_).snapshot();
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const RunInfo& info = snap.info;
  json j = json::object();
  j["run"] = {{"sweep_text", info.sweep_text},   {"sweep_hash", info.sweep_hash},
              {"base_path", info.base_path},     {"base_text", info.base_text},
              {"seed", info.seed},               {"sasmc_version", info.sasmc_version},
              {"n_samples", info.n_samples},     {"controllers", info.controllers},
              {"parameters", info.parameters},   {"started_at", info.started_at},
              {"finished_at", info.finished_at}, {"status", info.status},
              {"math_path", info.math_path}};
  json rows = json::array();
  for (const auto& r : snap.results) {
    json params = json::object();
    if (const SampleRow* sr = find_sample(snap.samples, r.sample))
      for (std::size_t i = 0; i < info.parameters.size() && i < sr->params.size(); ++i)
        params[info.parameters[i]] = num(sr->params[i]);
    json metrics = json::object();
    for (const auto& [name, v] : r.metrics) metrics[name] = num(v);
    rows.push_back({{"sample", r.sample}, {"params", std::move(params)}, {"controller", r.controller},
                    {"status", r.status}, {"t_end", num(r.t_end)},      {"reason", r.reason},
                    {"metrics", std::move(metrics)}});
  }
  j["rows"] = std::move(rows);
  // Invalid UTF-8 in a text (the sweep file, a reason) is replaced rather than thrown on.
  write_file(path, "JSON export", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

std::string digest_hex(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, hash_name(text));
  return buf;
}

}  // namespace sasmc
