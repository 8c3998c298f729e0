// Adaptation laws (27), (34), (36), (42): Ω_β invariance under the box projection and the
// conditions i, ii (and iv) of l_β.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "generators.hpp"
#include "sasmc/core/adaptation.hpp"
#include "sasmc/core/controller.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/scara.hpp"

using namespace sasmc;
using sasmc::testing::real_in;
using sasmc::testing::vec_in;

// (36): whatever ξ does, the estimate never leaves the closed box, in the sampled-data form
// (forward Euler at ΔT plus the clamp) and for the raw rate at the bounds.
RC_GTEST_PROP(Projection36, EstimateNeverLeavesBoxForArbitraryXiSequences, ()) {
  const auto preset = scara_preset("SASMC I", GainSet::simulation);
  const Controller<Scara2> ctrl(preset);
  const auto xis = *rc::gen::nonEmpty(rc::gen::container<std::vector<double>>(real_in(-1e3, 1e3, 0)));
  const double dt = *real_in(1e-5, 1e-1, 1e-3);
  ControlOutput<2, 2, 1> out;
  out.z_dot.setZero();
  ControllerState<2, 1> s{Vec<2>::Zero(), Vec<1>(6.0)};
  const auto& a = preset.adaptation;
  for (double xi : xis) {
    // Y_Eᵀ ξ arbitrary: the rate of (36) from it.
    out.beta_hat_E_dot = adaptation_rate(a, s.beta_hat_E, Vec<1>(xi));
    if (s.beta_hat_E[0] >= a.beta_max[0]) RC_ASSERT(out.beta_hat_E_dot[0] <= 0.0);  // never outward at the top
    if (s.beta_hat_E[0] <= a.beta_min[0]) RC_ASSERT(out.beta_hat_E_dot[0] >= 0.0);  // nor at the bottom
    ctrl.advance_euler(s, out, dt);
    RC_ASSERT(s.beta_hat_E[0] >= a.beta_min[0]);
    RC_ASSERT(s.beta_hat_E[0] <= a.beta_max[0]);
  }
}

// (36) inside the box is the gradient law (27); at a bound it stops only the outward rate.
TEST(Projection36, CasesOfRemark4) {
  AdaptationParams<1> a;
  a.kind = AdaptationKind::projection;
  a.Gamma(0, 0) = 100;
  a.beta_min[0] = 0.0;
  a.beta_max[0] = 6.0;
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(3.0), Vec<1>(0.5))[0], -50.0);
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(6.0), Vec<1>(-0.5))[0], 0.0);   // would push above max
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(6.0), Vec<1>(0.5))[0], -50.0);  // inward: allowed
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(0.0), Vec<1>(0.5))[0], 0.0);    // would push below min
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(0.0), Vec<1>(-0.5))[0], 50.0);
  a.kind = AdaptationKind::gradient;
  EXPECT_DOUBLE_EQ(adaptation_rate(a, Vec<1>(6.0), Vec<1>(-0.5))[0], 50.0);  // (27) has no bound
}

namespace {
AdaptationParams<2> modification42(double gamma_beta, double delta, double eps3) {
  AdaptationParams<2> a;
  a.kind = AdaptationKind::continuous_modification;
  a.Gamma = Vec<2>(10.0, 20.0).asDiagonal();
  a.Gamma_w << 2.0, 0.3, 0.3, 1.0;
  a.beta_a = Vec<2>(1.0, -1.0);
  a.delta_beta = delta;
  a.gamma_beta = gamma_beta;
  a.epsilon3 = eps3;
  a.validate(a.beta_a);
  return a;
}
}  // namespace

// Condition i: l_β = 0 in Ω_βE; condition ii: β̃ᵀ l_β >= 0 outside, for every true β_E in Ω_βE.
RC_GTEST_PROP(Modification42, ConditionsIAndII, ()) {
  const auto a = modification42(*real_in(1e-3, 100, 1), *real_in(1e-2, 5, 1), *real_in(1e-4, 2, 0.1));
  const Vec<2> beta_hat = *vec_in<2>(-10, 10, 0);
  // A true β_E inside Ω_βE: β_a + Γ_w⁻¹ u with ‖u‖ < δ_β.
  const Vec<2> u = *vec_in<2>(-1, 1, 0);
  const Vec<2> beta = a.beta_a + a.Gamma_w.inverse() * (u * (0.999 * a.delta_beta / std::max(1.0, u.norm())));
  const Vec<2> l = l_beta(a, beta_hat);
  const double r = (a.Gamma_w * (beta_hat - a.beta_a)).norm();
  if (r < a.delta_beta) RC_ASSERT(l.norm() == 0.0);  // i
  else RC_ASSERT((beta_hat - beta).dot(l) >= -1e-12 * (1 + l.norm()));  // ii
}

// Condition iv (37) with the constants of Appendix 2: β̃ᵀ l_β >= k'_β ‖β̃‖² − k''_β, for
// α6 in (0, γ_β); checked where the appendix's two cases apply.
RC_GTEST_PROP(Modification42, ConditionIvAppendix2, ()) {
  const double gamma_beta = *real_in(1e-2, 100, 1), delta = *real_in(1e-2, 5, 1), eps3 = *real_in(1e-3, 2, 0.1);
  const auto a = modification42(gamma_beta, delta, eps3);
  const double alpha6 = *real_in(1e-3, 0.999, 0.5) * gamma_beta;
  const Vec<2> beta_hat = *vec_in<2>(-20, 20, 0);
  const Vec<2> u = *vec_in<2>(-1, 1, 0);
  const Vec<2> beta = a.beta_a + a.Gamma_w.inverse() * (u * (0.999 * delta / std::max(1.0, u.norm())));
  const Vec<2> bt = beta_hat - beta;
  Eigen::SelfAdjointEigenSolver<Mat<2, 2>> es(a.Gamma_w);
  const double lmin = es.eigenvalues()[0];
  const double k1 = (gamma_beta - alpha6) * lmin * lmin;
  const double k2 = std::max(gamma_beta * gamma_beta * delta * delta / (4 * alpha6),
                             (gamma_beta - alpha6) * (2 * delta + eps3) * (2 * delta + eps3));
  RC_ASSERT(bt.dot(l_beta(a, beta_hat)) >= k1 * bt.squaredNorm() - k2 - 1e-9 * (1 + k2));
}

// (42) is continuous in β̂_E (the reason to prefer it, Example 2).
TEST(Modification42, ContinuousAtBothRadii) {
  const auto a = modification42(3.0, 1.0, 0.2);
  const Vec<2> dir = a.Gamma_w.inverse() * Vec<2>(0.6, 0.8);  // ‖Γ_w d‖ = 1 along this direction
  for (double r : {1.0, 1.2}) {
    const Vec<2> lo = l_beta(a, Vec<2>(a.beta_a + dir * r * (1 - 1e-12)));
    const Vec<2> hi = l_beta(a, Vec<2>(a.beta_a + dir * r * (1 + 1e-12)));
    EXPECT_LT((lo - hi).norm(), 1e-8) << "radius " << r;
  }
}

TEST(AdaptationParams, InvalidValuesNameTheParameter) {
  auto expect_field = [](const AdaptationParams<1>& a, const Vec<1>& b0, const std::string& field) {
    try {
      a.validate(b0);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  auto a = scara_preset("SASMC I", GainSet::simulation).adaptation;
  auto b = a; b.Gamma(0, 0) = -100; expect_field(b, Vec<1>(6.0), "Gamma");
  b = a; b.beta_max[0] = -1; expect_field(b, Vec<1>(6.0), "beta_min[0], beta_max[0]");
  expect_field(a, Vec<1>(7.0), "beta_hat_E(0)[0]");
  expect_field(a, Vec<1>(std::nan("")), "beta_hat_E(0)");
  auto cm = scara_preset("SASMC I", GainSet::simulation);
  use_continuous_modification(cm, ScaraDesign{}, 10.0);
  b = cm.adaptation; b.epsilon3 = 0; expect_field(b, Vec<1>(6.0), "epsilon3");
  b = cm.adaptation; b.gamma_beta = -1; expect_field(b, Vec<1>(6.0), "gamma_beta");
  b = cm.adaptation; b.delta_beta = 0; expect_field(b, Vec<1>(6.0), "delta_beta");
}
