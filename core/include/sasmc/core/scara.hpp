// The UCB/NSK 2-link direct-drive SCARA of section 6-1, eq. (45) of
// Yao & Tomizuka (1996). β = [p_a1, p_a2, p_a3, m_p]ᵀ (PAPER_NOTES errata), β_E = m_p (Y_E is
// the m_p column), β_R = [p_a1, p_a2, p_a3]ᵀ. G = 0 (horizontal plane); friction is lumped into
// f̃ in the paper, so F_f = 0 here and the plant adds friction as an effect (plant issue).
#pragma once

#include <array>
#include <cmath>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

struct Scara2 {
  static constexpr int n = 2;
  static constexpr int k = 4;
  static constexpr int kE = 1;
  static constexpr std::array<int, kE> estimated = {3};

  // Payload coefficients of p1, p2, p3 (45).
  static constexpr double c_p1 = 0.194;
  static constexpr double c_p2 = 0.0644;
  static constexpr double c_p3 = 0.0864;
  // Links and actuator limits (6-1), used by the plant issue and reports.
  static constexpr double l1 = 0.36, l2 = 0.24;
  static constexpr std::array<double, 2> tau_max = {245.0, 39.2};

  double p_a1 = 3.1623;
  double p_a2 = 0.1062;
  double p_a3 = 0.17285;
  double m_p = 0.0;  // payload [kg]

  static Scara2 with_payload(double payload) {
    require_finite("payload m_p", payload);
    Scara2 m;
    m.m_p = payload;
    return m;
  }

  // The same robot carrying another payload (Remark 8: a payload step).
  Scara2 with_payload_mass(double payload) const {
    require_finite("payload m_p", payload);
    Scara2 m = *this;
    m.m_p = payload;
    return m;
  }

  double p1() const noexcept { return p_a1 + c_p1 * m_p; }
  double p2() const noexcept { return p_a2 + c_p2 * m_p; }
  double p3() const noexcept { return p_a3 + c_p3 * m_p; }

  // (45) inertia matrix
  Mat<2, 2> M(const Vec<2>& q) const noexcept {
    const double c2 = std::cos(q[1]);
    const double p2_ = p2(), p3_ = p3();
    Mat<2, 2> m;
    m << p1() + (SASMC_MUTANT(inertia_single_p3) ? 1.0 : 2.0) * p3_ * c2, p2_ + p3_ * c2,
         p2_ + p3_ * c2, p2_;
    return m;
  }

  // (45) Coriolis and centrifugal matrix
  Mat<2, 2> C(const Vec<2>& q, const Vec<2>& q_dot) const noexcept {
    const double s2 = std::sin(q[1]);
    const double p3_ = p3();
    Mat<2, 2> c;
    c << -p3_ * q_dot[1] * s2, -p3_ * (q_dot[0] + q_dot[1]) * s2,
          p3_ * q_dot[0] * s2, 0.0;
    if (SASMC_MUTANT(coriolis_no_q2_dot)) c << 0.0, -p3_ * q_dot[0] * s2, p3_ * q_dot[0] * s2, 0.0;
    return c;
  }

  Vec<2> G(const Vec<2>&) const noexcept { return Vec<2>::Zero(); }      // (45) G = 0
  Vec<2> F_f(const Vec<2>&) const noexcept { return Vec<2>::Zero(); }    // lumped into f̃ (6-1)

  // (2) regressor: Y β = M q̈_r + C q̇_r + G for β = [p_a1, p_a2, p_a3, m_p].
  static Mat<2, 4> Y(const Vec<2>& q, const Vec<2>& q_dot, const Vec<2>& q_r_dot,
                     const Vec<2>& q_r_ddot) noexcept {
    const double c2 = std::cos(q[1]);
    const double s2 = std::sin(q[1]);
    return Y_cs(c2, s2, q_dot, q_r_dot, q_r_ddot);
  }

  // The same with cos q2, sin q2 given (lets a caller that already has them skip the trig).
  static Mat<2, 4> Y_cs(double c2, double s2, const Vec<2>& q_dot, const Vec<2>& q_r_dot,
                        const Vec<2>& q_r_ddot) noexcept {
    const double a1 = q_r_ddot[0], a2 = q_r_ddot[1];
    const double v1 = q_r_dot[0], v2 = q_r_dot[1];
    // p1, p2, p3 columns of M q̈_r + C q̇_r
    const double w1 = c2 * (2.0 * a1 + a2) - s2 * (q_dot[1] * v1 + (q_dot[0] + q_dot[1]) * v2);
    const double w2 = c2 * a1 + s2 * q_dot[0] * v1;
    Mat<2, 4> y;
    y << a1, a2, w1, c_p1 * a1 + c_p2 * a2 + c_p3 * w1,
         0.0, a1 + a2, w2, c_p2 * (a1 + a2) + c_p3 * w2;
    if (SASMC_MUTANT(regressor_m_p_scaled)) y.col(3) *= 1.01;
    return y;
  }

  Vec<4> beta() const noexcept { return Vec<4>(p_a1, p_a2, p_a3, m_p); }
};

}  // namespace sasmc
