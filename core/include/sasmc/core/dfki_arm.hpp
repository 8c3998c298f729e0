// The DFKI double pendulum, design C.0 (../shared/data/dfki_double_pendulum_sysid/SOURCE.md): a
// 2-link arm in a vertical plane, angles from the free-hanging position, q2 relative to link 1,
// with the paper's M and C structure (45) plus gravity, viscous and Coulomb friction and motor
// inertia. Upstream writes u = M q̈ + C q̇ − G_up + F with G_up = [−g m1 r1 s1 − g m2 (l1 s1 + r2 s12),
// −g m2 r2 s12]; in the form of (1), M q̈ + C q̇ + G + F_f = τ, G = −G_up.
//
// Base parameters (linear in them, Property 3), β = [a, b, d, p3, g1, g2, b1, b2, cf1, cf2]:
//   M = [[a + 2 p3 c2, b + p3 c2], [b + p3 c2, d]]
//     a = I1 + I2 + l1² m2 + gr² Ir + Ir,  b = I2 − gr Ir,  d = I2 + gr² Ir,  p3 = l1 m2 r2
//   C = [[−p3 s2 q̇2, −p3 s2 (q̇1 + q̇2)], [p3 s2 q̇1, 0]]     (C q̇ as upstream; Property 2 holds)
//   G = [g1 s1 + g2 s12, g2 s12],  g1 = g (m1 r1 + m2 l1),  g2 = g m2 r2
//   F_f = [b1 q̇1 + cf1 atan(100 q̇1), b2 q̇2 + cf2 atan(100 q̇2)]
// β_E (estimated) = the inertial and gravity parameters [a, b, d, p3, g1, g2]; friction is known.
// The physical parameters are read from upstream's model_parameters.yml by hw_replay
// (dfki_params.hpp); core knows nothing of files.
#pragma once

#include <array>
#include <cmath>

#include "sasmc/core/types.hpp"

namespace sasmc {

struct DfkiPhysical {
  double I1 = 0, I2 = 0, Ir = 0, b1 = 0, b2 = 0, cf1 = 0, cf2 = 0, g = 9.81, gr = 1, l1 = 0, l2 = 0, m1 = 0, m2 = 0,
         r1 = 0, r2 = 0, tl1 = 0, tl2 = 0;

  // The arm carrying a point mass m_p [kg] at the tip of link 2 (distance l2 from joint 2): link 2's
  // mass, centre of mass and inertia about joint 2 become m2 + m_p, (m2 r2 + m_p l2)/(m2 + m_p) and
  // I2 + m_p l2² (upstream's I1, I2 are about the joint axes: M11 has no m r² term of its own).
  DfkiPhysical with_tip_payload(double m_p) const noexcept {
    DfkiPhysical p = *this;
    if (m_p == 0.0) return p;
    p.m2 = m2 + m_p;
    p.r2 = (m2 * r2 + m_p * l2) / p.m2;
    p.I2 = I2 + m_p * l2 * l2;
    return p;
  }
};

struct DfkiArm {
  static constexpr int n = 2;
  static constexpr int k = 10;
  static constexpr int kE = 6;
  static constexpr std::array<int, kE> estimated = {0, 1, 2, 3, 4, 5};
  static constexpr double atan_gain = 100.0;  // upstream's smooth Coulomb term atan(100 q̇)

  double a = 0, b = 0, d = 0, p3 = 0, g1 = 0, g2 = 0, b1 = 0, b2 = 0, cf1 = 0, cf2 = 0;
  std::array<double, 2> tau_max = {0.0, 0.0};  // upstream torque limits tl1, tl2 [N·m] (0: none given)

  static DfkiArm from_physical(const DfkiPhysical& p) noexcept {
    DfkiArm m;
    m.a = p.I1 + p.I2 + p.l1 * p.l1 * p.m2 + p.gr * p.gr * p.Ir + p.Ir;
    m.b = p.I2 - p.gr * p.Ir;
    m.d = p.I2 + p.gr * p.gr * p.Ir;
    m.p3 = p.l1 * p.m2 * p.r2;
    m.g1 = p.g * (p.m1 * p.r1 + p.m2 * p.l1);
    m.g2 = p.g * p.m2 * p.r2;
    m.b1 = p.b1;
    m.b2 = p.b2;
    m.cf1 = p.cf1;
    m.cf2 = p.cf2;
    m.tau_max = {p.tl1, p.tl2};
    return m;
  }

  Mat<2, 2> M(const Vec<2>& q) const noexcept {
    const double c2 = std::cos(q[1]);
    Mat<2, 2> m;
    m << a + 2.0 * p3 * c2, b + p3 * c2,
         b + p3 * c2, d;
    return m;
  }

  Mat<2, 2> C(const Vec<2>& q, const Vec<2>& q_dot) const noexcept {
    const double s2 = std::sin(q[1]);
    Mat<2, 2> c;
    c << -p3 * q_dot[1] * s2, -p3 * (q_dot[0] + q_dot[1]) * s2,
          p3 * q_dot[0] * s2, 0.0;
    return c;
  }

  Vec<2> G(const Vec<2>& q) const noexcept {
    const double s1 = std::sin(q[0]), s12 = std::sin(q[0] + q[1]);
    return Vec<2>(g1 * s1 + g2 * s12, g2 * s12);
  }

  Vec<2> F_f(const Vec<2>& q_dot) const noexcept {
    return Vec<2>(b1 * q_dot[0] + cf1 * std::atan(atan_gain * q_dot[0]),
                  b2 * q_dot[1] + cf2 * std::atan(atan_gain * q_dot[1]));
  }

  // (2): Y β = M q̈_r + C q̇_r + G + F_f for β = [a, b, d, p3, g1, g2, b1, b2, cf1, cf2].
  static Mat<2, 10> Y(const Vec<2>& q, const Vec<2>& q_dot, const Vec<2>& q_r_dot, const Vec<2>& q_r_ddot) noexcept {
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double s1 = std::sin(q[0]), s12 = std::sin(q[0] + q[1]);
    const double a1 = q_r_ddot[0], a2 = q_r_ddot[1];
    const double v1 = q_r_dot[0], v2 = q_r_dot[1];
    const double w1 = c2 * (2.0 * a1 + a2) - s2 * (q_dot[1] * v1 + (q_dot[0] + q_dot[1]) * v2);
    const double w2 = c2 * a1 + s2 * q_dot[0] * v1;
    Mat<2, 10> y;
    y << a1, a2, 0.0, w1, s1, s12, q_dot[0], 0.0, std::atan(atan_gain * q_dot[0]), 0.0,
         0.0, a1, a2, w2, 0.0, s12, 0.0, q_dot[1], 0.0, std::atan(atan_gain * q_dot[1]);
    return y;
  }

  Vec<10> beta() const noexcept {
    Vec<10> v;
    v << a, b, d, p3, g1, g2, b1, b2, cf1, cf2;
    return v;
  }
};

}  // namespace sasmc
