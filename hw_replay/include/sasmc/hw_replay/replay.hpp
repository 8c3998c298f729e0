// Controller replay (mode a, `sasmc replay --mode controller`): the logged measurements, at the
// logged times, through the same controller kernel the simulations use (Controller::evaluate,
// advance_euler). Out come the torques it would command, its ξ and β̂_E, the Ω_β invariance check
// (β̂_E in the closed box of (36) at every row), and, when the log carries torques commanded by the
// same controller, the largest difference (exactly 0 on logs sasmc wrote: the states advance by the
// log's dt_ctrl when it has one, else by the timestamp differences).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sasmc/core/controller.hpp"
#include "sasmc/hw_replay/log_csv.hpp"

namespace sasmc {

struct ReplayReport {
  long rows = 0;
  JitterStats jitter;
  std::vector<SkippedRow> skipped;
  bool has_logged_tau = false;
  double max_tau_diff = std::numeric_limits<double>::quiet_NaN();  // max_k ‖τ_replay − τ_log‖∞
  double max_tau_diff_time = std::numeric_limits<double>::quiet_NaN();
  double max_xi = 0.0, max_tau = 0.0;
  bool finite = true;
  // Ω_β invariance (36): the smallest distance of β̂_E to the box's faces (>= 0 holds); NaN without
  // a projection.
  double omega_margin = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> beta_hat_E_final;
};

// Logical columns a replay reads: q1..n, q_dot1..n, optional tau1..n and dt_ctrl (present or not in
// `header`, after the column map).
// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
inline std::vector<std::string> replay_columns(int n, bool with_tau, bool with_dt) {
  std::vector<std::string> c;
  for (int i = 1; i <= n; ++i) c.push_back("q" + std::to_string(i));
  for (int i = 1; i <= n; ++i) c.push_back("q_dot" + std::to_string(i));
  if (with_tau)
    for (int i = 1; i <= n; ++i) c.push_back("tau" + std::to_string(i));
  if (with_dt) c.push_back("dt_ctrl");
  return c;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// The first line of a log: its column names.
std::vector<std::string> log_header(const std::string& path);
// The same through a column map: for a bag (map.bag) "time" and the mapping's columns.
std::vector<std::string> log_header(const std::string& path, const ColumnMap& map);

// `out` (optional) receives per row: time, τ (n), ξ (n), β̂_E (kE), z (nc).
template <RobotModel Model, int Nc, typename Trajectory>
ReplayReport replay_controller(const std::string& log_path, const ColumnMap& map, const Controller<Model, Nc>& ctrl,
                               const Trajectory& traj, bool skip_bad_rows, LogWriter* out = nullptr) {
  constexpr int n = Model::n, kE = Model::kE;
  const auto header = log_header(log_path, map);
  auto in_file = [&](const std::string& logical) {
    auto it = map.source.find(logical);
    const std::string src = it == map.source.end() ? logical : it->second;
    for (const auto& h : header)
      if (h == src) return true;
    return false;
  };
  bool with_tau = true;
  for (int i = 1; i <= n; ++i) with_tau = with_tau && in_file("tau" + std::to_string(i));
  const bool with_dt = in_file("dt_ctrl");
  ColumnMap m = map;
  // Optional columns present but not read stay known.
  if (!with_tau)
    for (int i = 1; i <= n; ++i)
      if (in_file("tau" + std::to_string(i))) m.ignored.push_back("tau" + std::to_string(i));
  LogReader reader(log_path, replay_columns(n, with_tau, with_dt), m, skip_bad_rows);
  ReplayReport rep;
  rep.has_logged_tau = with_tau;
  if (with_tau) rep.max_tau_diff = 0.0;
  const auto& ad = ctrl.params().adaptation;
  const bool projected = ad.kind == AdaptationKind::projection;
  if (projected) rep.omega_margin = std::numeric_limits<double>::infinity();
  typename Controller<Model, Nc>::State s{};
  typename Controller<Model, Nc>::Output prev{};
  double t = 0.0, t_prev = 0.0, dt_prev = 0.0;
  std::vector<double> v, row;
  bool first = true;
  while (reader.next(t, v)) {
    Vec<n> q, q_dot;
    for (int i = 0; i < n; ++i) {
      q[i] = v[static_cast<std::size_t>(i)];
      q_dot[i] = v[static_cast<std::size_t>(n + i)];
    }
    const auto d = traj(t);
    if (first) {
      s = ctrl.initial_state(q, q_dot, d);  // (17) from the first measurement, as the loop does
    } else {
      ctrl.advance_euler(s, prev, with_dt ? dt_prev : t - t_prev);
    }
    const auto o = ctrl.evaluate(t, s, q, q_dot, d);
    rep.finite = rep.finite && o.tau.allFinite() && o.xi.allFinite() && s.beta_hat_E.allFinite();
    rep.max_xi = std::max(rep.max_xi, o.xi.norm());
    rep.max_tau = std::max(rep.max_tau, o.tau.cwiseAbs().maxCoeff());
    if (with_tau) {
      double diff = 0.0;
      for (int i = 0; i < n; ++i) diff = std::max(diff, std::abs(o.tau[i] - v[static_cast<std::size_t>(2 * n + i)]));
      if (!(diff <= rep.max_tau_diff) || std::isnan(rep.max_tau_diff_time)) {
        rep.max_tau_diff = diff;
        rep.max_tau_diff_time = t;
      }
    }
    if (projected)
      for (int j = 0; j < kE; ++j)
        rep.omega_margin = std::min({rep.omega_margin, s.beta_hat_E[j] - ad.beta_min[j], ad.beta_max[j] - s.beta_hat_E[j]});
    if (out) {
      row.clear();
      for (int i = 0; i < n; ++i) row.push_back(o.tau[i]);
      for (int i = 0; i < n; ++i) row.push_back(o.xi[i]);
      for (int j = 0; j < kE; ++j) row.push_back(s.beta_hat_E[j]);
      for (int j = 0; j < Nc; ++j) row.push_back(s.z[j]);
      out->row(t, row);
    }
    prev = o;
    t_prev = t;
    if (with_dt) dt_prev = v.back();
    first = false;
  }
  rep.rows = reader.rows();
  rep.jitter = reader.jitter();
  rep.skipped = reader.skipped();
  rep.beta_hat_E_final.assign(s.beta_hat_E.data(), s.beta_hat_E.data() + kE);
  return rep;
}

}  // namespace sasmc
