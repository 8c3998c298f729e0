// Replay mode b (`sasmc replay --mode indices`): the paper's indices of section 6-2 from a log,
// with the desired trajectory of a scenario, at the log's own timestamps. With Δt_k = t_k − t_{k−1}, T = t_N − t_0:
//   L2[e] = sqrt((1/T) Σ_{k>=1} ‖e_k‖² Δt_k),  e_i^M = max_k |e_i,k|,
//   e_i^F = max over t_k >= t_N − 3 s,  L[e_if] = (1/3) Σ_{t_k > t_N − 3} |e_i,k| Δt_k,
//   L[u_i] = (1/T) Σ_{k>=1} |u_i,k| Δt_k,  L[Δu_i] = (1/N) Σ_{k>=1} |u_i,k − u_i,k−1|.
// On a uniform log these are the simulation's indices (PAPER_NOTES), to the rounding of Δt.
// Two streaming passes (the end time first), constant memory.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "sasmc/core/metrics.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/hw_replay/log_csv.hpp"

namespace sasmc {

template <int N>
struct LogIndexResult {
  Indices<N, 1> indices;  // beta_hat_E_final and xi_max are not defined from a log: NaN
  long rows = 0;
  double t0 = 0.0, t_end = 0.0;
};

// `map` must give the logical columns q1..qN and <torque>1..N (the applied torque: u in a sasmc
// log); with q_d_from_log also q_d1..N, which then replace the trajectory's q_d.
// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
template <int N, typename Trajectory>
LogIndexResult<N> log_indices(const std::string& path, const ColumnMap& map, const Trajectory& traj,
                              double final_window = 3.0, bool skip_bad_rows = false, const std::string& torque = "u",
                              bool q_d_from_log = false) {
  std::vector<std::string> cols;
  for (int i = 1; i <= N; ++i) cols.push_back("q" + std::to_string(i));
  for (int i = 1; i <= N; ++i) cols.push_back(torque + std::to_string(i));
  if (q_d_from_log)
    for (int i = 1; i <= N; ++i) cols.push_back("q_d" + std::to_string(i));
  LogIndexResult<N> out;
  double t = 0.0;
  std::vector<double> v;
  {
    LogReader first(path, cols, map, skip_bad_rows);
    bool any = false;
    while (first.next(t, v)) {
      if (!any) out.t0 = t;
      any = true;
    }
    out.t_end = t;
    out.rows = first.rows();
  }
  const double T = out.t_end - out.t0;
  if (!(T > 0.0)) throw InputError(path, "one row", "a log of at least two rows for the indices");
  if (final_window > T) throw InputError("final window", format_value(final_window), "a window no longer than the log");
  const double tol = 1e-9 * std::max(1.0, std::abs(out.t_end));
  const double t_win = out.t_end - final_window;
  LogReader r(path, cols, map, skip_bad_rows);
  Indices<N, 1>& x = out.indices;
  double sum_e2 = 0.0, t_prev = 0.0;
  Vec<N> u_prev = Vec<N>::Zero();
  long k = 0;
  while (r.next(t, v)) {
    Vec<N> q, u, q_d;
    for (int i = 0; i < N; ++i) {
      q[i] = v[static_cast<std::size_t>(i)];
      u[i] = v[static_cast<std::size_t>(N + i)];
      q_d[i] = q_d_from_log ? v[static_cast<std::size_t>(2 * N + i)] : 0.0;
    }
    if (!q_d_from_log) q_d = traj(t).q_d;
    const Vec<N> ae = (q - q_d).cwiseAbs();
    x.eM = x.eM.cwiseMax(ae);
    if (t >= t_win - tol) x.eF = x.eF.cwiseMax(ae);
    if (k >= 1) {
      const double dt = t - t_prev;
      sum_e2 += ae.squaredNorm() * dt;
      if (t > t_win + tol) x.Lef += ae * dt;
      x.Lu += u.cwiseAbs() * dt;
      x.Ldu += (u - u_prev).cwiseAbs();
    }
    u_prev = u;
    t_prev = t;
    ++k;
  }
  x.L2_e = std::sqrt(sum_e2 / T);
  x.Lef /= final_window;
  x.Lu /= T;
  x.Ldu /= static_cast<double>(k - 1);
  x.beta_hat_E_final.setConstant(std::nan(""));
  x.xi_max = std::nan("");
  return out;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace sasmc
