// The checks of Properties 1-3, Corollary 1, the assumptions (3) and (9), and the reference's derivatives.
#pragma once

#include <cmath>
#include <limits>

#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks::monitors {

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::properties_and_assumptions() {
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
}

}  // namespace sasmc::checks::monitors
