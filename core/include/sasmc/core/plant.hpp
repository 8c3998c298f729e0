// The plant of eq. (1) of Yao & Tomizuka (1996): M(q) q̈ + C(q, q̇) q̇ + G(q) + F_f(q̇) + f̃ = τ.
// The true model (its parameters, payload included) is the plant; the controller only sees the
// regressor structure and its estimates.
#pragma once

#include "sasmc/core/model.hpp"

namespace sasmc {

template <RobotModel Model>
struct Plant {
  static constexpr int n = Model::n;
  using StateVec = Vec<2 * n>;  // x = [q; q̇]
  Model model;

  // q̈ from (1) with f̃ = 0.
  Vec<n> acceleration(const Vec<n>& q, const Vec<n>& q_dot, const Vec<n>& tau) const noexcept {
    const Vec<n> rhs = tau - model.C(q, q_dot) * q_dot - model.G(q) - model.F_f(q_dot);  // (1)
    if constexpr (n <= 4) return model.M(q).inverse() * rhs;  // closed-form inverse, M s.p.d.
    else return model.M(q).llt().solve(rhs);
  }

  StateVec rhs(const StateVec& x, const Vec<n>& tau) const noexcept {
    const Vec<n> q = x.template head<n>(), q_dot = x.template tail<n>();
    StateVec dx;
    dx.template head<n>() = q_dot;
    dx.template tail<n>() = acceleration(q, q_dot, tau);
    return dx;
  }
};

}  // namespace sasmc
