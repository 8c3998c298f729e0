// The plant of eq. (1) of Yao & Tomizuka (1996): M(q) q̈ + C(q, q̇) q̇ + G(q) + F_f(q̇) + f̃ = τ.
// The true model (its parameters, payload included) is the plant; the controller only sees the
// regressor structure and its estimates. Plant<Model> is the set-up (model + effects); the
// closed loop realises it as a RealPlant (realistic_plant.hpp) whose state size depends on
// whether flexible modes are on.
#pragma once

#include "sasmc/core/effects.hpp"
#include "sasmc/core/model.hpp"

namespace sasmc {

template <RobotModel Model>
struct Plant {
  static constexpr int n = Model::n;
  using StateVec = Vec<2 * n>;  // x = [q; q̇] of the rigid plant
  Model model;
  PlantEffects<n> effects;      // all off by default: the paper's simulation

  // q̈ of the rigid plant (1) with f̃ = 0 and no extra friction, for a given torque.
  Vec<n> acceleration(const Vec<n>& q, const Vec<n>& q_dot, const Vec<n>& tau) const noexcept {
    return acceleration_of(model, q, q_dot, tau);
  }

  static Vec<n> acceleration_of(const Model& m, const Vec<n>& q, const Vec<n>& q_dot, const Vec<n>& tau) noexcept {
    const Vec<n> rhs = tau - m.C(q, q_dot) * q_dot - m.G(q) - m.F_f(q_dot);  // (1)
    if constexpr (n <= 4) return m.M(q).inverse() * rhs;  // closed-form inverse, M s.p.d.
    else return m.M(q).llt().solve(rhs);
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
