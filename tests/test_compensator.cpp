// Dynamic compensator (4), (5), (12) and the initial condition (17) / Corollary 1.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "generators.hpp"
#include "sasmc/core/compensator.hpp"
#include "sasmc/core/presets.hpp"

using namespace sasmc;
using sasmc::testing::vec_in;

// Corollary 1: z(0) from (17) gives ξ(0) = 0 for any initial error, for the paper's compensator.
RC_GTEST_PROP(Corollary1, InitialStateZeroesXi, ()) {
  Compensator<2, 2> c{CompensatorParams<2, 2>::pi_form(400, 40)};
  const Vec<2> e0 = *vec_in<2>(-1, 1), e0_dot = *vec_in<2>(-5, 5), q_d = *vec_in<2>(-3, 3);
  const Desired<2> d{q_d, *vec_in<2>(-5, 5), *vec_in<2>(-20, 20)};
  const Vec<2> z0 = c.initial_state(e0, e0_dot);
  const auto s = c.eval(z0, d.q_d + e0, d.q_d_dot + e0_dot, d);
  RC_ASSERT(s.xi.norm() <= 1e-12 * (1.0 + e0.norm() * 40 + e0_dot.norm()));
}

// Corollary 1 with a general compensator: n_c = 3 > n, C_z of full row rank.
RC_GTEST_PROP(Corollary1, InitialStateZeroesXiGeneralCompensator, ()) {
  CompensatorParams<2, 3> p;
  p.A_z << -1, 0.5, 0, 0, -2, 1, 0.3, 0, -3;
  p.B_z << 1, 0, 0, 1, 1, 1;
  p.C_z << 1, 0, 2, 0, 1, -1;
  p.D_z << 10, 1, 0, 12;
  p.validate();
  Compensator<2, 3> c{p};
  const Vec<2> e0 = *vec_in<2>(-1, 1), e0_dot = *vec_in<2>(-5, 5);
  const Desired<2> d{Vec<2>::Zero(), Vec<2>::Zero(), Vec<2>::Zero()};
  const auto s = c.eval(c.initial_state(e0, e0_dot), e0, e0_dot, d);
  RC_ASSERT(s.xi.norm() <= 1e-12 * (1.0 + 20 * e0.norm() + e0_dot.norm()));
}

// (5), (12) against a hand computation for the paper's compensator: ξ = ė + z + 40 e,
// q̇_r = q̇_d − z − 40 e, q̈_r = q̈_d − 400 e − 40 ė.
TEST(Compensator, SignalsMatchHandComputation) {
  Compensator<2, 2> c{CompensatorParams<2, 2>::pi_form(400, 40)};
  const Vec<2> z(0.1, -0.2), q(1.0, 2.0), q_dot(0.5, -0.5);
  const Desired<2> d{Vec<2>(0.9, 2.1), Vec<2>(0.4, -0.3), Vec<2>(3.0, -4.0)};
  const auto s = c.eval(z, q, q_dot, d);
  const Vec<2> e = q - d.q_d, e_dot = q_dot - d.q_d_dot;
  EXPECT_LT((s.xi - (e_dot + z + 40 * e)).norm(), 1e-14);
  EXPECT_LT((s.q_r_dot - (d.q_d_dot - z - 40 * e)).norm(), 1e-14);
  EXPECT_LT((s.q_r_ddot - (d.q_d_ddot - 400 * e - 40 * e_dot)).norm(), 1e-12);
  EXPECT_LT((s.z_dot - 400 * e).norm(), 1e-12);
  EXPECT_LT((s.xi - (q_dot - s.q_r_dot)).norm(), 1e-14);  // (5) second form
}

TEST(Compensator, RankDeficientCzIsRejectedByName) {
  CompensatorParams<2, 2> p = CompensatorParams<2, 2>::pi_form(400, 40);
  p.C_z << 1, 2, 2, 4;
  try {
    p.validate();
    FAIL() << "rank-deficient C_z accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "C_z");
    EXPECT_NE(std::string(e.what()).find("full row rank"), std::string::npos) << e.what();
  }
  // And through a controller preset.
  auto cp = scara_preset("SASMC I", GainSet::simulation);
  cp.compensator.C_z.setZero();
  EXPECT_THROW(cp.validate(), InputError);
}

TEST(Compensator, NonFiniteMatricesAreRejected) {
  CompensatorParams<2, 2> p = CompensatorParams<2, 2>::pi_form(400, 40);
  p.A_z(0, 0) = std::nan("");
  EXPECT_THROW(p.validate(), InputError);
}
