// Outputs that names from files cannot subvert, and files written whole or not at all: the atomic
// writer (core/atomic_file.hpp), the names' sinks (core/names.hpp: file stems, gnuplot quoting; the
// report's HTML cells), and the writers built on them (LogWriter, the report page).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sasmc/analysis/run/output.hpp"
#include "sasmc/analysis/report/report.hpp"
#include "sasmc/core/atomic_file.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/names.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {
namespace {

namespace fs = std::filesystem;

// A fresh empty folder per test.
std::string fresh_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("sasmc_untrusted_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::recursive_directory_iterator(dir)) v.push_back(fs::relative(e.path(), dir).string());
  std::sort(v.begin(), v.end());
  return v;
}

// -- the atomic writer ----------------------------------------------------------------------------

TEST(AtomicFile, CommitReplacesTheTargetWhole) {
  const std::string d = fresh_dir("commit"), p = d + "/out.csv";
  write_file_atomic(p, "old\n", "--out");
  AtomicFile f(p, "--out");
  f.write("new ");
  EXPECT_EQ(slurp(p), "old\n") << "the target changed before commit";
  f.write("text\n");
  f.commit();
  EXPECT_EQ(slurp(p), "new text\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"out.csv"}) << "a temporary file was left beside the target";
}

TEST(AtomicFile, AWriterDestroyedWithoutCommitLeavesNothing) {
  const std::string d = fresh_dir("abandon"), p = d + "/out.csv";
  {
    AtomicFile f(p, "--out");
    f.write("half a file");
  }
  EXPECT_TRUE(entries(d).empty()) << "an abandoned write left a file";
  write_file_atomic(p, "whole\n", "--out");
  {
    AtomicFile f(p, "--out");
    f.write("half");
  }
  EXPECT_EQ(slurp(p), "whole\n") << "an abandoned write changed the existing file";
}

TEST(AtomicFile, AnUnwritableFolderIsALocatedErrorAndLeavesNothing) {
  const std::string p = "/nonexistent_sasmc_dir/x.json";
  try {
    AtomicFile f(p, "--json");
    FAIL() << "no error for " << p;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--json");
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

// LogWriter (replay --out, --residual-out, convert): a replay that fails half-way leaves no
// well-formed shorter log that LogReader would accept as a whole one.
TEST(LogWriter, AWriterNotClosedLeavesNoShorterLog) {
  const std::string d = fresh_dir("logwriter"), p = d + "/replay.csv";
  {
    LogWriter w(p, {"tau1"});
    for (int i = 0; i < 5000; ++i) w.row(0.001 * i, {1.0 * i});
    // an error at row 5000: the writer goes out of scope without close()
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_TRUE(entries(d).empty());
  {
    LogWriter w(p, {"tau1"});
    w.row(0.0, {1.0});
    w.close();
  }
  EXPECT_EQ(slurp(p), "time,tau1\n0,1\n");
}

// -- names ----------------------------------------------------------------------------------------

TEST(Names, FileStemKeepsANameInsideItsFolder) {
  EXPECT_EQ(file_stem("SSMC I(ii)"), "SSMC_I_ii");
  EXPECT_EQ(file_stem("AC(i)"), "AC_i");
  for (const std::string hostile : {"../x", "/etc/passwd", "a/../../b", "..", ".hidden", "a\\b", "a\nb", "x`y`", ""}) {
    const std::string s = file_stem(hostile);
    EXPECT_FALSE(s.empty());
    EXPECT_EQ(s.find('/'), std::string::npos) << hostile << " -> " << s;
    EXPECT_EQ(s.find('\\'), std::string::npos) << hostile << " -> " << s;
    EXPECT_NE(s.front(), '.') << hostile << " -> " << s;
    EXPECT_EQ(control_char_at(s), std::string::npos) << hostile << " -> " << s;
    EXPECT_EQ(s.find('`'), std::string::npos) << hostile << " -> " << s;
  }
  EXPECT_NE(file_stem("a/b"), file_stem("a\\b"));  // encoded, so the two stay apart
}

TEST(Names, TwoNamesOfOneStemAreAnError) {
  EXPECT_NO_THROW(file_stems({"SASMC I", "SASMC II", "AC(i)"}, "controllers"));
  EXPECT_THROW(file_stems({"AC(i)", "AC i"}, "controllers"), InputError);
  EXPECT_NO_THROW(file_stems({"AC(i)", "AC(i)"}, "controllers"));  // one name twice is one file
}

TEST(Names, GnuplotQuotingShowsTheNameAndExpandsNothing) {
  EXPECT_EQ(gp_quote("x`touch F`$(touch G)\"y'"), "'x`touch F`$(touch G)\"y'''");
  EXPECT_EQ(gp_quote("a\n!touch H"), "'a!touch H'");  // no newline: "!touch H" never starts a line
  EXPECT_EQ(strip_control("a\r\nb\x1b"), "ab");
}

TEST(Names, RequireNameRefusesControlCharacters) {
  EXPECT_NO_THROW(require_name("controller.name", "SASMC II"));
  try {
    require_name("controller.name", "a\n!touch H");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a\\n!touch H"), std::string::npos) << e.what();
  }
  EXPECT_THROW(require_name("x", ""), InputError);
}

TEST(Names, ScenarioParserRefusesANewlineInAControllerNameWithItsLine) {
  const std::string base = "[scenario]\nname = \"t\"\n[robot]\nmodel = \"scara2\"\n";
  try {
    (void)parse_scenario(base + "[[controller]]\npreset = \"SASMC II\"\nname = \"a\\n!touch H\"\n", "f.toml");
    FAIL() << "accepted a name with a newline";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("f.toml:7"), std::string::npos) << w;
    EXPECT_NE(w.find("control characters"), std::string::npos) << w;
  }
  // Two controllers whose file names would be one.
  try {
    (void)parse_scenario(base + "[[controller]]\npreset = \"AC(i)\"\n[[controller]]\npreset = \"AC(i)\"\nname = \"AC i\"\n", "f.toml");
    FAIL() << "accepted two names of one file stem";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.toml:9"), std::string::npos) << e.what();
  }
}

// run --csv: a name with / and .. writes inside the folder; two names of one stem are refused before
// anything is written.
TEST(Names, CsvFilesOfHostileNamesStayInTheirFolder) {
  const std::string d = fresh_dir("csv");
  std::vector<NamedRun> runs(2);
  runs[0].first = "../../escaped";
  runs[1].first = "/tmp/abs";
  write_csv_dir(d + "/csv", runs);
  const auto e = entries(d);
  ASSERT_EQ(e.size(), 3u) << "expected csv/ and two files";
  for (const auto& x : e) EXPECT_EQ(x.rfind("csv", 0), 0u) << x;
  std::vector<NamedRun> clash(2);
  clash[0].first = "AC(i)";
  clash[1].first = "AC i";
  const std::string d2 = fresh_dir("csv_clash");
  EXPECT_THROW(write_csv_dir(d2 + "/csv", clash), InputError);
  EXPECT_FALSE(fs::exists(d2 + "/csv"));
}

// The report page: names reach gnuplot (titles, keys, tics, comment lines, data headers) and HTML
// (tables, captions) as data only.
TEST(Report, HostileNamesRunNoCommandAndShowAsWritten) {
  const std::string d = fresh_dir("report");
  const std::string cwd = fs::current_path().string();
  fs::current_path(d);  // a command that ran would create its file here or in the report folder
  const std::string bq = "x`touch F`$(touch G)\"y'", nl = "a\n!touch H";
  {
    report::Page page(d + "/rep", "report of " + bq);
    report::Figure f;
    f.name = "hostile";
    f.title = nl + " and " + bq;
    f.xlabel = bq;
    f.ylabel = nl;
    f.columns = {"t", nl, bq};
    f.rows = {{"0", "1", "2"}, {"1", "2", "3"}};
    f.setup = "set xtics (" + gp_quote(nl) + " 0, " + gp_quote(bq) + " 1)";
    f.plot = "plot @DATA@ using 1:2 with lines title " + report::gp_title(nl) + ", @DATA@ using 1:3 with lines title " +
             report::gp_title(bq);
    page.figure(f);
    page.table({"controller", "file"}, std::vector<std::vector<report::Cell>>{{bq, report::Cell::link("data/hostile.dat", nl)}});
    page.write();
  }
  fs::current_path(cwd);
  for (const char* made : {"F", "G", "H"}) {
    EXPECT_FALSE(fs::exists(d + "/" + made)) << "a name ran a command (" << made << ")";
    EXPECT_FALSE(fs::exists(d + "/rep/" + made)) << "a name ran a command (" << made << ")";
    EXPECT_FALSE(fs::exists(d + "/rep/data/" + made)) << "a name ran a command (" << made << ")";
  }
  const std::string gp = slurp(d + "/rep/data/hostile.gp");
  std::istringstream lines(gp);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_NE(line.rfind("!", 0), 0u) << "a script line starts a shell command: " << line;
    EXPECT_EQ(line.find("\"x`"), std::string::npos) << "a name in a double-quoted string: " << line;
  }
  EXPECT_NE(slurp(d + "/rep/data/hostile.dat").find("# t a!touch H"), std::string::npos);
  const std::string html = slurp(d + "/rep/index.html");
  EXPECT_NE(html.find("<td>x`touch F`$(touch G)&quot;y'</td>"), std::string::npos) << "the name is not shown as written";
  EXPECT_NE(html.find("<a href=\"data/hostile.dat\">a\n!touch H</a>"), std::string::npos) << "the link is not a link";
  EXPECT_TRUE(fs::exists(d + "/rep/hostile.png"));
  EXPECT_TRUE(fs::exists(d + "/rep/hostile.svg"));
  for (const auto& e : entries(d + "/rep")) EXPECT_EQ(e.find("partial"), std::string::npos) << "left behind: " << e;
  EXPECT_THROW(report::Cell::link("../x", "y"), std::logic_error);
  EXPECT_THROW(report::Cell::link("a\"onclick=\"x", "y"), std::logic_error);
}

}  // namespace
}  // namespace sasmc
