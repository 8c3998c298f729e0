// Internal to analysis/src/sweep/: the results store's SQLite handles, its schema and ResultStore::Impl,
// shared by store.cpp (creating, opening, writing, reading) and store_export.cpp (CSV, JSON).
#pragma once

#include "sasmc/analysis/sweep/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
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

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"


namespace sasmc::store_detail {


constexpr const char* kFormat = "sasmc results store";
// 2: results.status may be 'failed_limit' ([limits]). Version 1 stores open as well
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

// file: URI of a path (https://www.sqlite.org/uri.html): absolute, every byte but the unreserved
// ones and '/' percent-encoded, so that '?', '#', '%' or spaces in a name stay part of the name.
inline std::string file_uri(const std::string& path, const std::string& query) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).string();
  if (ec) abs = path;
  std::string u = "file://";
  for (const unsigned char c : abs) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      u += static_cast<char>(c);
    } else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      u += b;
    }
  }
  return query.empty() ? u : u + "?" + query;
}

// The writer lock of a store (store.hpp): an OFD write lock on PATH.lock, whose text names the
// holder. OFD locks belong to the open file description, so they are not dropped when some other
// descriptor of the file is closed (as POSIX locks are, which SQLite uses on the database file),
// a second description in the same process conflicts as another process's does, and the kernel
// releases them when the holder dies. The holder removes PATH.lock when it closes; a taker checks
// that the file it locked is still the one at PATH.lock, so it never holds a removed file.
class WriterLock {
 public:
  WriterLock() = default;
  WriterLock(WriterLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}
  WriterLock& operator=(WriterLock&& o) noexcept {
    if (this != &o) {
      release();
      fd_ = std::exchange(o.fd_, -1);
      path_ = std::move(o.path_);
    }
    return *this;
  }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  ~WriterLock() { release(); }

  static std::string lock_path(const std::string& db) { return db + ".lock"; }
  bool held() const noexcept { return fd_ >= 0; }

  static WriterLock acquire(const std::string& db) {
    const std::string lp = lock_path(db);
    for (int attempt = 0; attempt < 100; ++attempt) {
      const int fd = ::open(lp.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
      if (fd < 0) {
        const int e = errno;
        throw InputError(store_field(db), "cannot create its lock file " + in_quotes(lp) + ": " + std::strerror(e),
                         "a results store in a folder this process can write (a writer holds " + lp + ")");
      }
      struct flock fl {};
      fl.l_type = F_WRLCK;
      fl.l_whence = SEEK_SET;
      if (::fcntl(fd, F_OFD_SETLK, &fl) != 0) {
        const int e = errno;
        const std::string who = holder_text(fd);
        ::close(fd);
        if (e == EAGAIN || e == EACCES)
          throw InputError("results store", in_quotes(db),
                           "a results store no other process is writing (held by " + who +
                               "; the lock is released when that process ends)");
        throw InputError(store_field(db), "locking " + in_quotes(lp) + " failed: " + std::strerror(e),
                         "a file system with fcntl (OFD) locks");
      }
      struct stat a {}, b {};
      if (::fstat(fd, &a) == 0 && ::stat(lp.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
        char host[256] = "?";
        ::gethostname(host, sizeof host - 1);
        const std::string text = "pid " + std::to_string(::getpid()) + " on host " + host + " since " + now_utc() + "\n";
        if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
          const int e = errno;
          ::close(fd);
          throw InputError(store_field(db), "writing its lock file " + in_quotes(lp) + " failed: " + std::strerror(e),
                           "a folder this process can write");
        }
        WriterLock l;
        l.fd_ = fd;
        l.path_ = lp;
        return l;
      }
      ::close(fd);  // the holder removed it between our open and our lock: take the new one
    }
    throw InputError(store_field(db), "its lock file " + in_quotes(lp) + " replaced again and again",
                     "one writer at a time");
  }

  // The holder's text when a writer holds the lock of `db`, else "". Takes no lock (F_OFD_GETLK).
  static std::string holder(const std::string& db) {
    const int fd = ::open(lock_path(db).c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return {};
    struct flock fl {};
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    std::string who;
    if (::fcntl(fd, F_OFD_GETLK, &fl) != 0 || fl.l_type != F_UNLCK) who = holder_text(fd);
    ::close(fd);
    return who;
  }

 private:
  static std::string holder_text(int fd) {
    char buf[256];
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    std::string t;
    for (ssize_t i = 0; i < n; ++i)
      if (buf[i] == '\n') break;
      else t += std::isprint(static_cast<unsigned char>(buf[i])) ? buf[i] : '?';
    return t.empty() ? std::string("another process (that has not yet written its id)") : "process " + t;
  }
  void release() noexcept {
    if (fd_ < 0) return;
    ::unlink(path_.c_str());  // while still holding it: a taker of the old file sees it replaced
    ::close(fd_);
    fd_ = -1;
  }
  int fd_ = -1;
  std::string path_;
};

// Whether SQLite reads the file through a WAL: its header's read version (byte 19) is 2. Without
// SQLite; false for a file too short to be a database (SQLite names that problem when it reads it).
inline bool header_says_wal(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char h[20] = {};
  return f.read(h, sizeof h) && h[19] == 2;
}

}  // namespace sasmc::store_detail

namespace sasmc {

using namespace store_detail;

struct ResultStore::Impl {
  std::string path;
  WriterLock lock;  // held by a writer (create, open_for_writing); released after the database closes
  bool writable = false;
  Db db;  // declared before the statements: they are finalised first
  std::vector<std::string> controllers, parameters;
  long n_samples = 0;
  long shard_index = 0, shard_count = 1;
  std::string base_path, base_text;  // meta keys base_path, base_text (absent in older stores)
  std::string math_path;             // meta key math_path (absent in older stores)
  // Reused by every write_batch (prepared on the first one).
  Stmt has_sample, ins_sample, ins_param, ins_result, ins_metric;

  [[noreturn]] void fail(const std::string& problem, const std::string& expected) const {
    throw InputError(store_field(path), problem, expected);
  }
  // A store SQLite finds malformed (cut short, overwritten in part): the file is damaged, and what
  // can be done about it.
  [[noreturn]] void fail_damaged() const {
    fail("damaged: SQLite finds the database file malformed (cut short or overwritten in part; SQLite: " +
             in_quotes(db.p ? sqlite3_errmsg(db.p) : "malformed") + ")",
         "an intact results store. If " + path + "-wal lies beside it, copy both files together (SQLite recovers the "
         "last commits from the WAL when the store is next opened where it was written); or run the sweep again into a "
         "new store (an interrupted one continues with sasmc sweep FILE --db DB --resume, from an intact copy); or "
         "salvage its rows with: sqlite3 " + path + " .recover | sqlite3 recovered.db");
  }
  [[noreturn]] void fail_sqlite(const std::string& what) const {
    if (db.p && (sqlite3_errcode(db.p) & 0xff) == SQLITE_CORRUPT) fail_damaged();
    fail(what + " failed: SQLite error " + in_quotes(db.p ? sqlite3_errmsg(db.p) : "out of memory"),
         writable ? "a readable and writable sasmc results store" : "a readable sasmc results store");
  }
  void require_writable() const {
    if (!writable)
      fail("opened read-only (ResultStore::open)", "a store from ResultStore::create() or open_for_writing() to write to");
  }

  ~Impl() {
    if (!writable || !db.p) return;
    // Rollback journal mode for the closed store, so that reading it needs no -wal or -shm (store.hpp).
    // Not while a reader has it open: the switch needs the only connection, and waits for none.
    has_sample = Stmt();
    ins_sample = Stmt();
    ins_param = Stmt();
    ins_result = Stmt();
    ins_metric = Stmt();
    sqlite3_busy_timeout(db.p, 0);
    sqlite3_exec(db.p, "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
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

  // Opens `uri` and applies the settings for database files from elsewhere
  // (https://www.sqlite.org/security.html), then reads the meta table into `meta`: SQLITE_OK, or
  // the extended result code of the first step that failed (the caller decides what it means).
  int connect(const std::string& uri, int flags, std::map<std::string, std::string>& meta) {
    sqlite3_close_v2(std::exchange(db.p, nullptr));
    int rc = sqlite3_open_v2(uri.c_str(), &db.p, flags | SQLITE_OPEN_URI, nullptr);
    if (rc != SQLITE_OK) return db.p ? sqlite3_extended_errcode(db.p) : rc;
    sqlite3_extended_result_codes(db.p, 1);
    sqlite3_busy_timeout(db.p, 10000);
    for (const auto& [op, value] : {std::pair{SQLITE_DBCONFIG_DEFENSIVE, 1}, std::pair{SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0},
                                   std::pair{SQLITE_DBCONFIG_ENABLE_TRIGGER, 0}, std::pair{SQLITE_DBCONFIG_ENABLE_VIEW, 0}})
      if ((rc = sqlite3_db_config(db.p, op, value, nullptr)) != SQLITE_OK) return rc;
    for (const char* sql : {"PRAGMA trusted_schema = OFF", "PRAGMA cell_size_check = ON", "PRAGMA mmap_size = 0"})
      if ((rc = sqlite3_exec(db.p, sql, nullptr, nullptr, nullptr)) != SQLITE_OK) return sqlite3_extended_errcode(db.p);
    // The first read of the file: where the WAL-index is opened, and where a foreign file fails.
    sqlite3_stmt* s = nullptr;
    rc = sqlite3_prepare_v2(db.p, "SELECT key, value FROM meta", -1, &s, nullptr);
    const Stmt guard(s);
    if (rc != SQLITE_OK) return sqlite3_extended_errcode(db.p);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) meta[column_text(s, 0)] = column_text(s, 1);
    return rc == SQLITE_DONE ? SQLITE_OK : sqlite3_extended_errcode(db.p);
  }

  // A writer's connection: WAL (persistent in the file until the writer closes), NORMAL sync,
  // foreign keys, and a busy timeout so that a reader (summary while a sweep runs) and the writer
  // wait for each other instead of failing.
  void configure_writer() {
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
      const sqlite3_int64 n = sqlite3_column_int64(s.get(), 0);
      if (sqlite3_column_type(s.get(), 0) != SQLITE_INTEGER || n < 0 || n > std::numeric_limits<long>::max())
        fail("run.n_samples = " + column_text(s.get(), 0), "an integer >= 0");
      n_samples = static_cast<long>(n);
    }
    // Names in position order; the positions 0, 1, ... (samples' parameter values refer to them).
    auto names = [&](const char* table, bool need_one) {
      std::vector<std::string> v;
      const Stmt s = prepare((std::string("SELECT pos, name FROM ") + table + " ORDER BY pos").c_str(), what);
      while (step(s.get(), what)) {
        const std::string name = column_text(s.get(), 1);
        if (sqlite3_column_type(s.get(), 0) != SQLITE_INTEGER ||
            sqlite3_column_int64(s.get(), 0) != static_cast<sqlite3_int64>(v.size()))
          fail(std::string(table) + ".pos = " + column_text(s.get(), 0) + " of " + in_quotes(name),
               "positions 0, 1, 2, ... in order");
        if (name.empty() || std::find(v.begin(), v.end(), name) != v.end())
          fail(std::string(table) + ".name = " + in_quotes(name), "names that are non-empty and unique");
        v.push_back(name);
      }
      if (need_one && v.empty()) fail(std::string("no ") + table, "a sasmc results store with at least one controller");
      return v;
    };
    controllers = names("controllers", true);
    parameters = names("parameters", false);
    std::vector<std::string> shard;
    {
      const Stmt s = prepare("SELECT value FROM meta WHERE key = 'shard'", what);
      while (step(s.get(), what)) shard.push_back(column_text(s.get(), 0));
    }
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
    auto check_whole = [&] {
      if (!rows.empty() && rows.back().params.size() != parameters.size())
        fail("sample " + std::to_string(rows.back().index) + " with " + std::to_string(rows.back().params.size()) +
                 " parameter values",
             std::to_string(parameters.size()) + ", one per parameter (a consistent sasmc results store)");
    };
    while (step(s.get(), what)) {
      const sqlite3_int64 idx = sqlite3_column_int64(s.get(), 0);
      if (idx < 0 || idx >= n_samples)
        fail("sample " + column_text(s.get(), 0), "samples in [0, " + std::to_string(n_samples) + ") (run.n_samples)");
      if (rows.empty() || rows.back().index != idx) {
        check_whole();
        rows.push_back(SampleRow{static_cast<long>(idx), {}});
      }
      if (sqlite3_column_type(s.get(), 1) == SQLITE_NULL) continue;
      auto& params = rows.back().params;
      if (sqlite3_column_int64(s.get(), 1) != static_cast<sqlite3_int64>(params.size()) || params.size() >= parameters.size())
        fail("sample " + std::to_string(idx) + " value of parameter " + column_text(s.get(), 1),
             "one value for each of the " + std::to_string(parameters.size()) + " parameters (positions 0 to " +
                 std::to_string(static_cast<long>(parameters.size()) - 1) + ")");
      params.push_back(column_double(s.get(), 2));
    }
    check_whole();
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
        const sqlite3_int64 sample = sqlite3_column_int64(s.get(), 0);
        if (sample < 0 || sample >= n_samples)
          fail("result of sample " + column_text(s.get(), 0), "samples in [0, " + std::to_string(n_samples) + ") (run.n_samples)");
        r.sample = static_cast<long>(sample);
        r.controller = column_text(s.get(), 1);
        r.status = column_text(s.get(), 2);
        if (!one_of(r.status, {"ok", "diverged", "failed", "failed_limit"}))
          fail("result status " + in_quotes(r.status), "ok, diverged, failed or failed_limit");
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
    info.n_samples = n_samples;  // checked when the store was opened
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
