// Bound calculators for the theorem checks of Yao & Tomizuka (1996) (PAPER_NOTES, theorem map):
// the constants each bound needs, from the controller's parameters and the true plant's k', k''.
//   (13), (14)  c1 = λmin(K_ξ)/k'',  c2 = (ε/λmin(K_ξ)) sqrt(k''/k'),  t_r bound
//   (15)        ‖ξ(t)‖ ≤ (sqrt(2 V_s0/k') + c2) e^{−c1 t} − c2
//   (19), (23), (43), Remark 9: ‖ξ(t)‖² ≤ a_V e^{−λ_V t} V_s0 + a_φ I(t),  λ_V = 2 λmin(K_ξ)/k''
//               I(t) = ∫_0^t e^{−λ_V (t−ν)} φ(ν) dν, closed form for φ = φ0 e^{−λ_φ t} (25)
//   (37)        k'_β, k''_β of the continuous modification (42): Appendix 2, (50)-(52), the member
//               α6 = 3 γ_β / 4 of its family (proofs_checks/README.md)
//   (38)-(41)   α5, λ_Va, V_amax and the ‖β̃_E‖ bound.
#pragma once

#include <cmath>
#include <limits>

#include "sasmc/core/controller.hpp"
#include "sasmc/core/inertia_bounds.hpp"

namespace sasmc::checks {

// I(t) = ∫_0^t exp(−λ_V (t − ν)) φ0 exp(−λ_φ ν) dν, written so that it neither overflows nor
// cancels for any λ_V, λ_φ >= 0 (the integral in (19), (23), (43); closed form (25)).
inline double phi_integral(double lambda_V, const BoundaryLayer& phi, double t) noexcept {
  const double d = lambda_V - phi.lambda_phi;
  if (t <= 0.0) return 0.0;
  if (d == 0.0) return phi.phi0 * t * std::exp(-lambda_V * t);
  const double slow = d > 0.0 ? phi.lambda_phi : lambda_V;  // the slower exponential
  const double ad = std::abs(d);
  return phi.phi0 * std::exp(-slow * t) * (-std::expm1(-ad * t)) / ad;  // (25)
}

struct TheoremConstants {
  double k_prime = 0.0, k_double_prime = 0.0;  // Property 1 of the true plant
  double lambda_min_K = 0.0, lambda_max_K = 0.0;
  double lambda_V = 0.0;                       // (19)
  double epsilon = 0.0, c1 = 0.0, c2 = 0.0;    // (11), (14)
  double alpha1 = 0.0, epsilon2 = 0.0;         // (18), (22)
  BoundaryLayer phi;
  double lambda_max_Gamma = 0.0, lambda_min_Gamma = 0.0;
  double k_beta_p = 0.0, k_beta_pp = 0.0;      // (37) for (42)
  double alpha5 = 0.0, lambda_Va = 0.0;        // (38)

  // The coefficient a_φ of ∫φ in the ξ-ball bound of each law.
  double a_phi_smoothing1() const noexcept { return (2.0 / k_prime) / (4.0 * alpha1); }      // (19), (43)
  double a_phi_smoothing2() const noexcept { return (2.0 / k_prime) * (1.0 + epsilon2); }    // (23), Remark 9 consistent
  double a_phi_remark9_literal() const noexcept { return 1.0 + epsilon2; }                   // Remark 9 as printed

  // (13) reaching-time bound and (15) envelope for V_s0.
  double reaching_time_bound(double V_s0) const noexcept {
    return std::log1p(std::sqrt(2.0 * V_s0 / k_prime) / c2) / c1;  // (13)
  }
  double envelope_15(double V_s0, double t) const noexcept {
    return (std::sqrt(2.0 * V_s0 / k_prime) + c2) * std::exp(-c1 * t) - c2;  // (15)
  }
  // (41) with V_a0 = ½ β̃_E(0)ᵀ Γ⁻¹ β̃_E(0) (ξ(0) = 0) and V_amax = max{V_a0, α5/λ_Va} (40).
  double beta_tilde_bound_41(double V_a0) const noexcept {
    const double V_amax = std::max(V_a0, alpha5 / lambda_Va);
    return std::sqrt(2.0 * V_amax * lambda_max_Gamma);
  }
};

template <int N>
inline double lambda_min(const Mat<N, N>& A) {
  Eigen::SelfAdjointEigenSolver<Mat<N, N>> es(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}
template <int N>
inline double lambda_max(const Mat<N, N>& A) {
  Eigen::SelfAdjointEigenSolver<Mat<N, N>> es(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[N - 1];
}

// The constants for one controller on a plant with inertia bounds kb.
template <RobotModel Model, int Nc>
TheoremConstants theorem_constants(const ControllerParams<Model, Nc>& p, const InertiaBounds& kb) {
  if (!(kb.k_prime > 0.0) || !(kb.k_double_prime >= kb.k_prime))
    throw InputError("k', k''", format_value(kb.k_prime) + ", " + format_value(kb.k_double_prime),
                     "0 < k' <= k'' (Property 1)");
  TheoremConstants c;
  c.k_prime = kb.k_prime;
  c.k_double_prime = kb.k_double_prime;
  c.lambda_min_K = lambda_min<Model::n>(p.K_xi);
  c.lambda_max_K = lambda_max<Model::n>(p.K_xi);
  c.lambda_V = 2.0 * c.lambda_min_K / c.k_double_prime;  // (19)
  c.epsilon = p.robust.epsilon;
  c.c1 = c.lambda_min_K / c.k_double_prime;                                        // (14)
  c.c2 = (c.epsilon / c.lambda_min_K) * std::sqrt(c.k_double_prime / c.k_prime);   // (14)
  c.alpha1 = p.robust.alpha1;
  c.epsilon2 = p.robust.epsilon2;
  c.phi = p.robust.phi;
  const auto& a = p.adaptation;
  c.lambda_max_Gamma = lambda_max<Model::kE>(a.Gamma);
  c.lambda_min_Gamma = lambda_min<Model::kE>(a.Gamma);
  if (a.kind == AdaptationKind::continuous_modification) {
    // (37) for (42), Appendix 2 (50)-(52): k'_β = (γ_β − α6) λmin²(Γ_w),
    // k''_β = max{γ_β² δ_β²/(4 α6), (γ_β − α6)(2 δ_β + ε3)²}, 0 < α6 < γ_β; here α6 = 3 γ_β/4:
    // k'_β = γ_β λmin(Γ_w)²/4 and k''_β = γ_β (2 δ_β + ε3)²/4 (the max's second term is the larger).
    const double sw = lambda_min<Model::kE>(a.Gamma_w);
    c.k_beta_p = a.gamma_beta * sw * sw / 4.0;
    c.k_beta_pp = a.gamma_beta * std::pow(2.0 * a.delta_beta + a.epsilon3, 2) / 4.0;
    const double phi_max = p.robust.phi.phi0;  // φ0 e^{−λ_φ t} <= φ0
    const double law_term = p.robust.kind == RobustKind::smoothing2 ? (1.0 + c.epsilon2) * phi_max  // Remark 9
                                                                    : phi_max / (4.0 * c.alpha1);   // (38)
    c.alpha5 = law_term + c.k_beta_pp;                                                             // (38)
    c.lambda_Va = 2.0 * std::min(c.lambda_min_K, c.k_beta_p) /
                  std::max(c.k_double_prime, 1.0 / c.lambda_min_Gamma);  // (38): λmax(Γ⁻¹) = 1/λmin(Γ)
  }
  return c;
}

}  // namespace sasmc::checks
