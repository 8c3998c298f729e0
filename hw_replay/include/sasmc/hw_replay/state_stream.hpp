// The measured state and applied torque of a log, row by row, for the model modes of the replay
// (residual.hpp, resim.hpp): q1..n, q_dot1..n (when the velocity comes from the log) and the
// torque columns <torque>1..n (logical names, after the ColumnMap), each row through the
// Savitzky–Golay differentiator (smoothing.hpp), which supplies q̈ and, with velocity = sg, q̇.
#pragma once

#include <string>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/smoothing.hpp"

namespace sasmc {

enum class VelocityFrom { sg, log };

inline VelocityFrom parse_velocity_from(const std::string& s) {
  if (s == "sg") return VelocityFrom::sg;
  if (s == "log") return VelocityFrom::log;
  throw InputError("--velocity", "\"" + s + "\"", "sg (the Savitzky-Golay derivative of q) or log (the logged q_dot)");
}

struct StateStreamOptions {
  std::string torque = "tau";  // logical prefix of the applied torque: tau (DFKI tau_con), u (sasmc), tau_meas
  VelocityFrom velocity = VelocityFrom::sg;
  SgOptions sg;
  bool skip_bad_rows = false;
};

template <int N>
struct StateRow {
  Vec<N> q_raw = Vec<N>::Zero(), q_dot_log = Vec<N>::Zero(), tau = Vec<N>::Zero();
};

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
template <int N>
std::vector<std::string> state_columns(const StateStreamOptions& o) {
  std::vector<std::string> c;
  for (int i = 1; i <= N; ++i) c.push_back("q" + std::to_string(i));
  if (o.velocity == VelocityFrom::log)
    for (int i = 1; i <= N; ++i) c.push_back("q_dot" + std::to_string(i));
  for (int i = 1; i <= N; ++i) c.push_back(o.torque + std::to_string(i));
  return c;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// Calls f(t, q, q_dot, q_ddot, row) for every sample with a centred window: q is the raw logged
// position, q_dot the chosen velocity, q_ddot the smoothed acceleration. Returns the reader's
// row count, jitter and skipped rows through `reader_out`.
struct StreamSummary {
  long rows = 0, fitted = 0;
  JitterStats jitter;
  std::vector<SkippedRow> skipped;
};

template <int N, typename F>
StreamSummary stream_states(const std::string& path, const ColumnMap& map, const StateStreamOptions& o, F&& f) {
  o.sg.validate();
  LogReader reader(path, state_columns<N>(o), map, o.skip_bad_rows);
  SgDifferentiator<N, StateRow<N>> sg(o.sg);
  const bool vlog = o.velocity == VelocityFrom::log;
  StreamSummary s;
  double t = 0.0;
  std::vector<double> v;
  while (reader.next(t, v)) {
    StateRow<N> r;
    std::size_t c = 0;
    for (int i = 0; i < N; ++i) r.q_raw[i] = v[c++];
    if (vlog)
      for (int i = 0; i < N; ++i) r.q_dot_log[i] = v[c++];
    for (int i = 0; i < N; ++i) r.tau[i] = v[c++];
    if (const auto out = sg.push(t, r.q_raw, r)) {
      ++s.fitted;
      f(out->t, out->payload.q_raw, vlog ? out->payload.q_dot_log : out->q_dot, out->q_ddot, out->payload);
    }
  }
  s.rows = reader.rows();
  s.jitter = reader.jitter();
  s.skipped = reader.skipped();
  if (s.fitted == 0)
    throw InputError(path, std::to_string(s.rows) + " rows",
                     "at least 2 x half-width + 1 = " + std::to_string(2 * o.sg.half_width + 1) + " rows for the differentiator");
  return s;
}

}  // namespace sasmc
