// The closed loop owns time (DESIGN.md). Two modes:
//  - sampled data (PAPER_NOTES, conventions of 6-4): the controller samples q, q̇ at t_k = k ΔT;
//    the torque computed from the sample at t_k is applied, held, on [t_{k+d}, t_{k+d+1})
//    (d = delay in samples, zero-order hold); before t_d the torque is 0. z and β̂ advance by
//    forward Euler at ΔT; a projected estimate is clamped to its box. The plant is integrated by
//    Boost.Odeint between samples.
//  - continuous time: the controller is evaluated inside the ODE (the theorems as stated); the
//    augmented state [q, q̇, z, β̂_E] is integrated and sampled at t_k for the indices.
// A run that produces NaN/Inf or leaves |q|∞ <= q_bound, |q̇|∞ <= q_dot_bound ends "diverged" at
// the sample time; one that needs more than max_steps_per_sample integrator steps ends
// "step_budget". Neither throws.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "sasmc/core/controller.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/metrics.hpp"
#include "sasmc/core/plant.hpp"

namespace sasmc {

enum class LoopMode { sampled, continuous };
enum class StepperKind { rk4, rkck54, dopri5, rkf78 };
enum class RunStatus { ok, diverged, step_budget };

inline const char* to_string(LoopMode m) noexcept { return m == LoopMode::sampled ? "sampled" : "continuous"; }
inline const char* to_string(StepperKind s) noexcept {
  switch (s) {
    case StepperKind::rk4: return "rk4";
    case StepperKind::rkck54: return "rkck54";
    case StepperKind::dopri5: return "dopri5";
    case StepperKind::rkf78: return "rkf78";
  }
  return "?";
}
inline const char* to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::step_budget: return "step_budget";
  }
  return "?";
}
StepperKind parse_stepper(const std::string& field, const std::string& s);
LoopMode parse_loop_mode(const std::string& field, const std::string& s);

struct IntegratorOptions {
  StepperKind stepper = StepperKind::rk4;
  int substeps = 1;          // rk4: fixed steps per sample interval
  double abs_tol = 1e-10;    // controlled steppers
  double rel_tol = 1e-10;
  long max_steps_per_sample = 100000;

  // The run the accuracy contract compares with: tenfold tighter tolerance, or half the step.
  IntegratorOptions refined() const {
    IntegratorOptions r = *this;
    if (stepper == StepperKind::rk4) r.substeps *= 2;
    else { r.abs_tol /= 10.0; r.rel_tol /= 10.0; }
    return r;
  }
  void validate() const {
    if (substeps < 1) throw InputError("substeps", std::to_string(substeps), "an integer >= 1");
    require_positive("abs_tol", abs_tol);
    require_positive("rel_tol", rel_tol);
    if (max_steps_per_sample < 1)
      throw InputError("max_steps_per_sample", std::to_string(max_steps_per_sample), "an integer >= 1");
  }
};

struct SimOptions {
  LoopMode mode = LoopMode::sampled;
  double dt = 1e-3;      // ΔT
  double T_f = 10.0;
  int delay = 1;         // samples
  IntegratorOptions integrator;
  bool record = false;   // keep the time series
  double q_bound = 1e3;  // divergence guard [rad]
  double q_dot_bound = 1e4;  // [rad/s]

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
    integrator.validate();
  }
};

template <int N, int Nc, int KE>
struct SampleRecord {
  double t;
  Vec<N> q, q_dot, q_d, e, xi;
  Vec<N> u;        // torque applied on [t_k, t_{k+1})
  Vec<N> tau_cmd;  // torque computed from the sample at t_k
  Vec<KE> beta_hat_E;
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

// Integrate x over [t0, t1] with the chosen stepper; returns false when the step budget is spent.
template <typename State, typename System, typename Stepper>
bool integrate_interval_controlled(Stepper& st, System& sys, State& x, double t0, double t1, double& h,
                                   long budget, long& steps) {
  namespace odeint = boost::numeric::odeint;
  double t = t0;
  long used = 0;
  while (t < t1) {
    double step = std::min(h, t1 - t);
    const bool last = (t + step >= t1);
    if (last) step = t1 - t;
    const double t_before = t;
    odeint::controlled_step_result r = st.try_step(sys, x, t, step);
    if (++used > budget) { steps += used; return false; }
    if (r == odeint::success) {
      if (last) {
        t = t1;  // land on the sample exactly; a truncated last step does not shrink h
        h = std::max(h, step);
      } else {
        h = step;  // suggested next step
      }
      if (!x.allFinite()) break;
    } else {
      h = step;
      t = t_before;
    }
  }
  steps += used;
  return true;
}

template <typename State>
struct Integrator {
  IntegratorOptions opt;
  double h_ctrl;
  boost::numeric::odeint::runge_kutta4<State, double, State, double, boost::numeric::odeint::vector_space_algebra> rk4;
  decltype(boost::numeric::odeint::make_controlled(1.0, 1.0,
      boost::numeric::odeint::runge_kutta_cash_karp54<State, double, State, double,
                                                      boost::numeric::odeint::vector_space_algebra>())) rkck;
  decltype(boost::numeric::odeint::make_controlled(1.0, 1.0,
      boost::numeric::odeint::runge_kutta_dopri5<State, double, State, double,
                                                 boost::numeric::odeint::vector_space_algebra>())) dopri;
  decltype(boost::numeric::odeint::make_controlled(1.0, 1.0,
      boost::numeric::odeint::runge_kutta_fehlberg78<State, double, State, double,
                                                     boost::numeric::odeint::vector_space_algebra>())) rkf;

  explicit Integrator(const IntegratorOptions& o, double dt)
      : opt(o), h_ctrl(dt),
        rkck(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol,
             boost::numeric::odeint::runge_kutta_cash_karp54<State, double, State, double,
                                                             boost::numeric::odeint::vector_space_algebra>())),
        dopri(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol,
              boost::numeric::odeint::runge_kutta_dopri5<State, double, State, double,
                                                         boost::numeric::odeint::vector_space_algebra>())),
        rkf(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol,
            boost::numeric::odeint::runge_kutta_fehlberg78<State, double, State, double,
                                                           boost::numeric::odeint::vector_space_algebra>())) {}

  // The right-hand side may change at t0 (a new held torque): FSAL caches are reset.
  template <typename System>
  bool step_interval(System& sys, State& x, double t0, double t1, long& steps) {
    switch (opt.stepper) {
      case StepperKind::rk4: {
        const double h = (t1 - t0) / opt.substeps;
        for (int i = 0; i < opt.substeps; ++i) rk4.do_step(sys, x, t0 + i * h, h);
        steps += opt.substeps;
        return true;
      }
      case StepperKind::rkck54:
        return integrate_interval_controlled(rkck, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
      case StepperKind::dopri5:
        dopri.reset();
        return integrate_interval_controlled(dopri, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
      case StepperKind::rkf78:
        return integrate_interval_controlled(rkf, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
    }
    return true;
  }
};

template <int N>
bool out_of_bounds(const Vec<N>& q, const Vec<N>& q_dot, const SimOptions& o) noexcept {
  return !(q.allFinite() && q_dot.allFinite()) || q.cwiseAbs().maxCoeff() > o.q_bound ||
         q_dot.cwiseAbs().maxCoeff() > o.q_dot_bound;
}

}  // namespace detail

// Run the closed loop from (q0, q̇0) at t = 0 over [0, T_f].
template <RobotModel Model, int Nc, typename Trajectory>
RunResult<Model::n, Nc, Model::kE> simulate(const Plant<Model>& plant, const Controller<Model, Nc>& ctrl,
                                            const Trajectory& traj, const Vec<Model::n>& q0,
                                            const Vec<Model::n>& q0_dot, const SimOptions& opt) {
  constexpr int n = Model::n, kE = Model::kE;
  using Ctrl = Controller<Model, Nc>;
  using Out = typename Ctrl::Output;
  opt.validate();
  const long N = opt.samples();
  const double dt = opt.dt;
  RunResult<n, Nc, kE> res;
  IndexAccumulator<n, kE> acc(N, dt);
  if (opt.record) res.series.reserve(static_cast<std::size_t>(N + 1));

  typename Ctrl::State cs = ctrl.initial_state(q0, q0_dot, traj(0.0));
  auto fail = [&](RunStatus st, double t, std::string why) {
    res.status = st;
    res.t_end = t;
    res.reason = std::move(why);
    res.indices = Indices<n, kE>::nan();
    return res;
  };

  if (opt.mode == LoopMode::sampled) {
    using X = Vec<2 * n>;
    X x;
    x << q0, q0_dot;
    detail::Integrator<X> integ(opt.integrator, dt);
    std::vector<Vec<n>> pending(static_cast<std::size_t>(opt.delay) + 1, Vec<n>::Zero());  // τ_{k-d}..τ_k
    Vec<n> u = Vec<n>::Zero();
    auto sys = [&](const X& xs, X& dxdt, double) { dxdt = plant.rhs(xs, u); };
    for (long k = 0; k <= N; ++k) {
      const double t = static_cast<double>(k) * dt;
      const Vec<n> q = x.template head<n>(), q_dot = x.template tail<n>();
      if (detail::out_of_bounds(q, q_dot, opt)) return fail(RunStatus::diverged, t, "state non-finite or beyond bounds");
      const auto d = traj(t);
      const Out out = ctrl.evaluate(t, cs, q, q_dot, d);
      if (!out.tau.allFinite()) return fail(RunStatus::diverged, t, "controller output non-finite");
      pending[static_cast<std::size_t>(k % (opt.delay + 1))] = out.tau;
      // u_k = τ_{k−d}, 0 before t_d.
      u = (k >= opt.delay) ? pending[static_cast<std::size_t>((k - opt.delay) % (opt.delay + 1))] : Vec<n>::Zero();
      acc.add(k, out.e, out.xi, u);
      if (opt.record) res.series.push_back({t, q, q_dot, d.q_d, out.e, out.xi, u, out.tau, cs.beta_hat_E, cs.z});
      if (k == N) break;
      if (!integ.step_interval(sys, x, t, t + dt, res.integrator_steps))
        return fail(RunStatus::step_budget, t, "more than max_steps_per_sample integrator steps");
      ctrl.advance_euler(cs, out, dt);
    }
    res.t_end = static_cast<double>(N) * dt;
    res.indices = acc.finish(cs.beta_hat_E);
    return res;
  } else {
    constexpr int S = 2 * n + Nc + kE;
    using X = Vec<S>;
    X x;
    x << q0, q0_dot, cs.z, cs.beta_hat_E;
    detail::Integrator<X> integ(opt.integrator, dt);
    auto unpack = [](const X& xs) {
      typename Ctrl::State s;
      s.z = xs.template segment<Nc>(2 * n);
      s.beta_hat_E = xs.template segment<kE>(2 * n + Nc);
      return s;
    };
    auto sys = [&](const X& xs, X& dxdt, double t) {
      const Vec<n> q = xs.template head<n>(), q_dot = xs.template segment<n>(n);
      const Out out = ctrl.evaluate(t, unpack(xs), q, q_dot, traj(t));
      dxdt.template head<n>() = q_dot;
      dxdt.template segment<n>(n) = plant.acceleration(q, q_dot, out.tau);
      dxdt.template segment<Nc>(2 * n) = out.z_dot;
      dxdt.template segment<kE>(2 * n + Nc) = out.beta_hat_E_dot;
    };
    for (long k = 0; k <= N; ++k) {
      const double t = static_cast<double>(k) * dt;
      const Vec<n> q = x.template head<n>(), q_dot = x.template segment<n>(n);
      cs = unpack(x);
      if (detail::out_of_bounds(q, q_dot, opt) || !x.allFinite())
        return fail(RunStatus::diverged, t, "state non-finite or beyond bounds");
      const auto d = traj(t);
      const Out out = ctrl.evaluate(t, cs, q, q_dot, d);
      acc.add(k, out.e, out.xi, out.tau);
      if (opt.record) res.series.push_back({t, q, q_dot, d.q_d, out.e, out.xi, out.tau, out.tau, cs.beta_hat_E, cs.z});
      if (k == N) break;
      if (!integ.step_interval(sys, x, t, t + dt, res.integrator_steps))
        return fail(RunStatus::step_budget, t, "more than max_steps_per_sample integrator steps");
      typename Ctrl::State s = unpack(x);
      ctrl.project(s);  // projection (36): the closed box, also against integration error
      x.template segment<kE>(2 * n + Nc) = s.beta_hat_E;
    }
    res.t_end = static_cast<double>(N) * dt;
    res.indices = acc.finish(unpack(x).beta_hat_E);
    return res;
  }
}

}  // namespace sasmc
