// The checks of the sliding-mode results: Theorems 1-3 (13), (15), (19), (20), (23), (24), Remarks 2, 8 and 3.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks::monitors {

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::sliding_checks() {
  // Theorem 1: reaching time (13) and envelope (15) under the ideal law (11).
  if (rk != RobustKind::ideal) {
    structural("theorem1_13", "the law is " + law_name + ", not the ideal law (11)");
    structural("theorem1_15", "the law is " + law_name + ", not the ideal law (11)");
  } else {
    const double h_s = ctx.options.integrator.stepper == StepperKind::rk4
                           ? ctx.options.dt / ctx.options.integrator.substeps : ctx.options.dt;
    // The discrete sliding band: under (11) at a fixed step ξ chatters about 0 instead of staying on
    // it. The band is local in time, δ(t_k) = max{2 h_step max‖ξ̇‖, 4 max‖ξ − ξ_refined‖},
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
}

}  // namespace sasmc::checks::monitors
