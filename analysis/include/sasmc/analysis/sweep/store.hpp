// The results store of a sweep: one SQLite file (libsqlite3), batched transactions.
// Tables (see the schema in store.cpp):
//   run      the one run: sweep file text and hash, seed, sasmc version, start/end, status,
//            total samples, controllers and parameter names
//   samples  (sample index, parameter values)
//   results  (sample, controller, status ok/diverged/failed, t_end, reason)
//   metrics  (sample, controller, metric name, value)
// A batch (samples with all their results and metrics) is committed in one transaction, so after
// a crash or kill -9 at any moment the file holds whole samples only; completed_samples() tells a
// resumed run what to skip.
//
// Writers and readers. A store is written by one process at a time: create() and
// open_for_writing() take the writer lock, an OFD lock (fcntl F_OFD_SETLK) on the side file
// PATH.lock that holds the writer's "pid P on host H since T", kept for the life of the ResultStore
// and released by the kernel when the process ends, also by kill -9. A second writer (another
// process, or another ResultStore in this one) is refused at once with an InputError naming the
// holder. While a writer has it open the store is in WAL mode (journal PATH-wal, WAL-index
// PATH-shm), so readers and the writer do not block each other; the writer leaves it in rollback
// (DELETE) journal mode when it closes, so that reading a finished store needs no file beside it.
//
// Reading. open() is read-only: SQLITE_OPEN_READONLY, no journal-mode switch, no write ever, and
// SQLite's settings for files from elsewhere (https://www.sqlite.org/security.html: defensive
// mode, trusted_schema off, cell_size_check on, mmap_size 0, no views or triggers). The file's
// header says which way it is read, in this order:
//   1. rollback journal mode (what a writer leaves): URI mode=ro; nothing is created beside it.
//   2. WAL mode with a writer holding PATH.lock, or with PATH-wal or PATH-shm present (a sweep
//      writing it, or one that was killed): mode=ro through the WAL, as SQLite reads it, seeing
//      every committed transaction; in a writable folder the reader may create the -shm (SQLite
//      needs it).
//   3. If (2) cannot open the WAL-index (SQLITE_CANTOPEN, SQLITE_READONLY_CANTINIT/CANTLOCK: a
//      folder without write permission and no usable -shm, e.g. read-only media): immutable=1,
//      reading the file alone; refused (InputError) when a non-empty PATH-wal holds transactions
//      that the file lacks, since they could not be read.
//   4. WAL mode, no writer, no -wal or -shm (a finished store of an older sasmc): immutable=1, so
//      that no -wal/-shm is left beside it. A writer starting during such a read is not seen
//      (its transactions stay in its WAL until it closes).
// Counts read from a store (n_samples, ...) are checked before anything is sized by them.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sasmc {

namespace store_detail {
class WriterLock;
}

struct RunInfo {
  std::string sweep_text;        // the sweep file, verbatim
  std::string sweep_hash;        // hex digest of sweep_text and base_text (sweep_hash(Sweep), sweep.hpp)
  // The base scenario, verbatim, and where the sweep file named it (meta keys base_path and
  // base_text; empty in older stores, which lack them). base_hash: digest_hex(base_text), or empty.
  std::string base_path, base_text, base_hash;
  std::uint64_t seed = 0;
  std::string sasmc_version;
  long n_samples = 0;            // total samples of the sweep
  std::vector<std::string> controllers;  // in sweep order
  std::vector<std::string> parameters;   // varied parameter names, in sweep order
  // The share of the sweep this store holds (sasmc sweep --shard i/N, or one MPI rank's store):
  // the samples k with k mod shard_count == shard_index; 0/1 is the whole sweep. Kept in the meta
  // table (key "shard", "i/N"); a store without the key holds the whole sweep.
  long shard_index = 0, shard_count = 1;
  // What decides the last bits of the rows: the math library path of the runs, e.g.
  // "SLEEF 3.5.1 finz u10 with FMA, -ffp-contract=off; generic loop: glibc libm" (meta key
  // math_path; empty in stores written before it). Stores that differ in it may differ in the last
  // bits of a row; merge and compare say so.
  std::string math_path;
  // Filled by the store:
  std::string started_at, finished_at;   // ISO 8601 UTC
  std::string status;                    // "running", "complete", "interrupted"
};

struct SampleRow {
  long index = 0;
  std::vector<double> params;    // one value per RunInfo::parameters entry
};

struct ResultRow {
  long sample = 0;
  std::string controller;
  std::string status;            // "ok", "diverged", "failed"
  double t_end = 0.0;
  std::string reason;
  std::vector<std::pair<std::string, double>> metrics;  // NaN stored as NULL
};

// A store read column by column for statistics (summary, report, compare: sweep_table.hpp), in one
// snapshot and one pass over each table, keeping no text per row: 8 bytes per value, so a store of
// 1e6 samples x 13 metrics reads into about 13 x 8 MB.
struct StoreColumns {
  std::vector<long> sample;                // the samples table, sorted
  std::vector<std::vector<double>> param;  // param[j][k]: parameter j (RunInfo::parameters) of sample[k]
  static constexpr const char* kStatus[] = {"ok", "diverged", "failed", "failed_limit"};
  struct Controller {
    std::vector<long> sample;                 // its runs' samples, sorted
    std::vector<unsigned char> status;        // per run, an index into kStatus
    std::vector<std::string> metric_names;    // in the order first met
    std::vector<std::vector<double>> metric;  // metric[m][k]: metric_names[m] of run k (NaN: NULL or absent)
  };
  std::vector<Controller> controllers;  // in RunInfo::controllers order
  std::vector<std::string> left_out;    // the metric names `keep` left out
};

class ResultStore {
 public:
  // A new store, open for writing (it holds the writer lock); throws InputError naming the path if
  // it exists, cannot be created or another writer holds its lock.
  static ResultStore create(const std::string& path, const RunInfo& info);
  // An existing store, read-only (summary, report, compare, export, merge's inputs, sasmc sample,
  // Python's Store): never changed (see above); the writing members throw InputError. Throws
  // InputError naming the path if it is missing or not a sasmc store.
  static ResultStore open(const std::string& path);
  // An existing store to add to (sweep --resume, estimate --resume): takes the writer lock (an
  // InputError naming the holder when another writer has it) and puts the store in WAL mode.
  static ResultStore open_for_writing(const std::string& path);
  // Who holds the writer lock of the store at `path` ("pid P on host H since T"), or "" when no
  // writer has it. Takes no lock.
  static std::string writer(const std::string& path);

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  RunInfo run_info() const;
  std::vector<long> completed_samples() const;  // sorted
  // One transaction: the samples and all their results and metrics. A sample already present is
  // an error (InputError naming the sample).
  // `points` (sasmc estimate, below): the estimator's records of those samples, in the same transaction.
  struct EstimatePoint;
  void write_batch(const std::vector<SampleRow>& samples, const std::vector<ResultRow>& results,
                   const std::vector<EstimatePoint>& points = {});
  void set_status(const std::string& status);  // also sets finished_at for "complete"
  // Copies every sample of the store at `path` (with its parameters, results and metrics, value
  // for value: the doubles keep their bits) into this one, in one transaction (sasmc merge). The
  // caller has checked that the two stores are of the same sweep and share no sample; a sample
  // present in both fails the transaction, which then leaves this store unchanged.
  void append_store(const std::string& path);

  std::vector<SampleRow> samples() const;       // by index

  // Rare-event estimates (sasmc estimate): per point (a sample of the store) its stage of
  // the estimator (subset level, cross-entropy iteration; 0 for plain Monte Carlo), its importance
  // weight (1 but for cross-entropy) and its performance y (failure: y >= 1); in a table of their own
  // (estimate_points), written with the points' batch (write_batch). And the estimate itself, as a JSON text
  // (meta key "estimate"). Tables are created on first use, so sweep stores are unchanged.
  struct EstimatePoint {
    long sample = 0;
    int stage = 0;
    double weight = 1.0, y = 0.0;
  };
  std::vector<EstimatePoint> estimate_points() const;  // by sample
  void set_meta(const std::string& key, const std::string& value);
  std::string meta(const std::string& key) const;      // "" when absent
  std::vector<ResultRow> results() const;       // by (sample, controller order of RunInfo)
  // The samples, results and metrics as columns (StoreColumns), with the checks results() makes
  // (sample range, statuses, a metric without its result); rows of a controller the store does not
  // list are left out, as results() leaves them. With `keep`, only the metrics it keeps (by name).
  StoreColumns columns(const std::function<bool(const std::string&)>& keep = {}) const;

  // Exports: CSV with one row per (sample, controller): sample, the parameters, controller,
  // status, t_end, reason, then one column per metric name (sorted); JSON {run: {...},
  // rows: [{sample, params: {name: value}, controller, status, t_end, reason, metrics: {...}}]}.
  void export_csv(const std::string& path) const;
  void export_json(const std::string& path) const;

 private:
  struct Impl;
  explicit ResultStore(std::unique_ptr<Impl> impl);
  // Read-only without the lock, for writing with it.
  static ResultStore open_store(const std::string& path, store_detail::WriterLock lock);
  std::unique_ptr<Impl> impl_;
};

// Hex SHA-256 would need a crypto library; a 64-bit FNV-1a/SplitMix digest is enough to tell sweep
// files apart (it is not a security property). 16 hex digits.
std::string digest_hex(const std::string& text);

}  // namespace sasmc
