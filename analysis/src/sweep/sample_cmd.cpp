// One sample as a scenario file (sample_cmd.hpp; the command is cli/commands/sample.cpp): the store's copy of the sweep file and of its base scenario, the
// sample's stored parameter values, and sample_scenario_text() (sweep.hpp).
#include "sasmc/analysis/sweep/sample_cmd.hpp"
#include "sasmc/core/atomic_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

void write_sample(const SampleCommandOptions& o) {
  const ResultStore store = ResultStore::open(o.db);
  const RunInfo info = store.run_info();
  if (info.base_text.empty())
    throw InputError(o.db, "(no base scenario)", "a store written by sasmc 0.15 or later (it keeps the base scenario's text)");
  const std::vector<SampleRow> rows = store.samples();
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const SampleRow& r) { return r.index == o.index; });
  if (it == rows.end()) {
    std::string range = rows.empty() ? std::string("none") : std::to_string(rows.front().index) + " to " + std::to_string(rows.back().index);
    throw InputError("sample INDEX", std::to_string(o.index),
                     "a sample of " + o.db + " (it holds " + std::to_string(rows.size()) + " of the sweep's " +
                         std::to_string(info.n_samples) + " samples, indices " + range + ")");
  }
  const Sweep s = parse_sweep(info.sweep_text, "the sweep file kept in " + o.db, StoredBase{info.base_path, info.base_text});
  const std::string text = sample_scenario_text(s, o.index, it->params);
  std::error_code ec;
  if (!o.force && std::filesystem::exists(o.out, ec))
    throw InputError("--out", "\"" + o.out + "\"", "a file that does not exist yet (or --force to replace it)");
  write_file_atomic(o.out, text, "--out");
}

}  // namespace sasmc
