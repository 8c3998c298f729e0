// The conformance checks: the law, the loop and the plant as the theorems take them.
#pragma once

#include <cmath>
#include <limits>

#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks::monitors {

template <RobotModel Model, int Nc>
void MonitorRun<Model, Nc>::conformance_checks() {
  // ---- conformance: what the theorems take for granted about the implementation.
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
}

}  // namespace sasmc::checks::monitors
