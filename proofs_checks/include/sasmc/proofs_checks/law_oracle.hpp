// The control laws of Yao & Tomizuka (1996) transcribed a second time, from the paper's equations,
// for the conformance check `law_conformance`: it recomputes, from what a run recorded (the
// measurement, z_k, β̂_k at t_k), the torque and the adaptation rate the law claims, and compares them
// with what the loop applied. It shares no code with core/'s Compensator, robust_term,
// adaptation_rate or Controller::evaluate (only the model's regressor Y, which property3 checks
// against M and C), so a fault in those is seen here. The theorem bounds alone are loose (their
// tightness is mostly below 0.1 on the shipped scenarios) and do not see a fault that keeps the loop
// stable: the mutation table (tests/mutation/TABLE.md) shows which faults only this check catches.
#pragma once

#include <cmath>
#include <limits>

#include "sasmc/core/controller.hpp"

namespace sasmc::checks {

template <int N, int Nc, int KE>
struct LawValue {
  Vec<N> tau;          // (11), (18), (22), (26), (32)
  Vec<Nc> z_dot;       // (4)
  Vec<KE> beta_rate;   // (27), (34) with (36) or (42)
};

template <RobotModel Model, int Nc>
LawValue<Model::n, Nc, Model::kE> law_of_paper(const ControllerParams<Model, Nc>& P, double t, const Vec<Nc>& z,
                                               const Vec<Model::kE>& beta_hat_E, const Vec<Model::n>& q,
                                               const Vec<Model::n>& q_dot, const Desired<Model::n>& d) {
  constexpr int n = Model::n, k = Model::k, kE = Model::kE;
  const auto& cp = P.compensator;
  LawValue<n, Nc, kE> v;
  // (4), (5), (12)
  const Vec<n> e = q - d.q_d;
  const Vec<n> e_dot = q_dot - d.q_d_dot;
  v.z_dot = cp.A_z * z + cp.B_z * e;
  const Vec<n> y_z = cp.C_z * z + cp.D_z * e;
  const Vec<n> q_r_dot = d.q_d_dot - y_z;
  const Vec<n> q_r_ddot = d.q_d_ddot - cp.C_z * v.z_dot - cp.D_z * e_dot;
  // (5): ξ = ė + y_z (= q̇ − q̇_r). This form: under the ideal law (11) ξ/‖ξ‖ near ξ = 0 turns with the
  // last bits of ξ, and q̇ − q̇_r rounds differently (differences of 1e-9 of the torque seen).
  const Vec<n> xi = e_dot + y_z;
  // (2) with β̂ = [β̂_E; β_R]
  const Mat<n, k> Y = Model::Y(q, q_dot, q_r_dot, q_r_ddot);
  Vec<k> beta_hat = P.beta_nominal;
  Mat<n, kE> Y_E;
  for (int j = 0; j < kE; ++j) {
    const int c = Model::estimated[static_cast<std::size_t>(j)];
    beta_hat[c] = beta_hat_E[j];
    Y_E.col(j) = Y.col(c);
  }
  // Robust term; h = h_f + h_β (11), (33), h_β = σ_max(Y_E) β_max (10)
  const auto& R = P.robust;
  Vec<n> tau_r = Vec<n>::Zero();
  if (R.kind != RobustKind::none) {
    // σ_max(Y_E); Eigen leaves the singular values unset for a non-finite matrix (InvalidInput): NaN.
    const Eigen::JacobiSVD<Mat<n, kE>> svd(Y_E);
    const double sigma_max =
        svd.info() == Eigen::Success ? svd.singularValues()[0] : std::numeric_limits<double>::quiet_NaN();
    const double h = R.h_f + sigma_max * R.beta_max;
    const double nx = std::sqrt(xi.squaredNorm());
    const double phi = R.phi.phi0 * std::exp(-R.phi.lambda_phi * t);  // Remark 2
    if (R.kind == RobustKind::ideal) {
      if (nx > 0.0) tau_r = xi * (-(h + R.epsilon) / nx);  // (11)
    } else if (R.kind == RobustKind::smoothing1) {
      tau_r = xi * (-(1.0 + R.alpha1 * h) * h / (nx + phi));  // (18)
    } else {
      const double phi_h = phi / (h + R.epsilon1);  // (22)
      if (nx <= phi_h) {
        tau_r = -(R.K_tau_s * xi);
      } else if (nx <= (1.0 + R.epsilon2) * phi_h) {
        const double c3 = (nx - phi_h) / (R.epsilon2 * phi_h);
        tau_r = -(1.0 - c3) * (R.K_tau_s * xi) - (c3 * h / nx) * xi;
      } else {
        tau_r = xi * (-h / nx);
      }
    }
  }
  v.tau = Y * beta_hat - P.K_xi * xi + tau_r;  // (26), (32) with the robust term
  // Adaptation with ρ = Y_Eᵀ ξ
  const auto& A = P.adaptation;
  const Vec<kE> rho = Y_E.transpose() * xi;
  switch (A.kind) {
    case AdaptationKind::none: v.beta_rate.setZero(); break;
    case AdaptationKind::gradient: v.beta_rate = -(A.Gamma * rho); break;  // (27)
    case AdaptationKind::projection: {  // (36), Remark 4: a component stops at its bound when it would leave
      const Vec<kE> r = -(A.Gamma * rho);
      for (int i = 0; i < kE; ++i) {
        const bool leaves_max = beta_hat_E[i] >= A.beta_max[i] && r[i] > 0.0;
        const bool leaves_min = beta_hat_E[i] <= A.beta_min[i] && r[i] < 0.0;
        v.beta_rate[i] = leaves_max || leaves_min ? 0.0 : r[i];
      }
      break;
    }
    case AdaptationKind::continuous_modification: {  // (34) with l_β of (42)
      const Vec<kE> dev = A.Gamma_w * (beta_hat_E - A.beta_a);
      const double r = dev.norm();
      Vec<kE> l = Vec<kE>::Zero();
      if (r > A.delta_beta) {
        const double ramp = r <= A.delta_beta + A.epsilon3 ? (r - A.delta_beta) / A.epsilon3 : 1.0;
        l = (A.gamma_beta * ramp) * (A.Gamma_w * dev);
      }
      v.beta_rate = -(A.Gamma * (rho + l));
      break;
    }
  }
  return v;
}

}  // namespace sasmc::checks
