// Internal to analysis/src/sweep/: the results store's SQLite handles, its schema and ResultStore::Impl,
// shared by store.cpp (creating, opening, writing, reading) and store_export.cpp (CSV, JSON).
#pragma once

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


namespace sasmc::store_detail {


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

inline std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

inline std::string store_field(const std::string& path) { return "results store " + in_quotes(path); }

inline std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

inline bool one_of(const std::string& s, std::initializer_list<const char*> allowed) {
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

inline double column_double(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                  : sqlite3_column_double(s, i);
}

inline std::string column_text(sqlite3_stmt* s, int i) {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

}  // namespace sasmc::store_detail

namespace sasmc {

using namespace store_detail;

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


}  // namespace sasmc
