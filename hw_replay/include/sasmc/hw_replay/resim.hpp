// Replay mode d (`sasmc replay --mode resim`): open-loop re-simulation. Windows start every
// `stride` seconds from a logged state (q from the log, q̇ from the log or the Savitzky–Golay
// derivative); the model (1) with f̃ = 0 is integrated driven by the logged torques, each held from
// its row's time to the next (zero-order hold, as the recorders apply them), with the real
// timestamps. The prediction error ‖q_sim(t) − q_log(t)‖ is recorded at the first row at or after
// each horizon h of {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10} s up to the window length (and
// at the length). A window whose state leaves the finite or ‖q̇‖ ≤ 1e3 rad/s range is "diverged":
// its remaining horizons count as +inf. Memory: the active windows (⌈length/stride⌉) and one error
// per window and horizon, independent of the number of rows.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sasmc/core/integrator.hpp"
#include "sasmc/core/model.hpp"
#include "sasmc/core/plant.hpp"
#include "sasmc/hw_replay/state_stream.hpp"

namespace sasmc {

struct ResimOptions {
  StateStreamOptions stream;
  double length = 1.0;  // window length [s]
  double stride = 0.0;  // between window starts [s]; 0: the length
  IntegratorOptions integrator = [] {
    IntegratorOptions i;
    i.stepper = StepperKind::dopri5;
    i.abs_tol = 1e-10;
    i.rel_tol = 1e-10;
    return i;
  }();
  void validate() const {
    if (!(length > 0.0) || !std::isfinite(length))
      throw InputError("--horizon", format_value(length), "a window length in s, finite and > 0");
    if (!(stride >= 0.0) || !std::isfinite(stride))
      throw InputError("--stride", format_value(stride), "a time between window starts in s, finite and >= 0 (0: the length)");
    if (stride > 0.0 && length / stride > 1000.0)
      throw InputError("--stride", format_value(stride), "at least length / 1000 (at most 1000 windows in flight)");
    integrator.validate();
    stream.sg.validate();
  }
};

struct ResimHorizon {
  double h = 0.0;
  long windows = 0;                 // windows that reached it
  double median = 0.0, p90 = 0.0, max = 0.0;  // of ‖q_sim − q_log‖ [rad]
  double first = std::numeric_limits<double>::quiet_NaN();  // in the first window
};

struct ResimReport {
  StreamSummary stream;
  long windows = 0, diverged = 0;
  double first_diverged_time = std::numeric_limits<double>::quiet_NaN();  // window start of the first divergence
  std::vector<ResimHorizon> horizons;
};

inline std::vector<double> resim_horizons(double length) {
  std::vector<double> h;
  for (double x : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0})
    if (x < length * (1.0 - 1e-12)) h.push_back(x);
  h.push_back(length);
  return h;
}

template <RobotModel Model>
ResimReport open_loop_resim(const std::string& path, const ColumnMap& map, const Model& model, const ResimOptions& o) {
  o.validate();
  constexpr int n = Model::n;
  using X = Vec<2 * n>;
  const std::vector<double> hs = resim_horizons(o.length);
  const double stride = o.stride > 0.0 ? o.stride : o.length;
  struct Active {
    double t0 = 0.0;
    X x = X::Zero();
    std::size_t next = 0;  // the next horizon to record
    bool diverged = false;
    bool first = false;
  };
  std::vector<Active> active;
  std::vector<std::vector<double>> err(hs.size());
  ResimReport rep;
  rep.horizons.resize(hs.size());
  Plant<Model> plant;
  plant.model = model;
  Integrator<X> integ(o.integrator, 1e-4);
  Vec<n> tau_held = Vec<n>::Zero();
  double t_prev = 0.0, next_start = 0.0;
  bool have_prev = false;
  const double tol = 1e-9;
  rep.stream = stream_states<n>(path, map, o.stream, [&](double t, const Vec<n>& q, const Vec<n>& q_dot,
                                                         const Vec<n>&, const StateRow<n>& r) {
    if (have_prev) {
      auto sys = [&](const X& x, X& dx, double) { dx = plant.rhs(x, tau_held); };
      for (Active& a : active) {
        if (a.diverged) continue;
        long steps = 0;
        const bool ok = integ.step_interval(sys, a.x, t_prev, t, steps);
        if (!ok || !a.x.allFinite() || a.x.template tail<n>().norm() > 1e3) {
          a.diverged = true;
          ++rep.diverged;
          if (std::isnan(rep.first_diverged_time)) rep.first_diverged_time = a.t0;
        }
      }
    }
    for (Active& a : active) {
      while (a.next < hs.size() && t - a.t0 >= hs[a.next] - tol) {
        const double e = a.diverged ? std::numeric_limits<double>::infinity() : (a.x.template head<n>() - q).norm();
        err[a.next].push_back(e);
        if (a.first) rep.horizons[a.next].first = e;
        ++a.next;
      }
    }
    std::erase_if(active, [&](const Active& a) { return a.next >= hs.size(); });
    if (!have_prev || t >= next_start - tol) {
      Active a;
      a.t0 = t;
      a.x << q, q_dot;
      a.first = !have_prev;
      active.push_back(a);
      ++rep.windows;
      next_start = (have_prev ? next_start : t) + stride;
      while (t >= next_start - tol) next_start += stride;
    }
    tau_held = r.tau;  // (zero-order hold on [t, t_next))
    t_prev = t;
    have_prev = true;
  });
  for (std::size_t i = 0; i < hs.size(); ++i) {
    auto& v = err[i];
    ResimHorizon& h = rep.horizons[i];
    h.h = hs[i];
    h.windows = static_cast<long>(v.size());
    if (v.empty()) {
      h.median = h.p90 = h.max = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    std::sort(v.begin(), v.end());
    auto rank = [&](double p) { return v[static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(v.size())))) - 1]; };
    h.median = rank(0.5);
    h.p90 = rank(0.9);
    h.max = v.back();
  }
  return rep;
}

}  // namespace sasmc
