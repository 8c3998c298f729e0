// What every theorem check of one run reads (internal to proofs_checks): the per-sample
// Observation built in one pass from the recorded run and the true plant, the facts of the run
// that decide which assumptions hold, and the helpers that turn a margin track into a CheckResult.
// The checks themselves are in the files of their group (monitors_*.cpp), each compiled once per
// model behind explicit instantiations; monitors.cpp runs them and puts the results in catalogue
// order.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::checks::monitors {

inline std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "; ") + x;
  return s;
}

template <RobotModel Model, int Nc>
struct MonitorRun {
  static constexpr int n = Model::n, kE = Model::kE, k = Model::k;
  using Obs = Observation<n, Nc, kE>;

  MonitorRun(const CheckContext<Model, Nc>& ctx, const RunResult<n, Nc, kE>& run, const MonitorOptions& mo);

  const CheckContext<Model, Nc>& ctx;
  const RunResult<n, Nc, kE>& run;
  const MonitorOptions& mo;
  const Controller<Model, Nc>& ctrl;
  const ControllerParams<Model, Nc>& P;
  const TheoremConstants& K;
  double kp, kpp;  // the stated k', k''
  bool continuous;
  RobustKind rk;
  AdaptationKind ak;
  bool adaptive, sm1, sm2;
  std::string law_name, not_adaptive;

  // The true plant before and after a payload step (at t_step; infinity without one).
  Model m0, m1;
  double t_step;
  Mat<kE, kE> Gamma_inv;

  std::vector<Obs> obs;
  std::size_t Ns = 0;
  double t_end = 0.0, max_xi = 0.0, max_f = 0.0, max_tau = 0.0, max_e = 0.0;
  // The assumptions, as facts of this run: empty when it holds, else why not.
  std::string sampled_why, elastic_why, f_exceeds, f_nonzero, ybeta_exceeds, xi0_nonzero, beta_outside, status_why,
      beta_step_why;
  double int_err = 0.0, h_f = 0.0;

  std::vector<CheckResult> results;

  CheckResult start(const char* name) const;
  // Not applicable because the law is another one: no margin.
  void structural(const char* name, const std::string& why);
  // Finish a check from its track and the assumptions it needs (empty strings hold).
  void finish(CheckResult c, const detail::Track& tr, const std::vector<std::string>& needs, const std::string& units);
  detail::Track track(double tol) const;
  // ξ-ball bounds (19), (23), (25), (43), Remark 9: ‖ξ‖² <= a_V e^{−λ_V t} V_s0 + a_φ I(t).
  void xi_ball(const char* name, double a_V, double a_phi, std::vector<std::string> needs);
  // Pointwise Lyapunov inequality V̇_s <= −λ_V V_s + c φ(t) ((20) for (18), its analogue for (22)).
  void lyapunov(const char* name, double c_phi);
  // V_a of Theorem 4 and its derivative.
  double V_a(const Obs& o) const { return o.V_s + 0.5 * o.beta_tilde_E.dot(Gamma_inv * o.beta_tilde_E); }
  double V_a_dot(const Obs& o) const { return o.V_s_dot + o.beta_tilde_E.dot(Gamma_inv * o.beta_hat_E_dot); }

  // The groups of checks, each in its own file; each appends its results.
  void properties_and_assumptions();  // Properties 1-3, Corollary 1, (3), (9), q_d's derivatives
  void sliding_checks();              // Theorems 1-3, Remarks 2, 3 and 8
  void adaptive_checks();             // Theorems 4, 5, PE (28), Ω_β (36), the l_β conditions, (41), Remark 9
  void conformance_checks();          // the law, the loop and the plant as the theorems take them
};

template <RobotModel Model>
bool beta_E_in_Omega(const AdaptationParams<Model::kE>& a, const Vec<Model::k>& beta) {
  Vec<Model::kE> bE;
  for (int j = 0; j < Model::kE; ++j) bE[j] = beta[Model::estimated[static_cast<std::size_t>(j)]];
  if (a.kind == AdaptationKind::projection)
    return ((bE.array() > a.beta_min.array()) && (bE.array() < a.beta_max.array())).all();
  if (a.kind == AdaptationKind::continuous_modification) return (a.Gamma_w * (bE - a.beta_a)).norm() < a.delta_beta;
  return true;
}

// MonitorRun and each group are compiled once per model (each file's explicit instantiations).
#define SASMC_MONITORS_FOR_EACH_MODEL(X) X(Scara2, 2) X(DfkiArm, 2)

}  // namespace sasmc::checks::monitors
