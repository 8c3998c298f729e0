// The second model: the DFKI double pendulum (core/dfki_arm.hpp) with the parameters of upstream's
// model_3.0 and model_3.1 files, read from ../shared/data (never a copy in the repository).
// Properties 1-3 against independent computations, and the unchanged controller, closed loop and
// theorem monitors on it.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdio>
#include <fstream>

#include "check_helpers.hpp"
#include "generators.hpp"
#include "source_dir.hpp"
#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/inertia_bounds.hpp"
#include "sasmc/scenarios/dfki_params.hpp"

namespace sasmc {
namespace {

using sasmc::testing::real_in;
using sasmc::testing::vec_in;

const std::string data_dir = sasmc::test::source_dir() + "/../shared/data/dfki_double_pendulum_sysid/";

DfkiArm model_30() { return load_dfki_arm(data_dir + "design_C.0_model_3.0_parameters.yml"); }
DfkiArm model_31() { return load_dfki_arm(data_dir + "design_C.0_model_3.1_parameters.yml"); }

// SOURCE.md: without motor inertia p1 = I1 + I2 + l1² m2 = 0.10315, p2 = I2 = 0.05388,
// p3 = l1 m2 r2 = 0.03624 kg·m²; gravity g (m1 r1 + m2 l1) = 2.3654 N·m and g m2 r2 = 1.7773 N·m.
TEST(DfkiArm, ParametersOfBothFiles) {
  const auto p30 = load_dfki_parameters(data_dir + "design_C.0_model_3.0_parameters.yml");
  EXPECT_DOUBLE_EQ(p30.Ir, 9.937281205437459e-05);
  EXPECT_DOUBLE_EQ(p30.cf1, 0.093);
  EXPECT_DOUBLE_EQ(p30.gr, 6.0);
  const DfkiArm m31 = model_31();
  EXPECT_NEAR(m31.a, 0.10315, 5e-6);
  EXPECT_NEAR(m31.b, 0.05388, 5e-6);
  EXPECT_NEAR(m31.d, 0.05388, 5e-6);
  EXPECT_NEAR(m31.p3, 0.03624, 1e-5);  // SOURCE.md rounds 0.0362348
  EXPECT_NEAR(m31.g1, 2.3654, 5e-5);
  EXPECT_NEAR(m31.g2, 1.7773, 5e-5);
  EXPECT_EQ(m31.cf1, 0.0);
  const DfkiArm m30 = model_30();
  EXPECT_NEAR(m30.a - m31.a, 37.0 * 9.937281205437459e-05, 1e-15);  // gr² Ir + Ir
  EXPECT_NEAR(m30.b - m31.b, -6.0 * 9.937281205437459e-05, 1e-15);  // − gr Ir
}

TEST(DfkiArm, BadParameterFilesNameFileLineAndKey) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + name) << text;
    return dir + name;
  };
  const std::string good = "I1: 0.1\nI2: 0.05\nIr: 0\nb1: 0\nb2: 0\ncf1: 0\ncf2: 0\ng: 9.81\ngr: 6\nl1: 0.2\n"
                           "l2: 0.3\nm1: 0.6\nm2: 0.5\nr1: 0.2\nr2: 0.3\ntl1: 0\ntl2: 6\n";
  EXPECT_NO_THROW(load_dfki_parameters(write("good.yml", good)));
  auto expect_msg = [&](const std::string& file, const std::string& part) {
    try {
      load_dfki_parameters(file);
      ADD_FAILURE() << file << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_msg(write("unknown.yml", good + "m3: 1\n"), "unknown.yml:18: m3 = (unknown key)");
  expect_msg(write("nonnum.yml", "I1: heavy\n" + good.substr(good.find('\n') + 1)), "nonnum.yml:1: I1 = heavy: expected a number");
  expect_msg(write("negative.yml", "I1: -1\n" + good.substr(good.find('\n') + 1)), "negative.yml:1: I1 = -1: expected a number >= 0");
  expect_msg(write("missing.yml", good.substr(good.find('\n') + 1)), "missing.yml: I1 = (missing)");
  expect_msg(dir + "absent.yml", "absent.yml = (unreadable)");
}

// Property 1: M s.p.d. with k' I <= M <= k'' I over all q (M depends on q2 only).
TEST(DfkiArm, Property1InertiaBounds) {
  for (const DfkiArm& m : {model_30(), model_31()}) {
    const InertiaBounds kb = inertia_bounds(m);
    EXPECT_GT(kb.k_prime, 0.0);
    for (int i = 0; i <= 360; ++i) {
      const Vec<2> q(0.3, -3.14159 + i * 6.28318 / 360);
      Eigen::SelfAdjointEigenSolver<Mat<2, 2>> es(m.M(q));
      EXPECT_GE(es.eigenvalues()[0], kb.k_prime * (1 - 1e-12));
      EXPECT_LE(es.eigenvalues()[1], kb.k_double_prime * (1 + 1e-12));
    }
  }
}

// Property 2: Ṁ − 2C skew-symmetric, Ṁ by central difference along q̇.
RC_GTEST_PROP(DfkiArm, Property2SkewSymmetry, ()) {
  const DfkiArm m = model_30();
  const Vec<2> q = *vec_in<2>(-3.2, 3.2, 0.0), qd = *vec_in<2>(-15, 15, 0.0);
  const double h = 1e-6;
  const Mat<2, 2> Md = (m.M(q + h * qd) - m.M(q - h * qd)) / (2 * h);
  const Mat<2, 2> N = Md - 2.0 * m.C(q, qd);
  RC_ASSERT((N + N.transpose()).cwiseAbs().maxCoeff() <= 1e-7 * (1 + qd.norm()));
}

// Property 3: Y(q, q̇, q̇_r, q̈_r) β = M q̈_r + C q̇_r + G + F_f for any reference vectors.
RC_GTEST_PROP(DfkiArm, Property3Regressor, ()) {
  const DfkiArm m = model_30();
  const Vec<2> q = *vec_in<2>(-3.2, 3.2, 0.0), qd = *vec_in<2>(-15, 15, 0.0);
  const Vec<2> vr = *vec_in<2>(-15, 15, 0.0), ar = *vec_in<2>(-200, 200, 0.0);
  const Vec<2> direct = m.M(q) * ar + m.C(q, qd) * vr + m.G(q) + m.F_f(qd);
  const Vec<2> via_Y = DfkiArm::Y(q, qd, vr, ar) * m.beta();
  RC_ASSERT((direct - via_Y).norm() <= 1e-12 * (1 + direct.norm()));
}

// Gravity is the gradient of the potential V = −g1 cos q1 − g2 cos(q1 + q2) (hanging at q = 0).
TEST(DfkiArm, GravityIsThePotentialGradient) {
  const DfkiArm m = model_30();
  auto V = [&](const Vec<2>& q) { return -m.g1 * std::cos(q[0]) - m.g2 * std::cos(q[0] + q[1]); };
  const Vec<2> q(0.7, -1.1);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Vec<2> e = Vec<2>::Zero();
    e[i] = h;
    EXPECT_NEAR((V(q + e) - V(q - e)) / (2 * h), m.G(q)[i], 1e-8);
  }
}


// The controller of the paper, unchanged, on the gravity arm: SASMC I with the box projection over
// the six inertial and gravity parameters (β̂(0) 30% off, box ±50%), in the continuous-time loop;
// the theorem monitors observe it (Theorem 5 (43), Ω_β invariance, Property 1-3).
TEST(DfkiArm, ControllerAndMonitorsTakeTheModel) {
  const DfkiArm truth = model_30();
  const ControllerParams<DfkiArm> p = dfki_sasmc1(truth);
  Plant<DfkiArm> plant;
  plant.model = truth;
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.T_f = 3.0;
  opt.integrator.substeps = 10;
  const DfkiSwing traj;
  const auto d0 = traj(0.0);
  RunStatus st{};
  const auto r = testing::run_and_check(plant, p, traj, d0.q_d, d0.q_d_dot, opt, inertia_bounds(truth), {},
                                        static_cast<const ControllerParams<DfkiArm>*>(nullptr), &st);
  EXPECT_EQ(st, RunStatus::ok);
  for (const char* name : {"property1", "property2", "property3", "assumption_3", "assumption_9", "omega_beta_36",
                           "condition_i", "lyapunov_20", "theorem5_43", "theorem5_44"}) {
    const auto& c = testing::get(r, name);
    EXPECT_EQ(c.verdict, checks::Verdict::holds) << name << ": " << c.reason << " margin " << c.min_margin;
  }
}

}  // namespace
}  // namespace sasmc
