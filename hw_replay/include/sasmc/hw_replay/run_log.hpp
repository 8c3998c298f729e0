// A recorded closed-loop run as a log file (hw_replay/log_csv.hpp format): what the controller
// measured, what it commanded, its reference, ξ, β̂_E and z, and the step its states advanced by.
// `sasmc run ... --log FILE` writes it; `sasmc replay` reads it back through the same kernels.
#pragma once

#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/hw_replay/log_csv.hpp"

namespace sasmc {

// Column names (after time): q1..qn, q_dot1..n (measured), tau1..n (commanded at t_k), u1..n
// (applied on [t_k, t_k+1)), q_d1..n, xi1..n, beta_hat_E1..kE, z1..nc, dt_ctrl.
template <int N, int Nc, int KE>
std::vector<std::string> run_log_columns() {
  std::vector<std::string> c;
  auto add = [&](const char* base, int count) {
    for (int i = 1; i <= count; ++i) c.push_back(base + std::to_string(i));
  };
  add("q", N);
  add("q_dot", N);
  add("tau", N);
  add("u", N);
  add("q_d", N);
  add("xi", N);
  add("beta_hat_E", KE);
  add("z", Nc);
  c.push_back("dt_ctrl");
  return c;
}

// A sasmc log's columns, each known under its own name: any subset can be read (the replay modes
// read q, q_dot, tau, u, q_d, dt_ctrl), the others are known and skipped.
template <int N, int Nc, int KE>
ColumnMap run_log_map() {
  ColumnMap m;
  for (const auto& c : run_log_columns<N, Nc, KE>()) m.source[c] = c;
  return m;
}

template <int N, int Nc, int KE>
void write_run_log(const std::string& path, const RunResult<N, Nc, KE>& run, double dt) {
  LogWriter w(path, run_log_columns<N, Nc, KE>());
  std::vector<double> v;
  for (const auto& r : run.series) {
    v.clear();
    for (int i = 0; i < N; ++i) v.push_back(r.q_meas[i]);
    for (int i = 0; i < N; ++i) v.push_back(r.q_dot_meas[i]);
    for (int i = 0; i < N; ++i) v.push_back(r.tau_cmd[i]);
    for (int i = 0; i < N; ++i) v.push_back(r.u[i]);
    for (int i = 0; i < N; ++i) v.push_back(r.q_d[i]);
    for (int i = 0; i < N; ++i) v.push_back(r.xi[i]);
    for (int i = 0; i < KE; ++i) v.push_back(r.beta_hat_E[i]);
    for (int i = 0; i < Nc; ++i) v.push_back(r.z[i]);
    v.push_back(dt);
    w.row(r.t, v);
  }
  w.close();
}

}  // namespace sasmc
