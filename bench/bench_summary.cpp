// `sasmc summary` at the data's speed: a synthetic store of
// SASMC_BENCH_SUMMARY_ROWS samples (default 1e6) x 1 controller x 13 metrics and 2 parameters,
// written through the store's own API (ResultStore::create / write_batch; no simulation), then the
// default summary timed on it. The store is kept at SASMC_BENCH_SUMMARY_DB (default
// $TMPDIR/sasmc_bench_summary_N.db) and reused while complete, so that `/usr/bin/time -v sasmc summary`
// can measure the peak memory of the command alone.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/core/random.hpp"
#include "../tests/source_dir.hpp"

namespace {

long rows_wanted() {
  const char* e = std::getenv("SASMC_BENCH_SUMMARY_ROWS");
  return e ? std::max(1000L, std::atol(e)) : 1'000'000L;
}

std::string store_path(long n) {
  if (const char* e = std::getenv("SASMC_BENCH_SUMMARY_DB")) return e;
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp ? tmp : "/tmp") + "/sasmc_bench_summary_" + std::to_string(n) + ".db";
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The sweep the store claims to be (so that summary's chatter threshold runs the median plant, as on
// a real store): payload U[0, 3] kg and noise_std U[0, 1e-4] rad on paper-sim, SASMC II.
sasmc::RunInfo synthetic_info(long n) {
  sasmc::RunInfo info;
  info.base_path = sasmc::test::source_dir() + "/scenarios/paper-sim.toml";
  info.base_text = read_text(info.base_path);
  info.sweep_text = "# the synthetic store of bench/bench_summary.cpp (rows written by it, not simulated)\n"
                    "[sweep]\nname = \"bench-summary\"\nbase = \"" + info.base_path + "\"\nsamples = " + std::to_string(n) +
                    "\ndesign = \"random\"\nseed = 33\ncontrollers = [\"SASMC II\"]\n\n"
                    "[[parameter]]\nname = \"payload\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 3.0\n\n"
                    "[[parameter]]\nname = \"noise_std\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0e-4\n";
  info.sweep_hash = sasmc::digest_hex(info.sweep_text + info.base_text);
  return info;
}

// The store: sample i has payload U[0, 3] kg and noise_std U[0, 1e-4] rad; SASMC II's 13 indices are
// smooth functions of them with lognormal scatter, 0.3 % of the runs diverged (no metrics).
const std::string& synthetic_store() {
  static const std::string path = [] {
    const long n = rows_wanted();
    const std::string p = store_path(n);
    std::error_code ec;
    if (std::filesystem::exists(p, ec)) {
      try {
        const sasmc::RunInfo info = sasmc::ResultStore::open(p).run_info();
        if (info.n_samples == n && info.status == "complete" && info.sweep_text == synthetic_info(n).sweep_text) return p;
      } catch (const std::exception&) {
      }
      std::filesystem::remove(p, ec);
    }
    sasmc::RunInfo info = synthetic_info(n);
    info.seed = 33;
    info.n_samples = n;
    info.controllers = {"SASMC II"};
    info.parameters = {"payload", "noise_std"};
    sasmc::ResultStore st = sasmc::ResultStore::create(p, info);
    const char* names[] = {"L2_e",   "eM[1]",  "eM[2]",  "eF[1]",  "eF[2]",  "Lef[1]",       "Lef[2]",
                           "Lu[1]",  "Lu[2]",  "Ldu[1]", "Ldu[2]", "mp_hat_final", "xi_max"};
    const double scale[] = {1e-3, 2e-3, 2e-3, 1e-4, 1e-4, 1e-4, 1e-4, 30, 10, 0.05, 0.02, 1.0, 0.1};
    const long batch = 10'000;
    for (long b0 = 0; b0 < n; b0 += batch) {
      std::vector<sasmc::SampleRow> samples;
      std::vector<sasmc::ResultRow> results;
      for (long i = b0; i < std::min(n, b0 + batch); ++i) {
        const sasmc::RandomStream rs(info.seed, static_cast<std::uint64_t>(i), "bench-summary");
        const double payload = 3.0 * rs.uniform(0), noise = 1e-4 * rs.uniform(1);  // as the sweep text says
        samples.push_back({i, {payload, noise}});
        sasmc::ResultRow r{i, "SASMC II", "ok", 10.0, "", {}};
        if (rs.uniform(2) < 0.003) {
          r.status = "diverged";
          r.t_end = 3.0 * rs.uniform(3);
          r.reason = "|q| > q_bound";
        } else {
          for (std::size_t m = 0; m < std::size(names); ++m) {
            const double v = m == 11 ? payload + 0.1 * rs.normal(10 + m)
                                     : scale[m] * (1.0 + 0.3 * payload + 1e4 * noise) * std::exp(0.4 * rs.normal(10 + m));
            r.metrics.emplace_back(names[m], v);
          }
        }
        results.push_back(std::move(r));
      }
      st.write_batch(samples, results);
    }
    st.set_status("complete");
    return p;
  }();
  return path;
}

void BM_SummaryStore(benchmark::State& state) {
  const std::string& db = synthetic_store();
  for (auto _ : state) {
    std::ostringstream out;
    sasmc::summary_command(db, sasmc::SummaryOptions{}, out);
    benchmark::DoNotOptimize(out);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["rows"] = static_cast<double>(rows_wanted());
  state.counters["maxrss_MB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;  // includes writing the store when it did
}
BENCHMARK(BM_SummaryStore)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
