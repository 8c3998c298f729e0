#include "sasmc/hw_replay/log_csv.hpp"

#include "sasmc/hw_replay/bag.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <set>
#include <string_view>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/quantiles.hpp"
#include "sasmc/hw_replay/replay.hpp"

namespace sasmc {

namespace {

constexpr std::size_t kBuffer = 1 << 20;
// A line longer than this is not a log's row (a row of 1000 columns of 17-digit numbers is 18 kB):
// without a bound, a file without newlines would be held whole in memory.
constexpr std::size_t kMaxLine = std::size_t{1} << 20;
constexpr const char* kTooLong = "line longer than 1 MiB (kMaxLine: not a log's row, or a file without newlines)";

// An InputError whose message is "FILE:LINE: column NAME: PROBLEM".
class LogError : public InputError {
 public:
  LogError(const std::string& where, const std::string& problem)
      : InputError(where, "(log)", problem), message_(where + ": " + problem) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

std::string show(std::string_view s) {
  std::string out = "\"";
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) out += "...";
  return out + "\"";
}

}  // namespace

ColumnMap ColumnMap::dfki() {
  ColumnMap m;
  m.source = {{"q1", "pos_meas1"},     {"q2", "pos_meas2"},     {"q_dot1", "vel_meas1"},   {"q_dot2", "vel_meas2"},
              {"tau1", "tau_con1"},    {"tau2", "tau_con2"},    {"tau_meas1", "tau_meas1"}, {"tau_meas2", "tau_meas2"}};
  m.ignored = {"pos_filt1", "pos_filt2", "vel_filt1", "vel_filt2", "tau_fric1", "tau_fric2"};
  return m;
}

LogReader::LogReader(const std::string& path, const std::vector<std::string>& columns, const ColumnMap& map,
                     bool skip_bad_rows)
    : path_(path), buf_(std::make_unique_for_overwrite<char[]>(kBuffer)), n_wanted_(columns.size()), skip_bad_(skip_bad_rows), step_q_(std::make_unique<LogQuantiles>(1e-9, 1e5)) {
  if (map.bag) {  // a ROS 2 bag (bag.hpp): its rows, the wanted columns picked from the mapping's
    bag_ = std::make_unique<BagRows>(path, *map.bag);
    const auto given = map.bag->columns();
    header_ = {"time"};
    header_.insert(header_.end(), given.begin(), given.end());
    for (const auto& c : columns) {
      const auto it = std::find(given.begin(), given.end(), c);
      if (it == given.end()) {
        std::string all;
        for (const auto& g : given) all += (all.empty() ? "" : ", ") + g;
        throw InputError(map.bag->path + ": column " + c, "(not given)",
                         "a column the bag mapping gives (" + all + "; [command] gives tau, state.velocity q_dot, state.effort tau_meas)");
      }
      bag_slot_.push_back(static_cast<std::size_t>(it - given.begin()));
    }
    return;
  }
  f_ = open_file(path.c_str(), "rb");
  if (!f_) throw LogError(path, "cannot be opened for reading (" + std::string(std::strerror(errno)) + ")");
  std::string_view head;
  if (!read_line(head)) fail(1, "", "empty file (expected a header row with a time column)");
  line_ = 1;
  if (!head.empty() && head.back() == '\r') head.remove_suffix(1);
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = head.find(',', pos);
    header_.emplace_back(head.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  std::set<std::string> seen;
  for (const auto& h : header_) {
    if (h.empty()) fail(1, "", "empty column name in the header");
    if (!seen.insert(h).second) fail(1, h, "duplicate column in the header");
  }
  // Sources of the wanted columns.
  std::vector<std::string> source(columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) {
    auto it = map.source.find(columns[i]);
    source[i] = it == map.source.end() ? columns[i] : it->second;
    // One file column feeds one logical column, and time is its own: a second binding would be left
    // unfilled (0) without a word.
    if (source[i] == "time")
      fail(1, source[i], "mapped to " + columns[i] + " (the time column is the timestamps; it cannot also be " + columns[i] + ")");
    for (std::size_t k = 0; k < i; ++k)
      if (source[k] == source[i]) fail(1, source[i], "mapped to both " + columns[k] + " and " + columns[i] + " (one column each)");
  }
  slot_of_field_.assign(header_.size(), -1);
  wanted_names_ = header_;
  bool have_time = false;
  for (std::size_t j = 0; j < header_.size(); ++j) {
    const auto& h = header_[j];
    if (h == "time") {
      slot_of_field_[j] = -2;
      have_time = true;
      continue;
    }
    const auto it = std::find(source.begin(), source.end(), h);
    if (it != source.end()) {
      slot_of_field_[j] = static_cast<int>(it - source.begin());
      continue;
    }
    if (std::find(map.ignored.begin(), map.ignored.end(), h) != map.ignored.end()) continue;
    // A column the map knows but the caller did not ask for is not unknown.
    if (std::any_of(map.source.begin(), map.source.end(), [&](const auto& kv) { return kv.second == h; })) continue;
    std::string known = "time";
    for (const auto& s : source) known += ", " + s;
    for (const auto& [logical, file_column] : map.source)
      if (std::find(source.begin(), source.end(), file_column) == source.end()) known += ", " + file_column;
    for (const auto& s : map.ignored) known += ", " + s;
    fail(1, h, "unknown column (known: " + known + ")");
  }
  if (!have_time) fail(1, "time", "missing column (the timestamps in seconds)");
  for (std::size_t i = 0; i < source.size(); ++i)
    if (std::find(header_.begin(), header_.end(), source[i]) == header_.end())
      fail(1, source[i], "missing column" + (source[i] != columns[i] ? " (for " + columns[i] + ")" : std::string()));
}

LogReader::~LogReader() = default;

void LogReader::fail(long line, const std::string& column, const std::string& problem) const {
  throw LogError(path_ + ":" + std::to_string(line) + (column.empty() ? "" : ": column " + column), problem);
}


bool LogReader::read_line(std::string_view& out) {
  carry_.clear();
  while (true) {
    if (begin_ < end_) {
      const char* p = buf_.get() + begin_;
      const void* nl = std::memchr(p, '\n', end_ - begin_);
      if (nl) {
        const std::size_t len = static_cast<const char*>(nl) - p;
        if (carry_.size() + len > kMaxLine) fail(line_ + 1, "", kTooLong);
        if (carry_.empty()) {
          out = std::string_view(p, len);
        } else {
          carry_.append(p, len);
          out = carry_;
        }
        begin_ += len + 1;
        return true;
      }
      if (carry_.size() + (end_ - begin_) > kMaxLine) fail(line_ + 1, "", kTooLong);
      carry_.append(p, end_ - begin_);
      begin_ = end_;
    }
    if (eof_) {
      if (carry_.empty()) return false;
      fail(line_ + 1, "", "truncated last line (no newline at the end of the file): " + show(carry_));
    }
    end_ = std::fread(buf_.get(), 1, kBuffer, f_.get());
    begin_ = 0;
    if (end_ < kBuffer) {
      if (std::ferror(f_.get())) fail(line_ + 1, "", "read error");
      eof_ = true;
    }
  }
}

std::string LogReader::bag_format() const { return bag_ ? bag_->format() : std::string(); }
std::string LogReader::bag_alignment() const { return bag_ ? bag_->alignment() : std::string(); }

void LogReader::count_step(double t) {
  if (have_time_) {
    const double step = t - last_time_;
    step_q_->add(step);
    if (steps_ == 0 || step > max_step_) {
      max_step_ = step;
      max_step_time_ = t;
    }
    if (steps_ == 0 || step < min_step_) min_step_ = step;
    ++steps_;
  }
  last_time_ = t;
  have_time_ = true;
}

bool LogReader::next_from_bag(double& time, std::vector<double>& values) {
  double t = 0.0;
  while (bag_->next(t, bag_row_)) {
    ++line_;
    if (have_time_ && !(t > last_time_)) {
      char b[160];
      std::snprintf(b, sizeof b, "%.17g s %s the previous message's %.17g s (timestamps must increase)", t,
                    t == last_time_ ? "repeats" : "is before", last_time_);
      if (!skip_bad_) throw InputError(bag_->where() + ": time", format_value(t), b);
      skipped_.push_back({line_, bag_->where() + ": " + b});
      continue;
    }
    for (std::size_t i = 0; i < bag_slot_.size(); ++i) values[i] = bag_row_[bag_slot_[i]];
    count_step(t);
    time = t;
    ++rows_;
    return true;
  }
  if (rows_ == 0)
    throw InputError(path_, "(no rows)", "state messages on the mapping's topic" +
                                            std::string(bag_->skipped_before_command() > 0 ? " after the first command" : ""));
  return false;
}

bool LogReader::next(double& time, std::vector<double>& values) {
  values.resize(n_wanted_);
  if (bag_) return next_from_bag(time, values);
  std::string_view s;
  while (read_line(s)) {
    ++line_;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    std::string problem, column;
    double t = 0.0;
    std::size_t field = 0, pos = 0;
    while (problem.empty()) {
      const std::size_t comma = s.find(',', pos);
      const std::string_view cell = s.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
      if (field >= header_.size()) {
        problem = "more fields than the header's " + std::to_string(header_.size());
        break;
      }
      const int slot = slot_of_field_[field];
      if (slot != -1) {
        double v = 0.0;
        const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (ec != std::errc() || end != cell.data() + cell.size() || cell.empty()) {
          column = header_[field];
          problem = "not a number: " + show(cell);
        } else if (!std::isfinite(v)) {
          column = header_[field];
          problem = std::string(std::isnan(v) ? "NaN" : "infinite value") + ": " + show(cell);
        } else if (slot == -2) {
          t = v;
        } else {
          values[static_cast<std::size_t>(slot)] = v;
        }
      }
      ++field;
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    if (problem.empty() && field != header_.size())
      problem = std::to_string(field) + " fields, the header has " + std::to_string(header_.size());
    if (problem.empty() && have_time_ && !(t > last_time_)) {
      column = "time";
      char b[160];
      std::snprintf(b, sizeof b, "timestamp %.17g %s the previous row's %.17g (timestamps must increase)", t,
                    t == last_time_ ? "repeats" : "is before", last_time_);
      problem = b;
    }
    if (!problem.empty()) {
      if (!skip_bad_) fail(line_, column, problem);
      skipped_.push_back({line_, (column.empty() ? "" : "column " + column + ": ") + problem});
      continue;
    }
    count_step(t);
    time = t;
    ++rows_;
    return true;
  }
  if (rows_ == 0) fail(line_ + 1, "", "no data rows after the header");
  return false;
}

JitterStats LogReader::jitter() const {
  JitterStats j;
  j.steps = steps_;
  if (steps_ == 0) return j;
  j.max_step = max_step_;
  j.min_step = min_step_;
  j.max_step_time = max_step_time_;
  j.median_step = step_q_->quantile(0.5);
  j.long_steps = step_q_->count_above(1.25 * j.median_step);
  return j;
}

std::vector<std::string> log_header(const std::string& path, const ColumnMap& map) {
  if (!map.bag) return log_header(path);
  std::vector<std::string> h = {"time"};
  for (const auto& c : map.bag->columns()) h.push_back(c);
  return h;
}

std::vector<std::string> log_header(const std::string& path) {
  const File f = open_file(path.c_str(), "rb");
  if (!f) throw LogError(path, "cannot be opened for reading (" + std::string(std::strerror(errno)) + ")");
  std::string line;
  int c = 0;
  while ((c = std::fgetc(f.get())) != EOF && c != '\n') {
    if (line.size() >= kMaxLine)
      throw LogError(path + ":1", "header line longer than " + std::to_string(kMaxLine >> 20) + " MiB (kMaxLine; not a log's header, or no newlines)");
    line += static_cast<char>(c);
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> h;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    h.push_back(line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return h;
}

LogWriter::LogWriter(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), f_(path, "output log"), n_(columns.size()) {
  std::string h = "time";
  for (const auto& c : columns) {
    if (c.empty() || c.find_first_of(",\n\r") != std::string::npos || c == "time")
      throw LogError(path, "column name " + show(c) + " (expected a non-empty name without commas, not \"time\")");
    h += "," + c;
  }
  h += "\n";
  f_.write(h);
}

void LogWriter::row(double time, const std::vector<double>& values) {
  if (values.size() != n_)
    throw LogError(path_, std::to_string(values.size()) + " values for " + std::to_string(n_) + " columns");
  line_.clear();
  char b[32];
  if (!std::isfinite(time)) throw LogError(path_, "time " + std::to_string(time) + " (expected a finite value)");
  for (double v : values)
    if (!std::isfinite(v)) throw LogError(path_, "value " + std::to_string(v) + " at t = " + std::to_string(time) + " (expected finite values)");
  auto put = [&](double v) {
    const auto r = std::to_chars(b, b + sizeof b, v);  // shortest round-trip form
    line_.append(b, r.ptr);
  };
  put(time);
  for (double v : values) {
    line_ += ',';
    put(v);
  }
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), f_.stream()) != line_.size()) throw LogError(path_, "write failed");
}

void LogWriter::close() {
  if (!f_.committed()) f_.commit();
}

}  // namespace sasmc
