// A desired trajectory read from a log: q_d from the columns q_d1..n, and q̇_d,
// q̈_d from q_d_dot1..n and q_d_ddot1..n when the log has them, else from the Savitzky–Golay fit of
// q_d at the log's own timestamps (smoothing.hpp, the differentiator of the residual mode). The
// first and last half-width rows have no centred window: they take the derivatives of the nearest
// fitted row. Evaluated at a log row's time it returns that row; between rows, the last row at or
// before t (held). Memory: the q_d columns of the whole log (a replay of a recorded run, not a
// stream of unbounded length).
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/smoothing.hpp"

namespace sasmc {

template <int N>
class LogTrajectory {
 public:
  // has(logical) tells whether the log (after the column map) has a logical column.
  template <typename Has>
  static LogTrajectory load(const std::string& path, const ColumnMap& map, const Has& has, bool skip_bad_rows,
                            const SgOptions& sg) {
    LogTrajectory tr;
    auto names = [](const char* base) {
      std::vector<std::string> v;
      for (int i = 1; i <= N; ++i) v.push_back(base + std::to_string(i));
      return v;
    };
    auto all = [&](const char* base) {
      for (const auto& c : names(base))
        if (!has(c)) return false;
      return true;
    };
    if (!all("q_d")) throw InputError(path, "no columns q_d1..q_d" + std::to_string(N), "a log with the desired positions");
    tr.dot_from_log_ = all("q_d_dot");
    tr.ddot_from_log_ = tr.dot_from_log_ && all("q_d_ddot");
    std::vector<std::string> cols = names("q_d");
    if (tr.dot_from_log_) {
      const auto d = names("q_d_dot");
      cols.insert(cols.end(), d.begin(), d.end());
    }
    if (tr.ddot_from_log_) {
      const auto d = names("q_d_ddot");
      cols.insert(cols.end(), d.begin(), d.end());
    }
    LogReader r(path, cols, map, skip_bad_rows);
    double t = 0.0;
    std::vector<double> v;
    while (r.next(t, v)) {
      Desired<N> d;
      for (int i = 0; i < N; ++i) {
        d.q_d[i] = v[static_cast<std::size_t>(i)];
        d.q_d_dot[i] = tr.dot_from_log_ ? v[static_cast<std::size_t>(N + i)] : 0.0;
        d.q_d_ddot[i] = tr.ddot_from_log_ ? v[static_cast<std::size_t>(2 * N + i)] : 0.0;
      }
      tr.t_.push_back(t);
      tr.d_.push_back(d);
    }
    if (tr.t_.empty()) throw InputError(path, "no data rows", "a log with at least one row for q_d");
    if (!tr.ddot_from_log_) tr.differentiate(sg);
    return tr;
  }

  Desired<N> operator()(double t) const noexcept {
    auto it = std::upper_bound(t_.begin(), t_.end(), t);
    const std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
    return d_[k];
  }

  bool derivatives_from_log() const noexcept { return ddot_from_log_; }
  bool velocity_from_log() const noexcept { return dot_from_log_; }
  std::size_t rows() const noexcept { return t_.size(); }

 private:
  // q̇_d (unless logged) and q̈_d by the Savitzky–Golay fit of q_d at the log's timestamps.
  void differentiate(const SgOptions& sg) {
    const std::size_t n = t_.size(), m = static_cast<std::size_t>(sg.half_width);
    if (n < 2 * m + 1)
      throw InputError("--sg-half-width", std::to_string(sg.half_width),
                       "a window of at most the log's " + std::to_string(n) + " rows to differentiate q_d");
    SgDifferentiator<N, std::size_t> f(sg);
    std::size_t first = n, last = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (const auto o = f.push(t_[k], d_[k].q_d, k)) {
        if (!dot_from_log_) d_[o->payload].q_d_dot = o->q_dot;
        d_[o->payload].q_d_ddot = o->q_ddot;
        first = std::min(first, o->payload);
        last = std::max(last, o->payload);
      }
    for (std::size_t k = 0; k < n; ++k) {  // the edges: the nearest fitted row's derivatives
      if (k >= first && k <= last) continue;
      const std::size_t src = k < first ? first : last;
      if (!dot_from_log_) d_[k].q_d_dot = d_[src].q_d_dot;
      d_[k].q_d_ddot = d_[src].q_d_ddot;
    }
  }

  std::vector<double> t_;
  std::vector<Desired<N>> d_;
  bool dot_from_log_ = false, ddot_from_log_ = false;
};

}  // namespace sasmc
