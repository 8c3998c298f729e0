// Desired trajectories. The paper's (6-2) trajectory with analytic derivatives.
#pragma once

#include <cmath>
#include <memory>
#include <numbers>

#include "sasmc/core/mutation.hpp"
#include "sasmc/core/reference_table.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

template <int N>
struct Desired {
  Vec<N> q_d;
  Vec<N> q_d_dot;
  Vec<N> q_d_ddot;
};

// (6-2): q_d1 = 1.5 (1.181 − 0.3343 e^{−5t} − cos(π t − 0.561)),
//        q_d2 = 1.2716 − 0.4851 e^{−5t} − cos(1.25 π t − 0.666)   [rad], t in [0, 10] s.
struct PaperTrajectory {
  static constexpr int n = 2;
  // Optional: the values on a run's time grid, computed once by exact() and shared by the runs of
  // a sweep (reference_table.hpp); a time not in it is computed. The same bits either way.
  std::shared_ptr<const ReferenceTable<Desired<2>>> table;

  Desired<2> operator()(double t) const noexcept {
    if (table)
      if (const Desired<2>* d = table->find(t)) return *d;
    return exact(t);
  }

  static Desired<2> exact(double t) noexcept {
    constexpr double pi = std::numbers::pi;
    constexpr double w1 = pi, w2 = 1.25 * pi;
    const double ex = std::exp(-5.0 * t);
    const double a1 = w1 * t - 0.561, a2 = w2 * t - 0.666;
    const double c1 = std::cos(a1), s1 = std::sin(a1);
    const double c2 = std::cos(a2), s2 = std::sin(a2);
    Desired<2> d;
    d.q_d << 1.5 * (1.181 - 0.3343 * ex - c1), 1.2716 - 0.4851 * ex - c2;
    d.q_d_dot << 1.5 * (5.0 * 0.3343 * ex + w1 * s1), 5.0 * 0.4851 * ex + w2 * s2;
    d.q_d_ddot << 1.5 * (-25.0 * 0.3343 * ex + w1 * w1 * c1), -25.0 * 0.4851 * ex + w2 * w2 * c2;
    if (SASMC_MUTANT(q_d_ddot_sign)) d.q_d_ddot = -d.q_d_ddot;
    return d;
  }
};

// The DFKI arm's references (core/dfki_presets.hpp).
// A swing for tracking: q_d = (0.5 sin 2t, 0.8 sin(2t + 0.5)) rad.
struct DfkiSwing {
  Desired<2> operator()(double t) const noexcept {
    constexpr double w = 2.0;
    Desired<2> d;
    d.q_d << 0.5 * std::sin(w * t), 0.8 * std::sin(w * t + 0.5);
    d.q_d_dot << 0.5 * w * std::cos(w * t), 0.8 * w * std::cos(w * t + 0.5);
    d.q_d_ddot << -0.5 * w * w * std::sin(w * t), -0.8 * w * w * std::sin(w * t + 0.5);
    return d;
  }
};

// q_d ≡ 0: the arm hanging still.
struct DfkiHanging {
  Desired<2> operator()(double) const noexcept { return {Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>::Zero()}; }
};

}  // namespace sasmc
