// sasmc sweep FILE --db DB: a Monte Carlo sweep into a results store (sweep.hpp), its Ctrl-C
// handling and the summary line of the result; under an MPI launcher the MPI sweep (mpi_sweep.hpp).
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <tuple>

#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include "../command.hpp"
#include "sasmc/analysis/sweep/mpi_sweep.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

namespace {

// Ctrl-C during a sweep: the first SIGINT asks the engine to stop (the samples in flight finish and
// are committed, the store is marked interrupted); a second one exits at once, which leaves the
// store as consistent as a kill -9 does (every commit is one SQLite transaction).
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler needs a lock-free flag");
extern "C" void on_sigint(int) {
  if (g_stop.exchange(true)) _exit(exit_interrupted);
  static const char msg[] = "\nsasmc: interrupted: finishing the samples in flight (Ctrl-C again to quit at once)\n";
  [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
}
void stop_on_sigint() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
}

// --lanes: "auto" (0) or a lane count; resolve() then checks it against the CPU.
int parse_lanes(const std::string& text) {
  if (text == "auto") return 0;
  if (text == "1" || text == "4" || text == "8" || text == "16") return std::stoi(text);
  throw InputError("--lanes", "\"" + text + "\"", "auto, 1, 4, 8 or 16");
}

struct Options {
  std::string sweep_file;
  SweepOptions so;
  std::string lanes = "auto";
  std::string shard;
};

int run(Options& p) {
  SweepOptions& so = p.so;
  if (!p.shard.empty()) std::tie(so.shard_index, so.shard_count) = parse_shard("--shard", p.shard);
  so.lanes = parse_lanes(p.lanes);
  if (launched_by_mpi()) return mpi_sweep_command(p.sweep_file, so, std::cout);
  so.stop = &g_stop;
  stop_on_sigint();
  const SweepReport r = run_sweep(load_sweep(p.sweep_file), so, std::cerr);
  if (r.interrupted) {
    std::cerr << "sasmc: sweep interrupted: " << r.samples_run << " samples run and committed, " << r.samples_skipped
              << " were in the store before; " << so.db_path << " is marked interrupted. Continue it with:\n  sasmc sweep "
              << p.sweep_file << " --db " << so.db_path << (p.shard.empty() ? std::string() : " --shard " + p.shard)
              << " --resume\n";
    return exit_interrupted;
  }
  std::cout << "sweep " << p.sweep_file << " -> " << so.db_path << ": " << r.samples_run << " samples run, "
            << r.samples_skipped << " already in the store; results ok " << r.ok << ", diverged " << r.diverged
            << ", failed " << r.failed << ", above a limit " << r.failed_limit << "; " << r.wall_seconds << " s, "
            << (r.wall_seconds > 0 ? static_cast<double>(r.samples_run) / r.wall_seconds : 0.0) << " samples/s; store "
            << r.store_seconds << " s\n";
  std::cout << "paths: " << r.lane_runs << " runs in batches of " << r.lanes << " lanes (" << r.isa << "), "
            << r.generic_runs << " through the generic loop"
            << (r.generic_runs > 0 ? " (" + r.generic_reason + (r.generic_runs > 1 ? ", first sample" : "") + ")" : std::string())
            << "; math path: " << r.math_path << "\n";
  return exit_ok;
}

}  // namespace

Action setup_sweep(CLI::App& sw) {
  auto p = std::make_shared<Options>();
  SweepOptions& so = p->so;
  sw.add_option("sweep", p->sweep_file, "Sweep file (TOML): sasmc help sweep-file lists its keys, scenarios/README.md explains them")
      ->required();
  sw.add_option("--db", so.db_path, "Results store (SQLite) to create, or to continue with --resume")->required();
  sw.add_flag("--resume", so.resume, "Continue an interrupted sweep in --db (same sweep file and seed)");
  sw.add_option("--threads", so.threads, "Worker threads (0: all cores)")->capture_default_str();
  sw.add_option("--batch", so.batch, "Samples per store transaction (0: 64 x threads)")->capture_default_str();
  sw.add_flag("--quiet", so.quiet, "No progress on stderr");
  sw.add_option("--lanes", p->lanes,
                "Samples per SIMD batch: auto (the widest this CPU runs: 16 with AVX-512F, i.e. two interleaved batches of "
                "8 lanes, 4 with AVX2, else 1), 1, 4, 8 or 16. The rows do not depend on it")
      ->capture_default_str();
  sw.add_option("--shard", p->shard,
                "Run only shard i of N (0 <= i < N): the samples k with k mod N = i, into a store of its own; "
                "join the shards with sasmc merge. Under mpirun, sasmc-mpi splits the sweep over the ranks instead");
  return [p] { return run(*p); };
}

}  // namespace sasmc::cli
