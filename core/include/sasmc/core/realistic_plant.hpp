// The plant with its effects realised for one run (effects.hpp): friction, the sum of the
// disturbance terms f̃, a payload step (Remark 8), (a) a second-order mode on each joint's torque
// path and (b) joint elasticity with the sensor on the motor side.
//
// State layout: rigid  x = [q, q̇]                         (2n)
//               flexible x = [q, q̇, τ_a, τ̇_a, θ, θ̇]       (6n; unused parts stay 0)
// The link obeys (1): M q̈ + C q̇ + G + F_f + f̃ = τ_link, with τ_link = τ_a (rigid joints) or
// K (θ − q) + D (θ̇ − q̇) (elastic joints), and τ_a = u (no torque-path mode) or the mode's output.
#pragma once

#include <limits>
#include <vector>

#include "sasmc/core/plant.hpp"

namespace sasmc {

template <RobotModel Model, bool Flexible>
struct RealPlant {
  static constexpr int n = Model::n;
  static constexpr int S = Flexible ? 6 * n : 2 * n;
  using X = Vec<S>;

  Model model0, model1;  // before / after the payload step
  double t_step = std::numeric_limits<double>::infinity();
  Friction<n> friction;
  bool has_friction = false;
  std::vector<DisturbanceTerm<n>> disturbances;
  bool needs_xi = false;  // a worst-case term is present
  FlexibleMode flex;
  JointElasticity<n> elastic;

  // h_f: the controllers' design bound, for the worst case ρ h_f.
  RealPlant(const Plant<Model>& p, double h_f)
      : model0(p.model), model1(p.model), friction(p.effects.friction), flex(p.effects.flexible_mode),
        elastic(p.effects.elasticity) {
    p.effects.validate();
    if (p.effects.payload_step) {
      t_step = p.effects.payload_step->time;
      if constexpr (requires(const Model& m) { m.with_payload_mass(1.0); }) {
        model1 = p.model.with_payload_mass(p.effects.payload_step->payload);
      } else {
        throw InputError("payload_step", "given", "a model with a payload parameter");
      }
    }
    has_friction = friction.enabled();
    for (std::size_t i = 0; i < p.effects.disturbances.size(); ++i) {
      disturbances.push_back(DisturbanceTerm<n>::realise(p.effects.disturbances[i], h_f, p.effects.seed,
                                                         p.effects.sample, static_cast<int>(i)));
      needs_xi = needs_xi || p.effects.disturbances[i].kind == DisturbanceKind::worst_case;
    }
  }

  const Model& model_at(double t) const noexcept { return t < t_step ? model0 : model1; }

  X initial(const Vec<n>& q0, const Vec<n>& q0_dot) const noexcept {
    X x = X::Zero();
    x.template head<n>() = q0;
    x.template segment<n>(n) = q0_dot;
    if constexpr (Flexible) {
      x.template segment<n>(4 * n) = q0;      // θ(0) = q(0): no initial deflection (u = 0)
      x.template segment<n>(5 * n) = q0_dot;
    }
    return x;
  }

  static Vec<n> q_of(const X& x) noexcept { return x.template head<n>(); }
  static Vec<n> q_dot_of(const X& x) noexcept { return x.template segment<n>(n); }
  // What a position/velocity sensor sees: the motor side θ under joint elasticity, else q.
  Vec<n> sensed_q(const X& x) const noexcept {
    if constexpr (Flexible) if (elastic.enabled) return x.template segment<n>(4 * n);
    return q_of(x);
  }
  Vec<n> sensed_q_dot(const X& x) const noexcept {
    if constexpr (Flexible) if (elastic.enabled) return x.template segment<n>(5 * n);
    return q_dot_of(x);
  }

  Vec<n> f_tilde(double t, const Vec<n>& q_dot, const Vec<n>& xi) const noexcept {
    Vec<n> f = Vec<n>::Zero();
    for (const auto& d : disturbances) f += d(t, q_dot, xi);
    return f;
  }

  // τ_a: the torque out of the actuator path (the mode's output under (a), else u).
  Vec<n> actuator_torque(const X& x, const Vec<n>& u) const noexcept {
    if constexpr (Flexible) if (flex.enabled) return x.template segment<n>(2 * n);
    return u;
  }
  // τ_link: the torque on the link side of the joint ((b): spring and damper, else τ_a).
  Vec<n> link_torque(const X& x, const Vec<n>& tau_a) const noexcept {
    if constexpr (Flexible) {
      if (elastic.enabled) {
        const Vec<n> th = x.template segment<n>(4 * n), th_dot = x.template segment<n>(5 * n);
        return elastic.stiffness.cwiseProduct(th - q_of(x)) + elastic.damping.cwiseProduct(th_dot - q_dot_of(x));  // (b)
      }
    }
    return tau_a;
  }

  // f̃ as eq. (1) and (8) see it, relative to the applied torque u: everything that acts on the link
  // beyond the model's M q̈ + C q̇ + G + F_f. Friction and disturbances add to it, and so does the
  // part of u that the flexible path does not pass on (u − τ_link). tau_a is the actuator output.
  Vec<n> lumped_f_tilde(double t, const X& x, const Vec<n>& u, const Vec<n>& tau_a, const Vec<n>& xi) const noexcept {
    const Vec<n> q_dot = q_dot_of(x);
    Vec<n> f = u - link_torque(x, tau_a);
    if (has_friction) f += friction(q_dot);
    if (!disturbances.empty()) f += f_tilde(t, q_dot, xi);
    return f;
  }

  // ẋ for the held input u; xi is the controller's ξ (used only by a worst-case term).
  X rhs(double t, const X& x, const Vec<n>& u, const Vec<n>& xi) const noexcept {
    const Vec<n> q = q_of(x), q_dot = q_dot_of(x);
    X dx;
    const Vec<n> tau_a = actuator_torque(x, u);
    const Vec<n> tau_link = link_torque(x, tau_a);
    if constexpr (Flexible) {
      dx.template tail<4 * n>().setZero();
      if (flex.enabled) {
        const Vec<n> tau_a_dot = x.template segment<n>(3 * n);
        const double w = flex.omega_f;
        dx.template segment<n>(2 * n) = tau_a_dot;
        dx.template segment<n>(3 * n) = w * w * (u - tau_a) - 2.0 * flex.zeta_f * w * tau_a_dot;  // (a)
      }
      if (elastic.enabled) {
        dx.template segment<n>(4 * n) = x.template segment<n>(5 * n);
        dx.template segment<n>(5 * n) = (tau_a - tau_link).cwiseQuotient(elastic.motor_inertia);  // (b)
      }
    }
    Vec<n> lhs_extra = Vec<n>::Zero();
    if (has_friction) lhs_extra += friction(q_dot);
    if (!disturbances.empty()) lhs_extra += f_tilde(t, q_dot, xi);
    dx.template head<n>() = q_dot;
    dx.template segment<n>(n) = Plant<Model>::acceleration_of(model_at(t), q, q_dot, tau_link - lhs_extra);  // (1)
    return dx;
  }
};

}  // namespace sasmc
