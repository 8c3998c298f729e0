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
// Crash safety. WAL journal while written, synchronous = NORMAL: a committed transaction survives the writer's
// death (kill -9); a power loss may lose the last transactions but never leaves part of one.
// write_batch is one BEGIN IMMEDIATE … COMMIT, so the file holds whole batches only.
#include "store_impl.hpp"

namespace sasmc {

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
  WriterLock lock = WriterLock::acquire(path);
  if (std::filesystem::exists(path, ec)) throw exists_error(EEXIST);
  const std::string tmp = path + ".creating-" + std::to_string(::getpid());
  auto remove_tmp = [&] {
    for (const char* ext : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(tmp + ext, ec);
  };
  remove_tmp();
  auto impl = std::make_unique<Impl>();
  impl->path = path;  // for messages
  impl->writable = true;
  try {
    std::map<std::string, std::string> no_meta;
    const int rc = impl->connect(file_uri(tmp, ""), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, no_meta);
    if (rc != SQLITE_OK && rc != SQLITE_ERROR)  // SQLITE_ERROR: no meta table yet, as it should be
      impl->fail_sqlite("creating " + in_quotes(tmp));
    impl->configure_writer();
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
    impl.reset();  // closed: the WAL is checkpointed into the file and removed, rollback journal mode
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
  return open_store(path, std::move(lock));
}

namespace {

// The WAL-index cannot be opened or made (a folder without write permission and no usable -shm).
bool cannot_open_wal_index(int rc) {
  return (rc & 0xff) == SQLITE_CANTOPEN || rc == SQLITE_READONLY_CANTINIT || rc == SQLITE_READONLY_CANTLOCK;
}

bool exists_beside(const std::string& p) {
  std::error_code ec;
  return std::filesystem::exists(std::filesystem::symlink_status(p, ec));
}

// How a reader opens the store at `path`, steps 1, 2 and 4 of store.hpp: the URI query.
std::string read_query(const std::string& path) {
  const bool immutable = header_says_wal(path) && WriterLock::holder(path).empty() && !exists_beside(path + "-wal") &&
                         !exists_beside(path + "-shm");
  return immutable ? "mode=ro&immutable=1" : "mode=ro";
}

// Step 3 of store.hpp: whether a read that could not open the WAL-index may read the file alone;
// InputError when a non-empty -wal holds transactions that would be missed.
void check_immutable_fallback(const std::string& path) {
  std::error_code ec;
  const auto wal = std::filesystem::file_size(path + "-wal", ec);
  if (!ec && wal > 0)
    throw InputError(store_field(path),
                     "a write-ahead log " + in_quotes(path + "-wal") + " of " + std::to_string(wal) +
                         " bytes that cannot be read (the folder is not writable and " + in_quotes(path + "-shm") +
                         " is missing or unusable)",
                     "a store closed by its writer, or its folder writable (copy the store with its -wal somewhere writable)");
}

}  // namespace

ResultStore ResultStore::open_store(const std::string& path, WriterLock lock) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st))
    throw InputError(store_field(path), "missing (no such file)", "an existing sasmc results store");
  if (!std::filesystem::is_regular_file(st))
    throw InputError(store_field(path), "not a regular file", "a sasmc results store file");

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->writable = lock.held();
  impl->lock = std::move(lock);
  // Identify the file before changing anything in it (a writer's WAL switch below would convert any
  // SQLite database).
  std::map<std::string, std::string> meta;
  int rc;
  if (impl->writable) {
    rc = impl->connect(file_uri(path, ""), SQLITE_OPEN_READWRITE, meta);
  } else {
    const std::string query = read_query(path);
    rc = impl->connect(file_uri(path, query), SQLITE_OPEN_READONLY, meta);
    if (query == "mode=ro" && cannot_open_wal_index(rc)) {
      check_immutable_fallback(path);
      meta.clear();
      rc = impl->connect(file_uri(path, "mode=ro&immutable=1"), SQLITE_OPEN_READONLY, meta);
    }
  }
  if (rc != SQLITE_OK) {
    if (!impl->db.p) impl->fail_sqlite("opening");
    if ((rc & 0xff) == SQLITE_CORRUPT) impl->fail_damaged();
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
  if (impl->writable) impl->configure_writer();
  impl->load_run();
  return ResultStore(std::move(impl));
}

ResultStore ResultStore::open(const std::string& path) { return open_store(path, WriterLock()); }

ResultStore ResultStore::open_for_writing(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))  // before the lock, which would leave its file beside nothing
    throw InputError(store_field(path), "missing (no such file)", "an existing sasmc results store");
  return open_store(path, WriterLock::acquire(path));
}

std::string ResultStore::writer(const std::string& path) { return WriterLock::holder(path); }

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

void ResultStore::write_batch(const std::vector<SampleRow>& samples, const std::vector<ResultRow>& results,
                              const std::vector<EstimatePoint>& points) {
  Impl& s = live(impl_);
  s.require_writable();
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
  if (!points.empty()) {
    const std::string what = "writing the estimator's points";
    s.exec("CREATE TABLE IF NOT EXISTS estimate_points (sample INTEGER PRIMARY KEY REFERENCES samples (idx), "
           "stage INTEGER NOT NULL, weight REAL NOT NULL, y REAL)",
           what);
    const Stmt st = s.prepare("INSERT INTO estimate_points (sample, stage, weight, y) VALUES (?1, ?2, ?3, ?4)", what);
    for (const auto& p : points) {
      sqlite3_reset(st.get());
      s.bind(st.get(), 1, p.sample, what);
      s.bind(st.get(), 2, static_cast<long>(p.stage), what);
      s.bind(st.get(), 3, p.weight, what);
      s.bind(st.get(), 4, p.y, what);
      s.run(st.get(), what);
    }
  }
  t.commit();
}

void ResultStore::set_status(const std::string& status) {
  Impl& s = live(impl_);
  s.require_writable();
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
  s.require_writable();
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
  s.require_writable();
  const std::string what = "copying the samples of " + in_quotes(path);
  // Read-only, as open() reads a store (store.hpp).
  auto attach = [&](const std::string& query) {
    const Stmt a = s.prepare("ATTACH DATABASE ?1 AS src", what);
    const std::string uri = file_uri(path, query);  // bound SQLITE_STATIC: it lives until the step
    s.bind(a.get(), 1, uri, what);
    return sqlite3_step(a.get()) == SQLITE_DONE ? SQLITE_OK : sqlite3_extended_errcode(s.db.p);
  };
  const std::string query = read_query(path);
  int rc = attach(query);
  if (query == "mode=ro" && cannot_open_wal_index(rc)) {
    check_immutable_fallback(path);
    rc = attach("mode=ro&immutable=1");
  }
  if (rc != SQLITE_OK) s.fail_sqlite(what);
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

}  // namespace sasmc
