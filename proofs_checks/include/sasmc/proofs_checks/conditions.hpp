// The conditions on l_β of (34) as functions of one state, shared by the run monitors and the
// property tests (tests/test_properties_adaptation.cpp):
//   i   l_β(β̂_E) = 0 when β̂_E ∈ Ω_βE
//   ii  β̃_Eᵀ l_β(β̂_E) >= 0 when β̂_E ∉ Ω_βE (the text prints β̂_Eᵀ; the proofs of (38), (44) use β̃_E)
//   iv  β̃_Eᵀ l_β >= k'_β ‖β̃_E‖² − k''_β (37)
// l_β is read off the law as it is applied: β̂̇_E = −Γ (Y_Eᵀ ξ + l_β) (34).
#pragma once

#include "sasmc/core/adaptation.hpp"

namespace sasmc::checks {

// Ω_βE of the law: the open box (36) or the open ball ‖Γ_w(β_E − β_a)‖ < δ_β (42).
template <int KE>
bool in_Omega(const AdaptationParams<KE>& p, const Vec<KE>& b) noexcept {
  if (p.kind == AdaptationKind::projection)
    return ((b.array() > p.beta_min.array()) && (b.array() < p.beta_max.array())).all();
  if (p.kind == AdaptationKind::continuous_modification) return (p.Gamma_w * (b - p.beta_a)).norm() < p.delta_beta;
  return true;
}

// l_β implied by a rate: l_β = −Γ⁻¹ β̂̇_E − Y_Eᵀ ξ (34).
template <int KE>
Vec<KE> implied_l_beta(const AdaptationParams<KE>& p, const Vec<KE>& rate, const Vec<KE>& Y_E_t_xi) {
  return -(p.Gamma.inverse() * rate) - Y_E_t_xi;
}

// Margins (>= 0 holds); condition i and ii are tested only on their side of ∂Ω_βE: the other
// returns NaN.
template <int KE>
double condition_i_margin(const AdaptationParams<KE>& p, const Vec<KE>& beta_hat, const Vec<KE>& l) {
  return in_Omega(p, beta_hat) ? -l.norm() : std::numeric_limits<double>::quiet_NaN();
}
template <int KE>
double condition_ii_margin(const AdaptationParams<KE>& p, const Vec<KE>& beta_hat, const Vec<KE>& beta_tilde,
                           const Vec<KE>& l) {
  return in_Omega(p, beta_hat) ? std::numeric_limits<double>::quiet_NaN() : beta_tilde.dot(l);
}
inline double condition_iv_margin(double k_beta_p, double k_beta_pp, double beta_tilde_sq, double bt_dot_l) {
  return bt_dot_l - (k_beta_p * beta_tilde_sq - k_beta_pp);  // (37)
}

}  // namespace sasmc::checks
