// `mpirun -np N sasmc sweep FILE.toml --db out.db`: a static split of the samples over the ranks.
// Rank r runs shard r/N (the samples k with k mod N == r; run_sweep with oneTBB inside) into its
// own store `out.db.rank-r-of-N`; when every rank has finished, rank 0 merges the rank stores into
// out.db (merge_stores: same checks as `sasmc merge`) and removes them. A rank that dies leaves
// whole samples in its store; `mpirun -np N sasmc sweep FILE.toml --db out.db --resume` (the same
// N) completes every rank store and merges. Compiled into the sasmc executable only
// (SASMC_HAVE_MPI when built with -DSASMC_MPI=AUTO/ON and OpenMPI found).
#pragma once

#include <iosfwd>
#include <string>

#include "sasmc/analysis/sweep/sweep.hpp"

namespace sasmc {

// True when an MPI launcher started this process (OpenMPI's mpirun, a PMI or PMIx launcher such
// as srun) with more than one process, or with a size only MPI can tell (PMIx).
bool launched_by_mpi();

// The store of rank r of N next to `db`.
std::string rank_store_path(const std::string& db, int rank, int size);

// Runs the sweep as one rank of the MPI job; the exit code of this process (0 ok, 2 input error,
// 3 internal error). Without MPI in the build: an InputError saying how to get it, or to shard.
int mpi_sweep_command(const std::string& sweep_file, const SweepOptions& o, std::ostream& out);

}  // namespace sasmc
