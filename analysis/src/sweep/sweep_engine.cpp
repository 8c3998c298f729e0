// The sweep engine (sweep.hpp): oneTBB-parallel over the samples of a block, then one store
// transaction per block in sample order, so the store's rows do not depend on the thread count;
// a resumed run skips the samples the store already holds.
#include <filesystem>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <ostream>

#include <gnu/libc-version.h>
#include <unistd.h>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/lanes.hpp"
#include "sasmc/proofs_checks/run_checks.hpp"

#ifndef SASMC_VERSION
#define SASMC_VERSION "unknown"
#endif

namespace sasmc {
namespace {

struct SampleOutcome {
  SampleRow sample;
  std::vector<ResultRow> results;
};

// check.<name>.{margin,tightness,verdict} for the selected checks that fit the law (sweep.hpp).
void add_check_metrics(const checks::CaseCheck& cc, const std::vector<std::string>& names,
                       std::vector<std::pair<std::string, double>>& m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : cc.checks) {
    if (r.structural || std::find(names.begin(), names.end(), r.name) == names.end()) continue;
    const double code = r.verdict == checks::Verdict::holds ? 0.0 : r.verdict == checks::Verdict::violated ? 1.0
                        : r.bound_failed()                   ? 3.0 : 2.0;
    m.emplace_back("check." + r.name + ".margin", r.evaluated() && std::isfinite(r.min_margin) ? r.min_margin : nan);
    m.emplace_back("check." + r.name + ".tightness", r.max_tightness);
    m.emplace_back("check." + r.name + ".verdict", code);
  }
}

// [limits]: an ok run above a limit is "failed_limit", its reason naming the indices.
void mark_limits(const Sweep& s, ResultRow& r) {
  if (r.status != "ok" || s.limits.empty()) return;
  const std::string why = limits_exceeded(s, r.metrics);
  if (why.empty()) return;
  r.status = "failed_limit";
  r.reason = "above its limit: " + why;
}

ResultRow failed_row(const Sweep& s, long i, const std::string& controller, const std::string& why) {
  ResultRow r;
  r.sample = i;
  r.controller = controller;
  r.status = "failed";
  r.t_end = 0.0;
  r.reason = why;
  for (const auto& k : index_names(s.base.model)) r.metrics.emplace_back(k, std::numeric_limits<double>::quiet_NaN());
  return r;
}

template <int KE>
ResultRow row_of(const Sweep& s, long i, const std::string& controller, const RunResult<2, 2, KE>& run) {
  ResultRow r;
  r.sample = i;
  r.controller = controller;
  r.status = run.status == RunStatus::ok ? "ok" : run.status == RunStatus::diverged ? "diverged" : "failed";
  r.t_end = run.t_end;
  r.reason = run.reason;
  for (const auto& [k, v] : flatten(run.indices)) r.metrics.emplace_back(k, v);
  mark_limits(s, r);
  return r;
}

// Which path the runs took (SweepReport): counts, and the generic path's reason of the lowest sample.
struct PathCount {
  std::atomic<long> lane{0}, generic{0};
  std::mutex m;
  long reason_sample = -1;
  std::string reason;
  void generic_because(long i, const std::string& why) {
    ++generic;
    std::lock_guard<std::mutex> lk(m);
    if (reason_sample < 0 || i < reason_sample) {
      reason_sample = i;
      reason = why;
    }
  }
};

// One sample through the theorem checks (sweep.checks): the checks' own loop, every controller.
void run_checked(const Sweep& s, const RunSetup& setup, long i, SampleOutcome& out) {
  const InertiaBounds kb = checks::true_inertia_bounds(setup);
  for (const auto& c : setup.cases) {
    ResultRow r;
    r.sample = i;
    r.controller = c.name;
    try {
      const auto cc = checks::check_case(setup, c, setup.options.mode, {}, kb);
      r.status = cc.status == RunStatus::ok ? "ok" : cc.status == RunStatus::diverged ? "diverged" : "failed";
      r.t_end = cc.t_end;
      r.reason = cc.run_reason;
      for (const auto& [k, v] : flatten(cc.indices)) r.metrics.emplace_back(k, v);
      mark_limits(s, r);
      add_check_metrics(cc, s.checks, r.metrics);
      out.results.push_back(std::move(r));
    } catch (const std::exception& e) {
      out.results.push_back(failed_row(s, i, c.name, e.what()));
    }
  }
}

// The samples idx[0..count) together: per controller, the runs the lanes cover go in
// batches of W lanes (runs of one batch key, in sample order), the others through the generic loop
// (run_case). A run's row does not depend on W or on the other samples of the chunk: each lane's
// bits are its own (sasmc/core/lanes.hpp), and which path a run takes depends on that run alone.
// `values` (count of them): the samples' parameter values instead of the design's (run_points).
// robot.model = "dfki": every run through the generic loop (the lanes and the checks cover the SCARA).
std::vector<SampleOutcome> run_chunk_dfki(const Sweep& s, const long* idx, int count, PathCount& pc,
                                          const std::vector<double>* values) {
  std::vector<SampleOutcome> out(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    auto& o = out[static_cast<std::size_t>(j)];
    o.sample.index = idx[j];
    o.sample.params = values ? values[j] : sample_point(s, idx[j]);
    std::optional<DfkiRunSetup> st;
    try {
      st = dfki_sample_setup(s, idx[j], o.sample.params);
    } catch (const std::exception& e) {
      for (const auto& name : s.controllers) o.results.push_back(failed_row(s, idx[j], name, std::string("inadmissible sample: ") + e.what()));
      continue;
    }
    for (const auto& c : st->cases) {
      pc.generic_because(idx[j], "robot.model = \"dfki\" (the lanes run the SCARA)");
      try {
        o.results.push_back(row_of(s, idx[j], c.name, run_dfki_case(*st, c, st->options)));
      } catch (const std::exception& e) {
        o.results.push_back(failed_row(s, idx[j], c.name, e.what()));
      }
    }
  }
  return out;
}

std::vector<SampleOutcome> run_chunk(const Sweep& s, const long* idx, int count, int W, PathCount& pc,
                                     const std::vector<double>* values = nullptr) {
  if (s.base.model == "dfki") return run_chunk_dfki(s, idx, count, pc, values);
  std::vector<SampleOutcome> out(static_cast<std::size_t>(count));
  std::vector<std::optional<RunSetup>> setups(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) {
    auto& o = out[static_cast<std::size_t>(j)];
    o.sample.index = idx[j];
    o.sample.params = values ? values[j] : sample_point(s, idx[j]);
    try {
      setups[static_cast<std::size_t>(j)] = sample_setup(s, idx[j], o.sample.params);
    } catch (const std::exception& e) {
      for (const auto& name : s.controllers) o.results.push_back(failed_row(s, idx[j], name, std::string("inadmissible sample: ") + e.what()));
      continue;
    }
    if (!s.checks.empty()) {
      run_checked(s, *setups[static_cast<std::size_t>(j)], idx[j], o);
      for (std::size_t c = 0; c < o.results.size(); ++c) pc.generic_because(idx[j], "the sweep's theorem checks (sweep.checks)");
      setups[static_cast<std::size_t>(j)].reset();  // done
      continue;
    }
    o.results.resize(setups[static_cast<std::size_t>(j)]->cases.size());
  }
  std::size_t n_cases = 0;
  for (const auto& st : setups)
    if (st) n_cases = std::max(n_cases, st->cases.size());
  struct Pending {
    int j;
    lanes::Job job;
    lanes::BatchKey key;
  };
  for (std::size_t ci = 0; ci < n_cases; ++ci) {
    std::vector<Pending> pend;
    for (int j = 0; j < count; ++j) {
      const auto& st = setups[static_cast<std::size_t>(j)];
      if (!st || ci >= st->cases.size()) continue;
      const RunCase& c = st->cases[ci];
      ResultRow& slot = out[static_cast<std::size_t>(j)].results[ci];
      const std::string why = lanes::unsupported(st->plant, c.controller, st->options);
      if (why.empty()) {
        const lanes::Job job{&st->plant, &c.controller, st->q0, st->q0_dot};
        try {
          lanes::validate(job, st->options);
          pend.push_back({j, job, lanes::batch_key(st->plant, c.controller, st->options)});
        } catch (const std::exception& e) {
          slot = failed_row(s, idx[j], c.name, e.what());
          ++pc.lane;
        }
        continue;
      }
      pc.generic_because(idx[j], why);
      try {
        slot = row_of(s, idx[j], c.name, run_case_generic(*st, c, st->options));  // `why` is known
      } catch (const std::exception& e) {
        slot = failed_row(s, idx[j], c.name, e.what());
      }
    }
    // Batches of one key, up to W runs each, in sample order.
    std::vector<char> taken(pend.size(), 0);
    for (std::size_t a = 0; a < pend.size(); ++a) {
      if (taken[a]) continue;
      std::vector<std::size_t> members;
      for (std::size_t b = a; b < pend.size() && static_cast<int>(members.size()) < W; ++b)
        if (!taken[b] && pend[b].key == pend[a].key) members.push_back(b);
      std::vector<lanes::Job> jobs;
      for (std::size_t m : members) {
        taken[m] = 1;
        jobs.push_back(pend[m].job);
      }
      const RunSetup& first = *setups[static_cast<std::size_t>(pend[a].j)];
      try {
        const auto runs = lanes::run(W, first.trajectory, first.options, jobs);
        for (std::size_t m = 0; m < members.size(); ++m) {
          const int j = pend[members[m]].j;
          out[static_cast<std::size_t>(j)].results[ci] = row_of(s, idx[j], setups[static_cast<std::size_t>(j)]->cases[ci].name, runs[m]);
        }
      } catch (const std::exception& e) {
        for (std::size_t m : members) {
          const int j = pend[m].j;
          out[static_cast<std::size_t>(j)].results[ci] = failed_row(s, idx[j], setups[static_cast<std::size_t>(j)]->cases[ci].name, e.what());
        }
      }
      pc.lane += static_cast<long>(members.size());
    }
  }
  return out;
}

class Progress {
 public:
  Progress(std::ostream& os, long total, bool quiet)
      : os_(os), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) == 1), t0_(std::chrono::steady_clock::now()),
        last_(t0_) {}
  void update(long done, bool final = false) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double el = std::chrono::duration<double>(now - t0_).count();
    if (!final && !tty_ && std::chrono::duration<double>(now - last_).count() < 5.0) return;
    last_ = now;
    const double rate = el > 0 ? static_cast<double>(done) / el : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    char line[160];
    if (tty_) {
      const int width = 30, filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(static_cast<std::size_t>(width), '.');
      std::snprintf(line, sizeof line, "\r[%s] %ld/%ld samples  %.1f samples/s  ETA %.0f s ", bar.c_str(), done, total_,
                    rate, eta);
      os_ << line << (final ? "\n" : "") << std::flush;
    } else {
      std::snprintf(line, sizeof line, "sweep: %ld/%ld samples, %.1f samples/s, ETA %.0f s\n", done, total_, rate, eta);
      os_ << line << std::flush;
    }
  }

 private:
  std::ostream& os_;
  long total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_, last_;
};

}  // namespace

std::pair<long, long> parse_shard(const std::string& field, const std::string& text) {
  const std::string expected = "i/N with integers 0 <= i < N (shard i of N: the samples k with k mod N = i)";
  const auto slash = text.find('/');
  auto integer = [&](const std::string& t) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(field, "\"" + text + "\"", expected);
    return std::stol(t);
  };
  if (slash == std::string::npos) throw InputError(field, "\"" + text + "\"", expected);
  const long i = integer(text.substr(0, slash)), n = integer(text.substr(slash + 1));
  if (n < 1 || i >= n) throw InputError(field, "\"" + text + "\"", expected);
  return {i, n};
}

long shard_size(long n, long i, long N) { return n > i ? (n - i + N - 1) / N : 0; }

std::string math_path_description() {
  return "lanes: " + lanes::math_path() + "; generic loop: glibc " + gnu_get_libc_version();
}

RunInfo sweep_run_info(const Sweep& s) {
  RunInfo info;
  info.sweep_text = s.text;
  info.sweep_hash = sweep_hash(s);
  info.base_path = s.base_path;
  info.base_text = s.base_text;
  info.seed = s.seed;
  info.sasmc_version = SASMC_VERSION;
  info.n_samples = s.samples;
  info.controllers = s.controllers;
  for (const auto& p : s.parameters) info.parameters.push_back(p.name);
  info.math_path = math_path_description();
  return info;
}

std::vector<std::vector<ResultRow>> run_points(const Sweep& s, const std::vector<long>& ids,
                                               const std::vector<std::vector<double>>& values, int lanes_option) {
  if (ids.size() != values.size()) throw std::logic_error("run_points: one value vector per id");
  const int W = lanes::resolve(lanes_option, "--lanes");
  std::vector<std::vector<ResultRow>> out(ids.size());
  PathCount paths;
  const std::size_t chunk = static_cast<std::size_t>(W);
  const std::size_t n_chunks = (ids.size() + chunk - 1) / chunk;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c < r.end(); ++c) {
      const std::size_t b = c * chunk, e = std::min(ids.size(), b + chunk);
      auto got = run_chunk(s, ids.data() + b, static_cast<int>(e - b), W, paths, values.data() + b);
      for (std::size_t j = b; j < e; ++j) out[j] = std::move(got[j - b].results);
    }
  });
  return out;
}

SweepReport run_sweep(const Sweep& s, const SweepOptions& o, std::ostream& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw InputError("--threads", std::to_string(o.threads), "an integer >= 0 (0: all cores)");
  if (o.batch < 0) throw InputError("--batch", std::to_string(o.batch), "an integer >= 0");
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw InputError("--shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count),
                     "i/N with integers 0 <= i < N");
  const std::string shard = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  RunInfo info = sweep_run_info(s);
  info.shard_index = o.shard_index;
  info.shard_count = o.shard_count;
  const int W = lanes::resolve(o.lanes, "--lanes");

  if (std::error_code ec; !o.resume && std::filesystem::exists(o.db_path, ec))
    throw InputError("--db " + o.db_path, "a file that already exists",
                     "a path where no file exists yet; to continue the sweep in it: sasmc sweep " + s.path + " --db " +
                         o.db_path + " --resume");
  ResultStore store = o.resume ? ResultStore::open_for_writing(o.db_path) : ResultStore::create(o.db_path, info);
  if (o.resume) {
    const RunInfo old = store.run_info();
    if (old.sweep_text == info.sweep_text && old.base_text != info.base_text)
      throw InputError("--resume " + o.db_path,
                       "the base scenario " + info.base_path + " changed since the store was created (hash " +
                           (old.base_hash.empty() ? std::string("not recorded") : old.base_hash) + ", now " +
                           digest_hex(info.base_text) + ")",
                       "the base scenario the store was started with (its text is in the store: sasmc export --json)");
    if (old.sweep_hash != info.sweep_hash || old.seed != info.seed)
      throw InputError("--resume " + o.db_path, "a store of sweep " + old.sweep_hash + " seed " + std::to_string(old.seed),
                       "the store of this sweep file (hash " + info.sweep_hash + ", seed " + std::to_string(info.seed) + ")");
    if (old.shard_index != info.shard_index || old.shard_count != info.shard_count)
      throw InputError("--resume " + o.db_path,
                       "a store of shard " + std::to_string(old.shard_index) + "/" + std::to_string(old.shard_count),
                       "the store of shard " + shard + " (the --shard it was started with)");
    if (old.math_path != info.math_path)
      progress << "sasmc sweep: note: the store's rows so far were written with another math path ("
               << (old.math_path.empty() ? std::string("not recorded") : old.math_path) << "; now " << info.math_path
               << "): they may differ in the last bits from the rows this run adds\n";
    store.set_status("running");
  }
  std::vector<char> done(static_cast<std::size_t>(s.samples), 0);
  long skipped = 0;
  for (long i : store.completed_samples())
    if (i >= 0 && i < s.samples) { done[static_cast<std::size_t>(i)] = 1; ++skipped; }
  std::vector<long> todo;
  for (long i = o.shard_index; i < s.samples; i += o.shard_count)
    if (!done[static_cast<std::size_t>(i)]) todo.push_back(i);

  std::unique_ptr<tbb::global_control> gc;
  if (o.threads > 0) gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                                static_cast<std::size_t>(o.threads));
  const long threads = static_cast<long>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const long B = o.batch > 0 ? o.batch : 64 * std::max(1L, threads);  // fewer block barriers

  SweepReport rep;
  rep.samples_skipped = skipped;
  rep.lanes = W;
  rep.isa = lanes::isa_of(W);
  rep.math_path = info.math_path;
  PathCount paths;
  Progress bar(progress, shard_size(s.samples, o.shard_index, o.shard_count), o.quiet);
  // Workers (oneTBB, one task per sample: sample costs vary widely) fill `out`; a writer thread
  // commits each run of B consecutive samples (in `todo` order) as soon as all are done, so no
  // worker waits at a block boundary and the store's rows do not depend on the thread count.
  std::vector<SampleOutcome> out(todo.size());
  std::vector<std::atomic<bool>> ready(todo.size());
  for (auto& r : ready) r.store(false, std::memory_order_relaxed);
  std::atomic<bool> abort{false};
  std::atomic<bool> draining{false};  // stop requested and every started sample finished
  std::mutex m;
  std::condition_variable cv;
  std::exception_ptr writer_error;
  std::thread writer([&] {
    try {
      std::size_t next = 0;
      while (next < todo.size()) {
        const std::size_t end = std::min(todo.size(), next + static_cast<std::size_t>(B));
        {
          std::unique_lock<std::mutex> lk(m);
          cv.wait(lk, [&] {
            if (abort.load() || draining.load()) return true;
            for (std::size_t j = next; j < end; ++j)
              if (!ready[j].load(std::memory_order_acquire)) return false;
            return true;
          });
        }
        if (abort.load()) return;
        // Interrupted: commit the finished samples that follow the committed ones, then stop (the
        // rest, and any finished sample after a gap, is run again by --resume).
        std::size_t stop_at = end;
        if (draining.load()) {
          stop_at = next;
          while (stop_at < end && ready[stop_at].load(std::memory_order_acquire)) ++stop_at;
        }
        std::vector<SampleRow> samples;
        std::vector<ResultRow> results;
        for (std::size_t j = next; j < stop_at; ++j) {
          samples.push_back(std::move(out[j].sample));
          for (auto& r : out[j].results) {
            rep.ok += r.status == "ok";
            rep.diverged += r.status == "diverged";
            rep.failed += r.status == "failed";
            rep.failed_limit += r.status == "failed_limit";
            results.push_back(std::move(r));
          }
          out[j] = SampleOutcome{};
        }
        const auto ts = std::chrono::steady_clock::now();
        store.write_batch(samples, results);
        rep.store_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
        rep.samples_run += static_cast<long>(stop_at - next);
        if (o.committed) o.committed->store(rep.samples_run, std::memory_order_relaxed);
        bar.update(skipped + rep.samples_run);
        next = stop_at;
        if (stop_at < end) return;  // interrupted inside this block
      }
    } catch (...) {
      writer_error = std::current_exception();
      abort.store(true);
    }
  });
  // Stops and joins the writer on every way out of here: an exception from the workers (one outside
  // a sample's own try) must not reach the destructor of a joinable std::thread (std::terminate).
  struct JoinWriter {
    std::thread& t;
    std::atomic<bool>& abort;
    std::mutex& m;
    std::condition_variable& cv;
    ~JoinWriter() {
      if (!t.joinable()) return;
      {
        std::lock_guard<std::mutex> lk(m);
        abort.store(true);
      }
      cv.notify_one();
      t.join();
    }
  } join_writer{writer, abort, m, cv};
  // Publication of everything above to the workers through an atomic of our own: oneTBB's hand-off
  // already orders it, but Debian's libtbb is not built with ThreadSanitizer, which would not see
  // that ordering (the CI runs these tests under TSan).
  std::atomic<int> published{0};
  published.store(1, std::memory_order_release);
  // Tasks of W consecutive samples (one SIMD batch per controller and batch key).
  const std::size_t chunk = static_cast<std::size_t>(W);
  const std::size_t n_chunks = (todo.size() + chunk - 1) / chunk;
  std::atomic<int> active{0}, peak{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    (void)published.load(std::memory_order_acquire);
    const int now = active.fetch_add(1) + 1;
    for (int p = peak.load(); now > p && !peak.compare_exchange_weak(p, now);) {
    }
    struct Leave {
      std::atomic<int>& a;
      ~Leave() { a.fetch_sub(1); }
    } leave{active};
    for (std::size_t c = r.begin(); c < r.end(); ++c) {
      if (abort.load(std::memory_order_relaxed)) return;
      if (o.stop && o.stop->load(std::memory_order_relaxed)) return;
      const std::size_t b = c * chunk, e = std::min(todo.size(), b + chunk);
      auto got = run_chunk(s, todo.data() + b, static_cast<int>(e - b), W, paths);
      for (std::size_t j = b; j < e; ++j) {
        out[j] = std::move(got[j - b]);
        ready[j].store(true, std::memory_order_release);
      }
      { std::lock_guard<std::mutex> lk(m); }
      cv.notify_one();
    }
  }, tbb::simple_partitioner());
  if (o.stop && o.stop->load()) {
    {
      std::lock_guard<std::mutex> lk(m);
      draining.store(true);
    }
    cv.notify_one();
  }
  writer.join();
  if (writer_error) std::rethrow_exception(writer_error);
  rep.peak_workers = peak.load();
  const long finished = skipped + rep.samples_run;
  if (finished < shard_size(s.samples, o.shard_index, o.shard_count)) {
    rep.interrupted = true;
    rep.lane_runs = paths.lane;
    rep.generic_runs = paths.generic;
    rep.generic_reason = paths.reason;
    store.set_status("interrupted");
    bar.update(finished, true);
    rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
  }
  store.set_status("complete");
  rep.lane_runs = paths.lane;
  rep.generic_runs = paths.generic;
  rep.generic_reason = paths.reason;
  bar.update(finished, true);
  rep.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace sasmc
