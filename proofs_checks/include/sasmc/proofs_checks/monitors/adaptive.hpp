// The checks of the adaptive results: Theorems 4 and 5, PE (28), Ω_β invariance (36), conditions i, ii, iv (37) and (41), Remark 9.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks::monitors {

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::adaptive_checks() {
  // Theorem 4 (31): V̇_a = −ξᵀ K_ξ ξ for (26) + (27) with f̃ = 0, and V_a non-increasing.
  const bool ac = rk == RobustKind::none && ak == AdaptationKind::gradient;
  if (!ac) {
    structural("theorem4_31", "the law is " + law_name + ", not (26) with (27)");
    structural("theorem4_Va", "the law is " + law_name + ", not (26) with (27)");
  } else {
    auto tr = track(1e-9 * V_a_dot_scale() + 1e-15);
    if (continuous)
      for (const auto& o : obs) tr.add(o.t, -std::abs(V_a_dot(o) + o.xi.dot(P.K_xi * o.xi)));
    const std::string need_cont = sampled_why.empty() ? "" : sampled_why + ": V̇_a of (31) needs the continuous law";
    finish(start("theorem4_31"), tr, {need_cont, elastic_why, f_nonzero}, "W");
    const double Va0 = V_a(obs.front());
    auto tv = track(1e-6 * Va0 + 1e-12);
    for (const auto& o : obs) tv.add(o.t, Va0 - V_a(o), V_a(o), Va0);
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
    // (36) itself, not only the clamp: at every sample, per component j,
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
    auto tr = track(1e-9 * V_a_dot_scale() + 1e-15);
    if (continuous)
      for (const auto& o : obs) tr.add(o.t, -o.xi.dot(P.K_xi * o.xi) - V_a_dot(o));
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
}

}  // namespace sasmc::checks::monitors
