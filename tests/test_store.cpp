// The results store (store.hpp): bit-exact round trips, batch atomicity, rejection of foreign
// files, exports, and a real crash test (a writer killed with SIGKILL at seeded moments).
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

using namespace sasmc;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Same bits, or both NaN (NaN is stored as NULL, so its payload is not kept).
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

::testing::AssertionResult same_samples(const std::vector<SampleRow>& a, const std::vector<SampleRow>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " samples";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].index != b[i].index || a[i].params.size() != b[i].params.size())
      return ::testing::AssertionFailure() << "sample row " << i << ": index " << a[i].index << " vs " << b[i].index;
    for (std::size_t k = 0; k < a[i].params.size(); ++k)
      if (!same(a[i].params[k], b[i].params[k]))
        return ::testing::AssertionFailure() << "sample " << a[i].index << " param " << k << ": "
                                             << format_value(a[i].params[k]) << " vs " << format_value(b[i].params[k]);
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult same_results(const std::vector<ResultRow>& a, const std::vector<ResultRow>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " results";
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    auto fail = [&](const char* what) {
      return ::testing::AssertionFailure() << "result row " << i << " (sample " << x.sample << ", " << x.controller
                                           << " vs sample " << y.sample << ", " << y.controller << "): " << what;
    };
    if (x.sample != y.sample || x.controller != y.controller) return fail("key");
    if (x.status != y.status) return fail("status");
    if (!same(x.t_end, y.t_end)) return fail("t_end");
    if (x.reason != y.reason) return fail("reason");
    if (x.metrics.size() != y.metrics.size()) return fail("number of metrics");
    for (std::size_t k = 0; k < x.metrics.size(); ++k)
      if (x.metrics[k].first != y.metrics[k].first || !same(x.metrics[k].second, y.metrics[k].second))
        return fail("metric");
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// The message of the InputError f throws ("" and a failure if it throws none).
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception";
  return "";
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// Runs SQL on a file with SQLite directly (to make foreign or tampered files).
void raw_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

RunInfo make_info(long n_samples, std::vector<std::string> controllers, std::vector<std::string> parameters) {
  RunInfo info;
  info.sweep_text = "# sweep, with \"quotes\" and unicode: ξ, β̂\n[sweep]\nsamples = " + std::to_string(n_samples) +
                    "\n\tseed = 18364758544493064720\n";
  info.sweep_hash = digest_hex(info.sweep_text);
  info.seed = 0xfedcba9876543210ULL;  // above INT64_MAX
  info.sasmc_version = "0.1.0-test";
  info.n_samples = n_samples;
  info.controllers = std::move(controllers);
  info.parameters = std::move(parameters);
  return info;
}

// Deterministic sweep data with the awkward doubles mixed in.
SampleRow make_sample(long i, std::size_t n_params) {
  const RandomStream rs(7, static_cast<std::uint64_t>(i), "params");
  SampleRow r{i, {}};
  for (std::size_t k = 0; k < n_params; ++k) {
    double v = (rs.uniform(k) - 0.5) * std::pow(10.0, 3.0 * static_cast<double>(k) - 2.0);
    switch ((static_cast<std::size_t>(i) + 3 * k) % 29) {
      case 0: v = -0.0; break;
      case 1: v = std::numeric_limits<double>::denorm_min(); break;
      case 2: v = 1e308; break;
      case 3: v = kNaN; break;
      case 4: v = -3 * std::numeric_limits<double>::denorm_min(); break;
      default: break;
    }
    r.params.push_back(v);
  }
  return r;
}

ResultRow make_result(long i, std::size_t c, const std::string& controller) {
  const RandomStream rs(11, static_cast<std::uint64_t>(i) * 16 + c, "results");
  ResultRow r;
  r.sample = i;
  r.controller = controller;
  const auto kind = (static_cast<std::size_t>(i) * 7 + c) % 5;
  r.status = kind < 3 ? "ok" : kind == 3 ? "diverged" : "failed";
  r.t_end = r.status == "failed" ? kNaN : 10 * rs.uniform(0);
  r.reason = r.status == "ok" ? "" : "step " + std::to_string(i) + ", \"h\" too small\nat t_end";
  r.metrics = {{"L2_e", rs.uniform(1) * 1e-3},
               {"e_max", i % 4 == 0 ? kNaN : rs.uniform(2)},
               {"chatter", i % 9 == 0 ? -0.0 : rs.uniform(3) * 1e-300}};
  return r;
}

struct Batch {
  std::vector<SampleRow> samples;
  std::vector<ResultRow> results;
};

Batch make_batch(const RunInfo& info, long first, long count) {
  Batch b;
  for (long i = first; i < first + count; ++i) {
    b.samples.push_back(make_sample(i, info.parameters.size()));
    for (std::size_t c = 0; c < info.controllers.size(); ++c)
      b.results.push_back(make_result(i, c, info.controllers[c]));
  }
  return b;
}

void expect_same_run(const RunInfo& got, const RunInfo& want) {
  EXPECT_EQ(got.sweep_text, want.sweep_text);
  EXPECT_EQ(got.sweep_hash, want.sweep_hash);
  EXPECT_EQ(got.seed, want.seed);
  EXPECT_EQ(got.sasmc_version, want.sasmc_version);
  EXPECT_EQ(got.n_samples, want.n_samples);
  EXPECT_EQ(got.controllers, want.controllers);
  EXPECT_EQ(got.parameters, want.parameters);
}

bool iso_utc(const std::string& s) {
  return std::regex_match(s, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"));
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("sasmc_test_store_" + std::to_string(::getpid()) + "_" + t->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  const RunInfo info_ = make_info(1000, {"SASMC I", "SASMC II", "PD, \"tuned\""}, {"m_p", "delay", "h_f"});
  fs::path dir_;
};

}  // namespace

TEST_F(StoreTest, RunInfoRoundTrip) {
  const auto path = file("run.sqlite");
  {
    const auto s = ResultStore::create(path, info_);
    const RunInfo got = s.run_info();
    expect_same_run(got, info_);
    EXPECT_EQ(got.status, "running");
    EXPECT_TRUE(iso_utc(got.started_at)) << got.started_at;
    EXPECT_EQ(got.finished_at, "");
  }
  auto s = ResultStore::open_for_writing(path);
  expect_same_run(s.run_info(), info_);
  s.set_status("interrupted");
  EXPECT_EQ(s.run_info().status, "interrupted");
  EXPECT_EQ(s.run_info().finished_at, "");
  s.set_status("complete");
  const RunInfo done = ResultStore::open(path).run_info();
  EXPECT_EQ(done.status, "complete");
  EXPECT_TRUE(iso_utc(done.finished_at)) << done.finished_at;
  EXPECT_GE(done.finished_at, done.started_at);
  EXPECT_TRUE(contains(input_error([&] { s.set_status("done"); }), "\"done\""));
  EXPECT_EQ(s.run_info().status, "complete");
}

TEST_F(StoreTest, SamplesRoundTripBitExact) {
  const auto path = file("samples.sqlite");
  const double dmin = std::numeric_limits<double>::denorm_min();
  const std::vector<double> awkward = {-0.0,  0.0,   dmin, -dmin, 2.2250738585072009e-308, 2.2250738585072014e-308,
                                       1e308, -1e308, std::numeric_limits<double>::max(), kInf, -kInf, kNaN,
                                       0.1,   1.0,   -7.0, 9007199254740993.0, 1e19, 0x1.fffffffffffffp-1};
  const RunInfo info = make_info(100, {"A"}, {"p", "q", "r"});
  std::vector<SampleRow> written;
  for (std::size_t i = 0; i < awkward.size(); ++i)
    written.push_back({static_cast<long>(i),
                       {awkward[i], awkward[(i + 1) % awkward.size()], awkward[(i + 7) % awkward.size()]}});
  {
    auto s = ResultStore::create(path, info);
    s.write_batch({written.begin(), written.begin() + 5}, {});
    s.write_batch({written.begin() + 5, written.end()}, {});
    EXPECT_TRUE(same_samples(s.samples(), written));
  }
  const auto got = ResultStore::open(path).samples();
  EXPECT_TRUE(same_samples(got, written));
  ASSERT_EQ(got.size(), written.size());
  EXPECT_TRUE(std::signbit(got[0].params[0]));  // -0.0 keeps its sign
  EXPECT_EQ(std::bit_cast<std::uint64_t>(got[2].params[0]), 1u);
  EXPECT_TRUE(std::isnan(got[11].params[0]));
}

TEST_F(StoreTest, ResultsAndMetricsRoundTrip) {
  const auto path = file("results.sqlite");
  Batch b = make_batch(info_, 0, 40);
  // The store orders results by (sample, controller order of the run), whatever the write order.
  std::vector<ResultRow> shuffled(b.results.rbegin(), b.results.rend());
  b.results[1].t_end = -0.0;
  shuffled[shuffled.size() - 2].t_end = -0.0;
  b.results[2].metrics.clear();
  shuffled[shuffled.size() - 3].metrics.clear();
  {
    auto s = ResultStore::create(path, info_);
    s.write_batch(b.samples, shuffled);
  }
  const auto s = ResultStore::open(path);
  const auto got = s.results();
  EXPECT_TRUE(same_results(got, b.results));
  ASSERT_EQ(got.size(), 120u);
  EXPECT_TRUE(std::signbit(got[1].t_end));
  EXPECT_EQ(got[0].metrics.front().first, "L2_e");  // the order a row listed its metrics
  EXPECT_TRUE(std::isnan(got[0].metrics[1].second));  // sample 0: e_max NaN
  EXPECT_TRUE(std::signbit(got[0].metrics[2].second));  // sample 0: chatter -0.0
  EXPECT_TRUE(same_samples(s.samples(), b.samples));
}

TEST_F(StoreTest, CompletedSamples) {
  auto s = ResultStore::create(file("completed.sqlite"), info_);
  EXPECT_TRUE(s.completed_samples().empty());
  for (const auto& [first, count] : {std::pair{5L, 2L}, std::pair{0L, 3L}, std::pair{9L, 1L}}) {
    const Batch b = make_batch(info_, first, count);
    s.write_batch(b.samples, b.results);
  }
  EXPECT_EQ(s.completed_samples(), (std::vector<long>{0, 1, 2, 5, 6, 9}));
  // Results for a sample that is already present may come in a later batch ...
  Batch b = make_batch(info_, 20, 1);
  b.results.pop_back();
  s.write_batch(b.samples, b.results);
  s.write_batch({}, {make_result(20, 2, info_.controllers[2])});
  EXPECT_EQ(s.results().size(), 7u * 3u);
  // ... but not for a sample that is neither present nor in the batch.
  const Batch c = make_batch(info_, 30, 1);
  const auto msg =
      input_error([&] { s.write_batch(c.samples, {c.results[0], make_result(31, 0, info_.controllers[0])}); });
  EXPECT_TRUE(contains(msg, "result sample = 31"));
  EXPECT_TRUE(contains(msg, file("completed.sqlite")));
  EXPECT_EQ(s.completed_samples(), (std::vector<long>{0, 1, 2, 5, 6, 9, 20}));
}

TEST_F(StoreTest, DuplicateSampleRejectedAndBatchRolledBack) {
  const auto path = file("dup.sqlite");
  auto s = ResultStore::create(path, info_);
  const Batch first = make_batch(info_, 0, 2);
  s.write_batch(first.samples, first.results);
  const auto before_samples = s.samples();
  const auto before_results = s.results();

  // Samples 2 and 3 are new; 1 is present: nothing of the batch may stay.
  Batch b = make_batch(info_, 2, 2);
  const Batch dup = make_batch(info_, 1, 1);
  b.samples.push_back(dup.samples[0]);
  const auto msg = input_error([&] { s.write_batch(b.samples, b.results); });
  EXPECT_TRUE(contains(msg, "sample = 1"));
  EXPECT_TRUE(contains(msg, path));
  EXPECT_TRUE(same_samples(s.samples(), before_samples));
  EXPECT_TRUE(same_results(s.results(), before_results));
  EXPECT_EQ(s.completed_samples(), (std::vector<long>{0, 1}));

  // A failure inside SQLite (a result already stored) also rolls the whole batch back.
  Batch c = make_batch(info_, 2, 2);
  c.results.push_back(first.results[0]);
  const auto msg2 = input_error([&] { s.write_batch(c.samples, c.results); });
  EXPECT_TRUE(contains(msg2, path));
  EXPECT_TRUE(contains(msg2, "UNIQUE constraint failed")) << msg2;
  EXPECT_EQ(s.completed_samples(), (std::vector<long>{0, 1}));

  // The same sample twice in one batch.
  Batch d = make_batch(info_, 4, 1);
  d.samples.push_back(d.samples[0]);
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(d.samples, d.results); }), "sample = 4"));

  // The store is still usable, and the rejected batch can be written once corrected.
  const Batch ok = make_batch(info_, 2, 3);
  s.write_batch(ok.samples, ok.results);
  EXPECT_EQ(s.completed_samples(), (std::vector<long>{0, 1, 2, 3, 4}));
  EXPECT_EQ(ResultStore::open(path).results().size(), 15u);
}

TEST_F(StoreTest, WriteBatchRejectsMalformedRows) {
  auto s = ResultStore::create(file("bad.sqlite"), info_);
  Batch b = make_batch(info_, 0, 1);
  b.samples[0].params.pop_back();
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "sample 0 params = 2 values"));
  b = make_batch(info_, 1000, 1);
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "sample = 1000"));
  b = make_batch(info_, 0, 1);
  b.results[0].controller = "LQR";
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "\"LQR\""));
  b = make_batch(info_, 0, 1);
  b.results[0].status = "crashed";
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "\"crashed\""));
  b = make_batch(info_, 0, 1);
  b.results[0].metrics.push_back(b.results[0].metrics[0]);
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "\"L2_e\""));
  b = make_batch(info_, 0, 1);
  b.results.push_back(b.results[0]);
  EXPECT_TRUE(contains(input_error([&] { s.write_batch(b.samples, b.results); }), "listed twice"));
  EXPECT_TRUE(s.completed_samples().empty());
  EXPECT_TRUE(s.results().empty());
}

TEST_F(StoreTest, OpenMissingFile) {
  const auto path = file("nonexistent.sqlite");
  EXPECT_TRUE(contains(input_error([&] { ResultStore::open(path); }), path));
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(StoreTest, OpenNonSqliteFile) {
  const auto path = file("sweep.toml");
  const std::string text = "[sweep]\nsamples = 1000\n# not a database, just some text of a few hundred bytes\n" +
                           std::string(300, 'x') + "\n";
  write_text(path, text);
  const auto msg = input_error([&] { ResultStore::open(path); });
  EXPECT_TRUE(contains(msg, path));
  EXPECT_TRUE(contains(msg, "not a sasmc results store"));
  EXPECT_EQ(read_text(path), text);
  // An empty file is an empty SQLite database: not ours either.
  const auto empty = file("empty.sqlite");
  write_text(empty, "");
  EXPECT_TRUE(contains(input_error([&] { ResultStore::open(empty); }), "not a sasmc results store"));
  // A directory.
  EXPECT_TRUE(contains(input_error([&] { ResultStore::open(dir_.string()); }), dir_.string()));
}

TEST_F(StoreTest, OpenSqliteFileWithoutOurSchema) {
  const auto path = file("other.sqlite");
  raw_sql(path, "CREATE TABLE samples (idx INTEGER PRIMARY KEY, x REAL); INSERT INTO samples VALUES (1, 2.5);");
  const std::string before = read_text(path);
  const auto msg = input_error([&] { ResultStore::open(path); });
  EXPECT_TRUE(contains(msg, path));
  EXPECT_TRUE(contains(msg, "not a sasmc results store"));
  EXPECT_EQ(read_text(path), before);  // not converted to WAL or otherwise touched
  // A meta table of somebody else.
  raw_sql(path, "CREATE TABLE meta (key TEXT, value TEXT); INSERT INTO meta VALUES ('format', 'other');");
  EXPECT_TRUE(contains(input_error([&] { ResultStore::open(path); }), "not a sasmc results store"));
}

TEST_F(StoreTest, OpenOtherSchemaVersion) {
  const auto path = file("v99.sqlite");
  ResultStore::create(path, info_);
  raw_sql(path, "UPDATE meta SET value = '99' WHERE key = 'schema_version';");
  const auto msg = input_error([&] { ResultStore::open(path); });
  EXPECT_TRUE(contains(msg, path));
  EXPECT_TRUE(contains(msg, "schema version \"99\""));
}

TEST_F(StoreTest, CreateOverExistingFileFails) {
  const auto path = file("exists.sqlite");
  write_text(path, "precious");
  EXPECT_TRUE(contains(input_error([&] { ResultStore::create(path, info_); }), path));
  EXPECT_EQ(read_text(path), "precious");
  const auto store = file("store.sqlite");
  const Batch b = make_batch(info_, 0, 3);
  ResultStore::create(store, info_).write_batch(b.samples, b.results);
  EXPECT_TRUE(contains(input_error([&] { ResultStore::create(store, info_); }), store));
  EXPECT_EQ(ResultStore::open(store).completed_samples(), (std::vector<long>{0, 1, 2}));
  const auto nodir = file("no/such/dir/store.sqlite");
  EXPECT_TRUE(contains(input_error([&] { ResultStore::create(nodir, info_); }), nodir));
  // A bad RunInfo leaves no file behind.
  RunInfo bad = info_;
  bad.controllers = {"A", "A"};
  EXPECT_TRUE(contains(input_error([&] { ResultStore::create(file("bad.sqlite"), bad); }), "\"A\""));
  EXPECT_FALSE(fs::exists(file("bad.sqlite")));
}

TEST_F(StoreTest, MovedStore) {
  auto a = ResultStore::create(file("a.sqlite"), info_);
  ResultStore b = std::move(a);
  const Batch x = make_batch(info_, 0, 1);
  b.write_batch(x.samples, x.results);
  a = ResultStore::open(file("a.sqlite"));
  EXPECT_EQ(a.completed_samples(), (std::vector<long>{0}));
}

namespace {
// A small store with every kind of awkward field for the exports.
ResultStore export_store(const std::string& path) {
  auto s = ResultStore::create(path, make_info(10, {"SASMC I", "PD \"x\""}, {"m_p", "delay, s"}));
  s.write_batch({{0, {0.1, -0.0}}, {1, {1e308, kNaN}}},
                {{0, "SASMC I", "ok", 1.5, "", {{"L2_e", 0.25}, {"e_max", kNaN}}},
                 {0, "PD \"x\"", "diverged", 0.75, "blew up, at t=0.75\nsecond line", {{"L2_e", 3.0}}},
                 {1, "SASMC I", "failed", kNaN, "say \"no\"", {{"chatter", 2.5e-300}}}});
  return s;
}
}  // namespace

TEST_F(StoreTest, ExportCsv) {
  const auto s = export_store(file("export.sqlite"));
  const auto csv = file("export.csv");
  s.export_csv(csv);
  EXPECT_EQ(read_text(csv),
            "sample,m_p,\"delay, s\",controller,status,t_end,reason,L2_e,chatter,e_max\n"
            "0,0.10000000000000001,-0,SASMC I,ok,1.5,,0.25,,\n"
            "0,0.10000000000000001,-0,\"PD \"\"x\"\"\",diverged,0.75,\"blew up, at t=0.75\nsecond line\",3,,\n"
            "1,1e+308,,SASMC I,failed,,\"say \"\"no\"\"\",,2.5e-300,\n");
  const auto bad = file("no/dir/export.csv");
  EXPECT_TRUE(contains(input_error([&] { s.export_csv(bad); }), bad));
}

TEST_F(StoreTest, ExportJson) {
  const auto s = export_store(file("export.sqlite"));
  const auto path = file("export.json");
  s.export_json(path);
  const auto j = nlohmann::json::parse(read_text(path));
  const RunInfo info = s.run_info();
  EXPECT_EQ(j["run"]["sweep_text"], info.sweep_text);
  EXPECT_EQ(j["run"]["sweep_hash"], digest_hex(info.sweep_text));
  EXPECT_EQ(j["run"]["seed"].get<std::uint64_t>(), 0xfedcba9876543210ULL);
  EXPECT_EQ(j["run"]["n_samples"], 10);
  EXPECT_EQ(j["run"]["controllers"], nlohmann::json({"SASMC I", "PD \"x\""}));
  EXPECT_EQ(j["run"]["parameters"], nlohmann::json({"m_p", "delay, s"}));
  EXPECT_EQ(j["run"]["status"], "running");
  EXPECT_EQ(j["run"]["started_at"], info.started_at);
  ASSERT_EQ(j["rows"].size(), 3u);
  const auto& r0 = j["rows"][0];
  EXPECT_EQ(r0["sample"], 0);
  EXPECT_EQ(r0["controller"], "SASMC I");
  EXPECT_EQ(r0["status"], "ok");
  EXPECT_EQ(r0["t_end"].get<double>(), 1.5);
  EXPECT_EQ(r0["reason"], "");
  EXPECT_EQ(r0["params"]["m_p"].get<double>(), 0.1);
  EXPECT_TRUE(std::signbit(r0["params"]["delay, s"].get<double>()));
  EXPECT_EQ(r0["metrics"]["L2_e"].get<double>(), 0.25);
  EXPECT_TRUE(r0["metrics"]["e_max"].is_null());
  const auto& r1 = j["rows"][1];
  EXPECT_EQ(r1["controller"], "PD \"x\"");
  EXPECT_EQ(r1["reason"], "blew up, at t=0.75\nsecond line");
  EXPECT_EQ(r1["metrics"], nlohmann::json({{"L2_e", 3.0}}));
  const auto& r2 = j["rows"][2];
  EXPECT_EQ(r2["sample"], 1);
  EXPECT_EQ(r2["params"]["m_p"].get<double>(), 1e308);
  EXPECT_TRUE(r2["params"]["delay, s"].is_null());
  EXPECT_TRUE(r2["t_end"].is_null());
  EXPECT_EQ(r2["metrics"]["chatter"].get<double>(), 2.5e-300);
}

TEST(StoreDigest, SixteenLowercaseHexDigitsDeterministic) {
  EXPECT_EQ(digest_hex(""), "c3817c016ba4ff30");  // FNV-1a offset basis, SplitMix64 finaliser
  EXPECT_EQ(digest_hex("a"), "5f29c2aadd9b8527");
  EXPECT_EQ(digest_hex("seed = 1\n"), "55dc9f5800dc84d5");
  EXPECT_TRUE(std::regex_match(digest_hex("[sweep]\nsamples = 10\n"), std::regex("[0-9a-f]{16}")));
  EXPECT_NE(digest_hex("seed = 1\n"), digest_hex("seed = 2\n"));
}

// The crash test: a child process writes batches of 50 samples and is killed with SIGKILL at a
// seeded random moment: 5, 20 and 80 ms (plus up to 25%) after its store exists, and, so that a
// slow machine (sanitizers) also kills a writer with batches behind it, 5 ms after its first
// batch is committed. The store must open, hold a whole-batch prefix of samples, each with all
// its results and metrics, and resuming must give exactly the rows of an uninterrupted run.
TEST_F(StoreTest, KillDuringWritesLeavesWholeBatches) {
  constexpr long kBatch = 50, kBatches = 300, kN = kBatch * kBatches;
  const RunInfo info = make_info(kN, {"SASMC I", "SASMC II"}, {"m_p", "delay"});
  const std::size_t n_ctrl = info.controllers.size();
  auto write_batches = [&](ResultStore& s, long from_batch) {
    for (long b = from_batch; b < kBatches; ++b) {
      const Batch x = make_batch(info, b * kBatch, kBatch);
      s.write_batch(x.samples, x.results);
    }
  };

  std::vector<SampleRow> ref_samples;
  std::vector<ResultRow> ref_results;
  {
    auto ref = ResultStore::create(file("reference.sqlite"), info);
    write_batches(ref, 0);
    ref_samples = ref.samples();
    ref_results = ref.results();
  }
  ASSERT_EQ(ref_samples.size(), static_cast<std::size_t>(kN));
  ASSERT_EQ(ref_results.size(), static_cast<std::size_t>(kN) * n_ctrl);

  const RandomStream delays(20240917, 0, "kill delays");
  bool interrupted_mid_sweep = false;
  const int base_ms[] = {5, 20, 80, 5};
  const std::size_t after_first_batch = 3;  // the round that waits for the first commit
  for (std::size_t round = 0; round < std::size(base_ms); ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const auto path = file("killed-" + std::to_string(round) + ".sqlite");
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {  // the writer: never returns into the test
      ::close(ready[0]);
      try {
        auto s = ResultStore::create(path, info);
        if (::write(ready[1], "c", 1) != 1) ::_exit(3);  // created
        for (long b = 0; b < kBatches; ++b) {
          const Batch x = make_batch(info, b * kBatch, kBatch);
          s.write_batch(x.samples, x.results);
          if (b == 0 && ::write(ready[1], "b", 1) != 1) ::_exit(3);  // first batch committed
        }
        for (;;) ::pause();  // done: wait for the kill
      } catch (...) {
        ::_exit(2);
      }
    }
    ::close(ready[1]);
    auto await = [&](char want) {
      pollfd p{ready[0], POLLIN, 0};
      char c = 0;
      return ::poll(&p, 1, 60000) == 1 && ::read(ready[0], &c, 1) == 1 && c == want;
    };
    const bool started = await('c') && (round != after_first_batch || await('b'));
    const auto delay_us = static_cast<long>(1000.0 * base_ms[round] * (1.0 + 0.25 * delays.uniform(round)));
    if (started) std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ::close(ready[0]);  // only now: an earlier close would kill the writer with SIGPIPE
    ASSERT_TRUE(started) << "the writer did not create its store or commit its first batch";
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "writer status " << status;

    // (a) it opens
    auto s = ResultStore::open_for_writing(path);
    expect_same_run(s.run_info(), info);
    // (b) a prefix 0..m-1 of whole batches
    const auto done = s.completed_samples();
    const long m = static_cast<long>(done.size());
    std::printf("[          ] round %zu: killed after %.1f ms with %ld samples stored\n", round,
                static_cast<double>(delay_us) / 1000.0, m);
    EXPECT_EQ(m % kBatch, 0) << m;
    for (long k = 0; k < m; ++k) ASSERT_EQ(done[static_cast<std::size_t>(k)], k);
    if (round == after_first_batch) {
      EXPECT_GE(m, kBatch);
    }
    if (m > 0 && m < kN) interrupted_mid_sweep = true;
    // (c) every stored sample with all its results and metrics, exactly as written
    const auto got_samples = s.samples();
    const auto got_results = s.results();
    ASSERT_EQ(got_results.size(), static_cast<std::size_t>(m) * n_ctrl);
    for (const auto& r : got_results) ASSERT_EQ(r.metrics.size(), 3u) << r.sample;
    EXPECT_TRUE(same_samples(got_samples, {ref_samples.begin(), ref_samples.begin() + m}));
    EXPECT_TRUE(same_results(got_results, {ref_results.begin(), ref_results.begin() + m * static_cast<long>(n_ctrl)}));
    // (d) resuming gives the uninterrupted store
    write_batches(s, m / kBatch);
    EXPECT_TRUE(same_samples(s.samples(), ref_samples));
    EXPECT_TRUE(same_results(s.results(), ref_results));
  }
  EXPECT_TRUE(interrupted_mid_sweep);
}

// -- Untrusted stores: read-only opens, one writer at a time, hostile contents -----------------------

namespace {

struct FileState {
  std::string bytes;
  fs::file_time_type mtime;
  std::vector<std::string> folder;  // the names in the store's folder
};

FileState state_of(const std::string& path) {
  FileState s{read_text(path), fs::last_write_time(path), {}};
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) s.folder.push_back(e.path().filename().string());
  std::sort(s.folder.begin(), s.folder.end());
  return s;
}

// The journal mode the file's header records: bytes 18 and 19 are 2 in WAL mode, 1 in rollback mode.
std::string header_journal(const std::string& path) {
  const std::string h = read_text(path).substr(0, 20);
  return h.size() == 20 && h[18] == 2 && h[19] == 2 ? "wal" : h.size() == 20 && h[18] == 1 ? "rollback" : "?";
}

// Every reading member, as summary, report, export and merge use them.
void read_everything(const std::string& path, const fs::path& out_dir) {
  const auto s = ResultStore::open(path);
  (void)s.run_info();
  (void)s.completed_samples();
  (void)s.samples();
  (void)s.results();
  (void)s.estimate_points();
  (void)s.meta("format");
  s.export_csv((out_dir / "e.csv").string());
  s.export_json((out_dir / "e.json").string());
}

// Runs f in a child process (as user nobody when this one is root: root writes into any folder) and
// returns its exit status and what it wrote to the pipe it is given.
template <typename F>
std::pair<int, std::string> in_child_without_root(F&& f) {
  int p[2];
  if (::pipe(p) != 0) return {-1, "pipe"};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(p[0]);
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(90);
    int code = 0;
    std::string msg;
    try {
      msg = f();
    } catch (const InputError& e) {
      msg = e.what();
      code = 2;
    } catch (const std::exception& e) {
      msg = e.what();
      code = 3;
    }
    if (::write(p[1], msg.data(), msg.size()) < 0) code = 91;
    ::_exit(code);
  }
  ::close(p[1]);
  std::string msg;
  char buf[512];
  for (ssize_t n; (n = ::read(p[0], buf, sizeof buf)) > 0;) msg.append(buf, static_cast<std::size_t>(n));
  ::close(p[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status), msg};
}

}  // namespace

// summary, report, export, merge and Python's Store read a store through ResultStore::open: the
// file's bytes, its mtime and the folder's names stay as they were, whichever journal mode the file
// has (rollback, as a writer now leaves it; WAL, as older sasmc versions left it).
TEST_F(StoreTest, ReadOnlyOpenLeavesTheFileUnchanged) {
  for (const std::string mode : {"DELETE", "WAL"}) {
    SCOPED_TRACE(mode);
    const fs::path folder = dir_ / mode, out = dir_ / (mode + "-out");
    fs::create_directories(folder);
    fs::create_directories(out);
    const std::string path = (folder / "s.db").string();
    {
      auto s = ResultStore::create(path, info_);
      const Batch x = make_batch(info_, 0, 20);
      s.write_batch(x.samples, x.results);
      s.set_status("complete");
    }
    raw_sql(path, "PRAGMA journal_mode = " + mode);
    const std::string journal = mode == "WAL" ? "wal" : "rollback";
    ASSERT_EQ(header_journal(path), journal);
    const FileState before = state_of(path);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a write would show in the mtime
    read_everything(path, out);
    read_everything(path, out);
    const FileState after = state_of(path);
    EXPECT_TRUE(after.bytes == before.bytes) << "the store's bytes changed";
    EXPECT_TRUE(after.mtime == before.mtime) << "the store's mtime changed";
    EXPECT_EQ(after.folder, before.folder);
    EXPECT_EQ(header_journal(path), journal) << "a read switched the journal mode";
  }
}

// A writer leaves the store in rollback journal mode, so that readers need nothing beside it.
TEST_F(StoreTest, WriterLeavesTheStoreInRollbackJournalMode) {
  const auto path = file("s.db");
  ResultStore::create(path, info_);
  EXPECT_EQ(header_journal(path), "rollback");
  {
    auto s = ResultStore::open_for_writing(path);
    EXPECT_EQ(header_journal(path), "wal");
    const Batch x = make_batch(info_, 0, 3);
    s.write_batch(x.samples, x.results);
  }
  EXPECT_EQ(header_journal(path), "rollback");
  EXPECT_FALSE(fs::exists(path + "-wal"));
  EXPECT_FALSE(fs::exists(path + "-shm"));
  EXPECT_FALSE(fs::exists(path + ".lock"));
  EXPECT_EQ(ResultStore::open(path).completed_samples().size(), 3u);
}

// A store another process is writing is read through its WAL: the reader sees every committed batch,
// also those not yet checkpointed into the file.
TEST_F(StoreTest, ReaderSeesTheCommittedBatchesOfARunningWriter) {
  const auto path = file("s.db");
  auto w = ResultStore::create(path, info_);
  const Batch x = make_batch(info_, 0, 7);
  w.write_batch(x.samples, x.results);
  ASSERT_GT(fs::file_size(path + "-wal"), 0u);
  EXPECT_TRUE(same_samples(ResultStore::open(path).samples(), x.samples));
  EXPECT_TRUE(same_results(ResultStore::open(path).results(), x.results));
}

// The writing members of a read-only store are refused before anything is written.
TEST_F(StoreTest, WritesToAReadOnlyOpenAreRefused) {
  const auto path = file("s.db");
  ResultStore::create(path, info_);
  const FileState before = state_of(path);
  auto s = ResultStore::open(path);
  const Batch x = make_batch(info_, 0, 1);
  for (const auto& msg : {input_error([&] { s.write_batch(x.samples, x.results); }),
                          input_error([&] { s.set_status("complete"); }),
                          input_error([&] { s.set_meta("k", "v"); }),
                          input_error([&] { s.append_store(path); })}) {
    EXPECT_TRUE(contains(msg, path));
    EXPECT_TRUE(contains(msg, "opened read-only"));
  }
  EXPECT_TRUE(s.completed_samples().empty());
  EXPECT_TRUE(state_of(path).bytes == before.bytes);
}

// Read-only media: a folder this process cannot write. A closed store opens (immutable: nothing is
// created beside it); a WAL-mode store whose -shm cannot be made is read from the file alone when
// its -wal is empty (fallback of store.hpp, step 3), and refused, naming the -wal, when the -wal
// holds transactions the file lacks.
TEST_F(StoreTest, ReadOnlyFolderIsReadWithImmutableFallback) {
  const auto path = file("s.db");
  {
    auto s = ResultStore::create(path, info_);
    const Batch x = make_batch(info_, 0, 5);
    s.write_batch(x.samples, x.results);
  }
  auto read_in_child = [&] {
    return in_child_without_root([&] {
      const auto s = ResultStore::open(path);
      return std::to_string(s.completed_samples().size()) + " samples, " + std::to_string(s.results().size()) + " results";
    });
  };
  auto lock_folder = [&](bool locked) { fs::permissions(dir_, locked ? fs::perms(0555) : fs::perms(0755)); };
  // Rollback journal mode (as the writer leaves it), and WAL mode without -wal or -shm (older sasmc).
  for (const std::string mode : {"DELETE", "WAL"}) {
    raw_sql(path, "PRAGMA journal_mode = " + mode);
    lock_folder(true);
    const auto [code, msg] = read_in_child();
    lock_folder(false);
    EXPECT_EQ(code, 0) << mode << ": " << msg;
    EXPECT_EQ(msg, "5 samples, 15 results") << mode;
  }
  // WAL mode with an empty -wal (a writer killed after a checkpoint): the -shm cannot be made.
  write_text(path + "-wal", "");
  lock_folder(true);
  {
    const auto [code, msg] = read_in_child();
    EXPECT_EQ(code, 0) << msg;
    EXPECT_EQ(msg, "5 samples, 15 results");
  }
  lock_folder(false);
  fs::remove(path + "-wal");
  // A -wal with a committed transaction the file lacks (its writer's checkpoint never ran), no -shm.
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_db_config(db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE run SET status = 'complete'", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  ASSERT_GT(fs::file_size(path + "-wal"), 0u);
  fs::remove(path + "-shm");
  lock_folder(true);
  {
    const auto [code, msg] = read_in_child();
    EXPECT_EQ(code, 2) << msg;
    EXPECT_TRUE(contains(msg, path + "-wal")) << msg;
  }
  lock_folder(false);
}

// Paths with the characters a file: URI gives a meaning to.
TEST_F(StoreTest, PathsWithUriCharactersOpen) {
  for (const std::string name : {"a?mode=rw.db", "b#c.db", "c%41 d.db", "file:e.db"}) {
    const auto path = file(name);
    {
      auto s = ResultStore::create(path, info_);
      const Batch x = make_batch(info_, 0, 2);
      s.write_batch(x.samples, x.results);
    }
    EXPECT_EQ(ResultStore::open(path).completed_samples().size(), 2u) << name;
    EXPECT_EQ(ResultStore::open_for_writing(path).completed_samples().size(), 2u) << name;
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a?mode=rw.db", "b#c.db", "c%41 d.db", "file:e.db"}));
}

// One writer at a time: a second create/open_for_writing, in this process or another, is refused at
// once naming the holder; readers are not; the lock goes with its holder, also with kill -9.
TEST_F(StoreTest, SecondWriterIsRefusedNamingTheHolder) {
  const auto path = file("s.db");
  const std::string me = "held by process pid " + std::to_string(::getpid()) + " on host ";
  {
    auto a = ResultStore::create(path, info_);
    const auto msg = input_error([&] { ResultStore::open_for_writing(path); });
    EXPECT_TRUE(contains(msg, path));
    EXPECT_TRUE(contains(msg, me));
    EXPECT_TRUE(contains(msg, "a results store no other process is writing"));
    EXPECT_TRUE(contains(ResultStore::writer(path), "pid " + std::to_string(::getpid())));
    EXPECT_EQ(ResultStore::open(path).run_info().status, "running");  // readers take no lock
    const Batch x = make_batch(info_, 0, 2);
    a.write_batch(x.samples, x.results);
  }
  EXPECT_EQ(ResultStore::writer(path), "");
  EXPECT_FALSE(fs::exists(path + ".lock"));

  // Another process holds it: refused, naming that process; free again once it is killed.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(ready[0]);
    try {
      auto s = ResultStore::open_for_writing(path);
      if (::write(ready[1], "o", 1) != 1) ::_exit(3);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(ready[1]);
  char c = 0;
  pollfd p{ready[0], POLLIN, 0};
  const bool opened = ::poll(&p, 1, 60000) == 1 && ::read(ready[0], &c, 1) == 1 && c == 'o';
  std::string msg;
  if (opened) msg = input_error([&] { ResultStore::open_for_writing(path); });
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(ready[0]);
  ASSERT_TRUE(opened) << "the child did not open the store for writing";
  EXPECT_TRUE(contains(msg, "held by process pid " + std::to_string(pid) + " on host ")) << msg;
  auto again = ResultStore::open_for_writing(path);  // the kernel released the killed holder's lock
  EXPECT_EQ(again.completed_samples().size(), 2u);
  EXPECT_TRUE(contains(input_error([&] { ResultStore::open_for_writing(path); }), me));
}

// A tampered or hostile store is refused with a located message, not read into wrong shapes.
// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
TEST_F(StoreTest, HostileStoreContentsAreRefused) {
  const auto make = [&](const std::string& name) {
    const auto path = file(name);
    auto s = ResultStore::create(path, info_);
    const Batch x = make_batch(info_, 0, 4);
    s.write_batch(x.samples, x.results);
    return path;
  };
  struct Case {
    const char* sql;
    const char* expect;
    bool at_open;
  };
  const Case cases[] = {
      {"DELETE FROM sample_params WHERE sample = 2 AND param = 1", "sample 2 value of parameter 2", false},
      {"DELETE FROM sample_params WHERE sample = 3 AND param = 2", "sample 3 with 2 parameter values", false},
      {"PRAGMA ignore_check_constraints = ON; UPDATE run SET n_samples = -5", "run.n_samples = -5", true},
      {"UPDATE run SET n_samples = 3", "sample 3: expected samples in [0, 3)", false},
      {"UPDATE parameters SET pos = 7 WHERE pos = 2", "parameters.pos = 7", true},
      {"PRAGMA ignore_check_constraints = ON; UPDATE results SET status = 'fine' WHERE sample = 1", "result status \"fine\"", false},
      {"DELETE FROM controllers", "no controllers", true},
      {"DROP TABLE meta; CREATE VIEW meta AS SELECT 'format' AS key, 'sasmc results store' AS value", "not a sasmc results store", true},
  };
  int k = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.sql);
    const auto path = make("h" + std::to_string(k++) + ".db");
    raw_sql(path, c.sql);
    const auto msg = input_error([&] {
      const auto s = ResultStore::open(path);
      (void)s.samples();
      (void)s.results();
    });
    EXPECT_TRUE(contains(msg, path));
    EXPECT_TRUE(contains(msg, c.expect));
    if (c.at_open) {
      EXPECT_TRUE(contains(input_error([&] { ResultStore::open(path); }), c.expect));
    }
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
