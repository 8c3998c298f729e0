// The controller of Yao & Tomizuka (1996) as a composition (DESIGN.md, core/):
//   τ = Y(q, q̇, q̇_r, q̈_r) β̂ − K_ξ ξ + τ_robust                           (11), (18), (22), (26), (32)
// with the dynamic compensator (4), (5), (12), (17), a robust term (robust_term.hpp) and an
// adaptation law (adaptation.hpp). β̂ = [β̂_E; β_R]: the entries of β not in Model::estimated
// are known and fixed at beta_nominal.
//
// A step (evaluate) is noexcept, allocation-free and deterministic; the controller state (z, β̂_E)
// is explicit data. Parameters are validated once, at construction.
#pragma once

#include <optional>
#include <string>

#include "sasmc/core/adaptation.hpp"
#include "sasmc/core/compensator.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/model.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/robust_term.hpp"

namespace sasmc {

template <RobotModel Model, int Nc = Model::n>
struct ControllerParams {
  static constexpr int n = Model::n, k = Model::k, kE = Model::kE;
  std::string name;
  CompensatorParams<n, Nc> compensator;
  Mat<n, n> K_xi = Mat<n, n>::Identity();
  RobustParams<n> robust;
  AdaptationParams<kE> adaptation;
  Vec<k> beta_nominal = Vec<k>::Zero();  // β̂(0): β_R known values and the initial β̂_E
  std::optional<Vec<Nc>> z0;             // explicit z(0); unset: z(0) from (17)

  Vec<kE> beta_hat_E0() const noexcept {
    Vec<kE> b;
    for (int j = 0; j < kE; ++j) b[j] = beta_nominal[Model::estimated[static_cast<std::size_t>(j)]];
    return b;
  }

  void validate() const {
    compensator.validate();
    require_spd("K_xi", K_xi);
    robust.validate();
    if (!beta_nominal.allFinite()) throw InputError("beta_nominal", format_value(beta_nominal), "finite values");
    adaptation.validate(beta_hat_E0());
    if (z0 && !z0->allFinite()) throw InputError("z0", format_value(*z0), "finite values");
  }
};

template <int Nc, int KE>
struct ControllerState {
  Vec<Nc> z;
  Vec<KE> beta_hat_E;
};

template <int N, int Nc, int KE>
struct ControlOutput {
  Vec<N> tau;
  Vec<N> xi;
  Vec<N> e;
  Vec<Nc> z_dot;
  Vec<KE> beta_hat_E_dot;
  double h;  // h = h_f + h_β (11)
};

template <RobotModel Model, int Nc = Model::n>
class Controller {
 public:
  static constexpr int n = Model::n, k = Model::k, kE = Model::kE;
  using Params = ControllerParams<Model, Nc>;
  using State = ControllerState<Nc, kE>;
  using Output = ControlOutput<n, Nc, kE>;

  explicit Controller(Params p) : p_(std::move(p)), comp_{p_.compensator} { p_.validate(); }

  const Params& params() const noexcept { return p_; }
  const Compensator<n, Nc>& compensator() const noexcept { return comp_; }

  // z(0) from (17) unless params.z0 is given; β̂_E(0) from beta_nominal.
  State initial_state(const Vec<n>& q0, const Vec<n>& q0_dot, const Desired<n>& d0) const {
    if (!q0.allFinite() || !q0_dot.allFinite())
      throw InputError("initial state (q, q_dot)", format_value(q0) + ", " + format_value(q0_dot), "finite values");
    State s;
    s.z = p_.z0 ? *p_.z0 : comp_.initial_state(q0 - d0.q_d, q0_dot - d0.q_d_dot);  // (17)
    if (SASMC_MUTANT(z0_zero)) s.z.setZero();
    s.beta_hat_E = p_.beta_hat_E0();
    return s;
  }

  Output evaluate(double t, const State& s, const Vec<n>& q, const Vec<n>& q_dot, const Desired<n>& d) const noexcept {
    const auto sig = comp_.eval(s.z, q, q_dot, d);
    const Mat<n, k> Y = Model::Y(q, q_dot, sig.q_r_dot, sig.q_r_ddot);  // (2)
    Vec<k> beta_hat = p_.beta_nominal;
    for (int j = 0; j < kE; ++j) beta_hat[Model::estimated[static_cast<std::size_t>(j)]] = s.beta_hat_E[j];
    const Mat<n, kE> Y_E = select_Y_E<Model>(Y);
    Output out;
    out.xi = sig.xi;
    out.e = sig.e;
    out.z_dot = sig.z_dot;
    out.h = 0.0;
    Vec<n> tau_robust = Vec<n>::Zero();
    if (p_.robust.kind != RobustKind::none) {
      out.h = p_.robust.h_f + (SASMC_MUTANT(h_beta_full_Y) ? Y.norm() : induced_norm(Y_E)) * p_.robust.beta_max;  // (11), (33), h_β by (10)
      tau_robust = robust_term(p_.robust, sig.xi, out.h, t);
      if (SASMC_MUTANT(robust_sign)) tau_robust = -tau_robust;
    }
    if (SASMC_MUTANT(K_xi_half_joint2)) {
      Mat<n, n> K = p_.K_xi;
      K(n - 1, n - 1) *= 0.5;
      out.tau = Y * beta_hat - K * sig.xi + tau_robust;
    } else {
      out.tau = Y * beta_hat - p_.K_xi * sig.xi + tau_robust;  // (11), (18), (22), (26), (32)
    }
    out.beta_hat_E_dot = adaptation_rate(p_.adaptation, s.beta_hat_E, Vec<kE>(Y_E.transpose() * sig.xi));  // (27), (34), (36)
    return out;
  }

  // Sampled-data update (PAPER_NOTES): forward Euler at ΔT; a projected estimate is clamped.
  // Returns what the clamp removed from β̂_E (clamp_to_box).
  Vec<kE> advance_euler(State& s, const Output& out, double dt) const noexcept {
    const double h = SASMC_MUTANT(euler_half_step) ? 0.5 * dt : dt;
    s.z += h * out.z_dot;
    s.beta_hat_E += h * out.beta_hat_E_dot;
    return clamp_to_box(p_.adaptation, s.beta_hat_E);
  }

  Vec<kE> project(State& s) const noexcept { return clamp_to_box(p_.adaptation, s.beta_hat_E); }

 private:
  // ‖Y_E‖ = σ_max(Y_E), the induced 2-norm (section II).
  static double induced_norm(const Mat<n, kE>& Y_E) noexcept {
    if constexpr (kE == 1) {
      return Y_E.norm();
    } else if constexpr (n < kE && n <= 3) {
      // σ_max² is the largest eigenvalue of the smaller Gram matrix Y_E Y_Eᵀ (closed form for n <= 3).
      Eigen::SelfAdjointEigenSolver<Mat<n, n>> es;
      es.computeDirect(Y_E * Y_E.transpose(), Eigen::EigenvaluesOnly);
      return std::sqrt(std::max(0.0, es.eigenvalues()[n - 1]));
    } else {
      Eigen::SelfAdjointEigenSolver<Mat<kE, kE>> es(Y_E.transpose() * Y_E, Eigen::EigenvaluesOnly);
      return std::sqrt(std::max(0.0, es.eigenvalues()[kE - 1]));
    }
  }

  Params p_;
  Compensator<n, Nc> comp_;
};

}  // namespace sasmc
