// Robust (sliding-mode) feedback terms of Yao & Tomizuka (1996), section III:
//   ideal          τ_v'  = −(h + ε) ξ/‖ξ‖                                           (11)
//   smoothing 1    τ_s'  = −(1 + α1 h) h ξ/(‖ξ‖ + φ(t))                             (18), (33)
//   smoothing 2    τ_s'' = −K_τs ξ                          ‖ξ‖ ≤ φ_h               (22)
//                        = −(1 − c3) K_τs ξ − c3 h ξ/‖ξ‖    φ_h < ‖ξ‖ ≤ (1+ε2) φ_h
//                        = −h ξ/‖ξ‖                         beyond
//                  φ_h = φ(t)/(h + ε1),  c3 = (‖ξ‖ − φ_h)/(ε2 φ_h)
// with h = h_f + h_β (11), (33) and h_β = ‖Y_E‖ β_max (10).
// φ(t) = φ0 e^{−λ_φ t} (Remark 2); λ_φ = 0 is the constant boundary layer.
#pragma once

#include <cmath>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

enum class RobustKind { none, ideal, smoothing1, smoothing2 };

inline const char* to_string(RobustKind k) noexcept {
  switch (k) {
    case RobustKind::none: return "none";
    case RobustKind::ideal: return "ideal (11)";
    case RobustKind::smoothing1: return "smoothing 1 (18)";
    case RobustKind::smoothing2: return "smoothing 2 (22)";
  }
  return "?";
}

// Boundary-layer thickness φ(t) = φ0 exp(−λ_φ t) (Remark 2).
struct BoundaryLayer {
  double phi0 = 1.0;
  double lambda_phi = 0.0;
  double operator()(double t) const noexcept { return lambda_phi == 0.0 ? phi0 : phi0 * std::exp(-lambda_phi * t); }
};

template <int N>
struct RobustParams {
  RobustKind kind = RobustKind::none;
  double h_f = 0.0;        // bound on ‖f̃‖ (3), constant
  double beta_max = 0.0;   // bound on ‖β̃‖ used in h_β (10)
  double epsilon = 0.0;    // ε of (11)
  double alpha1 = 0.0;     // α1 of (18)
  BoundaryLayer phi;       // φ(t) of (18), (22)
  Mat<N, N> K_tau_s = Mat<N, N>::Zero();  // K_τs of (22)
  double epsilon1 = 0.0;   // ε1 of (22)
  double epsilon2 = 0.0;   // ε2 of (22)

  void validate() const {
    if (kind == RobustKind::none) return;
    require_nonnegative("h_f", h_f);
    require_nonnegative("beta_max", beta_max);
    switch (kind) {
      case RobustKind::ideal: require_positive("epsilon", epsilon); break;
      case RobustKind::smoothing1:
        require_positive("alpha1", alpha1);
        require_positive("phi", phi.phi0);
        require_nonnegative("lambda_phi", phi.lambda_phi);
        break;
      case RobustKind::smoothing2:
        require_spd("K_tau_s", K_tau_s);
        require_positive("epsilon1", epsilon1);
        require_positive("epsilon2", epsilon2);
        require_positive("phi", phi.phi0);
        require_nonnegative("lambda_phi", phi.lambda_phi);
        break;
      case RobustKind::none: break;
    }
  }
};

// The robust term for given ξ, h = h_f + h_β and time t. Continuous except for (11) at ξ = 0,
// where it returns 0 (the sign of the zero vector is taken as zero).
template <int N>
Vec<N> robust_term(const RobustParams<N>& p, const Vec<N>& xi, double h, double t) noexcept {
  const double nx = xi.norm();
  switch (p.kind) {
    case RobustKind::none: return Vec<N>::Zero();
    case RobustKind::ideal:
      if (nx == 0.0) return Vec<N>::Zero();
      return -((SASMC_MUTANT(ideal_no_epsilon) ? h : h + p.epsilon) / nx) * xi;  // (11)
    case RobustKind::smoothing1:
      if (SASMC_MUTANT(s1_no_alpha1_h)) return -(h / (nx + p.phi(t))) * xi;
      if (SASMC_MUTANT(s1_phi_doubled)) return -((1.0 + p.alpha1 * h) * h / (nx + 2.0 * p.phi(t))) * xi;
      return -((1.0 + p.alpha1 * h) * h / (nx + p.phi(t))) * xi;  // (18)
    case RobustKind::smoothing2: {
      const double phi_h = p.phi(t) / (SASMC_MUTANT(s2_phi_h_no_eps1) ? h : h + p.epsilon1);  // (22)
      if (SASMC_MUTANT(s2_inner_lt) ? nx < phi_h : nx <= phi_h)
        return SASMC_MUTANT(s2_no_K_tau_s) ? Vec<N>::Zero() : Vec<N>(-(p.K_tau_s * xi));
      if (SASMC_MUTANT(s2_outer_lt) ? nx < (1.0 + p.epsilon2) * phi_h : nx <= (1.0 + p.epsilon2) * phi_h) {
        double c3 = (nx - phi_h) / (p.epsilon2 * phi_h);  // (22)
        if (SASMC_MUTANT(s2_c3_complement)) c3 = 1.0 - c3;
        return -(1.0 - c3) * (p.K_tau_s * xi) - (c3 * h / nx) * xi;
      }
      return -(h / nx) * xi;  // (22)
    }
  }
  return Vec<N>::Zero();
}

}  // namespace sasmc
