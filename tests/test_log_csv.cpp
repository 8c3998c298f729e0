// Robot logs (hw_replay/log_csv.hpp): the DFKI recordings parse through the column map, with their
// timestamp jitter; every file of the malformed corpus tests/data/bad_logs/ is rejected with its
// expected message; skip_bad_rows counts and lists what it skips; written logs read back bit for bit.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "source_dir.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/column_map_toml.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/replay.hpp"

namespace sasmc {
namespace {

const std::string src = sasmc::test::source_dir();
const std::string dfki = src + "/../shared/data/dfki_double_pendulum_sysid/";
const std::vector<std::string> dfki_columns = {"q1", "q2", "q_dot1", "q_dot2", "tau1", "tau2", "tau_meas1", "tau_meas2"};

// SOURCE.md: 4993 and 4979 rows; median step 2.000 ms, max 5.0 and 5.5 ms, 9 and 16 steps > 2.5 ms.
TEST(LogReader, DfkiFilesWithJitter) {
  struct Expect {
    const char* file;
    long rows;
    double max_ms;
    long long_steps;
  };
  for (const Expect& e : {Expect{"design_C.0_sysid_trajectory_00.csv", 4993, 5.0, 9},
                          Expect{"design_C.0_sysid_trajectory_02.csv", 4979, 5.5, 16}}) {
    LogReader r(dfki + e.file, dfki_columns, ColumnMap::dfki());
    double t = 0, t_prev = -1;
    std::vector<double> v;
    double tau_peak = 0;
    while (r.next(t, v)) {
      ASSERT_GT(t, t_prev);
      t_prev = t;
      tau_peak = std::max(tau_peak, std::abs(v[5]));
    }
    EXPECT_EQ(r.rows(), e.rows) << e.file;
    EXPECT_TRUE(r.skipped().empty());
    const auto j = r.jitter();
    EXPECT_EQ(j.steps, e.rows - 1);
    EXPECT_NEAR(j.median_step, 2.0e-3, 2.0e-6) << e.file;  // the histogram's 0.1% bins
    EXPECT_NEAR(j.max_step, e.max_ms * 1e-3, 0.06e-3) << e.file;
    EXPECT_EQ(j.long_steps, e.long_steps) << e.file;
    EXPECT_GT(tau_peak, 0.5);  // tau_con2 = 0.8 cos(10 t) or 0.6 cos(5 t)
  }
}

TEST(LogReader, MalformedCorpusRejectedMessageByMessage) {
  std::ifstream list(src + "/tests/data/bad_logs/expected.txt");
  ASSERT_TRUE(list) << "tests/data/bad_logs/expected.txt";
  std::string line;
  int n = 0;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string file = src + "/tests/data/bad_logs/" + line.substr(0, tab), expect = line.substr(tab + 1);
    ++n;
    try {
      LogReader r(file, {"q1", "q2"});
      double t;
      std::vector<double> v;
      while (r.next(t, v)) {
      }
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), file + expect) << "file " << line.substr(0, tab);
    }
  }
  EXPECT_GE(n, 19);
}

TEST(LogReader, SkipBadRowsCountsAndListsThem) {
  const std::string f = ::testing::TempDir() + "skip.csv";
  std::ofstream(f) << "time,q1,q2\n0,1,2\n0.001,x,2\n0.002,1,2\n0.002,1,2\n0.003,1\n0.004,1,2\n";
  LogReader r(f, {"q1", "q2"}, {}, true);
  double t;
  std::vector<double> v;
  std::vector<double> times;
  while (r.next(t, v)) times.push_back(t);
  EXPECT_EQ(times, (std::vector<double>{0, 0.002, 0.004}));
  ASSERT_EQ(r.skipped().size(), 3u);
  EXPECT_EQ(r.skipped()[0].line, 3);
  EXPECT_EQ(r.skipped()[0].problem, "column q1: not a number: \"x\"");
  EXPECT_EQ(r.skipped()[1].line, 5);
  EXPECT_EQ(r.skipped()[2].line, 6);
  // The structural problems stay errors even when skipping.
  EXPECT_THROW(LogReader(src + "/tests/data/bad_logs/unknown_column.csv", {"q1", "q2"}, {}, true), InputError);
}

TEST(LogReader, ColumnMapNamesTheSource) {
  try {
    LogReader r(dfki + "design_C.0_sysid_trajectory_00.csv", {"q1", "q3"}, ColumnMap::dfki());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: column q3: missing column"), std::string::npos) << e.what();
  }
}

// Round trip: every double LogWriter writes reads back with the same bits.
RC_GTEST_PROP(LogWriter, RoundTripIsBitExact, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(1, 200);
  const auto raw = *rc::gen::container<std::vector<std::uint64_t>>(n * 3, rc::gen::arbitrary<std::uint64_t>());
  const std::string f = ::testing::TempDir() + "roundtrip.csv";
  std::vector<std::vector<double>> rows;
  {
    LogWriter w(f, {"a", "b"});
    double t = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> row(2);
      for (int j = 0; j < 2; ++j) {
        double d;
        std::uint64_t bits = raw[3 * i + j];
        std::memcpy(&d, &bits, sizeof d);
        if (!std::isfinite(d)) d = static_cast<double>(bits >> 11) * 1e-300;
        row[static_cast<std::size_t>(j)] = d;
      }
      t += 1e-3 + static_cast<double>(raw[3 * i + 2] % 1000) * 1e-9;
      w.row(t, row);
      rows.push_back({t, row[0], row[1]});
    }
    w.close();
  }
  LogReader r(f, {"a", "b"});
  double t;
  std::vector<double> v;
  std::size_t i = 0;
  while (r.next(t, v)) {
    RC_ASSERT(i < rows.size());
    RC_ASSERT(std::memcmp(&t, &rows[i][0], sizeof t) == 0);
    RC_ASSERT(std::memcmp(&v[0], &rows[i][1], sizeof t) == 0);
    RC_ASSERT(std::memcmp(&v[1], &rows[i][2], sizeof t) == 0);
    ++i;
  }
  RC_ASSERT(i == rows.size());
}

// A reader whose constructor throws on a bad header closes its file (the FILE*
// is owned by a member, destroyed on the exception path). 5,000 rejected logs in one process leave
// the open-descriptor count of /proc/self/fd as it was; before the fix each one leaked a descriptor
// and a long fuzzing run stopped at "Too many open files".
std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

TEST(LogReader, RejectedLogsLeakNoDescriptor) {
  const std::string bad = src + "/tests/data/bad_logs/";
  const std::vector<std::string> files = {"duplicate_column.csv", "empty.csv", "missing_time.csv", "unknown_column.csv",
                                          "empty_header_name.csv"};
  const std::vector<std::string> cols = {"q1", "q2"};
  const std::size_t before = open_descriptors();
  long rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    try {
      LogReader r(bad + files[static_cast<std::size_t>(i) % files.size()], cols);
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, 5000);
  EXPECT_EQ(open_descriptors(), before);
  // The writer too: a bad column name is rejected after the file was opened.
  const std::string out = ::testing::TempDir() + "sasmc_fd_leak.csv";
  for (int i = 0; i < 1000; ++i) EXPECT_THROW(LogWriter(out, {"q1", "bad,name"}), InputError);
  EXPECT_EQ(open_descriptors(), before);
  std::filesystem::remove(out);
}

TEST(LogWriter, RejectsNonFiniteValuesAndBadNames) {
  const std::string f = ::testing::TempDir() + "w.csv";
  LogWriter w(f, {"a"});
  EXPECT_THROW(w.row(0.0, {std::nan("")}), InputError);
  EXPECT_THROW(w.row(0.0, {1.0, 2.0}), InputError);
  EXPECT_THROW(LogWriter(f, {"a,b"}), InputError);
}

}  // namespace
}  // namespace sasmc

// -- logs and column maps from elsewhere ---------------------------------------------------------------

namespace sasmc {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string error_text(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not an InputError) ") + e.what();
  }
  return "(no error)";
}

}  // namespace

// A row (or a whole file) without a newline was held in memory however long it grew: now a line
// longer than 1 MiB is an error at its line, in the reader and in log_header().
TEST(LogReader, LineLongerThanOneMebibyteIsRefusedAtItsLine) {
  const std::string row(3u << 20, '7');
  const std::string p = write_temp("long_line.csv", "time,q1\n0,1\n" + row + "\n");
  const std::string e = error_text([&] {
    LogReader r(p, {"q1"});
    double t = 0;
    std::vector<double> v;
    while (r.next(t, v)) {
    }
  });
  EXPECT_NE(e.find("long_line.csv:3: line longer than 1 MiB"), std::string::npos) << e.substr(0, 300);
  const std::string h = write_temp("long_header.csv", "time," + row + "\n0,1\n");
  const std::string eh = error_text([&] { log_header(h); });
  EXPECT_NE(eh.find("long_header.csv:1: header line longer than 1 MiB"), std::string::npos) << eh.substr(0, 300);
  const std::string er = error_text([&] { LogReader r(h, {"q1"}); });
  EXPECT_NE(er.find("long_header.csv:1: line longer than 1 MiB"), std::string::npos) << er.substr(0, 300);
}

// q1 = "time" left q1 at 0 in every row (the time column is read as the timestamps first), and one
// header bound to two logical columns filled only the first: both are errors now.
TEST(LogReader, ColumnMapBindingTimeOrOneHeaderTwiceIsRefused) {
  const std::string log = write_temp("bind.csv", "time,a,b\n0,1,2\n0.1,3,4\n");
  ColumnMap time_map;
  time_map.source = {{"q1", "time"}, {"q2", "a"}};
  time_map.ignored = {"b"};
  const std::string e1 = error_text([&] { LogReader r(log, {"q1", "q2"}, time_map); });
  EXPECT_NE(e1.find("bind.csv:1: column time: mapped to q1"), std::string::npos) << e1;
  ColumnMap twice;
  twice.source = {{"q1", "a"}, {"q2", "a"}};
  twice.ignored = {"b"};
  const std::string e2 = error_text([&] { LogReader r(log, {"q1", "q2"}, twice); });
  EXPECT_NE(e2.find("bind.csv:1: column a: mapped to both q1 and q2"), std::string::npos) << e2;
  const std::string toml = write_temp("bind_time.toml", "[columns]\nq1 = \"time\"\nq2 = \"a\"\n");
  const std::string e3 = error_text([&] { load_column_map(toml); });
  EXPECT_NE(e3.find("bind_time.toml:2: columns.q1 = \"time\": expected a header other than time"), std::string::npos) << e3;
}

// A column map is a file from elsewhere: it gets the text check the other TOML readers make (non-ASCII
// bytes outside strings are refused with their line before toml++ reads the file), and a missing one
// is a located error.
TEST(LogReader, ColumnMapTextIsCheckedBeforeTomlReadsIt) {
  const std::string bad = write_temp("non_ascii.toml", "[columns]\nq1 = \"a\"\n\xc3\xa9 = \"b\"\n");
  const std::string e1 = error_text([&] { load_column_map(bad); });
  EXPECT_NE(e1.find("non_ascii.toml:3: TOML syntax"), std::string::npos) << e1;
  const std::string e2 = error_text([&] { load_column_map(bad + ".missing"); });
  EXPECT_NE(e2.find("(cannot open)"), std::string::npos) << e2;
}

}  // namespace sasmc
