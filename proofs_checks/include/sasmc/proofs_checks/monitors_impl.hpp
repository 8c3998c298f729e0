// The monitors of checks.hpp. One pass builds the per-sample Observation from the recorded run and
// the true plant; then each check tracks its margin over the observations.
#pragma once

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace sasmc::checks {

namespace detail {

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

template <RobotModel Model>
bool beta_E_in_Omega(const AdaptationParams<Model::kE>& a, const Vec<Model::k>& beta) {
  Vec<Model::kE> bE;
  for (int j = 0; j < Model::kE; ++j) bE[j] = beta[Model::estimated[static_cast<std::size_t>(j)]];
  if (a.kind == AdaptationKind::projection)
    return ((bE.array() > a.beta_min.array()) && (bE.array() < a.beta_max.array())).all();
  if (a.kind == AdaptationKind::continuous_modification) return (a.Gamma_w * (bE - a.beta_a)).norm() < a.delta_beta;
  return true;
}

}  // namespace detail

template <RobotModel Model, int Nc>
std::vector<CheckResult> evaluate_checks(const CheckContext<Model, Nc>& ctx,
                                         const RunResult<Model::n, Nc, Model::kE>& run, const MonitorOptions& mo) {
  constexpr int n = Model::n, kE = Model::kE, k = Model::k;
  using detail::fmt;
  using Obs = Observation<n, Nc, kE>;
  if (ctx.controller == nullptr) throw InputError("CheckContext.controller", "null", "a controller");
  if (run.series.empty()) throw InputError("run", "no recorded samples", "a run with SimOptions::record = true");
  const auto& ctrl = *ctx.controller;
  const auto& P = ctrl.params();
  const TheoremConstants& K = ctx.constants;
  const double kp = ctx.stated.k_prime, kpp = ctx.stated.k_double_prime;
  const bool continuous = ctx.options.mode == LoopMode::continuous;
  const RobustKind rk = P.robust.kind;
  const AdaptationKind ak = P.adaptation.kind;
  const bool adaptive = ak != AdaptationKind::none;

  // The true plant before and after a payload step.
  const Model m0 = ctx.plant.model;
  Model m1 = m0;
  double t_step = std::numeric_limits<double>::infinity();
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
  const Mat<kE, kE> Gamma_inv = P.adaptation.Gamma.inverse();

  // ---- observations
  std::vector<Obs> obs;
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
      Eigen::JacobiSVD<Mat<n, kE>> svd(Y_E);
      o.h_beta = svd.singularValues()[0] * P.robust.beta_max;  // (10)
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
  const std::size_t Ns = obs.size();
  const double t_end = obs.back().t;
  double max_xi = 0.0, max_f = 0.0, max_tau = 0.0, max_e = 0.0;
  for (const auto& o : obs) {
    max_xi = std::max(max_xi, o.xi.norm());
    max_f = std::max(max_f, o.f.norm());
    max_tau = std::max(max_tau, o.tau_law.norm());
    max_e = std::max(max_e, o.e.norm());
  }

  // ---- assumptions (facts of this run)
  std::string sampled_why, elastic_why, f_exceeds, f_nonzero, ybeta_exceeds, xi0_nonzero, beta_outside, status_why;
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
  const double int_err = continuous && std::isfinite(ctx.integration_error) ? ctx.integration_error : 0.0;
  const double h_f = P.robust.h_f;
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
  if (adaptive && (!detail::beta_E_in_Omega<Model>(P.adaptation, m0.beta()) ||
                   !detail::beta_E_in_Omega<Model>(P.adaptation, m1.beta())))
    beta_outside = "the true β_E is outside Ω_βE";
  // Remark 8: a payload step changes β (and M) at t_step. The bounds that integrate from t = 0 with a
  // constant β (the envelopes and balls from V_s0 or V_a0, Theorem 4's V_a and limits, (41)) do not
  // apply across it; the pointwise inequalities, which use the plant of each instant, still do.
  std::string beta_step_why;
  if (std::isfinite(t_step) && t_step <= t_end)
    beta_step_why = "β changes at t = " + fmt(t_step) + " s (payload step, Remark 8)";
  if (run.status != RunStatus::ok)
    status_why = std::string("run ended ") + sasmc::to_string(run.status) + " at t = " + fmt(run.t_end) + " s";

  // ---- the checks
  std::vector<CheckResult> results;
  auto start = [&](const char* name) {
    const CheckInfo* ci = find_check(name);
    CheckResult c;
    c.name = ci->name;
    c.source = ci->source;
    c.statement = ci->statement;
    return c;
  };
  auto structural = [&](const char* name, const std::string& why) {
    CheckResult c = start(name);
    c.verdict = Verdict::not_applicable;
    c.structural = true;
    c.reason = why;
    results.push_back(std::move(c));
  };
  // Finish a check from its track and the assumptions it needs (empty strings hold).
  auto finish = [&](CheckResult c, const detail::Track& tr, const std::vector<std::string>& needs,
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
      c.reason = detail::join(failed);
    } else if (!tr.any) {
      c.verdict = Verdict::holds;
      if (c.note.empty()) c.note = "vacuous: no sample where the condition is tested";
    } else {
      c.verdict = c.bound_failed() ? Verdict::violated : Verdict::holds;
    }
    results.push_back(std::move(c));
  };
  auto track = [&](double tol) {
    detail::Track t;
    t.tol = tol;
    t.keep = mo.keep_series;
    return t;
  };
  const std::string law_name = std::string(sasmc::to_string(rk)) + " with " + sasmc::to_string(ak);

  // Property 1: k' I <= M(q) <= k'' I.
  {
    auto tr = track(1e-9 * kpp);
    for (const auto& o : obs) tr.add(o.t, std::min(o.lam_min_M - kp, kpp - o.lam_max_M));
    finish(start("property1"), tr, {}, "kg·m²");
  }
  // Property 2: Ṁ − 2C skew-symmetric.
  {
    auto tr = track(1e-7);
    for (const auto& o : obs) tr.add(o.t, -o.prop2_residual / o.prop2_scale);
    finish(start("property2"), tr, {}, "relative");
  }
  // Property 3: Y β = M q̈_r + C q̇_r + G + F_f (2).
  {
    auto tr = track(1e-12);
    for (const auto& o : obs) tr.add(o.t, -o.prop3_residual / o.prop3_scale);
    finish(start("property3"), tr, {}, "relative");
  }
  // Corollary 1 (17): ξ(0) = 0 in the controller's own coordinates.
  {
    const auto& r0 = run.series.front();
    const double scale = 1.0 + r0.q_dot_meas.norm() + (P.compensator.D_z * r0.e).norm();
    auto tr = track(1e-12 * scale);
    tr.add(r0.t, -r0.xi.norm());
    finish(start("corollary1_17"), tr, {P.z0 ? "z(0) is given explicitly, not by (17)" : ""}, "rad/s");
  }
  // The assumptions (3) and (9) themselves, for the robust laws.
  if (rk == RobustKind::none) {
    structural("assumption_3", "the law " + law_name + " has no robust term (no h_f)");
    structural("assumption_9", "the law " + law_name + " has no robust term (no h_β)");
  } else {
    const std::string eff = sampled_why.empty() ? "" : sampled_why + ": f̃ includes the sampling error";
    auto t3 = track(1e-9 * (1.0 + h_f));
    for (const auto& o : obs) t3.add(o.t, h_f - o.f.norm(), o.f.norm(), h_f);
    finish(start("assumption_3"), t3, {eff, elastic_why}, "N·m");
    double hb = 0.0;
    for (const auto& o : obs) hb = std::max(hb, o.h_beta);
    auto t9 = track(1e-9 * (1.0 + hb));
    for (const auto& o : obs) t9.add(o.t, o.h_beta - o.Y_beta_tilde, o.Y_beta_tilde, o.h_beta);
    finish(start("assumption_9"), t9, {}, "N·m");
  }
  // Theorem 1: reaching time (13) and envelope (15) under the ideal law (11).
  if (rk != RobustKind::ideal) {
    structural("theorem1_13", "the law is " + law_name + ", not the ideal law (11)");
    structural("theorem1_15", "the law is " + law_name + ", not the ideal law (11)");
  } else {
    const double h_s = ctx.options.integrator.stepper == StepperKind::rk4
                           ? ctx.options.dt / ctx.options.integrator.substeps : ctx.options.dt;
    // The discrete sliding band: under (11) at a fixed step ξ chatters about 0 instead of staying on
    // it. Issue 17: the band is local in time, δ(t_k) = max{2 h_step max‖ξ̇‖, 4 max‖ξ − ξ_refined‖},
    // both maxima over t_k ± 5 samples: the chatter from the local derivative, and the integration
    // error actually estimated (the refined run at half the step; 4 = Richardson's 2 for a
    // first-order error, times 2). The maximum over the whole run, as before, let the reaching phase
    // set it (2.75 rad/s at 1 ms for ξ(0) = (3, −2)). The estimated error alone is too small in the
    // chattering: it failed (15) inside the assumptions in 57 of 262 property cases (tightness
    // 1.27), as the coarse and refined runs chatter alike; hence the derivative term.
    const bool local_err = continuous && ctx.integration_error_at.size() == Ns;
    std::vector<double> band(Ns);
    {
      constexpr std::size_t w = 5;
      for (std::size_t i = 0; i < Ns; ++i) {
        double m = 0.0, xd = 0.0;
        for (std::size_t j = i >= w ? i - w : 0; j <= std::min(Ns - 1, i + w); ++j) {
          if (local_err) m = std::max(m, ctx.integration_error_at[j]);
          xd = std::max(xd, obs[j].xi_dot_norm);
        }
        band[i] = std::max(4.0 * m, 2.0 * h_s * xd);
      }
    }
    const double max_band = *std::max_element(band.begin(), band.end());
    const double V_s0 = obs.front().V_s;
    const double t_r = K.reaching_time_bound(V_s0);
    // The sliding band is in the bound; an integration error within it does not disqualify.
    std::string integ_why = sampled_why;
    if (continuous && !ctx.integration_why.empty() && int_err <= 0.05 * max_xi + 2.0 * max_band) integ_why.clear();
    const std::vector<std::string> needs = {integ_why, elastic_why, f_exceeds, ybeta_exceeds, beta_step_why};
    double band_at_reach = std::numeric_limits<double>::quiet_NaN();
    {
      auto tr = track(ctx.options.dt);
      double t_obs = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t i = 0; i < Ns; ++i)
        if (obs[i].xi.norm() <= band[i]) { t_obs = obs[i].t; band_at_reach = band[i]; break; }
      if (std::isnan(t_obs)) tr.add(t_end, t_r - t_end, t_end, t_r);
      else tr.add(t_obs, t_r - t_obs, t_obs, t_r);
      CheckResult c = start("theorem1_13");
      finish(std::move(c), tr, needs, "s");
      results.back().note += (results.back().note.empty() ? "" : "; ") + std::string("t_r bound ") + fmt(t_r) +
                             " s, local sliding band ‖ξ‖ <= " +
                             fmt(std::isnan(band_at_reach) ? max_band : band_at_reach) + " at reaching, at most " +
                             fmt(max_band);
    }
    {
      // With the local band the integration error is in the bound, sample by sample.
      auto tr = track(1e-6 * max_xi + 1e-12 + (local_err ? 0.0 : 2.0 * int_err));
      for (std::size_t i = 0; i < Ns; ++i) {
        const auto& o = obs[i];
        const double b = std::max(K.envelope_15(V_s0, o.t), 0.0) + band[i];
        tr.add(o.t, b - o.xi.norm(), o.xi.norm(), b);
      }
      finish(start("theorem1_15"), tr, needs, "rad/s");
    }
  }
  // ξ-ball bounds (19), (23), (25), (43), Remark 9: ‖ξ‖² <= a_V e^{−λ_V t} V_s0 + a_φ I(t).
  auto xi_ball = [&](const char* name, double a_V, double a_phi, std::vector<std::string> needs) {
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
  };
  // Pointwise Lyapunov inequality V̇_s <= −λ_V V_s + c φ(t) ((20) for (18), its analogue for (22)).
  auto lyapunov = [&](const char* name, double c_phi) {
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
  };
  const bool sm1 = rk == RobustKind::smoothing1, sm2 = rk == RobustKind::smoothing2;
  const std::string not_adaptive = ak == AdaptationKind::none ? "" : "adaptive (" + std::string(sasmc::to_string(ak)) + "): see Theorem 5 / Remark 9";
  // Theorem 2 (19), (20).
  if (!sm1) {
    structural("theorem2_19", "the law is " + law_name + ", not smoothing 1 (18)");
    structural("lyapunov_20", "the law is " + law_name + ", not smoothing 1 (18)");
  } else {
    if (adaptive) structural("theorem2_19", not_adaptive);
    else xi_ball("theorem2_19", 2.0 / kp, K.a_phi_smoothing1(), {});
    lyapunov("lyapunov_20", 1.0 / (4.0 * K.alpha1));
  }
  // Theorem 3 (23), (24).
  if (!sm2) {
    structural("theorem3_23", "the law is " + law_name + ", not smoothing 2 (22)");
    structural("pointwise_24", "the law is " + law_name + ", not smoothing 2 (22)");
    structural("lyapunov_23", "the law is " + law_name + ", not smoothing 2 (22)");
  } else {
    if (adaptive) structural("theorem3_23", not_adaptive);
    else xi_ball("theorem3_23", 2.0 / kp, K.a_phi_smoothing2(), {});
    {
      double scale = 0.0;
      for (const auto& o : obs) scale = std::max(scale, o.h * o.xi.norm() + K.phi(o.t));
      auto tr = track(1e-12 * scale);
      for (const auto& o : obs) {
        const double lhs = o.h * o.xi.norm() + o.xi.dot(o.tau_robust);
        const double b = (1.0 + K.epsilon2) * K.phi(o.t);
        tr.add(o.t, b - lhs, lhs, b);
      }
      finish(start("pointwise_24"), tr, {}, "W");
    }
    lyapunov("lyapunov_23", 1.0 + K.epsilon2);
  }
  // Remark 2 (25): φ → 0 exponentially.
  if (!(sm1 || sm2)) structural("remark2_25", "the law is " + law_name + ", not a smoothed law (18)/(22)");
  else if (K.phi.lambda_phi <= 0.0) structural("remark2_25", "φ is constant (λ_φ = 0): Remark 2 needs φ(t) → 0");
  else xi_ball("remark2_25", 2.0 / kp, sm1 ? K.a_phi_smoothing1() : K.a_phi_smoothing2(), {});

  // Remark 8: with β changing at a payload step, what still holds is the smoothed laws' ξ-ball
  // restarted from the state after the step (the comparison argument of (19), (23), (43) from t_s):
  // ‖ξ(t)‖² <= (2/k') e^{−λ_V (t − t_s)} V_s(t_s) + a_φ ∫_{t_s}^t e^{−λ_V (t − ν)} φ(ν) dν, t >= t_s,
  // t_s the first sample at or after the step (V_s with the new M).
  if (!(sm1 || sm2)) {
    structural("remark8_restart", "the law is " + law_name + ", not a smoothed law (18)/(22)");
  } else if (beta_step_why.empty()) {
    structural("remark8_restart", std::isfinite(t_step) ? "the run ends (t = " + fmt(t_end) + " s) before the payload step at t = " +
                                                              fmt(t_step) + " s"
                                                        : std::string("no payload step in the run (Remark 8 is about a changing β)"));
  } else {
    std::size_t i_s = 0;
    while (i_s < Ns && obs[i_s].t < t_step) ++i_s;
    auto tr = track(1e-6 * max_xi + 1e-12 + 2.0 * int_err);
    if (i_s < Ns) {
      const double t_s = obs[i_s].t, V_s_ts = obs[i_s].V_s;
      const BoundaryLayer phi_s{K.phi(t_s), K.phi.lambda_phi};  // φ(t_s + u) = φ(t_s) e^{−λ_φ u}
      const double a_phi = sm1 ? K.a_phi_smoothing1() : K.a_phi_smoothing2();
      for (std::size_t i = i_s; i < Ns; ++i) {
        const auto& o = obs[i];
        const double u = o.t - t_s;
        const double b2 = (2.0 / kp) * std::exp(-K.lambda_V * u) * V_s_ts + a_phi * phi_integral(K.lambda_V, phi_s, u);
        const double b = std::sqrt(std::max(b2, 0.0));
        tr.add(o.t, b - o.xi.norm(), o.xi.norm(), b);
      }
    }
    finish(start("remark8_restart"), tr, {sampled_why, elastic_why, f_exceeds, ybeta_exceeds}, "rad/s");
    results.back().note += (results.back().note.empty() ? "" : "; ") + std::string("restarted at the payload step, t = ") +
                           fmt(t_step) + " s";
  }

  // Remark 3: zero steady-state e under a constant disturbance, G_ξ^{-1}(s) = s/(s² + k_p s + k_i).
  {
    const auto& cz = P.compensator;
    bool pi_form = Nc == n;
    if constexpr (Nc == n) {
      pi_form = cz.A_z.isZero(0.0) && Eigen::FullPivLU<Mat<Nc, n>>(cz.B_z).rank() == n;
    }
    std::string ref_why, f_why, xi_why;
    if (!pi_form) ref_why = "the compensator has no integrator (A_z = 0, B_z invertible): G_ξ^{-1}(0) ≠ 0";
    for (const auto& o : obs) {
      const Desired<n> d = ctx.trajectory(o.t);
      if (d.q_d_dot.norm() > 0.0 || d.q_d_ddot.norm() > 0.0) {
        ref_why += (ref_why.empty() ? "" : "; ") + std::string("q_d is not constant");
        break;
      }
    }
    const Vec<n> f_end = obs.back().f;
    for (const auto& o : obs)
      if ((o.f - f_end).norm() > 1e-6 * (1.0 + f_end.norm())) { f_why = "f̃ is not constant (changes at t = " + fmt(o.t) + " s)"; break; }
    const double t_tail = t_end - 1.0;
    const Vec<n> xi_end = obs.back().xi;
    for (const auto& o : obs)
      if (o.t >= t_tail && (o.xi - xi_end).norm() > 1e-3 * (xi_end.norm() + 1e-9)) {
        xi_why = "ξ is not settled over the last 1 s";
        break;
      }
    auto tr = track(0.0);
    const double e_end = obs.back().e.norm();
    tr.add(t_end, mo.remark3_tolerance - e_end, e_end, mo.remark3_tolerance);
    finish(start("remark3"), tr, {sampled_why, elastic_why, ref_why, f_why, xi_why}, "rad");
  }
  // Theorem 4 (31): V̇_a = −ξᵀ K_ξ ξ for (26) + (27) with f̃ = 0, and V_a non-increasing.
  auto V_a_of = [&](const Obs& o) { return o.V_s + 0.5 * o.beta_tilde_E.dot(Gamma_inv * o.beta_tilde_E); };
  auto V_a_dot_of = [&](const Obs& o) { return o.V_s_dot + o.beta_tilde_E.dot(Gamma_inv * o.beta_hat_E_dot); };
  const bool ac = rk == RobustKind::none && ak == AdaptationKind::gradient;
  if (!ac) {
    structural("theorem4_31", "the law is " + law_name + ", not (26) with (27)");
    structural("theorem4_Va", "the law is " + law_name + ", not (26) with (27)");
  } else {
    double scale = 0.0;
    for (const auto& o : obs)
      scale = std::max(scale, o.xi.norm() * (o.tau_law.norm() + o.f.norm()) +
                                  std::abs(o.beta_tilde_E.dot(Gamma_inv * o.beta_hat_E_dot)));
    auto tr = track(1e-9 * scale + 1e-15);
    if (continuous)
      for (const auto& o : obs) tr.add(o.t, -std::abs(V_a_dot_of(o) + o.xi.dot(P.K_xi * o.xi)));
    const std::string need_cont = sampled_why.empty() ? "" : sampled_why + ": V̇_a of (31) needs the continuous law";
    finish(start("theorem4_31"), tr, {need_cont, elastic_why, f_nonzero}, "W");
    const double Va0 = V_a_of(obs.front());
    auto tv = track(1e-6 * Va0 + 1e-12);
    for (const auto& o : obs) tv.add(o.t, Va0 - V_a_of(o), V_a_of(o), Va0);
    finish(start("theorem4_Va"), tv, {sampled_why, elastic_why, f_nonzero, beta_step_why}, "J");
  }
  // PE (28) of the desired trajectory: λmin of ∫_t^{t+T} Y_Eᵀ Y_E(q_d, q̇_d, q̇_d, q̈_d) dν over windows.
  double pe_min = std::numeric_limits<double>::quiet_NaN();
  if (!adaptive) {
    structural("pe_28", "no adaptation");
  } else {
    const double dt = ctx.options.dt;
    const long W = std::max<long>(1, std::lround(mo.pe_window / dt));
    std::vector<Mat<kE, kE>> G(Ns);
    for (std::size_t i = 0; i < Ns; ++i) {
      const Desired<n> d = ctx.trajectory(obs[i].t);
      const Mat<n, kE> YE = select_Y_E<Model>(Model::Y(d.q_d, d.q_d_dot, d.q_d_dot, d.q_d_ddot));
      G[i] = YE.transpose() * YE * dt;
    }
    auto tr = track(0.0);
    Mat<kE, kE> S = Mat<kE, kE>::Zero();
    double scale = 0.0;
    for (std::size_t i = 0; i < Ns; ++i) {
      S += G[i];
      if (static_cast<long>(i) >= W) S -= G[i - static_cast<std::size_t>(W)];
      if (static_cast<long>(i) + 1 >= W) {
        const double lm = lambda_min<kE>(S);
        scale = std::max(scale, lambda_max<kE>(S));
        tr.add(obs[i].t - mo.pe_window, lm - 1e-9 * (1.0 + scale));
        pe_min = std::isnan(pe_min) ? lm : std::min(pe_min, lm);
      }
    }
    finish(start("pe_28"), tr, {}, "ε_d");
    results.back().note = "T = " + fmt(mo.pe_window) + " s, min λ = " + fmt(pe_min);
  }
  // Theorem 4 b, c / Theorem 5 B: finite-horizon surrogate of ξ, e → 0 and (with PE) β̃ → 0.
  if (!adaptive) {
    structural("theorem4_convergence", "no adaptation");
  } else {
    const double t_tail = t_end * (1.0 - mo.tail_fraction);
    double e_tail = 0.0;
    for (const auto& o : obs)
      if (o.t >= t_tail) e_tail = std::max(e_tail, o.e.norm());
    double ratio = max_e > 0.0 ? e_tail / max_e : 0.0;
    const double b0 = obs.front().beta_tilde_E.norm();
    if (b0 > 0.0 && pe_min > 0.0) ratio = std::max(ratio, obs.back().beta_tilde_E.norm() / b0);
    auto tr = track(0.0);
    tr.add(t_end, mo.convergence_ratio - ratio, ratio, mo.convergence_ratio);
    finish(start("theorem4_convergence"), tr, {sampled_why, elastic_why, f_nonzero, beta_step_why}, "ratio");
  }
  // Ω_β invariance under (35)/(36): β̂_E in the closed box.
  if (ak != AdaptationKind::projection) {
    structural("omega_beta_36", "the adaptation is " + std::string(sasmc::to_string(ak)) + ", not the projection (36)");
  } else {
    // (36) itself, not only the clamp (issue 17): at every sample, per component j,
    //  (a) β̂_E in the closed box;
    //  (b) at the boundary the rate the loop applied never points outward (β̂_j = β_max,j: rate <= 0;
    //      β̂_j = β_min,j: rate >= 0), as a displacement over ΔT;
    //  (c) the clamp removed no more than an update can overshoot the box from inside: in the
    //      sampled loop forward Euler's ΔT |rate_{k−1}|; in continuous time the integration error at
    //      the switching surface, allowed as one interval's travel at twice the larger end rate,
    //      2 ΔT max|Γ Y_Eᵀ ξ| (RK4's stages straddle the surface: a case of the property suite sat
    //      on β_min with the rate stopped at both ends and still lost 3 substeps' travel, 4e-8).
    // (a) alone holds for any law while the clamp is in place; (b) fails for a law that adapts by
    // (27) at the boundary, (c) for an update that leaves Ω_β by more than one step's travel.
    const auto& A = P.adaptation;
    const double dt = ctx.options.dt;
    auto tr = track(0.0);
    double m_box = std::numeric_limits<double>::infinity(), m_rate = m_box, m_clamp = m_box;
    for (std::size_t i = 0; i < Ns; ++i) {
      const auto& o = obs[i];
      double mb = std::numeric_limits<double>::infinity(), mr = mb, mc = mb;
      for (int j = 0; j < kE; ++j) {
        mb = std::min({mb, o.beta_hat_E[j] - A.beta_min[j], A.beta_max[j] - o.beta_hat_E[j]});
        if (o.beta_hat_E[j] >= A.beta_max[j]) mr = std::min(mr, -std::max(o.beta_rate_applied[j], 0.0) * dt);
        if (o.beta_hat_E[j] <= A.beta_min[j]) mr = std::min(mr, -std::max(-o.beta_rate_applied[j], 0.0) * dt);
        if (i > 0) {
          const auto& p = obs[i - 1];
          const double g = continuous ? 2.0 * dt * std::max(std::abs((A.Gamma * p.Y_E_t_xi)[j]), std::abs((A.Gamma * o.Y_E_t_xi)[j]))
                                      : dt * std::abs(p.beta_rate_applied[j]);
          const double round = 1e-12 * (1.0 + std::abs(A.beta_min[j]) + std::abs(A.beta_max[j]));
          mc = std::min(mc, g + round - std::abs(o.beta_clamp[j]));
        }
      }
      m_box = std::min(m_box, mb);
      m_rate = std::min(m_rate, mr);
      m_clamp = std::min(m_clamp, mc);
      tr.add(o.t, std::min({mb, mr, mc}));
    }
    finish(start("omega_beta_36"), tr, {}, "β units");
    auto& note = results.back().note;
    note += (note.empty() ? "" : "; ") + std::string("min margins: box ") + fmt(m_box) + ", rate at the boundary " +
            (std::isfinite(m_rate) ? fmt(m_rate) : std::string("(never at it)")) + ", clamp " + fmt(m_clamp);
  }
  // Conditions i, ii of l_β, iv (37) and bound (41) for (42).
  const bool modified = ak == AdaptationKind::projection || ak == AdaptationKind::continuous_modification;
  if (!modified) {
    for (const char* nm : {"condition_i", "condition_ii"})
      structural(nm, "the adaptation is " + std::string(sasmc::to_string(ak)) + ", not (34) with (35)/(36) or (42)");
  } else {
    double scale = 0.0;
    for (const auto& o : obs) scale = std::max(scale, o.Y_E_t_xi.norm() * (1.0 + o.beta_tilde_E.norm()));
    auto ti = track(1e-12 * (1.0 + scale));
    auto tii = track(1e-12 * (1.0 + scale));
    for (const auto& o : obs) {
      const Vec<kE> l = implied_l_beta(P.adaptation, o.beta_hat_E_dot, o.Y_E_t_xi);
      const double mi = condition_i_margin(P.adaptation, o.beta_hat_E, l);
      if (!std::isnan(mi)) ti.add(o.t, mi);
      else tii.add(o.t, condition_ii_margin(P.adaptation, o.beta_hat_E, o.beta_tilde_E, l));
    }
    finish(start("condition_i"), ti, {}, "l_β units");
    finish(start("condition_ii"), tii, {beta_outside}, "β·l_β");
  }
  if (ak != AdaptationKind::continuous_modification) {
    structural("condition_iv_37", "the adaptation is " + std::string(sasmc::to_string(ak)) + ", not (42)");
    structural("bound_41", "the adaptation is " + std::string(sasmc::to_string(ak)) + ", not (42)");
  } else {
    double scale = 0.0;
    for (const auto& o : obs) scale = std::max(scale, K.k_beta_p * o.beta_tilde_E.squaredNorm() + K.k_beta_pp);
    auto tr = track(1e-12 * (1.0 + scale));
    for (const auto& o : obs) {
      const Vec<kE> l = l_beta(P.adaptation, o.beta_hat_E);
      tr.add(o.t, condition_iv_margin(K.k_beta_p, K.k_beta_pp, o.beta_tilde_E.squaredNorm(), o.beta_tilde_E.dot(l)));
    }
    finish(start("condition_iv_37"), tr, {beta_outside}, "β·l_β");
    if (rk != RobustKind::smoothing1 && rk != RobustKind::smoothing2) {
      structural("bound_41", "the law is " + law_name + ", not (32)/(22) with (42)");
    } else {
      const double Va0 = 0.5 * obs.front().beta_tilde_E.dot(Gamma_inv * obs.front().beta_tilde_E);
      const double b41 = K.beta_tilde_bound_41(Va0);
      auto tb = track(1e-6 * b41);
      for (const auto& o : obs) tb.add(o.t, b41 - o.beta_tilde_E.norm(), o.beta_tilde_E.norm(), b41);
      finish(start("bound_41"), tb, {sampled_why, elastic_why, f_exceeds, xi0_nonzero, beta_outside, beta_step_why},
             "β units");
    }
  }
  // Theorem 5 (43), (44) and Remark 9.
  if (!(sm1 && modified)) {
    structural("theorem5_43", "the law is " + law_name + ", not (32) with (34)");
  } else {
    xi_ball("theorem5_43", 0.0, K.a_phi_smoothing1(), {xi0_nonzero});
  }
  if (!((sm1 || sm2) && modified)) {
    structural("theorem5_44", "the law is " + law_name + ", not (32)/(22) with (34)");
  } else {
    double scale = 0.0;
    for (const auto& o : obs)
      scale = std::max(scale, o.xi.norm() * (o.tau_law.norm() + o.f.norm()) +
                                  std::abs(o.beta_tilde_E.dot(Gamma_inv * o.beta_hat_E_dot)));
    auto tr = track(1e-9 * scale + 1e-15);
    if (continuous)
      for (const auto& o : obs) tr.add(o.t, -o.xi.dot(P.K_xi * o.xi) - V_a_dot_of(o));
    const std::string need_cont = sampled_why.empty() ? "" : sampled_why + ": V̇_a of (44) needs the continuous law";
    finish(start("theorem5_44"), tr, {need_cont, elastic_why, f_nonzero, beta_outside}, "W");
  }
  if (!(sm2 && modified)) {
    structural("remark9_consistent", "the law is " + law_name + ", not (22) with (34)");
    structural("remark9_literal", "the law is " + law_name + ", not (22) with (34)");
  } else {
    xi_ball("remark9_consistent", 0.0, K.a_phi_smoothing2(), {xi0_nonzero});
    xi_ball("remark9_literal", 0.0, K.a_phi_remark9_literal(), {xi0_nonzero});
  }
  // ---- conformance (issue 17): what the theorems take for granted about the implementation.
  // The law at every recorded sample, once (law_oracle.hpp): both conformance checks use it.
  std::vector<LawValue<n, Nc, kE>> law;
  law.reserve(run.series.size());
  for (const auto& r : run.series)
    law.push_back(law_of_paper<Model, Nc>(P, r.t, r.z, r.beta_hat_E, r.q_meas, r.q_dot_meas, ctx.trajectory(r.t)));
  {
    double s_tau = 0.0, s_rate = 0.0;
    for (const auto& r : run.series) {
      s_tau = std::max(s_tau, r.tau_cmd.norm());
      s_rate = std::max(s_rate, r.beta_hat_E_dot.norm());
    }
    auto tr = track(0.0);
    double worst_tau = 0.0, worst_rate = 0.0;
    for (std::size_t i = 0; i < run.series.size(); ++i) {
      const auto& r = run.series[i];
      const auto& v = law[i];
      const double dtau = (v.tau - r.tau_cmd).norm() / (1.0 + s_tau);
      const double drate = (v.beta_rate - r.beta_hat_E_dot).norm() / (1.0 + s_rate);
      worst_tau = std::max(worst_tau, dtau);
      worst_rate = std::max(worst_rate, drate);
      tr.add(r.t, 1e-9 - std::max(dtau, drate));
    }
    finish(start("law_conformance"), tr, {}, "relative");
    results.back().note = "max relative difference: τ " + fmt(worst_tau) + ", β̂̇_E " + fmt(worst_rate) + " (allowed 1e-9)";
  }
  {
    const auto& act = ctx.plant.effects.actuator;
    const auto& S = run.series;
    const int dly = ctx.options.delay;
    auto tr = track(0.0);
    for (std::size_t i = 0; i < S.size(); ++i) {
      const auto& r = S[i];
      double m = std::numeric_limits<double>::infinity();
      const double su = 1e-12 * (1.0 + r.tau_cmd.norm());
      if (continuous) {
        m = su - (r.u - r.tau_cmd.cwiseMax(-act.tau_max).cwiseMin(act.tau_max)).norm();
      } else {
        const Vec<n> expect = static_cast<long>(i) >= dly ? act.apply(S[i - static_cast<std::size_t>(dly)].tau_cmd) : Vec<n>::Zero();
        m = su - (r.u - expect).norm();
        if (i + 1 < S.size()) {
          const auto& nx = S[i + 1];
          const Vec<Nc> z1 = r.z + ctx.options.dt * law[i].z_dot;
          Vec<kE> b1 = r.beta_hat_E + ctx.options.dt * r.beta_hat_E_dot;
          if (ak == AdaptationKind::projection) b1 = b1.cwiseMax(P.adaptation.beta_min).cwiseMin(P.adaptation.beta_max);
          m = std::min({m, 1e-12 * (1.0 + z1.norm()) - (nx.z - z1).norm(), 1e-12 * (1.0 + b1.norm()) - (nx.beta_hat_E - b1).norm()});
        }
      }
      tr.add(r.t, m);
    }
    finish(start("loop_conformance"), tr, {}, "N·m, state units");
  }
  if (continuous) {
    structural("plant_conformance", "the continuous-time loop (no held torque)");
  } else if (ctx.plant.effects.flexible()) {
    structural("plant_conformance", "a torque-path mode or joint elasticity (its state is not recorded)");
  } else if (ctx.options.state_jitter > 0.0) {
    structural("plant_conformance", "the sensitivity probe moves the state between samples");
  } else {
    using RP = RealPlant<Model, false>;
    const RP rp(ctx.plant, P.robust.h_f);
    const auto& S = run.series;
    Integrator<typename RP::X> integ(ctx.options.integrator, ctx.options.dt);
    auto tr = track(0.0);
    long steps = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < S.size(); ++i) {
      const auto& r = S[i];
      auto sys = [&](const typename RP::X& xs, typename RP::X& dxdt, double t) {
        Vec<n> xi = r.xi;  // the held ξ_k, or ξ(t) from the true state and z_k for a worst-case term
        if (rp.needs_xi) xi = ctrl.compensator().eval(r.z, rp.sensed_q(xs), rp.sensed_q_dot(xs), ctx.trajectory(t)).xi;
        dxdt = rp.rhs(t, xs, r.u, xi);
      };
      typename RP::X x = rp.initial(r.q, r.q_dot);
      if (!sasmc::detail::step_sample_interval(integ, sys, x, r.t, r.t + ctx.options.dt, rp.t_step, steps)) break;
      const auto& nx = S[i + 1];
      const double d = std::sqrt((RP::q_of(x) - nx.q).squaredNorm() + (RP::q_dot_of(x) - nx.q_dot).squaredNorm()) /
                       (1.0 + nx.q.norm() + nx.q_dot.norm());
      worst = std::max(worst, d);
      tr.add(nx.t, 1e-9 - d);
    }
    finish(start("plant_conformance"), tr, {}, "relative");
    results.back().note = "max relative difference " + fmt(worst) + " (allowed 1e-9)";
  }
  {
    auto tr = track(0.0);
    constexpr double dl = 1e-5;  // truncation ~1e-8 relative for (6-2), rounding ~1e-10
    for (const auto& o : obs) {
      const Desired<n> d = ctx.trajectory(o.t), a = ctx.trajectory(o.t - dl), b = ctx.trajectory(o.t + dl);
      const double e1 = (d.q_d_dot - (b.q_d - a.q_d) / (2.0 * dl)).norm() / (1.0 + d.q_d_dot.norm());
      const double e2 = (d.q_d_ddot - (b.q_d_dot - a.q_d_dot) / (2.0 * dl)).norm() / (1.0 + d.q_d_ddot.norm());
      tr.add(o.t, 1e-6 - std::max(e1, e2));
    }
    finish(start("trajectory_derivatives"), tr, {}, "relative");
  }
  // Catalogue order.
  std::vector<CheckResult> ordered;
  for (const auto& ci : check_catalogue())
    for (auto& r : results)
      if (r.name == ci.name) ordered.push_back(std::move(r));
  return ordered;
}

}  // namespace sasmc::checks
