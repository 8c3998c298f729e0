// Dynamic compensator and dynamic sliding mode of Yao & Tomizuka (1996), section III:
//   ż = A_z z + B_z e,  y_z = C_z z + D_z e                                    (4)
//   ξ = ė + y_z = q̇ − q̇_r,  q̇_r = q̇_d − y_z                                    (5)
//   q̈_r = q̈_d − ẏ_z = q̈_d − (C_z ż + D_z ė)                                   (12)
//   C_z z(0) = −ė(0) − D_z e(0)  (needs C_z of full row rank)  ⇒ ξ(0) = 0        (17)
#pragma once

#include "sasmc/core/errors.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

template <int N, int Nc>
struct CompensatorParams {
  Mat<Nc, Nc> A_z = Mat<Nc, Nc>::Zero();
  Mat<Nc, N> B_z = Mat<Nc, N>::Zero();
  Mat<N, Nc> C_z = Mat<N, Nc>::Zero();
  Mat<N, N> D_z = Mat<N, N>::Zero();

  // The paper's choice (6-3) and Remark 3: A_z = 0, B_z = k_i I, C_z = I, D_z = k_p I,
  // G_ξ^{-1}(s) = s/(s² + k_p s + k_i).
  static CompensatorParams pi_form(double k_i, double k_p) requires(N == Nc) {
    CompensatorParams c;
    c.B_z = k_i * Mat<N, N>::Identity();
    c.C_z = Mat<N, N>::Identity();
    c.D_z = k_p * Mat<N, N>::Identity();
    return c;
  }

  void validate() const {
    if (!A_z.allFinite()) throw InputError("A_z", format_value(A_z), "finite entries");
    if (!B_z.allFinite()) throw InputError("B_z", format_value(B_z), "finite entries");
    if (!C_z.allFinite()) throw InputError("C_z", format_value(C_z), "finite entries");
    if (!D_z.allFinite()) throw InputError("D_z", format_value(D_z), "finite entries");
    Eigen::FullPivLU<Mat<N, Nc>> lu(C_z);
    if (lu.rank() < N)
      throw InputError("C_z", format_value(C_z),
                       "full row rank (rank " + std::to_string(N) + ", got " + std::to_string(lu.rank()) +
                           ") so that z(0) can satisfy (17)");
  }
};

template <int N, int Nc>
struct CompensatorSignals {
  Vec<N> e, e_dot;
  Vec<N> y_z;
  Vec<Nc> z_dot;
  Vec<N> q_r_dot, q_r_ddot;
  Vec<N> xi;
};

template <int N, int Nc>
struct Compensator {
  CompensatorParams<N, Nc> p;

  // (17): minimum-norm z(0) with C_z z(0) = −ė(0) − D_z e(0).
  Vec<Nc> initial_state(const Vec<N>& e0, const Vec<N>& e0_dot) const {
    const Vec<N> rhs = -e0_dot - p.D_z * e0;  // (17)
    const Mat<N, N> CCt = p.C_z * p.C_z.transpose();
    return p.C_z.transpose() * CCt.ldlt().solve(rhs);
  }

  CompensatorSignals<N, Nc> eval(const Vec<Nc>& z, const Vec<N>& q, const Vec<N>& q_dot,
                                 const Desired<N>& d) const noexcept {
    CompensatorSignals<N, Nc> s;
    s.e = q - d.q_d;
    s.e_dot = q_dot - d.q_d_dot;
    s.y_z = p.C_z * z + p.D_z * s.e;                         // (4)
    s.z_dot = p.A_z * z + p.B_z * s.e;                       // (4)
    s.q_r_dot = d.q_d_dot - s.y_z;                           // (5)
    s.q_r_ddot = d.q_d_ddot - (p.C_z * s.z_dot + p.D_z * s.e_dot);  // (12)
    if (SASMC_MUTANT(q_r_ddot_no_D_z)) s.q_r_ddot = d.q_d_ddot - p.C_z * s.z_dot;
    s.xi = s.e_dot + s.y_z;                                  // (5)
    if (SASMC_MUTANT(xi_sign_y_z)) s.xi = s.e_dot - s.y_z;
    return s;
  }
};

}  // namespace sasmc
