// Robot logs as CSV: a header row, a `time` column in seconds, other columns named.
//
// LogReader streams a file in constant memory (a fixed read buffer; timestamp jitter in a fixed
// log-spaced histogram, quantiles.hpp). Reading is strict: a missing or unknown column, a row with the wrong number
// of fields, a non-numeric, NaN or infinite cell, a non-increasing (duplicate or backward)
// timestamp, a last line without its newline (truncated) and an empty file are each an InputError
//   FILE:LINE: column NAME: PROBLEM
// Nothing is skipped silently; with skip_bad_rows a bad data row is skipped, counted and listed
// (line and problem), and the header, an empty file and a truncated last line stay errors.
//
// A ColumnMap lets a log with other names load unedited: each logical column the caller asks for
// names the file's header it comes from, and `ignored` lists the file's other columns (any column
// neither mapped nor ignored is unknown). LogWriter writes the same format, with every number in
// its shortest round-trip form so that a written log reads back bit for bit.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sasmc/core/atomic_file.hpp"
#include "sasmc/core/file.hpp"

namespace sasmc {

struct BagMapping;  // bag.hpp
class BagRows;

struct ColumnMap {
  std::map<std::string, std::string> source;  // logical name → header in the file (identity if absent)
  std::vector<std::string> ignored;           // file columns that are known but not used
  // A ROS 2 bag's mapping (bag.hpp): set, the log is a bag read through it (is_bag()), not a CSV.
  std::shared_ptr<const BagMapping> bag;
  // The DFKI double pendulum's files (../shared/data/dfki_double_pendulum_sysid/SOURCE.md) onto the
  // logical names q1, q2, q_dot1, q_dot2, tau1, tau2 (commanded), tau_meas1, tau_meas2.
  static ColumnMap dfki();
};

struct SkippedRow {
  long line = 0;
  std::string problem;
};

// Timestamp steps: median (to 0.1% relative), max, and the count above 1.25 × median.
struct JitterStats {
  long steps = 0;
  double median_step = 0.0, max_step = 0.0, min_step = 0.0;
  long long_steps = 0;  // steps > 1.25 × median
  double max_step_time = 0.0;  // time at the end of the longest step
};

class LogReader {
 public:
  // `columns` are the logical names wanted besides time, in the order next() fills them.
  LogReader(const std::string& path, const std::vector<std::string>& columns, const ColumnMap& map = {},
            bool skip_bad_rows = false);
  ~LogReader();  // defined where LogQuantiles is complete
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next good row: its time and the wanted columns. false at the end of the file.
  bool next(double& time, std::vector<double>& values);

  long rows() const noexcept { return rows_; }        // good data rows read so far
  long line() const noexcept { return line_; }        // line of the last row returned (1 = header)
  const std::vector<SkippedRow>& skipped() const noexcept { return skipped_; }
  JitterStats jitter() const;
  const std::vector<std::string>& header() const noexcept { return header_; }
  // A bag: its format and how its topics were aligned (bag.hpp); empty for a CSV.
  std::string bag_format() const;
  std::string bag_alignment() const;

 private:
  bool next_from_bag(double& time, std::vector<double>& values);
  void count_step(double t);
  bool read_line(std::string_view& out);
  [[noreturn]] void fail(long line, const std::string& column, const std::string& problem) const;

  std::string path_;
  File f_;  // owned: closed on every path, also when the constructor throws
  std::unique_ptr<char[]> buf_;  // kBuffer bytes, not zeroed (fread fills what is read)
  std::size_t begin_ = 0, end_ = 0;
  bool eof_ = false;
  std::string carry_;  // a line that straddles two buffer fills
  std::vector<std::string> header_;
  std::vector<int> slot_of_field_;  // per file column: index in values (−1 ignored, −2 time)
  std::size_t n_wanted_ = 0;
  std::vector<std::string> wanted_names_;  // per file column: the name used in messages
  bool skip_bad_ = false;
  long line_ = 0, rows_ = 0;
  double last_time_ = 0.0;
  bool have_time_ = false;
  std::vector<SkippedRow> skipped_;
  std::unique_ptr<BagRows> bag_;       // a bag's rows (bag.hpp), or null for a CSV
  std::vector<double> bag_row_;        // its columns, before the wanted ones are picked
  std::vector<std::size_t> bag_slot_;  // wanted column i -> index in bag_row_
  // Timestamp steps: quantiles to 0.1% (log-spaced bins from 1e-9 s to 1e5 s, quantiles.hpp).
  std::unique_ptr<class LogQuantiles> step_q_;
  long steps_ = 0;
  double max_step_ = 0.0, min_step_ = 0.0, max_step_time_ = 0.0;
};

// Writes whole or not at all (AtomicFile): the rows go to a temporary file beside `path`, and close()
// makes it the file. A writer destroyed without close() (a replay that failed at row 5000) leaves
// no file, not a shorter log that reads as a whole one.
class LogWriter {
 public:
  LogWriter(const std::string& path, const std::vector<std::string>& columns);  // columns after "time"
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  void row(double time, const std::vector<double>& values);
  void close();  // flushes, syncs and renames; errors name the file

 private:
  std::string path_;
  AtomicFile f_;
  std::size_t n_ = 0;
  std::string line_;
};

}  // namespace sasmc
