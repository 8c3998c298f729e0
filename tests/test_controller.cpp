// The controller composition τ = Y β̂ − K_ξ ξ + τ_robust and its parameter checks.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstring>

#include "generators.hpp"
#include "sasmc/core/controller.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/core/trajectory.hpp"

using namespace sasmc;
using sasmc::testing::real_in;
using sasmc::testing::vec_in;

// Every preset: τ equals the paper's law recomputed from its pieces ((11), (18), (22), (26), (32)).
RC_GTEST_PROP(Controller, TorqueIsTheComposedLaw, ()) {
  const auto& names = preset_names();
  const std::string name = names[*rc::gen::inRange<std::size_t>(0, names.size())];
  const auto p = scara_preset(name, GainSet::simulation);
  const Controller<Scara2> ctrl(p);
  const double t = *real_in(0, 10, 0);
  const Desired<2> d = PaperTrajectory{}(t);
  const Vec<2> q = d.q_d + *vec_in<2>(-0.1, 0.1), q_dot = d.q_d_dot + *vec_in<2>(-1, 1);
  ControllerState<2, 1> s{*vec_in<2>(-1, 1), Vec<1>(*real_in(0, 6, 6))};
  const auto out = ctrl.evaluate(t, s, q, q_dot, d);
  // Independent recomputation with the paper's compensator (6-3).
  const Vec<2> e = q - d.q_d, e_dot = q_dot - d.q_d_dot;
  const Vec<2> xi = e_dot + s.z + 40 * e;
  const Vec<2> q_r_dot = d.q_d_dot - s.z - 40 * e, q_r_ddot = d.q_d_ddot - 400 * e - 40 * e_dot;
  const Mat<2, 4> Y = Scara2::Y(q, q_dot, q_r_dot, q_r_ddot);
  const Vec<4> beta_hat(3.1623, 0.1062, 0.17285, s.beta_hat_E[0]);
  const double h = p.robust.h_f + Y.col(3).norm() * 6.0;  // (10), (11)
  const Vec<2> expected = Y * beta_hat - p.K_xi * xi + robust_term(p.robust, xi, h, t);
  RC_ASSERT((out.tau - expected).norm() <= 1e-10 * (1 + expected.norm()));
  RC_ASSERT((out.xi - xi).norm() <= 1e-12 * (1 + xi.norm()));
  if (p.adaptation.kind == AdaptationKind::gradient)
    RC_ASSERT(std::abs(out.beta_hat_E_dot[0] + 100.0 * Y.col(3).dot(xi)) <= 1e-9 * (1 + std::abs(out.beta_hat_E_dot[0])));
  if (p.adaptation.kind == AdaptationKind::none) RC_ASSERT(out.beta_hat_E_dot[0] == 0.0);
}

// Same inputs, same bits.
TEST(Controller, DeterministicBits) {
  const Controller<Scara2> ctrl(scara_preset("SASMC II", GainSet::simulation));
  const Desired<2> d = PaperTrajectory{}(1.234);
  const ControllerState<2, 1> s{Vec<2>(0.01, -0.02), Vec<1>(3.0)};
  const Vec<2> q = d.q_d + Vec<2>(1e-3, -2e-3), q_dot = d.q_d_dot;
  const auto a = ctrl.evaluate(1.234, s, q, q_dot, d);
  const auto b = ctrl.evaluate(1.234, s, q, q_dot, d);
  EXPECT_EQ(std::memcmp(a.tau.data(), b.tau.data(), sizeof(double) * 2), 0);
}

TEST(Controller, InvalidGainsNameTheParameter) {
  auto expect_field = [](ControllerParams<Scara2> p, const std::string& field) {
    try {
      Controller<Scara2> c(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
    }
  };
  const auto base = scara_preset("SASMC I", GainSet::simulation);
  auto p = base; p.K_xi(0, 1) = 1.0; expect_field(p, "K_xi");          // not symmetric
  p = base; p.K_xi(1, 1) = 0.0; expect_field(p, "K_xi");               // not positive definite
  p = base; p.K_xi(0, 0) = std::nan(""); expect_field(p, "K_xi");
  p = base; p.adaptation.Gamma(0, 0) = -100; expect_field(p, "Gamma");
  p = base; p.robust.alpha1 = -1; expect_field(p, "alpha1");
  p = base; p.robust.phi.phi0 = 0; expect_field(p, "phi");
  p = base; p.z0 = Vec<2>(std::nan(""), 0); expect_field(p, "z0");
  // The message names the value and what is allowed.
  p = base; p.robust.phi.phi0 = -2.5;
  try { Controller<Scara2> c(p); FAIL(); } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "phi = -2.5: expected a finite number > 0");
  }
}

TEST(Controller, NonFiniteInitialStateIsRejected) {
  const Controller<Scara2> ctrl(scara_preset("AC(i)", GainSet::simulation));
  const auto d = PaperTrajectory{}(0.0);
  EXPECT_THROW(ctrl.initial_state(Vec<2>(std::nan(""), 0), d.q_d_dot, d), InputError);
  EXPECT_THROW(ctrl.initial_state(d.q_d, Vec<2>(INFINITY, 0), d), InputError);
}

TEST(Presets, ExperimentGainsOf6_5AndUnknownNames) {
  const auto p = scara_preset("SASMC II", GainSet::experiment);
  EXPECT_EQ(p.K_xi(0, 0), 30);
  EXPECT_EQ(p.K_xi(1, 1), 4);
  EXPECT_EQ(p.robust.K_tau_s(0, 0), 40);
  EXPECT_EQ(p.robust.K_tau_s(1, 1), 6);
  EXPECT_EQ(p.robust.phi.phi0, 150);
  EXPECT_EQ(p.adaptation.Gamma(0, 0), 5);
  EXPECT_EQ(scara_preset("AC(ii)", GainSet::experiment).K_xi(1, 1), 10);
  EXPECT_THROW(scara_preset("SSMC I(ii)", GainSet::experiment), InputError);  // not in 6-5
  EXPECT_THROW(scara_preset("SASMC III", GainSet::simulation), InputError);
  const auto s = scara_preset("SSMC I(ii)", GainSet::simulation);
  EXPECT_EQ(s.robust.phi.phi0, 0.5);
  EXPECT_EQ(s.adaptation.kind, AdaptationKind::none);
  EXPECT_EQ(s.beta_nominal[3], 6.0);  // keeps m̂_p = 6
  EXPECT_EQ(scara_preset("AC(ii)", GainSet::simulation).K_xi(0, 0), 650);
  EXPECT_EQ(scara_preset("SASMC I", GainSet::simulation).adaptation.kind, AdaptationKind::projection);
}
