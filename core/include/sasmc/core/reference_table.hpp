// A desired trajectory evaluated once on a run's time grid and shared read-only by every run on
// that grid. The sampled loop asks for q_d, q̇_d, q̈_d at the sample
// times t_k = k ΔT and, when a term of the plant needs the controller's ξ(t) (the worst-case
// disturbance), at every stage time of the fixed-step integrator. For the paper's trajectory
// (6-2) each call costs an exp and two sin/cos pairs; a sweep repeats the same calls in every
// sample and every controller.
//
// Bit-identity: an entry is the trajectory's own value at the very double t the loop asks for
// (the table is filled with the times the loop and Boost.Odeint's RK4 compute, t_k = k ΔT and
// t_i + c h with c ∈ {0, 1/2, 1}), and a lookup compares the stored t with the asked t exactly.
// A time not in the table (an adaptive stepper, a payload step that splits an interval) is
// computed by the trajectory, so a run gives the same bits with the table as without it.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace sasmc {

template <typename Entry>
class ReferenceTable {
 public:
  // The grid of a run: `samples` intervals of ΔT = dt, `substeps` RK4 steps in each; with
  // `stages`, the RK4 stage times too (else the sample times alone). traj(t) gives the entries.
  template <typename Trajectory>
  ReferenceTable(const Trajectory& traj, double dt, long samples, int substeps, bool stages)
      : dt_(dt), samples_(samples), substeps_(substeps), stages_(stages) {
    const double h = dt / substeps;
    inv_half_ = 2.0 / h;
    slots_.resize(static_cast<std::size_t>(2 * substeps * samples + 2));
    for (long k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) * dt;  // the loop's sample time
      add(traj, t);
      if (k == samples || !stages) continue;
      // Integrator::step_interval(t, t + dt): h = (t1 − t0)/substeps, t_i = t0 + i h; RK4's stages
      // at t_i, t_i + 0.5 h, t_i + 0.5 h, t_i + 1.0 h (odeint's generic RK: t + c dt).
      const double t1 = t + dt, hs = (t1 - t) / substeps;
      for (int i = 0; i < substeps; ++i) {
        const double ti = t + i * hs;
        add(traj, ti);
        add(traj, ti + 0.5 * hs);
        add(traj, ti + 1.0 * hs);
      }
    }
  }

  double dt() const noexcept { return dt_; }
  long samples() const noexcept { return samples_; }
  int substeps() const noexcept { return substeps_; }
  bool stages() const noexcept { return stages_; }
  std::size_t entries() const noexcept {
    std::size_t m = 0;
    for (const auto& s : slots_) m += static_cast<std::size_t>(s.used);
    return m;
  }

  // The entry computed at exactly t, or nullptr when t is not one of the table's times.
  const Entry* find(double t) const noexcept {
    const double f = t * inv_half_;
    if (!(f >= 0.0 && f < static_cast<double>(slots_.size()) - 0.5)) return nullptr;
    const Slot& s = slots_[static_cast<std::size_t>(f + 0.5)];  // f >= 0: the nearest slot, no libm call
    for (int j = 0; j < s.used; ++j)
      if (s.t[j] == t) return &s.d[j];
    return nullptr;
  }

 private:
  struct Slot {
    double t[2];
    Entry d[2];
    int used = 0;
  };

  template <typename Trajectory>
  void add(const Trajectory& traj, double t) {
    const double f = t * inv_half_;
    if (!(f >= 0.0 && f < static_cast<double>(slots_.size()) - 0.5)) return;
    Slot& s = slots_[static_cast<std::size_t>(f + 0.5)];
    for (int j = 0; j < s.used; ++j)
      if (s.t[j] == t) return;
    if (s.used == 2) return;  // a third time near one grid point: computed at lookup
    s.t[s.used] = t;
    s.d[s.used] = traj(t);
    ++s.used;
  }

  double dt_;
  long samples_;
  int substeps_;
  bool stages_;
  double inv_half_ = 0.0;
  std::vector<Slot> slots_;
};

}  // namespace sasmc
