// The closed loop: sampling, delay and hold as PAPER_NOTES fixes them; continuous-time mode;
// divergence and step budget as results, never crashes or hangs.
#include <gtest/gtest.h>

#include <cstring>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

using namespace sasmc;

namespace {
RunResult<2, 2, 1> run(const std::string& preset, SimOptions opt, ControllerParams<Scara2>* override_p = nullptr) {
  const PaperSim sim = paper_sim();
  const Controller<Scara2> ctrl(override_p ? *override_p : scara_preset(preset, GainSet::simulation));
  return simulate(sim.plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, opt);
}
}  // namespace

// u on [t_k, t_{k+1}) is τ computed at t_{k−d}; zero before t_d.
TEST(SampledLoop, DelayAndZeroOrderHold) {
  for (int d : {0, 1, 3}) {
    SimOptions opt;
    opt.T_f = 3.0;
    opt.delay = d;
    opt.record = true;
    const auto r = run("AC(i)", opt);  // the preset that stays stable with 3 samples of delay
    ASSERT_EQ(r.status, RunStatus::ok) << "d = " << d;
    ASSERT_EQ(r.series.size(), 3001u);
    for (std::size_t k = 0; k < r.series.size(); ++k) {
      const Vec<2> expected = k < static_cast<std::size_t>(d) ? Vec<2>::Zero() : r.series[k - d].tau_cmd;
      ASSERT_EQ(r.series[k].u, expected) << "d = " << d << ", k = " << k;
    }
  }
}

// ξ(0) = 0 with z(0) from (17) (Corollary 1) in the closed loop, and the first sample's torque
// computed but not applied.
TEST(SampledLoop, StartsOnTheSlidingSurface) {
  SimOptions opt;
  opt.T_f = 3.0;
  opt.record = true;
  const auto r = run("SASMC I", opt);
  EXPECT_LT(r.series[0].xi.norm(), 1e-14);
  EXPECT_EQ(r.series[0].u, Vec<2>::Zero());
  EXPECT_NE(r.series[0].tau_cmd, Vec<2>::Zero());
}

TEST(SampledLoop, SameInputsSameBits) {
  SimOptions opt;
  const auto a = run("SSMC I(ii)", opt), b = run("SSMC I(ii)", opt);
  EXPECT_EQ(std::memcmp(&a.indices.L2_e, &b.indices.L2_e, sizeof(double)), 0);
  EXPECT_EQ(a.indices.Ldu, b.indices.Ldu);
  EXPECT_EQ(a.indices.beta_hat_E_final, b.indices.beta_hat_E_final);
}

// RK4 is fourth order: halving the step shrinks the change of an index about 16-fold.
TEST(SampledLoop, Rk4ConvergesAtFourthOrder) {
  SimOptions opt;
  opt.T_f = 3.0;
  double v[3];
  for (int i = 0; i < 3; ++i) {
    opt.integrator.substeps = 1 << i;
    v[i] = run("SSMC I(i)", opt).indices.L2_e;
  }
  const double ratio = (v[0] - v[1]) / (v[1] - v[2]);
  EXPECT_GT(ratio, 10.0);
  EXPECT_LT(ratio, 24.0);
}

// A diverging run is a result: status and time, no exception, no hang.
TEST(SampledLoop, DivergenceIsAResult) {
  auto p = scara_preset("AC(ii)", GainSet::simulation);
  p.K_xi = Vec<2>(6e4, 6e3).asDiagonal();  // far beyond what one sample of delay tolerates
  SimOptions opt;
  const auto r = run("", opt, &p);
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_GT(r.t_end, 0.0);
  EXPECT_LT(r.t_end, 10.0);
  EXPECT_TRUE(std::isnan(r.indices.L2_e));
}

TEST(ContinuousLoop, StepBudgetIsAResult) {
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.integrator.stepper = StepperKind::dopri5;
  opt.integrator.abs_tol = opt.integrator.rel_tol = 1e-12;
  opt.integrator.max_steps_per_sample = 3;
  const auto r = run("SMC", opt);  // the ideal law (11) switches on ξ = 0
  EXPECT_EQ(r.status, RunStatus::step_budget);
  EXPECT_LT(r.t_end, 10.0);
}

// Theorem 4 (AC, f̃ = 0) in continuous time: asymptotic tracking and, with PE (28), m̂_p → m_p.
TEST(ContinuousLoop, AdaptiveControllerTracksAsymptotically) {
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.integrator.stepper = StepperKind::dopri5;
  opt.integrator.abs_tol = opt.integrator.rel_tol = 1e-10;
  const auto r = run("AC(i)", opt);
  ASSERT_EQ(r.status, RunStatus::ok);
  EXPECT_LT(r.indices.eF.maxCoeff(), 1e-8);
  EXPECT_LT(std::abs(r.indices.beta_hat_E_final[0]), 1e-6);
  EXPECT_GT(r.indices.eM.maxCoeff(), 1e-4);  // there was a transient to recover from
}

TEST(SimOptions, InvalidOptionsNameTheField) {
  auto expect_field = [](SimOptions o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  SimOptions o;
  auto b = o; b.dt = 0; expect_field(b, "dt");
  b = o; b.dt = 3e-3; expect_field(b, "T_f / dt");  // 10 / 0.003 is not an integer
  b = o; b.delay = -1; expect_field(b, "delay");
  b = o; b.integrator.substeps = 0; expect_field(b, "substeps");
  b = o; b.integrator.rel_tol = -1; expect_field(b, "rel_tol");
  b = o; b.T_f = std::nan(""); expect_field(b, "T_f");
  EXPECT_THROW(parse_stepper("--stepper", "euler"), InputError);
  EXPECT_THROW(parse_loop_mode("--mode", "hybrid"), InputError);
}
