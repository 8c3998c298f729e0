// Parameter adaptation laws of Yao & Tomizuka (1996), sections IV and V:
//   gradient        β̂̇_E = −Γ Y_Eᵀ ξ                                                 (27)
//   box projection  per component: −(Γ Y_Eᵀ ξ)_i inside the box; 0 at β_max,i when
//                   (Γ Y_Eᵀ ξ)_i < 0; 0 at β_min,i when (Γ Y_Eᵀ ξ)_i > 0, Γ diagonal  (36)
//   continuous      β̂̇_E = −Γ Y_Eᵀ ξ − Γ l_β(β̂_E)                                   (34)
//   modification    with l_β of (42) (Remark 5): 0 inside ‖Γ_w(β̂_E − β_a)‖ ≤ δ_β,
//                   a ramp over ε3, γ_β Γ_w² (β̂_E − β_a) beyond.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

enum class AdaptationKind { none, gradient, projection, continuous_modification };

inline const char* to_string(AdaptationKind k) noexcept {
  switch (k) {
    case AdaptationKind::none: return "none";
    case AdaptationKind::gradient: return "gradient (27)";
    case AdaptationKind::projection: return "box projection (36)";
    case AdaptationKind::continuous_modification: return "continuous modification (42)";
  }
  return "?";
}

template <int KE>
struct AdaptationParams {
  AdaptationKind kind = AdaptationKind::none;
  Mat<KE, KE> Gamma = Mat<KE, KE>::Identity();  // Γ_β
  // Ω_βE as a box (β_min, β_max) for (36) (Remark 4).
  Vec<KE> beta_min = Vec<KE>::Constant(-1e300);
  Vec<KE> beta_max = Vec<KE>::Constant(1e300);
  // (42): Ω_βE = {‖Γ_w(β_E − β_a)‖ < δ_β}.
  Mat<KE, KE> Gamma_w = Mat<KE, KE>::Identity();
  Vec<KE> beta_a = Vec<KE>::Zero();
  double delta_beta = 0.0;
  double gamma_beta = 0.0;
  double epsilon3 = 0.0;

  // GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
  // inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
  void validate(const Vec<KE>& beta_hat_E0) const {
    if (!beta_hat_E0.allFinite()) throw InputError("beta_hat_E(0)", format_value(beta_hat_E0), "finite values");
    if (kind == AdaptationKind::none) return;
    require_spd("Gamma", Gamma);
    if (kind == AdaptationKind::projection) {
      if (!Gamma.isDiagonal(0.0))
        throw InputError("Gamma", format_value(Gamma), "a diagonal matrix for the box projection (36) (Remark 4)");
      for (int i = 0; i < KE; ++i) {
        const std::string idx = "[" + std::to_string(i) + "]";
        require_finite("beta_min" + idx, beta_min[i]);
        require_finite("beta_max" + idx, beta_max[i]);
        if (!(beta_min[i] < beta_max[i]))
          throw InputError("beta_min" + idx + ", beta_max" + idx,
                           format_value(beta_min[i]) + ", " + format_value(beta_max[i]), "beta_min < beta_max");
        if (beta_hat_E0[i] < beta_min[i] || beta_hat_E0[i] > beta_max[i])
          throw InputError("beta_hat_E(0)" + idx, format_value(beta_hat_E0[i]),
                           "a value in the closed box [" + format_value(beta_min[i]) + ", " +
                               format_value(beta_max[i]) + "] (34)");
      }
    }
    if (kind == AdaptationKind::continuous_modification) {
      require_spd("Gamma_w", Gamma_w);
      if (!beta_a.allFinite()) throw InputError("beta_a", format_value(beta_a), "finite values");
      require_positive("delta_beta", delta_beta);
      require_positive("gamma_beta", gamma_beta);
      require_positive("epsilon3", epsilon3);
    }
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
};

// l_β of (42).
template <int KE>
Vec<KE> l_beta(const AdaptationParams<KE>& p, const Vec<KE>& beta_hat_E) noexcept {
  const Vec<KE> d = beta_hat_E - p.beta_a;
  const Vec<KE> wd = p.Gamma_w * d;
  const double r = wd.norm();
  if (r <= p.delta_beta) return Vec<KE>::Zero();                                  // (42) inside
  const Vec<KE> w2d = p.Gamma_w * wd;                                             // Γ_w² (β̂_E − β_a)
  const double sign = SASMC_MUTANT(l_beta_sign) ? -1.0 : 1.0;
  if (r <= p.delta_beta + p.epsilon3 && !SASMC_MUTANT(l_beta_no_ramp))
    return (sign * p.gamma_beta * (r - p.delta_beta) / p.epsilon3) * w2d;  // (42)
  return (sign * p.gamma_beta) * w2d;                                        // (42) outside
}

// β̂̇_E for the chosen law, given ρ = Y_Eᵀ ξ.
template <int KE>
Vec<KE> adaptation_rate(const AdaptationParams<KE>& p, const Vec<KE>& beta_hat_E, const Vec<KE>& Y_E_t_xi_) noexcept {
  const Vec<KE> Y_E_t_xi = SASMC_MUTANT(gamma_sign) ? Vec<KE>(-Y_E_t_xi_) : Y_E_t_xi_;
  switch (p.kind) {
    case AdaptationKind::none: return Vec<KE>::Zero();
    case AdaptationKind::gradient: return -(p.Gamma * Y_E_t_xi);  // (27)
    case AdaptationKind::projection: {
      const Vec<KE> g = p.Gamma * Y_E_t_xi;  // Γ Y_Eᵀ ξ, Γ diagonal
      Vec<KE> rate;
      for (int i = 0; i < KE; ++i) {
        const bool at_max = beta_hat_E[i] >= p.beta_max[i];
        const bool at_min = beta_hat_E[i] <= p.beta_min[i];
        rate[i] = ((at_max && g[i] < 0.0) || (at_min && g[i] > 0.0)) ? 0.0 : -g[i];  // (36)
        if (SASMC_MUTANT(projection_test_inverted)) rate[i] = ((at_max && g[i] > 0.0) || (at_min && g[i] < 0.0)) ? 0.0 : -g[i];
        if (SASMC_MUTANT(projection_adapts_27)) rate[i] = -g[i];
      }
      return rate;
    }
    case AdaptationKind::continuous_modification:
      return -(p.Gamma * (Y_E_t_xi + l_beta(p, beta_hat_E)));  // (34) with (42)
  }
  return Vec<KE>::Zero();
}

// The projected estimate stays in the closed box: clamp after a discrete update (PAPER_NOTES,
// sampled data). Returns what the clamp removed (the unclamped minus the clamped estimate), which
// the check omega_beta_36 bounds.
template <int KE>
Vec<KE> clamp_to_box(const AdaptationParams<KE>& p, Vec<KE>& beta_hat_E) noexcept {
  if (p.kind != AdaptationKind::projection || SASMC_MUTANT(clamp_dropped)) return Vec<KE>::Zero();
  const Vec<KE> unclamped = beta_hat_E;
  beta_hat_E = beta_hat_E.cwiseMax(p.beta_min).cwiseMin(p.beta_max);
  return unclamped - beta_hat_E;
}

}  // namespace sasmc
