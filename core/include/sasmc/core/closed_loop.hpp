// The closed loop owns time (DESIGN.md). Two modes:
//  - sampled data (PAPER_NOTES, conventions of 6-4): the controller samples the sensors at
//    t_k = k ΔT; the torque computed from the sample at t_k passes the actuator (saturation, DAC)
//    and is applied, held, on [t_{k+d}, t_{k+d+1}) (d = delay in samples, zero-order hold); before
//    t_d the torque is 0. z and β̂ advance by forward Euler at ΔT; a projected estimate is clamped
//    to its box. The plant is integrated by Boost.Odeint between samples (split at a payload step).
//  - continuous time: the controller is evaluated inside the ODE (the theorems as stated) on the
//    exact sensed state; of the actuator only saturation applies; the augmented state
//    [plant, z, β̂_E] is integrated and sampled at t_k for the indices.
// Indices use the true link error e_k = q(t_k) − q_d(t_k) and the applied torque u_k.
// A run that produces NaN/Inf or leaves |q|∞ <= q_bound, |q̇|∞ <= q_dot_bound ends "diverged" at
// the sample time; one that needs more than max_steps_per_sample integrator steps ends
// "step_budget". Neither throws.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "sasmc/core/controller.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/integrator.hpp"
#include "sasmc/core/metrics.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/realistic_plant.hpp"

namespace sasmc {

enum class LoopMode { sampled, continuous };
enum class RunStatus { ok, diverged, step_budget };

inline const char* to_string(LoopMode m) noexcept { return m == LoopMode::sampled ? "sampled" : "continuous"; }
inline const char* to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::step_budget: return "step_budget";
  }
  return "?";
}
LoopMode parse_loop_mode(const std::string& field, const std::string& s);

struct SimOptions {
  LoopMode mode = LoopMode::sampled;
  double dt = 1e-3;      // ΔT
  double T_f = 10.0;
  int delay = 1;         // samples
  IntegratorOptions integrator;
  bool record = false;   // keep the time series
  double q_bound = 1e3;  // divergence guard [rad]
  double q_dot_bound = 1e4;  // [rad/s]
  // Sensitivity probe (0: off): after every sample interval each joint angle of the plant moves by
  // ±state_jitter rad, the sign from the counter-based stream "probe/jitter". It mimics an
  // integration error of that size, to tell a loop that amplifies such errors from one whose
  // integrator has not converged (--verify-convergence).
  double state_jitter = 0.0;

  long samples() const { return std::lround(T_f / dt); }
  void validate() const {
    require_positive("dt", dt);
    require_positive("T_f", T_f);
    const long N = samples();
    if (N < 1 || std::abs(static_cast<double>(N) * dt - T_f) > 1e-9 * T_f)
      throw InputError("T_f / dt", format_value(T_f) + " / " + format_value(dt), "an integer number of samples");
    if (delay < 0 || delay > 1000) throw InputError("delay", std::to_string(delay), "an integer in [0, 1000] samples");
    require_positive("q_bound", q_bound);
    require_positive("q_dot_bound", q_dot_bound);
    require_nonnegative("state_jitter", state_jitter);
    integrator.validate();
  }
};

template <int N, int Nc, int KE>
struct SampleRecord {
  double t;
  Vec<N> q, q_dot, q_d, e, xi;  // true link state and error; the controller's ξ
  Vec<N> q_meas, q_dot_meas;    // what the controller saw
  Vec<N> u;                     // torque applied on [t_k, t_{k+1})
  Vec<N> tau_cmd;               // torque computed from the sample at t_k
  Vec<N> xi_true;               // ξ from the true link state and the controller's z_k (5)
  Vec<N> f_tilde;               // f̃ of (1) relative to u at t_k (RealPlant::lumped_f_tilde)
  Vec<KE> beta_hat_E;
  Vec<KE> beta_hat_E_dot;       // the rate the law applied from t_k (27), (34), (36)
  Vec<KE> beta_clamp;           // what the clamp to the box (36) removed from β̂_E at the update ending at t_k
  Vec<Nc> z;
};

template <int N, int Nc, int KE>
struct RunResult {
  RunStatus status = RunStatus::ok;
  double t_end = 0.0;
  std::string reason;
  Indices<N, KE> indices;
  std::vector<SampleRecord<N, Nc, KE>> series;
  long integrator_steps = 0;
};

namespace detail {

template <typename P, typename X>
bool out_of_bounds(const X& x, const SimOptions& o) noexcept {
  return !x.allFinite() || P::q_of(x).cwiseAbs().maxCoeff() > o.q_bound ||
         P::q_dot_of(x).cwiseAbs().maxCoeff() > o.q_dot_bound;
}

// The sensitivity probe of SimOptions::state_jitter: q_i += ±δ.
template <int n, typename X>
void apply_jitter(X& x, double delta, long k) noexcept {
  static constexpr RandomStream probe(0, 0, "probe/jitter");
  for (int i = 0; i < n; ++i)
    x[i] += (probe.bits(static_cast<std::uint64_t>(k * n + i)) & 1u) ? delta : -delta;
}

// One sample interval [t, t1], split at a payload step inside it (the plant changes there).
template <typename Integ, typename Sys, typename X>
bool step_sample_interval(Integ& integ, Sys& sys, X& x, double t, double t1, double t_step, long& steps) {
  if (t_step > t && t_step < t1)
    return integ.step_interval(sys, x, t, t_step, steps) && integ.step_interval(sys, x, t_step, t1, steps);
  return integ.step_interval(sys, x, t, t1, steps);
}

// A run that stops early: its status, time and reason; its indices are NaN.
template <int n, int Nc, int kE>
RunResult<n, Nc, kE> stopped(RunResult<n, Nc, kE>& res, RunStatus st, double t, std::string why) {
  res.status = st;
  res.t_end = t;
  res.reason = std::move(why);
  res.indices = Indices<n, kE>::nan();
  return std::move(res);
}

template <RobotModel Model, int Nc, typename Trajectory, bool Flexible>
RunResult<Model::n, Nc, Model::kE> run_sampled(const Plant<Model>& plant, const Controller<Model, Nc>& ctrl,
                                               const Trajectory& traj, const Vec<Model::n>& q0,
                                               const Vec<Model::n>& q0_dot, const SimOptions& opt) {
  constexpr int n = Model::n, kE = Model::kE;
  using P = RealPlant<Model, Flexible>;
  using X = typename P::X;
  using Out = typename Controller<Model, Nc>::Output;
  const P rp(plant, ctrl.params().robust.h_f);
  const auto& sensor = plant.effects.sensor;
  const auto& act = plant.effects.actuator;
  const long N = opt.samples();
  const double dt = opt.dt;
  RunResult<n, Nc, kE> res;
  IndexAccumulator<n, kE> acc(N, dt, std::min(3.0, opt.T_f));  // 6-2: the last 3 s
  if (opt.record) res.series.reserve(static_cast<std::size_t>(N + 1));
  auto fail = [&](RunStatus st, double t, std::string why) { return stopped(res, st, t, std::move(why)); };

  std::array<RandomStream, n> noise = [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<RandomStream, n>{RandomStream(plant.effects.seed, plant.effects.sample,
                                                    "sensor/noise/joint" + std::to_string(I))...};
  }(std::make_index_sequence<n>{});
  const bool noisy = (sensor.noise_std.array() > 0.0).any();
  VelocityFilter<n> vfilter(sensor.velocity_cutoff_hz, dt);

  X x = rp.initial(q0, q0_dot);
  Integrator<X> integ(opt.integrator, dt);
  std::vector<Vec<n>> pending(static_cast<std::size_t>(opt.delay) + 1, Vec<n>::Zero());  // τ_{k-d}..τ_k
  Vec<n> u = Vec<n>::Zero(), xi_held = Vec<n>::Zero(), v_meas = Vec<n>::Zero();
  Vec<n> u_new = Vec<n>::Zero();  // the torque computed at t_k (mutant zoh_mid_interval)
  double t_k = 0.0;
  Vec<kE> clamped = Vec<kE>::Zero();  // what the clamp removed at the last update
  // Set from the first measurement at k = 0. Zero before: Eigen's default constructor leaves a
  // vector uninitialised, and GCC sees a path to res.indices that reads cs.beta_hat_E unset.
  typename Controller<Model, Nc>::State cs{Vec<Nc>::Zero(), Vec<kE>::Zero()};
  // Mode (a) alone, rigid state layout: the mode is solved exactly under the held torque.
  const bool analytic_mode = !Flexible && plant.effects.flexible_mode.enabled;
  TorquePathSolution<n> mode(plant.effects.flexible_mode);
  auto sys = [&](const X& xs, X& dxdt, double t) {
    Vec<n> xi = xi_held;
    if (rp.needs_xi)  // ξ(t) from the true sensed state and the held compensator state z_k
      xi = ctrl.compensator().eval(cs.z, rp.sensed_q(xs), rp.sensed_q_dot(xs), traj(t)).xi;
    if (SASMC_MUTANT(zoh_mid_interval) && !analytic_mode && t >= t_k + 0.5 * dt) {
      dxdt = rp.rhs(t, xs, u_new, xi);
      return;
    }
    dxdt = rp.rhs(t, xs, analytic_mode ? mode.tau_a(t) : u, xi);
  };
  for (long k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (out_of_bounds<P>(x, opt)) return fail(RunStatus::diverged, t, "state non-finite or beyond bounds");
    // Sensors: noise, quantisation, velocity.
    Vec<n> q_meas = rp.sensed_q(x);
    for (int i = 0; i < n; ++i) {
      if (noisy) q_meas[i] += sensor.noise_std[i] * noise[static_cast<std::size_t>(i)].normal(static_cast<std::uint64_t>(k));
      q_meas[i] = sensor.quantise(q_meas[i]);
    }
    if (sensor.velocity == VelocitySource::exact) {
      v_meas = rp.sensed_q_dot(x);
    } else if (k == 0) {
      v_meas = rp.sensed_q_dot(x);  // the filter starts from the known initial velocity
      vfilter.reset(q_meas, v_meas);
    } else {
      v_meas = vfilter.update(q_meas);
    }

    const auto d = traj(t);
    if (k == 0) cs = ctrl.initial_state(q_meas, v_meas, d);  // (17) from the first measurement
    const Out out = ctrl.evaluate(t, cs, q_meas, v_meas, d);
    if (!out.tau.allFinite()) return fail(RunStatus::diverged, t, "controller output non-finite");
    pending[static_cast<std::size_t>(k % (opt.delay + 1))] = act.apply(out.tau);
    // u_k = actuator(τ_{k−d}), 0 before t_d.
    u = (k >= opt.delay) ? pending[static_cast<std::size_t>((k - opt.delay) % (opt.delay + 1))] : Vec<n>::Zero();
    u_new = pending[static_cast<std::size_t>(k % (opt.delay + 1))];
    t_k = t;
    if (SASMC_MUTANT(delay_dropped)) u = u_new;
    xi_held = out.xi;
    if (analytic_mode) mode.restart(t, u);
    const Vec<n> q = P::q_of(x);
    const Vec<n> e = q - d.q_d;
    acc.add(k, e, out.xi, u);
    if (opt.record) {
      SampleRecord<n, Nc, kE> r;
      r.t = t; r.q = q; r.q_dot = P::q_dot_of(x); r.q_d = d.q_d; r.e = e; r.xi = out.xi;
      r.q_meas = q_meas; r.q_dot_meas = v_meas; r.u = u; r.tau_cmd = out.tau; r.beta_hat_E = cs.beta_hat_E; r.z = cs.z;
      r.beta_hat_E_dot = out.beta_hat_E_dot; r.beta_clamp = clamped;
      r.xi_true = ctrl.compensator().eval(cs.z, q, r.q_dot, d).xi;
      const Vec<n> tau_a = analytic_mode ? mode.tau_a(t) : rp.actuator_torque(x, u);
      r.f_tilde = rp.lumped_f_tilde(t, x, u, tau_a, out.xi);
      if (SASMC_MUTANT(record_f_tilde_zero)) r.f_tilde.setZero();
      if (SASMC_MUTANT(record_u_commanded)) r.u = u_new;
      if (SASMC_MUTANT(record_beta_hat_next)) {
        auto next = cs;
        ctrl.advance_euler(next, out, dt);
        r.beta_hat_E = next.beta_hat_E;
      }
      res.series.push_back(r);
    }
    if (k == N) break;
    if (!step_sample_interval(integ, sys, x, t, t + dt, rp.t_step, res.integrator_steps)) return fail(RunStatus::step_budget, t, "more than max_steps_per_sample integrator steps");
    if (opt.state_jitter > 0.0) apply_jitter<n>(x, opt.state_jitter, k);
    clamped = ctrl.advance_euler(cs, out, dt);
  }
  res.t_end = static_cast<double>(N) * dt;
  res.indices = acc.finish(cs.beta_hat_E);
  return res;
}

template <RobotModel Model, int Nc, typename Trajectory, bool Flexible>
RunResult<Model::n, Nc, Model::kE> run_continuous(const Plant<Model>& plant, const Controller<Model, Nc>& ctrl,
                                                  const Trajectory& traj, const Vec<Model::n>& q0,
                                                  const Vec<Model::n>& q0_dot, const SimOptions& opt) {
  constexpr int n = Model::n, kE = Model::kE;
  using P = RealPlant<Model, Flexible>;
  using Ctrl = Controller<Model, Nc>;
  using Out = typename Ctrl::Output;
  constexpr int SP = P::S, S = SP + Nc + kE;
  using X = Vec<S>;
  const P rp(plant, ctrl.params().robust.h_f);
  const auto& tau_max = plant.effects.actuator.tau_max;
  const long N = opt.samples();
  const double dt = opt.dt;
  RunResult<n, Nc, kE> res;
  IndexAccumulator<n, kE> acc(N, dt, std::min(3.0, opt.T_f));  // 6-2: the last 3 s
  if (opt.record) res.series.reserve(static_cast<std::size_t>(N + 1));
  auto fail = [&](RunStatus st, double t, std::string why) { return stopped(res, st, t, std::move(why)); };
  X x;
  x.template head<SP>() = rp.initial(q0, q0_dot);
  {
    const auto cs0 = ctrl.initial_state(rp.sensed_q(x.template head<SP>()), rp.sensed_q_dot(x.template head<SP>()), traj(0.0));
    x.template segment<Nc>(SP) = cs0.z;
    x.template segment<kE>(SP + Nc) = cs0.beta_hat_E;
  }
  Integrator<X> integ(opt.integrator, dt);
  Vec<kE> clamped = Vec<kE>::Zero();  // what the clamp removed after the last interval
  auto unpack = [](const X& xs) {
    typename Ctrl::State s;
    s.z = xs.template segment<Nc>(SP);
    s.beta_hat_E = xs.template segment<kE>(SP + Nc);
    return s;
  };
  auto sys = [&](const X& xs, X& dxdt, double t) {
    const typename P::X xp = xs.template head<SP>();
    const Out out = ctrl.evaluate(t, unpack(xs), rp.sensed_q(xp), rp.sensed_q_dot(xp), traj(t));
    const Vec<n> tau = out.tau.cwiseMax(-tau_max).cwiseMin(tau_max);
    dxdt.template head<SP>() = rp.rhs(t, xp, tau, out.xi);
    dxdt.template segment<Nc>(SP) = out.z_dot;
    dxdt.template segment<kE>(SP + Nc) = out.beta_hat_E_dot;
  };
  for (long k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) * dt;
    const typename P::X xp = x.template head<SP>();
    if (out_of_bounds<P>(xp, opt) || !x.allFinite()) return fail(RunStatus::diverged, t, "state non-finite or beyond bounds");
    const auto cs = unpack(x);
    const auto d = traj(t);
    const Out out = ctrl.evaluate(t, cs, rp.sensed_q(xp), rp.sensed_q_dot(xp), d);
    const Vec<n> u = out.tau.cwiseMax(-tau_max).cwiseMin(tau_max);
    const Vec<n> e = P::q_of(xp) - d.q_d;
    acc.add(k, e, out.xi, u);
    if (opt.record) {
      SampleRecord<n, Nc, kE> r;
      r.t = t; r.q = P::q_of(xp); r.q_dot = P::q_dot_of(xp); r.q_d = d.q_d; r.e = e; r.xi = out.xi;
      r.q_meas = rp.sensed_q(xp); r.q_dot_meas = rp.sensed_q_dot(xp); r.u = u; r.tau_cmd = out.tau;
      r.beta_hat_E = cs.beta_hat_E; r.z = cs.z;
      r.beta_hat_E_dot = out.beta_hat_E_dot; r.beta_clamp = clamped;
      r.xi_true = ctrl.compensator().eval(cs.z, r.q, r.q_dot, d).xi;
      r.f_tilde = rp.lumped_f_tilde(t, xp, u, rp.actuator_torque(xp, u), out.xi);
      if (SASMC_MUTANT(record_f_tilde_zero)) r.f_tilde.setZero();
      if (SASMC_MUTANT(record_beta_hat_next)) r.beta_hat_E = cs.beta_hat_E + dt * out.beta_hat_E_dot;
      res.series.push_back(r);
    }
    if (k == N) break;
    if (!step_sample_interval(integ, sys, x, t, t + dt, rp.t_step, res.integrator_steps)) return fail(RunStatus::step_budget, t, "more than max_steps_per_sample integrator steps");
    if (opt.state_jitter > 0.0) apply_jitter<n>(x, opt.state_jitter, k);
    typename Ctrl::State s = unpack(x);
    clamped = ctrl.project(s);  // projection (36): the closed box, also against integration error
    x.template segment<kE>(SP + Nc) = s.beta_hat_E;
  }
  res.t_end = static_cast<double>(N) * dt;
  res.indices = acc.finish(unpack(x).beta_hat_E);
  return res;
}

}  // namespace detail

// Run the closed loop from (q0, q̇0) at t = 0 over [0, T_f].
template <RobotModel Model, int Nc, typename Trajectory>
RunResult<Model::n, Nc, Model::kE> simulate(const Plant<Model>& plant, const Controller<Model, Nc>& ctrl,
                                            const Trajectory& traj, const Vec<Model::n>& q0,
                                            const Vec<Model::n>& q0_dot, const SimOptions& opt) {
  opt.validate();
  if (plant.effects.payload_step && plant.effects.payload_step->time > opt.T_f)
    throw InputError("payload_step.time", format_value(plant.effects.payload_step->time),
                     "a time within the run (<= T_f = " + format_value(opt.T_f) + " s)");
  if (!q0.allFinite() || !q0_dot.allFinite())
    throw InputError("initial state (q, q_dot)", format_value(q0) + ", " + format_value(q0_dot), "finite values");
  const bool flex = plant.effects.flexible();
  if (opt.mode == LoopMode::sampled) {
    // Mode (a) without joint elasticity is solved exactly between samples (TorquePathSolution),
    // unless overdamped: then it is integrated as part of the state like elasticity.
    const bool exact_mode = !plant.effects.elasticity.enabled && TorquePathSolution<Model::n>::applicable(plant.effects.flexible_mode);
    return flex && !exact_mode ? detail::run_sampled<Model, Nc, Trajectory, true>(plant, ctrl, traj, q0, q0_dot, opt)
                               : detail::run_sampled<Model, Nc, Trajectory, false>(plant, ctrl, traj, q0, q0_dot, opt);
  }
  return flex ? detail::run_continuous<Model, Nc, Trajectory, true>(plant, ctrl, traj, q0, q0_dot, opt)
              : detail::run_continuous<Model, Nc, Trajectory, false>(plant, ctrl, traj, q0, q0_dot, opt);
}

}  // namespace sasmc

// Instances compiled once: the run loops of the paper's SCARA on its trajectory (6-2) and
// of the DFKI arm on its swing and hanging references are explicitly instantiated in
// core/src/closed_loop_*.cpp; every other translation unit only declares them. Each loop carries
// the four odeint steppers, and compiling them again in every file that ran a simulation was most
// of the build. A translation unit that must compile its own copy (other flags than the library)
// defines SASMC_NO_EXTERN_INSTANCES before the include.
#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/core/trajectory.hpp"

namespace sasmc {

// One run loop: (extern) template RunResult<...> detail::run_LOOP<Model, n, Traj, FLEX>(...).
#define SASMC_RUN_LOOP_INSTANCE(EXT, LOOP, MODEL, TRAJ, FLEX)                                          \
  EXT template RunResult<MODEL::n, MODEL::n, MODEL::kE> detail::LOOP<MODEL, MODEL::n, TRAJ, FLEX>(       \
      const Plant<MODEL>&, const Controller<MODEL, MODEL::n>&, const TRAJ&, const Vec<MODEL::n>&,        \
      const Vec<MODEL::n>&, const SimOptions&);
#define SASMC_RUN_LOOP_INSTANCES(EXT, MODEL, TRAJ)                \
  SASMC_RUN_LOOP_INSTANCE(EXT, run_sampled, MODEL, TRAJ, false)    \
  SASMC_RUN_LOOP_INSTANCE(EXT, run_sampled, MODEL, TRAJ, true)     \
  SASMC_RUN_LOOP_INSTANCE(EXT, run_continuous, MODEL, TRAJ, false) \
  SASMC_RUN_LOOP_INSTANCE(EXT, run_continuous, MODEL, TRAJ, true)

#ifndef SASMC_NO_EXTERN_INSTANCES
SASMC_RUN_LOOP_INSTANCES(extern, Scara2, PaperTrajectory)
SASMC_RUN_LOOP_INSTANCES(extern, DfkiArm, DfkiSwing)
SASMC_RUN_LOOP_INSTANCES(extern, DfkiArm, DfkiHanging)
#endif

}  // namespace sasmc
