// What every theorem check of one run reads: the per-sample
// Observation built in one pass from the recorded run and the true plant, the facts of the run
// that decide which assumptions hold, and the helpers that turn a margin track into a CheckResult.
// The checks are in one header per group of theorems beside this one; sasmc compiles each once
// per model it has (proofs_checks/src/monitors/*.cpp, explicit instantiations), so checks.hpp's
// includers never parse them. A model of your own includes sasmc/proofs_checks/monitors/all.hpp
// where it calls evaluate_checks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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
  // The size of the terms of V̇_a over the run, the scale of the tolerance of (31) and (44).
  double V_a_dot_scale() const {
    double scale = 0.0;
    for (const auto& o : obs)
      scale = std::max(scale, o.xi.norm() * (o.tau_law.norm() + o.f.norm()) +
                                  std::abs(o.beta_tilde_E.dot(Gamma_inv * o.beta_hat_E_dot)));
    return scale;
  }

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

// The models sasmc compiles the monitors for (the .cpp files' explicit instantiations).
#define SASMC_MONITORS_FOR_EACH_MODEL(X) X(Scara2, 2) X(DfkiArm, 2)

namespace internal {
template <RobotModel Model, int Nc>
const Controller<Model, Nc>& controller_of(const CheckContext<Model, Nc>& ctx) {
  if (ctx.controller == nullptr) throw InputError("CheckContext.controller", "null", "a controller");
  return *ctx.controller;
}
}  // namespace internal

template <RobotModel Model, int Nc>
MonitorRun<Model, Nc>::MonitorRun(const CheckContext<Model, Nc>& ctx_, const RunResult<n, Nc, kE>& run_,
                                  const MonitorOptions& mo_)
    : ctx(ctx_),
      run(run_),
      mo(mo_),
      ctrl(internal::controller_of(ctx_)),
      P(ctrl.params()),
      K(ctx.constants),
      kp(ctx.stated.k_prime),
      kpp(ctx.stated.k_double_prime),
      continuous(ctx.options.mode == LoopMode::continuous),
      rk(P.robust.kind),
      ak(P.adaptation.kind),
      adaptive(ak != AdaptationKind::none),
      sm1(rk == RobustKind::smoothing1),
      sm2(rk == RobustKind::smoothing2),
      law_name(std::string(sasmc::to_string(rk)) + " with " + sasmc::to_string(ak)),
      not_adaptive(ak == AdaptationKind::none ? "" : "adaptive (" + std::string(sasmc::to_string(ak)) + "): see Theorem 5 / Remark 9"),
      m0(ctx.plant.model),
      m1(m0),
      t_step(std::numeric_limits<double>::infinity()),
      Gamma_inv(P.adaptation.Gamma.inverse()) {
  if (run.series.empty()) throw InputError("run", "no recorded samples", "a run with SimOptions::record = true");
  if (ctx.plant.effects.payload_step) {
    if constexpr (requires(const Model& m) { m.with_payload_mass(1.0); }) {
      m1 = m0.with_payload_mass(ctx.plant.effects.payload_step->payload);
      t_step = ctx.plant.effects.payload_step->time;
    }
  }
  auto beta_E_of = [](const Vec<k>& b) {
    Vec<kE> bE;
    for (int j = 0; j < kE; ++j) bE[j] = b[Model::estimated[static_cast<std::size_t>(j)]];
    return bE;
  };

  // ---- observations
  obs.reserve(run.series.size());
  for (std::size_t i = 0; i < run.series.size(); ++i) {
    const auto& r = run.series[i];
    Obs o;
    o.t = r.t;
    o.q = r.q;
    o.q_dot = r.q_dot;
    const Desired<n> d = ctx.trajectory(r.t);
    typename Controller<Model, Nc>::State s{r.z, r.beta_hat_E};
    const auto out = ctrl.evaluate(r.t, s, r.q, r.q_dot, d);  // the law at the true state
    const auto sig = ctrl.compensator().eval(r.z, r.q, r.q_dot, d);
    const Model& m = r.t < t_step ? m0 : m1;
    const Mat<n, n> M = m.M(r.q);
    const Mat<n, n> C = m.C(r.q, r.q_dot);
    o.xi = out.xi;
    o.e = out.e;
    o.V_s = 0.5 * o.xi.dot(M * o.xi);
    Eigen::SelfAdjointEigenSolver<Mat<n, n>> es(M, Eigen::EigenvaluesOnly);
    o.lam_min_M = es.eigenvalues()[0];
    o.lam_max_M = es.eigenvalues()[n - 1];
    o.f = r.f_tilde + (out.tau - r.u);  // f̃ relative to the law: Mξ̇ + Cξ + Yβ + f = τ_law (8)
    o.tau_law = out.tau;
    const Mat<n, k> Y = Model::Y(r.q, r.q_dot, sig.q_r_dot, sig.q_r_ddot);
    const Vec<k> beta = m.beta();
    Vec<k> beta_hat = P.beta_nominal;
    for (int j = 0; j < kE; ++j) beta_hat[Model::estimated[static_cast<std::size_t>(j)]] = r.beta_hat_E[j];
    o.Y_beta_tilde = (Y * (beta_hat - beta)).norm();
    const Mat<n, kE> Y_E = select_Y_E<Model>(Y);
    {
      // Eigen leaves the singular values unset for a non-finite Y_E (InvalidInput): NaN then.
      const Eigen::JacobiSVD<Mat<n, kE>> svd(Y_E);
      const double sigma_max =
          svd.info() == Eigen::Success ? svd.singularValues()[0] : std::numeric_limits<double>::quiet_NaN();
      o.h_beta = sigma_max * P.robust.beta_max;  // (10)
    }
    o.h = out.h;
    o.tau_robust = out.tau - (Y * beta_hat - P.K_xi * o.xi);
    const Vec<n> rhs8 = out.tau - Y * beta - o.f;  // M ξ̇ + C ξ (8)
    o.V_s_dot = o.xi.dot(rhs8);
    o.xi_dot_norm = (M.inverse() * (rhs8 - C * o.xi)).norm();
    o.beta_hat_E = r.beta_hat_E;
    o.beta_tilde_E = r.beta_hat_E - beta_E_of(beta);
    o.beta_hat_E_dot = out.beta_hat_E_dot;
    o.beta_rate_applied = r.beta_hat_E_dot;
    o.beta_clamp = r.beta_clamp;
    o.Y_E_t_xi = Y_E.transpose() * o.xi;
    // Property 2 by central difference of M along q̇ (O(δ²) error; δ scaled to ‖q̇‖).
    const double qd = r.q_dot.norm();
    if (qd > 0.0) {
      const double delta = 1e-5 / qd;
      const Mat<n, n> Mdot = (m.M(r.q + delta * r.q_dot) - m.M(r.q - delta * r.q_dot)) / (2.0 * delta);
      const Mat<n, n> Nm = Mdot - 2.0 * C;
      o.prop2_residual = (Nm + Nm.transpose()).cwiseAbs().maxCoeff();
    } else {
      o.prop2_residual = 0.0;
    }
    o.prop2_scale = (1.0 + M.norm()) * (1.0 + qd);
    const Vec<n> rhs2 = M * sig.q_r_ddot + C * sig.q_r_dot + m.G(r.q) + m.F_f(r.q_dot);
    o.prop3_residual = (Y * beta - rhs2).norm();
    o.prop3_scale = 1.0 + (M * sig.q_r_ddot).norm() + (C * sig.q_r_dot).norm() + m.G(r.q).norm() + m.F_f(r.q_dot).norm();
    obs.push_back(o);
  }
  Ns = obs.size();
  t_end = obs.back().t;
  for (const auto& o : obs) {
    max_xi = std::max(max_xi, o.xi.norm());
    max_f = std::max(max_f, o.f.norm());
    max_tau = std::max(max_tau, o.tau_law.norm());
    max_e = std::max(max_e, o.e.norm());
  }

  // ---- assumptions (facts of this run)
  if (!continuous)
    sampled_why = "sampled data (ΔT = " + fmt(ctx.options.dt * 1e3) + " ms, delay " + std::to_string(ctx.options.delay) +
                  " samples)";
  if (ctx.plant.effects.elasticity.enabled) elastic_why = "joint elasticity (the controller senses the motor side)";
  // Effects outside the model (1) the theorems are proved for: a torque-path mode, and saturation
  // (τ applied ≠ τ of the law). Their share of f̃ makes (3) not applicable rather than violated.
  std::string unmodelled_why;
  if (ctx.plant.effects.flexible_mode.enabled) unmodelled_why = "torque-path mode (a) (outside the model (1))";
  if (continuous)
    for (const auto& r : run.series)
      if ((r.tau_cmd - r.u).cwiseAbs().maxCoeff() > 0.0) {
        unmodelled_why += (unmodelled_why.empty() ? "" : "; ") + std::string("torque saturation from t = ") + fmt(r.t) + " s";
        break;
      }
  if (!unmodelled_why.empty()) elastic_why += (elastic_why.empty() ? "" : "; ") + unmodelled_why;
  // Checks that follow the dynamics need a resolved integration: fold it into the sampled reason slot.
  if (continuous && !ctx.integration_why.empty()) sampled_why = ctx.integration_why;
  int_err = continuous && std::isfinite(ctx.integration_error) ? ctx.integration_error : 0.0;
  h_f = P.robust.h_f;
  for (const auto& o : obs) {
    const double nf = o.f.norm();
    if (f_exceeds.empty() && rk != RobustKind::none && nf > h_f * (1.0 + 1e-9) + 1e-12)
      f_exceeds = "‖f̃‖ > h_f at t = " + fmt(o.t) + " s (‖f̃‖ = " + fmt(nf) + ", h_f = " + fmt(h_f) + ")";
    if (f_nonzero.empty() && nf > 1e-9 * (1.0 + max_tau))
      f_nonzero = "f̃ ≠ 0 at t = " + fmt(o.t) + " s (‖f̃‖ = " + fmt(nf) + ")";
    if (ybeta_exceeds.empty() && rk != RobustKind::none && o.Y_beta_tilde > o.h_beta * (1.0 + 1e-9) + 1e-12)
      ybeta_exceeds = "‖Yβ̃‖ > h_β at t = " + fmt(o.t) + " s (" + fmt(o.Y_beta_tilde, 6) + " > " + fmt(o.h_beta, 6) + ")";
  }
  {
    const auto& o = obs.front();
    const Desired<n> d0 = ctx.trajectory(o.t);
    const double scale = 1.0 + (o.q_dot - d0.q_d_dot).norm() + (P.compensator.D_z * o.e).norm();
    if (o.xi.norm() > 1e-9 * scale) xi0_nonzero = "ξ(0) ≠ 0 (‖ξ(0)‖ = " + fmt(o.xi.norm()) + ")";
  }
  if (adaptive && (!beta_E_in_Omega<Model>(P.adaptation, m0.beta()) ||
                   !beta_E_in_Omega<Model>(P.adaptation, m1.beta())))
    beta_outside = "the true β_E is outside Ω_βE";
  // Remark 8: a payload step changes β (and M) at t_step. The bounds that integrate from t = 0 with a
  // constant β (the envelopes and balls from V_s0 or V_a0, Theorem 4's V_a and limits, (41)) do not
  // apply across it; the pointwise inequalities, which use the plant of each instant, still do.
  if (std::isfinite(t_step) && t_step <= t_end)
    beta_step_why = "β changes at t = " + fmt(t_step) + " s (payload step, Remark 8)";
  if (run.status != RunStatus::ok)
    status_why = std::string("run ended ") + sasmc::to_string(run.status) + " at t = " + fmt(run.t_end) + " s";

}

template <RobotModel Model, int Nc>
CheckResult MonitorRun<Model, Nc>::start(const char* name) const {
  const CheckInfo* ci = find_check(name);
  CheckResult c;
  c.name = ci->name;
  c.source = ci->source;
  c.statement = ci->statement;
  return c;
}

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::structural(const char* name, const std::string& why) {
  CheckResult c = start(name);
  c.verdict = Verdict::not_applicable;
  c.structural = true;
  c.reason = why;
  results.push_back(std::move(c));
}

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::finish(CheckResult c, const detail::Track& tr, const std::vector<std::string>& needs,
                                   const std::string& units) {
  std::vector<std::string> failed;
  for (const auto& s : needs)
    if (!s.empty()) failed.push_back(s);
  c.units = units;
  c.tolerance = tr.tol;
  if (tr.any) {
    c.min_margin = tr.min_m;
    c.t_min = tr.t_min;
    c.t_first_violation = tr.t_viol;
    if (std::isfinite(tr.tight)) c.max_tightness = tr.tight;
    c.margin = tr.series;
  }
  if (!status_why.empty()) c.note = status_why;
  if (!failed.empty()) {
    c.verdict = Verdict::not_applicable;
    c.reason = join(failed);
  } else if (!tr.any) {
    c.verdict = Verdict::holds;
    if (c.note.empty()) c.note = "vacuous: no sample where the condition is tested";
  } else {
    c.verdict = c.bound_failed() ? Verdict::violated : Verdict::holds;
  }
  results.push_back(std::move(c));
}

template <RobotModel Model, int Nc>
detail::Track MonitorRun<Model, Nc>::track(double tol) const {
  detail::Track t;
  t.tol = tol;
  t.keep = mo.keep_series;
  return t;
}

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::xi_ball(const char* name, double a_V, double a_phi, std::vector<std::string> needs) {
  auto tr = track(1e-6 * max_xi + 1e-12 + 2.0 * int_err);
  const double V_s0 = obs.front().V_s;
  for (const auto& o : obs) {
    const double b2 = a_V * std::exp(-K.lambda_V * o.t) * V_s0 + a_phi * phi_integral(K.lambda_V, K.phi, o.t);
    const double b = std::sqrt(std::max(b2, 0.0));
    tr.add(o.t, b - o.xi.norm(), o.xi.norm(), b);
  }
  needs.push_back(sampled_why);
  needs.push_back(elastic_why);
  needs.push_back(f_exceeds);
  needs.push_back(ybeta_exceeds);
  needs.push_back(beta_step_why);
  finish(start(name), tr, needs, "rad/s");
}

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::lyapunov(const char* name, double c_phi) {
  double scale = 0.0;
  for (const auto& o : obs)
    scale = std::max(scale, o.xi.norm() * (o.tau_law.norm() + o.f.norm() + o.h) + c_phi * K.phi(o.t));
  auto tr = track(1e-9 * scale + 1e-15);
  if (continuous)
    for (const auto& o : obs) {
      const double b = -K.lambda_V * o.V_s + c_phi * K.phi(o.t);
      tr.add(o.t, b - o.V_s_dot);
    }
  finish(start(name), tr, {sampled_why.empty() ? "" : sampled_why + ": V̇_s of (8) needs the continuous law",
                           elastic_why, f_exceeds, ybeta_exceeds}, "W");
}

// Compiled once (proofs_checks/src/monitors/monitor_run.cpp) for sasmc's models.
#define SASMC_DECLARE(M, NC) extern template struct MonitorRun<M, NC>;
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_DECLARE)
#undef SASMC_DECLARE

}  // namespace sasmc::checks::monitors
