// Boost.Odeint steppers for the closed loop: fixed-step RK4 (substeps per sample interval) or a
// controlled embedded pair (Cash–Karp 5(4), Dormand–Prince 5(4), Fehlberg 7(8)) with absolute and
// relative tolerances and a step budget per sample interval.
#pragma once

#include <algorithm>
#include <string>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "sasmc/core/errors.hpp"

namespace sasmc {

enum class StepperKind { rk4, rkck54, dopri5, rkf78 };

inline const char* to_string(StepperKind s) noexcept {
  switch (s) {
    case StepperKind::rk4: return "rk4";
    case StepperKind::rkck54: return "rkck54";
    case StepperKind::dopri5: return "dopri5";
    case StepperKind::rkf78: return "rkf78";
  }
  return "?";
}
StepperKind parse_stepper(const std::string& field, const std::string& s);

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

namespace detail {

// Integrate x over [t0, t1] with a controlled stepper; false when the step budget is spent.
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
    const odeint::controlled_step_result r = st.try_step(sys, x, t, step);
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
using rk4_t = boost::numeric::odeint::runge_kutta4<State, double, State, double,
                                                   boost::numeric::odeint::vector_space_algebra>;
template <typename State>
using rkck_t = boost::numeric::odeint::runge_kutta_cash_karp54<State, double, State, double,
                                                               boost::numeric::odeint::vector_space_algebra>;
template <typename State>
using dopri_t = boost::numeric::odeint::runge_kutta_dopri5<State, double, State, double,
                                                           boost::numeric::odeint::vector_space_algebra>;
template <typename State>
using rkf_t = boost::numeric::odeint::runge_kutta_fehlberg78<State, double, State, double,
                                                             boost::numeric::odeint::vector_space_algebra>;
template <typename E>
using controlled_t = decltype(boost::numeric::odeint::make_controlled(1.0, 1.0, E()));

}  // namespace detail

template <typename State>
struct Integrator {
  IntegratorOptions opt;
  double h_ctrl;
  detail::rk4_t<State> rk4;
  detail::controlled_t<detail::rkck_t<State>> rkck;
  detail::controlled_t<detail::dopri_t<State>> dopri;
  detail::controlled_t<detail::rkf_t<State>> rkf;

  // odeint's controlled steppers copy the error stepper they are given (make_controlled and
  // controlled_runge_kutta take it by const&), and a new stepper's scratch states (k_i, x_tmp, dxdt)
  // are fixed-size Eigen vectors, left uninitialised by Eigen's default constructor. GCC 12 reports
  // that copy as -Wuninitialized at Eigen's PlainObjectBase copy constructor, inlined here. The
  // copied values are never read: every step writes a scratch state before it reads it (dopri5's
  // FSAL derivative too: it is computed on the first call and after each reset()).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
  Integrator(const IntegratorOptions& o, double dt)
      : opt(o), h_ctrl(dt),
        rkck(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol, detail::rkck_t<State>())),
        dopri(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol, detail::dopri_t<State>())),
        rkf(boost::numeric::odeint::make_controlled(o.abs_tol, o.rel_tol, detail::rkf_t<State>())) {}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

  // The right-hand side may change at t0 (a new held torque): the FSAL cache is reset.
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
        return detail::integrate_interval_controlled(rkck, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
      case StepperKind::dopri5:
        dopri.reset();
        return detail::integrate_interval_controlled(dopri, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
      case StepperKind::rkf78:
        return detail::integrate_interval_controlled(rkf, sys, x, t0, t1, h_ctrl, opt.max_steps_per_sample, steps);
    }
    return true;
  }
};

}  // namespace sasmc
