// Sharded sweeps (sweep --shard i/N) and sasmc merge: the merged store has the single-process
// rows bit for bit, and merge refuses shards of different sweeps and names missing or doubled
// samples with their shard files.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "sasmc/analysis/sweep/merge.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

using namespace sasmc;
namespace fs = std::filesystem;

namespace {
const std::string src = sasmc::test::source_dir();

fs::path temp_dir(const std::string& name) {
  return sasmc::test::scratch_dir("shard_" + name);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void run(const Sweep& s, const std::string& db, long i, long n, int threads = 1, long batch = 0) {
  SweepOptions o;
  o.db_path = db;
  o.shard_index = i;
  o.shard_count = n;
  o.threads = threads;
  o.batch = batch;
  o.quiet = true;
  std::ostringstream progress;
  run_sweep(s, o, progress);
}

// Every sample, result and metric with the same bits (NaN is stored as NULL: both NaN).
void expect_same_rows(const std::string& a_db, const std::string& b_db) {
  const auto a = ResultStore::open(a_db), b = ResultStore::open(b_db);
  const auto sa = a.samples(), sb = b.samples();
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].index, sb[i].index);
    ASSERT_EQ(sa[i].params.size(), sb[i].params.size());
    for (std::size_t j = 0; j < sa[i].params.size(); ++j) EXPECT_TRUE(same_bits(sa[i].params[j], sb[i].params[j]));
  }
  const auto ra = a.results(), rb = b.results();
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].sample, rb[i].sample);
    EXPECT_EQ(ra[i].controller, rb[i].controller);
    EXPECT_EQ(ra[i].status, rb[i].status);
    EXPECT_EQ(ra[i].reason, rb[i].reason);
    EXPECT_TRUE(same_bits(ra[i].t_end, rb[i].t_end));
    ASSERT_EQ(ra[i].metrics.size(), rb[i].metrics.size());
    for (std::size_t m = 0; m < ra[i].metrics.size(); ++m) {
      EXPECT_EQ(ra[i].metrics[m].first, rb[i].metrics[m].first);
      const double x = ra[i].metrics[m].second, y = rb[i].metrics[m].second;
      EXPECT_TRUE(same_bits(x, y) || (std::isnan(x) && std::isnan(y))) << ra[i].metrics[m].first;
    }
  }
}

std::string merge_error(const std::string& out, const std::vector<std::string>& in) {
  try {
    merge_stores(out, in);
  } catch (const InputError& e) {
    EXPECT_FALSE(fs::exists(out)) << "a refused merge left " << out;
    return e.what();
  }
  ADD_FAILURE() << "merge accepted";
  return {};
}
}  // namespace

TEST(Shard, ParseShard) {
  EXPECT_EQ(parse_shard("--shard", "0/1"), (std::pair<long, long>{0, 1}));
  EXPECT_EQ(parse_shard("--shard", "3/8"), (std::pair<long, long>{3, 8}));
  for (const char* bad : {"", "1", "2/2", "-1/4", "1/0", "a/b", "1/4x", " 1/4", "1//4"}) {
    try {
      parse_shard("--shard", bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard = \"" + std::string(bad) + "\": expected i/N"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(shard_size(10, 0, 3), 4);
  EXPECT_EQ(shard_size(10, 2, 3), 3);
  EXPECT_EQ(shard_size(2, 3, 4), 0);
}

// Shards of 3 (and a shard count larger than some shards' share) merged: the single-process rows.
// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
TEST(Shard, MergedShardsEqualTheSingleProcessRun) {
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const fs::path d = temp_dir("merge");
  const std::string whole = (d / "whole.db").string();
  run(s, whole, 0, 1, 2);
  for (long n : {3L, 5L}) {
    std::vector<std::string> shards;
    for (long i = 0; i < n; ++i) {
      shards.push_back((d / ("s" + std::to_string(i) + "of" + std::to_string(n) + ".db")).string());
      run(s, shards.back(), i, n, i % 2 ? 2 : 1, i == 0 ? 2 : 0);
      const auto st = ResultStore::open(shards.back());
      EXPECT_EQ(st.run_info().shard_index, i);
      EXPECT_EQ(st.run_info().shard_count, n);
      for (long k : st.completed_samples()) EXPECT_EQ(k % n, i);
      EXPECT_EQ(static_cast<long>(st.completed_samples().size()), shard_size(s.samples, i, n));
    }
    std::reverse(shards.begin(), shards.end());  // any order
    const std::string merged = (d / ("merged" + std::to_string(n) + ".db")).string();
    const auto rep = merge_stores(merged, shards);
    EXPECT_EQ(rep.samples, s.samples);
    EXPECT_FALSE(fs::exists(merged + ".merging"));
    expect_same_rows(whole, merged);
    const auto info = ResultStore::open(merged).run_info();
    EXPECT_EQ(info.status, "complete");
    EXPECT_EQ(info.shard_count, 1);
    EXPECT_EQ(info.sweep_hash, ResultStore::open(whole).run_info().sweep_hash);
    // The merged store is a whole-sweep store: a resume finds nothing to do.
    SweepOptions o;
    o.db_path = merged;
    o.resume = true;
    o.quiet = true;
    std::ostringstream progress;
    EXPECT_EQ(run_sweep(s, o, progress).samples_run, 0);
  }
  fs::remove_all(d);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

TEST(Shard, StoreAndResumeKeepToTheirShard) {
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const fs::path d = temp_dir("keep");
  const std::string db = (d / "s1of4.db").string();
  run(s, db, 1, 4);
  {
    auto st = ResultStore::open_for_writing(db);
    // A sample of another shard is refused by the store.
    try {
      st.write_batch({SampleRow{2, std::vector<double>(s.parameters.size(), 0.0)}}, {});
      ADD_FAILURE() << "sample 2 accepted by shard 1/4";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("sample = 2: expected a sample of shard 1/4"), std::string::npos) << e.what();
    }
  }  // closed: the resumes below take the writer lock
  // A resume with another --shard is refused.
  SweepOptions o;
  o.db_path = db;
  o.resume = true;
  o.quiet = true;
  o.shard_index = 2;
  o.shard_count = 4;
  std::ostringstream progress;
  try {
    run_sweep(s, o, progress);
    ADD_FAILURE() << "resume of shard 1/4 as 2/4 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a store of shard 1/4: expected the store of shard 2/4"), std::string::npos)
        << e.what();
  }
  o.shard_index = 1;
  EXPECT_EQ(run_sweep(s, o, progress).samples_run, 0);
  fs::remove_all(d);
}

TEST(Shard, MergeRefusesShardsOfDifferentSweeps) {
  const fs::path d = temp_dir("different");
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  Sweep reseeded = s;
  reseeded.seed += 1;
  const Sweep other = load_sweep(src + "/tests/sweeps/small_worse.toml");
  const std::string a = (d / "a0.db").string(), b = (d / "b1.db").string(), c = (d / "c1.db").string();
  run(s, a, 0, 2);
  run(reseeded, b, 1, 2);
  run(other, c, 1, 2);
  const std::string out = (d / "out.db").string();
  std::string e = merge_error(out, {a, b});
  EXPECT_NE(e.find("shard store \"" + b + "\""), std::string::npos) << e;
  EXPECT_NE(e.find("seed " + std::to_string(reseeded.seed)), std::string::npos) << e;
  EXPECT_NE(e.find("shards of different sweeps cannot be merged"), std::string::npos) << e;
  e = merge_error(out, {a, c});
  EXPECT_NE(e.find("shard store \"" + c + "\" = sweep hash " + sweep_hash(other)), std::string::npos) << e;
  // Not a store at all, and a missing file.
  const std::string junk = (d / "junk.db").string();
  { std::ofstream(junk) << "not sqlite"; }
  e = merge_error(out, {a, junk});
  EXPECT_NE(e.find(junk), std::string::npos) << e;
  e = merge_error(out, {a, (d / "nope.db").string()});
  EXPECT_NE(e.find("nope.db"), std::string::npos) << e;
  fs::remove_all(d);
}

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
TEST(Shard, MergeNamesMissingAndDoubledSamples) {
  const fs::path d = temp_dir("missing");
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");  // 24 samples
  std::vector<std::string> sh;
  for (long i = 0; i < 3; ++i) {
    sh.push_back((d / ("s" + std::to_string(i) + ".db")).string());
    run(s, sh.back(), i, 3);
  }
  const std::string out = (d / "out.db").string();
  // Shard 2/3 not given.
  std::string e = merge_error(out, {sh[0], sh[1]});
  EXPECT_NE(e.find("no shard store holds samples 2, 5, 8, 11, 14, 17, 20, 23 (8 samples) (no store of shard 2/3 given)"),
            std::string::npos)
      << e;
  // A shard that lacks samples (a copy of shard 1/3 without samples 4 and 19, as a killed run leaves it).
  const std::string partial = (d / "partial1.db").string();
  {
    const auto full = ResultStore::open(sh[1]);
    auto p = ResultStore::create(partial, full.run_info());
    std::vector<SampleRow> samples;
    std::vector<ResultRow> results;
    for (const auto& r : full.samples())
      if (r.index != 4 && r.index != 19) samples.push_back(r);
    for (const auto& r : full.results())
      if (r.sample != 4 && r.sample != 19) results.push_back(r);
    p.write_batch(samples, results);
  }
  e = merge_error(out, {sh[0], partial, sh[2]});
  EXPECT_NE(e.find("shard store \"" + partial + "\" (shard 1/3, status running) lacks samples 4, 19 (2 samples)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("--shard 1/3 --db " + partial + " --resume"), std::string::npos) << e;
  // The resume completes it, and then the merge goes through with the single-process rows.
  {
    SweepOptions o;
    o.db_path = partial;
    o.resume = true;
    o.quiet = true;
    o.shard_index = 1;
    o.shard_count = 3;
    std::ostringstream progress;
    EXPECT_EQ(run_sweep(s, o, progress).samples_run, 2);
  }
  // Doubled: a copy of shard 0/3 under another name, and the same file twice.
  const std::string copy = (d / "copy0.db").string();
  fs::copy_file(sh[0], copy);
  e = merge_error(out, {sh[0], partial, sh[2], copy});
  EXPECT_NE(e.find("shard stores \"" + sh[0] + "\" (shard 0/3) and \"" + copy +
                   "\" (shard 0/3) both hold samples 0, 3, 6, 9, 12, 15, 18, 21 (8 samples)"),
            std::string::npos)
      << e;
  e = merge_error(out, {sh[0], partial, sh[2], sh[0]});
  EXPECT_NE(e.find("given twice"), std::string::npos) << e;
  // An existing output is refused, and left alone.
  { std::ofstream(out) << "keep"; }
  try {
    merge_stores(out, {sh[0], partial, sh[2]});
    ADD_FAILURE() << "existing output overwritten";
  } catch (const InputError& x) {
    EXPECT_NE(std::string(x.what()).find("a file that already exists"), std::string::npos) << x.what();
  }
  fs::remove(out);
  merge_stores(out, {sh[0], partial, sh[2]});
  const std::string whole = (d / "whole.db").string();
  run(s, whole, 0, 1, 2);
  expect_same_rows(whole, out);
  fs::remove_all(d);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// A store's sample count sizes merge's bookkeeping: a shard store claiming 1e12 samples (tampered,
// or from elsewhere) is refused, naming it, before anything is allocated for them.
TEST(Shard, MergeRefusesAStoreWhoseSampleCountIsTooLarge) {
  const fs::path d = temp_dir("huge_count");
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const std::string a = (d / "a0.db").string(), b = (d / "b1.db").string();
  run(s, a, 0, 2);
  run(s, b, 1, 2);
  for (const auto& p : {a, b}) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(p.c_str(), &db), SQLITE_OK);
    EXPECT_EQ(sqlite3_exec(db, "UPDATE run SET n_samples = 1000000000000", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  const std::string e = merge_error((d / "out.db").string(), {a, b});
  EXPECT_NE(e.find("shard store \"" + a + "\" = 1000000000000 samples (run.n_samples): expected at most 1e8"),
            std::string::npos)
      << e;
  fs::remove_all(d);
}
