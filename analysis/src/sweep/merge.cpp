// sasmc merge (merge.hpp): checks of the shards, then a copy of their samples into one store.
#include "sasmc/analysis/sweep/merge.hpp"

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {
namespace {

std::string q(const std::string& s) { return "\"" + s + "\""; }

std::string shard_text(const RunInfo& r) {
  return std::to_string(r.shard_index) + "/" + std::to_string(r.shard_count);
}

// "3, 7, 11 (3 samples)", at most 12 indices listed.
std::string index_list(const std::vector<long>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < 12; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > 12) s += ", ... (" + std::to_string(v.size()) + " samples)";
  else s += v.size() == 1 ? " (1 sample)" : " (" + std::to_string(v.size()) + " samples)";
  return s;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

struct Input {
  std::string path;
  RunInfo info;
  std::vector<long> samples;
};

}  // namespace

MergeReport merge_stores(const std::string& out, const std::vector<std::string>& inputs) {
  const auto t0 = std::chrono::steady_clock::now();
  if (inputs.empty()) throw InputError("merge", "(no shard stores)", "OUT.db SHARD.db [SHARD.db ...]");
  std::error_code ec;
  if (std::filesystem::exists(out, ec))
    throw InputError("merge output " + q(out), "a file that already exists", "a path where no file exists yet");

  std::vector<Input> in;
  std::map<std::string, std::string> seen;  // canonical path -> as given
  for (const auto& p : inputs) {
    const auto canon = std::filesystem::weakly_canonical(p, ec).string();
    if (!ec && seen.count(canon))
      throw InputError("merge: shard store " + q(p), "given twice (also as " + q(seen[canon]) + ")",
                       "each shard store once");
    if (!ec && canon == std::filesystem::weakly_canonical(out, ec).string())
      throw InputError("merge: shard store " + q(p), "the output file", "an output path other than the shards");
    seen[canon] = p;
    const auto st = ResultStore::open(p);  // names the file when it is missing or not a store
    in.push_back(Input{p, st.run_info(), st.completed_samples()});
  }

  // The same sweep.
  const RunInfo& ref = in[0].info;
  for (std::size_t k = 1; k < in.size(); ++k) {
    const RunInfo& r = in[k].info;
    const std::string field = "merge: shard store " + q(in[k].path);
    const std::string of_ref = " (of " + q(in[0].path) + ")";
    if (r.sweep_text == ref.sweep_text && r.base_text != ref.base_text)
      throw InputError(field, "base scenario " + (r.base_path.empty() ? std::string("(not recorded)") : r.base_path) +
                                  " with hash " + (r.base_hash.empty() ? std::string("(not recorded)") : r.base_hash),
                       "the base scenario of the first shard, " + ref.base_path + " with hash " + ref.base_hash + of_ref +
                           ": the base scenario changed between the shards, so they are different sweeps");
    if (r.sweep_hash != ref.sweep_hash || r.seed != ref.seed)
      throw InputError(field, "sweep hash " + r.sweep_hash + ", seed " + std::to_string(r.seed),
                       "the sweep of the first shard: hash " + ref.sweep_hash + ", seed " + std::to_string(ref.seed) +
                           of_ref + "; shards of different sweeps cannot be merged");
    if (r.sasmc_version != ref.sasmc_version)
      throw InputError(field, "written by sasmc " + r.sasmc_version,
                       "the sasmc version of the first shard, " + ref.sasmc_version + of_ref);
    if (r.n_samples != ref.n_samples || r.controllers != ref.controllers || r.parameters != ref.parameters)
      throw InputError(field,
                       std::to_string(r.n_samples) + " samples, controllers [" + join(r.controllers) +
                           "], parameters [" + join(r.parameters) + "]",
                       std::to_string(ref.n_samples) + " samples, controllers [" + join(ref.controllers) +
                           "], parameters [" + join(ref.parameters) + "]" + of_ref);
  }

  // Every sample exactly once.
  const long n = ref.n_samples;
  if (n > kMaxSweepSamples)  // before anything is sized by it
    throw InputError("merge: shard store " + q(in[0].path), std::to_string(n) + " samples (run.n_samples)",
                     "at most 1e8 samples, the limit of a sweep file");
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  std::map<std::pair<int, int>, std::vector<long>> doubled;
  for (std::size_t k = 0; k < in.size(); ++k)
    for (long i : in[k].samples) {
      if (i < 0 || i >= n)
        throw InputError("merge: shard store " + q(in[k].path), "sample " + std::to_string(i),
                         "samples in [0, " + std::to_string(n) + ")");
      int& o = owner[static_cast<std::size_t>(i)];
      if (o >= 0) doubled[{o, static_cast<int>(k)}].push_back(i);
      else o = static_cast<int>(k);
    }
  std::string problems;
  for (const auto& [files, idx] : doubled)
    problems += "\n  shard stores " + q(in[static_cast<std::size_t>(files.first)].path) + " (shard " +
                shard_text(in[static_cast<std::size_t>(files.first)].info) + ") and " +
                q(in[static_cast<std::size_t>(files.second)].path) + " (shard " +
                shard_text(in[static_cast<std::size_t>(files.second)].info) + ") both hold samples " +
                index_list(idx);
  std::vector<std::vector<long>> missing_of(in.size());
  std::vector<long> uncovered;
  for (long i = 0; i < n; ++i) {
    if (owner[static_cast<std::size_t>(i)] >= 0) continue;
    bool charged = false;
    for (std::size_t k = 0; k < in.size() && !charged; ++k)
      if (i % in[k].info.shard_count == in[k].info.shard_index) {
        missing_of[k].push_back(i);
        charged = true;
      }
    if (!charged) uncovered.push_back(i);
  }
  for (std::size_t k = 0; k < in.size(); ++k)
    if (!missing_of[k].empty())
      problems += "\n  shard store " + q(in[k].path) + " (shard " + shard_text(in[k].info) + ", status " +
                  in[k].info.status + ") lacks samples " + index_list(missing_of[k]) +
                  "; complete it with: sasmc sweep SWEEP.toml --shard " + shard_text(in[k].info) + " --db " +
                  in[k].path + " --resume";
  if (!uncovered.empty()) {
    // The shards nobody gave, when the inputs share one N.
    std::string absent;
    const long N = in[0].info.shard_count;
    bool same_n = true;
    for (const auto& x : in) same_n = same_n && x.info.shard_count == N;
    if (same_n && N > 1) {
      std::vector<char> given(static_cast<std::size_t>(N), 0);
      for (const auto& x : in) given[static_cast<std::size_t>(x.info.shard_index)] = 1;
      for (long i = 0; i < N; ++i)
        if (!given[static_cast<std::size_t>(i)]) absent += (absent.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(N);
      absent = " (no store of shard " + absent + " given)";
    }
    problems += "\n  no shard store holds samples " + index_list(uncovered) + absent;
  }
  if (!problems.empty())
    throw InputError("merge into " + q(out), "shards that do not hold every sample of the sweep exactly once:" + problems,
                     "shard stores that together hold samples 0 .. " + std::to_string(n - 1) + " once each");

  // The copy, into a file that becomes `out` only when whole.
  const std::string tmp = out + ".merging";
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(tmp + ext, ec);
  RunInfo info = ref;
  info.shard_index = 0;
  info.shard_count = 1;
  std::string note;
  for (std::size_t k = 1; k < in.size(); ++k)
    if (in[k].info.math_path != ref.math_path) {
      note += "\n  " + q(in[k].path) + ": " + (in[k].info.math_path.empty() ? "(not recorded)" : in[k].info.math_path) +
              "\n    vs " + q(in[0].path) + ": " + (ref.math_path.empty() ? "(not recorded)" : ref.math_path);
      if (info.math_path.find(in[k].info.math_path) == std::string::npos) info.math_path += " | " + in[k].info.math_path;
    }
  if (!note.empty())
    note = "the shards differ in the math path, so their rows may differ in the last bits from one machine's:" + note;
  try {
    {
      auto store = ResultStore::create(tmp, info);
      for (const auto& x : in) store.append_store(x.path);
      const auto got = store.completed_samples();
      if (static_cast<long>(got.size()) != n)
        throw InputError("merge into " + q(out), std::to_string(got.size()) + " samples after the copy",
                         std::to_string(n) + " samples");
      store.set_status("complete");
    }  // closed: the WAL is checkpointed into the file and removed
    std::filesystem::rename(tmp, out);
  } catch (...) {
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(tmp + ext, ec);
    throw;
  }
  MergeReport rep;
  rep.samples = n;
  rep.inputs = static_cast<long>(in.size());
  rep.math_path_note = note;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace sasmc
