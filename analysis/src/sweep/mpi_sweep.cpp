// The MPI sweep (mpi_sweep.hpp), on OpenMPI's C API.
//
// Why a static split (shard r/N per rank) rather than chunks handed out by rank 0: the ranks do
// not talk while they run, so the only MPI costs are start-up, one reduction and the merge; every
// rank's store is a shard store, so the resume after a rank's death and the merge are the code
// paths `--shard` + `sasmc merge` already use and test; and no rank needs to be a dispatcher.
// The stride (k mod N) spreads the costly samples (sample costs vary widely and, on a grid, with
// the index) evenly over the ranks; what it cannot do is rebalance between nodes of unequal speed.
//
// Waiting ranks poll non-blocking requests with short sleeps: OpenMPI's blocking calls spin on a
// core, which would take it from the oneTBB workers of the ranks still running.
#include "sasmc/analysis/sweep/mpi_sweep.hpp"

#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "sasmc/analysis/sweep/merge.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/core/errors.hpp"

#ifdef SASMC_HAVE_MPI
#include <mpi.h>
#endif

namespace sasmc {

namespace {
long env_long(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return *end == '\0' ? x : -1;
}
[[maybe_unused]] std::string q(const std::string& s) { return "\"" + s + "\""; }
}  // namespace

bool launched_by_mpi() {
  for (const char* n : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (env_long(n) >= 0) return env_long(n) > 1;
  return std::getenv("PMIX_RANK") != nullptr;  // srun --mpi=pmix: the size comes from MPI
}

std::string rank_store_path(const std::string& db, int rank, int size) {
  return db + ".rank-" + std::to_string(rank) + "-of-" + std::to_string(size);
}

#ifndef SASMC_HAVE_MPI

#ifdef SASMC_MPI_EXECUTABLE
// sasmc itself, in a build that has sasmc-mpi beside it.
int mpi_sweep_command(const std::string&, const SweepOptions&, std::ostream&) {
  throw InputError("mpirun (this process is one of several started by an MPI launcher)", "sasmc, which loads no MPI",
                   "sasmc-mpi under the launcher (mpirun -np N sasmc-mpi sweep FILE --db DB), or shards without MPI: "
                   "sasmc sweep FILE --shard i/N --db shard_i.db, then sasmc merge OUT.db shard_*.db");
}
#else
int mpi_sweep_command(const std::string&, const SweepOptions&, std::ostream&) {
  throw InputError("mpirun (this process is one of several started by an MPI launcher)",
                   "a sasmc built without MPI",
                   "a build with MPI (install libopenmpi-dev, cmake -DSASMC_MPI=ON), or shards without MPI: "
                   "sasmc sweep FILE --shard i/N --db shard_i.db, then sasmc merge OUT.db shard_*.db");
}
#endif

#else

namespace {

// Waits for a request without spinning a core.
void wait(MPI_Request& r) {
  int done = 0;
  for (auto pause = std::chrono::microseconds(50);; pause = std::min(pause * 2, std::chrono::microseconds(20000))) {
    MPI_Test(&r, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(pause);
  }
}

// Other rank stores of `db` (another N): a resume must use the N they were written with.
void refuse_other_sizes(const std::string& db, int size) {
  namespace fs = std::filesystem;
  const fs::path p(db);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".rank-";
  const std::string mine = "-of-" + std::to_string(size);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) != 0) continue;
    const auto of = f.rfind("-of-");
    if (of == std::string::npos || f.substr(of) == mine) continue;
    const std::string n = f.substr(of + 4);  // not a rank store: PATH.rank-r-of-N.creating-PID
    if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos) continue;
    throw InputError("--db " + db, "rank store " + q(e.path().string()) + " of an MPI run with " + f.substr(of + 4) +
                                       " ranks",
                     "the number of ranks the sweep was started with (mpirun -np " + f.substr(of + 4) +
                         " ... --resume), or sasmc merge of those rank stores");
  }
}

}  // namespace

int mpi_sweep_command(const std::string& sweep_file, const SweepOptions& o, std::ostream& out) {
  namespace fs = std::filesystem;
  int provided = 0;
  // Only the main thread calls MPI (oneTBB's workers and the store's writer thread do not).
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  // 0: run, 1: input error, 2: internal error; then the report's counts.
  enum { kInput, kInternal, kRun, kSkipped, kOk, kDiverged, kFailed, kDone, kN };
  long mine[kN] = {}, all[kN] = {};
  std::string error;
  SweepReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (o.shard_count > 1)
      throw InputError("--shard", std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count),
                       "no --shard under mpirun (the " + std::to_string(size) + " ranks split the sweep)");
    const Sweep s = load_sweep(sweep_file);
    std::error_code ec;
    if (fs::exists(o.db_path, ec)) {
      if (!o.resume)
        throw InputError("results store " + q(o.db_path), "a file that already exists",
                         "a path where no file exists yet (or --resume)");
      const auto st = ResultStore::open(o.db_path);
      const RunInfo r = st.run_info();
      if (r.sweep_hash != sweep_hash(s) || r.seed != s.seed)
        throw InputError("--resume " + o.db_path, "a store of sweep " + r.sweep_hash + " seed " + std::to_string(r.seed),
                         "the store of this sweep file (hash " + sweep_hash(s) + ", seed " + std::to_string(s.seed) + ")");
      if (r.shard_count != 1 || static_cast<long>(st.completed_samples().size()) != s.samples)
        throw InputError("--resume " + o.db_path, "an incomplete single-process store",
                         "a store written by an MPI run (merged, complete), or no file: resume it without mpirun");
      mine[kDone] = 1;  // merged before: nothing to do
      mine[kSkipped] = rank == 0 ? s.samples : 0;
    } else {
      if (o.resume) refuse_other_sizes(o.db_path, size);
      SweepOptions ro = o;
      ro.shard_index = rank;
      ro.shard_count = size;
      ro.db_path = rank_store_path(o.db_path, rank, size);
      ro.resume = o.resume && fs::exists(ro.db_path, ec);  // a rank may have died before creating it
      ro.quiet = o.quiet || rank != 0;
      rep = run_sweep(s, ro, std::cerr);
      mine[kRun] = rep.samples_run;
      mine[kSkipped] = rep.samples_skipped;
      mine[kOk] = rep.ok;
      mine[kDiverged] = rep.diverged;
      mine[kFailed] = rep.failed;
    }
  } catch (const InputError& e) {
    error = e.what();
    mine[kInput] = 1;
  } catch (const std::exception& e) {
    error = e.what();
    mine[kInternal] = 1;
  }
  if (!error.empty())
    std::cerr << "sasmc: " << (mine[kInput] ? "error" : "internal error") << " (rank " << rank << " of " << size
              << "): " << error << "\n";
  MPI_Request req;
  MPI_Iallreduce(mine, all, kN, MPI_LONG, MPI_SUM, MPI_COMM_WORLD, &req);
  wait(req);
  const double run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  int rc = all[kInternal] ? 3 : all[kInput] ? 2 : 0;
  if (rank == 0 && rc == 0 && all[kDone] == 0) {
    std::vector<std::string> stores;
    for (int r = 0; r < size; ++r) stores.push_back(rank_store_path(o.db_path, r, size));
    try {
      const MergeReport m = merge_stores(o.db_path, stores);
      std::error_code ec;
      for (const auto& p : stores)
        for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p + ext, ec);
      out << "sweep " << sweep_file << " -> " << o.db_path << " (" << size << " MPI ranks): " << all[kRun]
          << " samples run, " << all[kSkipped] << " already in the rank stores; results ok " << all[kOk]
          << ", diverged " << all[kDiverged] << ", failed " << all[kFailed] << "; " << run_seconds << " s, "
          << (run_seconds > 0 ? static_cast<double>(all[kRun]) / run_seconds : 0.0) << " samples/s; merge "
          << m.seconds << " s\n";
    } catch (const InputError& e) {
      std::cerr << "sasmc: error (rank 0, merging the rank stores): " << e.what() << "\n";
      rc = 2;
    } catch (const std::exception& e) {
      std::cerr << "sasmc: internal error (rank 0, merging the rank stores): " << e.what() << "\n";
      rc = 3;
    }
  } else if (rank == 0 && rc == 0) {
    out << "sweep " << sweep_file << " -> " << o.db_path << ": complete already (" << all[kSkipped]
        << " samples), nothing to run\n";
  } else if (rank == 0) {
    std::cerr << "sasmc: " << all[kInput] + all[kInternal] << " of " << size
              << " ranks failed; the rank stores " << rank_store_path(o.db_path, 0, size)
              << " ... hold whole samples only: fix the cause and rerun with --resume (the same -np)\n";
  }
  // The others wait for the merge (without spinning), then all leave together.
  int rc_all = rc;
  MPI_Ibcast(&rc_all, 1, MPI_INT, 0, MPI_COMM_WORLD, &req);
  wait(req);
  MPI_Finalize();
  return rank == 0 ? rc_all : rc;
}

#endif

}  // namespace sasmc
