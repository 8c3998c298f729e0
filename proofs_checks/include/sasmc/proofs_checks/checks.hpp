// Theorem checks (PAPER_NOTES, theorem map): each check is a monitor that observes a recorded run,
// computes its margin (bound − observed) at every sample, and gives a verdict:
//   holds          the check applies (its law, its assumptions) and min margin >= −tolerance;
//   violated       it applies and the margin fell below −tolerance: a defect, or a finding;
//   not applicable it does not apply; `reason` names what failed (the law is another one, or an
//                  assumption: sampled data, ‖f̃‖ > h_f at t = …, ξ(0) ≠ 0, …). The margin is still
//                  reported when it can be computed: outside its assumptions a bound that fails is
//                  information (how far, from when), not a verdict.
// The observed quantities use the true link state and the true plant (β, M, f̃ of (1)); the
// controller's law is re-evaluated at the true state, so in continuous time the checks see exactly
// the law the ODE integrated. evaluate_checks() is the monitor set; check_catalogue() lists them.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/proofs_checks/conditions.hpp"
#include "sasmc/proofs_checks/constants.hpp"
#include "sasmc/proofs_checks/law_oracle.hpp"

namespace sasmc::checks {

enum class Verdict { holds, violated, not_applicable };
inline const char* to_string(Verdict v) noexcept {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::violated: return "violated";
    case Verdict::not_applicable: return "n/a";
  }
  return "?";
}

struct CheckInfo {
  const char* name;       // stable identifier (CLI, store)
  const char* source;     // the paper's result and equation
  const char* statement;  // what is checked
};
// Every check, in the order of the theorem map.
const std::vector<CheckInfo>& check_catalogue();
const CheckInfo* find_check(const std::string& name);

struct CheckResult {
  std::string name, source, statement;
  Verdict verdict = Verdict::not_applicable;
  std::string reason;        // why not applicable (empty when it applies)
  std::string note;          // e.g. "vacuous: β̂_E never left Ω_βE"
  bool structural = false;   // n/a because the law is another one (no margin computed)
  double min_margin = std::numeric_limits<double>::quiet_NaN();  // bound − observed
  double t_min = std::numeric_limits<double>::quiet_NaN();       // when it occurred
  double tolerance = 0.0;    // numerical allowance: violated when min_margin < −tolerance
  double t_first_violation = std::numeric_limits<double>::quiet_NaN();  // first margin < −tolerance
  double max_tightness = std::numeric_limits<double>::quiet_NaN();      // max observed/bound
  std::string units;
  std::vector<double> margin;  // per sample (only with keep_series)

  bool evaluated() const noexcept { return !std::isnan(min_margin); }
  bool bound_failed() const noexcept { return evaluated() && min_margin < -tolerance; }
};

struct MonitorOptions {
  bool keep_series = false;
  // Finite-horizon surrogates of the asymptotic claims (Theorem 4 b, c): the tail window and ratio.
  double tail_fraction = 0.1;
  double convergence_ratio = 0.1;
  double pe_window = 1.0;  // T of (28) [s]
  double remark3_tolerance = 1e-6;  // |e(T_f)| allowed for "zero steady-state error" [rad]
};

// What the monitors need besides the run: the set-up it came from.
template <RobotModel Model, int Nc>
struct CheckContext {
  static constexpr int n = Model::n;
  Plant<Model> plant;
  const Controller<Model, Nc>* controller = nullptr;
  std::function<Desired<n>(double)> trajectory;
  SimOptions options;
  TheoremConstants constants;
  InertiaBounds stated;  // the k', k'' the bounds use (normally the computed ones)
  // The integration error of a continuous-time run (integration_check()): bounds on ξ allow for it,
  // and when it is gross the checks that follow the dynamics are not applicable, with this reason.
  double integration_error = 0.0;
  std::string integration_why;
  // The same per sample, ‖ξ(t_k) − ξ_refined(t_k)‖ (empty when not estimated): the local sliding
  // band of (13), (15).
  std::vector<double> integration_error_at;
};

struct IntegrationEstimate {
  double max_dxi = 0.0;  // max over samples of ‖ξ − ξ_refined‖: the error estimate of the run
  std::vector<double> dxi;  // ‖ξ − ξ_refined‖ per sample (empty when the runs differ in length)
  double max_xi = 0.0;
  std::string why;       // non-empty when the error exceeds `gross` · max‖ξ‖: not resolved
};

// Compare a continuous-time run with the same run at the refined integrator (half the rk4 step or
// tenfold tighter tolerance).
template <int N, int Nc, int KE>
IntegrationEstimate integration_check(const RunResult<N, Nc, KE>& run, const RunResult<N, Nc, KE>& refined,
                                      double gross = 0.05) {
  IntegrationEstimate est;
  if (run.status != refined.status || run.series.size() != refined.series.size()) {
    est.max_dxi = std::numeric_limits<double>::infinity();
    est.why = std::string("continuous-time integration not resolved (run ") + to_string(run.status) +
              ", refined run " + to_string(refined.status) + ")";
    return est;
  }
  double t_worst = 0.0;
  for (const auto& r : run.series) est.max_xi = std::max(est.max_xi, r.xi_true.norm());
  for (std::size_t i = 0; i < run.series.size(); ++i) {
    const double d = (run.series[i].xi_true - refined.series[i].xi_true).norm();
    est.dxi.push_back(d);
    if (!(d <= est.max_dxi)) { est.max_dxi = d; t_worst = run.series[i].t; }
  }
  if (!(est.max_dxi <= gross * est.max_xi + 1e-9)) {
    char b[200];
    std::snprintf(b, sizeof b, "continuous-time integration not resolved (ξ moves by %.3g at t = %.4g s at the refined step)",
                  est.max_dxi, t_worst);
    est.why = b;
  }
  return est;
}

namespace detail {

// Running minimum of a margin with its time, first violation and tightness.
struct Track {
  double tol = 0.0;
  double min_m = std::numeric_limits<double>::infinity(), t_min = std::numeric_limits<double>::quiet_NaN();
  double t_viol = std::numeric_limits<double>::quiet_NaN();
  double tight = -std::numeric_limits<double>::infinity();
  bool any = false;
  std::vector<double> series;
  bool keep = false;
  void add(double t, double margin, double observed = std::numeric_limits<double>::quiet_NaN(),
           double bound = std::numeric_limits<double>::quiet_NaN()) {
    // A bound and an observation both within the tolerance of 0 (ξ(0) = 0 against a bound that starts
    // at 0) say nothing: skip the sample, or the minimum margin would always be that rounding.
    if (bound >= 0.0 && bound <= tol && observed >= 0.0 && observed <= tol) return;
    any = true;
    if (std::isnan(margin)) margin = -std::numeric_limits<double>::infinity();  // non-finite observation
    if (margin < min_m) { min_m = margin; t_min = t; }
    if (margin < -tol && std::isnan(t_viol)) t_viol = t;
    if (bound > 0.0 && !std::isnan(observed)) tight = std::max(tight, observed / bound);
    if (keep) series.push_back(margin);
  }
};

}  // namespace detail

// The per-sample observation every monitor reads.
template <int N, int Nc, int KE>
struct Observation {
  double t;
  Vec<N> q, q_dot, e, xi;
  double V_s;             // ½ ξᵀ M ξ
  double lam_min_M, lam_max_M;
  Vec<N> f;               // effective f̃: everything in (8) besides the law and Y β
  Vec<N> tau_law, tau_robust;
  double h, h_beta;       // (11)/(33), (10)
  double Y_beta_tilde;    // ‖Y β̃‖ (9)
  double V_s_dot;         // ξᵀ(τ − Y β − f̃) = ξᵀ(M ξ̇ + C ξ) by (8) and Property 2
  Vec<KE> beta_hat_E, beta_tilde_E, beta_hat_E_dot, Y_E_t_xi;
  Vec<KE> beta_rate_applied;  // the rate the loop applied from this sample (SampleRecord::beta_hat_E_dot)
  Vec<KE> beta_clamp;         // what the clamp removed at the update ending here (SampleRecord::beta_clamp)
  double prop2_residual, prop2_scale;  // max |(N + Nᵀ)_ij|, N = Ṁ − 2C (Ṁ by central difference along q̇)
  double prop3_residual, prop3_scale;  // ‖Y β − (M q̈_r + C q̇_r + G + F_f)‖
  double xi_dot_norm;     // ‖ξ̇‖ from (8)
};

template <RobotModel Model, int Nc>
std::vector<CheckResult> evaluate_checks(const CheckContext<Model, Nc>& ctx,
                                         const RunResult<Model::n, Nc, Model::kE>& run,
                                         const MonitorOptions& mo = {});

}  // namespace sasmc::checks

#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/scara.hpp"

// evaluate_checks is compiled in the library for the models sasmc has (Scara2 and DfkiArm, Nc = 2);
// its definition and the checks, one header per group of theorems, are in
// sasmc/proofs_checks/monitors/ (all.hpp for a model of your own).
namespace sasmc::checks {
extern template std::vector<CheckResult> evaluate_checks<Scara2, 2>(const CheckContext<Scara2, 2>&,
                                                                    const RunResult<2, 2, 1>&, const MonitorOptions&);
extern template std::vector<CheckResult> evaluate_checks<DfkiArm, 2>(const CheckContext<DfkiArm, 2>&,
                                                                     const RunResult<2, 2, 6>&, const MonitorOptions&);
}  // namespace sasmc::checks
