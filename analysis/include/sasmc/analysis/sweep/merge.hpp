// Joining the stores of one sweep's shards (sasmc sweep --shard i/N, or the per-rank stores of an
// MPI run) into one store with the rows of a single-process run.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace sasmc {

struct MergeReport {
  long samples = 0;     // in the merged store (all of the sweep)
  long inputs = 0;
  double seconds = 0;
  // Shards whose math path (RunInfo::math_path) differs from the first's: their rows may differ
  // from what one machine would write in the last bits. The merged store records every path.
  std::string math_path_note;
};

// Checks before anything is written, each an InputError naming the shard file(s) and the sample
// indices: every input is a sasmc store, of the same sweep (file hash, seed, sasmc version,
// samples, controllers and parameters as the first), no file given twice, no sample in two
// inputs, and together they hold every sample 0 .. n-1 (a missing sample is charged to the input
// whose shard should hold it, with the command that completes it). Then the samples are copied
// (ResultStore::append_store) into `out` + ".merging", which is renamed to `out` when complete:
// `out` exists only whole. `out` must not exist.
MergeReport merge_stores(const std::string& out, const std::vector<std::string>& inputs);

}  // namespace sasmc
