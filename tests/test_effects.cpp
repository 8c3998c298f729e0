// Plant effects, sensors and actuators: each checked against its
// definition in effects.hpp / realistic_plant.hpp.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <numbers>

#include "generators.hpp"
#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/realistic_plant.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

using namespace sasmc;
using sasmc::testing::real_in;
using sasmc::testing::vec_in;

namespace {
constexpr double pi = std::numbers::pi;
}

// Quantisation error within half a count (153,600 counts/rev, the paper's resolver).
RC_GTEST_PROP(Sensor, QuantisationWithinHalfACount, ()) {
  SensorModel<2> s;
  s.counts_per_rev = *rc::gen::element(153600L, 4096L, 1000L, 1L);
  const double q = *real_in(-20, 20, 0);
  RC_ASSERT(std::abs(s.quantise(q) - q) <= 0.5 * s.count() * (1 + 1e-12));
  // and the result is an integer number of counts
  const double c = s.quantise(q) / s.count();
  RC_ASSERT(std::abs(c - std::round(c)) < 1e-6);
}

// The velocity filter's step response: a unit velocity step (position ramp) gives
// v_k = 1 − a^k with a = exp(−2π f_c ΔT): 63.2% after one time constant 1/(2π f_c).
TEST(Sensor, VelocityFilterStepResponse) {
  const double fc = 50.0, dt = 1e-4;
  VelocityFilter<2> f(fc, dt);
  f.reset(Vec<2>::Zero(), Vec<2>::Zero());
  const double a = std::exp(-2 * pi * fc * dt);
  const int k_tau = static_cast<int>(std::lround(1.0 / (2 * pi * fc) / dt));
  Vec<2> v;
  for (int k = 1; k <= 20 * k_tau; ++k) {
    v = f.update(Vec<2>(k * dt, -2.0 * k * dt));  // velocities 1 and −2
    ASSERT_NEAR(v[0], 1.0 - std::pow(a, static_cast<double>(k)), 1e-9);
    if (k == k_tau) {
      EXPECT_NEAR(v[0], 1.0 - std::exp(-1.0), 2e-3);
    }
  }
  EXPECT_NEAR(v[0], 1.0, 1e-8);
  EXPECT_NEAR(v[1], -2.0, 2e-8);
}

// Applied torque never beyond saturation, with and without the DAC.
RC_GTEST_PROP(Actuator, NeverBeyondSaturation, ()) {
  ActuatorModel<2> a;
  a.tau_max = Vec<2>(245.0, 39.2);
  if (*rc::gen::arbitrary<bool>()) {
    a.dac_bits = *rc::gen::inRange(1, 17);
    a.dac_full_scale = *vec_in<2>(1.0, 400.0, 245.0);
  }
  const Vec<2> tau = *vec_in<2>(-1e4, 1e4, 0);
  const Vec<2> u = a.apply(tau);
  RC_ASSERT((u.cwiseAbs().array() <= a.tau_max.array()).all());
  if (a.dac_bits > 0) {  // on a DAC level
    for (int i = 0; i < 2; ++i) {
      const double s = 2 * a.dac_full_scale[i] / std::ldexp(1.0, a.dac_bits);
      const double lvl = u[i] / s;
      RC_ASSERT(std::abs(u[i]) == a.tau_max[i] || std::abs(lvl - std::round(lvl)) < 1e-9);
    }
  }
}

TEST(Actuator, TwelveBitDacResolution) {
  ActuatorModel<2> a;
  a.tau_max = Vec<2>(245.0, 39.2);
  a.dac_bits = 12;
  a.dac_full_scale = Vec<2>(245.0, 39.2);
  const double s2 = 2 * 39.2 / 4096;
  EXPECT_NEAR(a.apply(Vec<2>(0.0, 0.4 * s2))[1], 0.0, 1e-15);
  EXPECT_NEAR(a.apply(Vec<2>(0.0, 0.6 * s2))[1], s2, 1e-15);
  EXPECT_DOUBLE_EQ(a.apply(Vec<2>(1e6, -1e6))[0], 245.0 - 2 * 245.0 / 4096);  // top level is FS − s
  EXPECT_DOUBLE_EQ(a.apply(Vec<2>(1e6, -1e6))[1], -39.2);
}

// The closed loop applies the saturated torque: with tight limits, u never exceeds them.
TEST(Actuator, ClosedLoopRespectsSaturation) {
  const PaperSim sim = paper_sim();
  Plant<Scara2> plant = sim.plant;
  plant.effects.actuator.tau_max = Vec<2>(20.0, 2.0);
  SimOptions opt;
  opt.T_f = 2.0;
  opt.record = true;
  const Controller<Scara2> ctrl(scara_preset("SASMC II", GainSet::simulation));
  const auto r = simulate(plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, opt);
  ASSERT_EQ(r.status, RunStatus::ok);
  double worst1 = 0, worst2 = 0, cmd = 0;
  for (const auto& s : r.series) {
    worst1 = std::max(worst1, std::abs(s.u[0]));
    worst2 = std::max(worst2, std::abs(s.u[1]));
    cmd = std::max(cmd, std::abs(s.tau_cmd[0]));
  }
  EXPECT_LE(worst1, 20.0);
  EXPECT_LE(worst2, 2.0);
  EXPECT_GT(cmd, 20.0);  // the limit was active
}

// Friction F_f = F_v q̇ + F_c sign_b(q̇): odd, of the sign of q̇, full Coulomb beyond the band.
RC_GTEST_PROP(Friction, SignAndMagnitude, ()) {
  Friction<2> f;
  f.F_v = *vec_in<2>(0, 5, 1);
  f.F_c = *vec_in<2>(0, 10, 2);
  f.velocity_band = *real_in(1e-4, 0.1, 0.01);
  const Vec<2> v = *vec_in<2>(-10, 10, 0);
  const Vec<2> F = f(v);
  for (int i = 0; i < 2; ++i) {
    RC_ASSERT(F[i] * v[i] >= 0.0);
    RC_ASSERT(std::abs(f(Vec<2>(-v))[i] + F[i]) <= 1e-12);
    if (std::abs(v[i]) >= f.velocity_band)
      RC_ASSERT(std::abs(std::abs(F[i]) - (f.F_v[i] * std::abs(v[i]) + f.F_c[i])) <= 1e-12 * (1 + std::abs(F[i])));
  }
}

// (a) The torque-path mode: its resonance recovered from a simulated step response. The damped
// oscillation of τ_a − u has frequency ω_f sqrt(1 − ζ_f²).
TEST(FlexibleMode, ResonanceFromStepResponse) {
  Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  plant.effects.flexible_mode = {true, 2 * pi * 100.0, 0.02};
  const RealPlant<Scara2, true> rp(plant, 7.0);
  auto x = rp.initial(Vec<2>::Zero(), Vec<2>::Zero());
  const Vec<2> u(1.0, 0.5);
  const double h = 1e-6;
  std::vector<double> crossings;
  std::vector<double> ys;
  double prev = -1.0;
  for (int k = 0; k < 40000; ++k) {  // 40 ms
    const double t = k * h;
    // RK4 by hand on the realised plant (independent of the loop's odeint wiring)
    const auto k1 = rp.rhs(t, x, u, Vec<2>::Zero());
    const auto k2 = rp.rhs(t + h / 2, decltype(x)(x + h / 2 * k1), u, Vec<2>::Zero());
    const auto k3 = rp.rhs(t + h / 2, decltype(x)(x + h / 2 * k2), u, Vec<2>::Zero());
    const auto k4 = rp.rhs(t + h, decltype(x)(x + h * k3), u, Vec<2>::Zero());
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double y = x[4] - u[0];  // τ_a,1 − u_1
    if (prev < 0 && y >= 0) crossings.push_back(t);
    if (!crossings.empty()) ys.push_back(y);
    prev = y;
  }
  ASSERT_GE(crossings.size(), 3u);
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double f_expected = 100.0 * std::sqrt(1 - 0.02 * 0.02);
  EXPECT_NEAR(1.0 / period, f_expected, 0.005 * f_expected);
  // Unit DC gain: over whole periods the oscillation averages to the input.
  const std::size_t whole = static_cast<std::size_t>(std::lround((crossings.back() - crossings.front()) / h));
  double mean = 0.0;
  for (std::size_t i = 0; i < whole; ++i) mean += ys[i];
  EXPECT_NEAR(mean / static_cast<double>(whole), 0.0, 0.02);
}

// (b) Joint elasticity: with the link clamped by a huge inertia, the motor side oscillates at
// sqrt(K / J_m), and the sensor reads the motor side.
TEST(JointElasticity, MotorSideResonanceAndSensor) {
  Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  plant.model.p_a1 = 2e9;  // clamp the link (M ≈ [[2e9, 1e9], [1e9, 1e9]])
  plant.model.p_a2 = 1e9;
  plant.model.p_a3 = 0.0;
  plant.effects.elasticity.enabled = true;
  plant.effects.elasticity.motor_inertia = Vec<2>(0.01, 0.01);
  plant.effects.elasticity.stiffness = Vec<2>(400.0, 400.0);  // sqrt(K/J) = 200 rad/s
  plant.effects.elasticity.damping = Vec<2>(0.0, 0.0);
  const RealPlant<Scara2, true> rp(plant, 7.0);
  auto x = rp.initial(Vec<2>::Zero(), Vec<2>::Zero());
  x[8] = 0.01;  // θ_1(0) = 0.01 rad: released from a deflection
  EXPECT_DOUBLE_EQ(rp.sensed_q(x)[0], 0.01);
  const double h = 1e-5, T = 2 * pi / 200.0;
  for (int k = 0; k < static_cast<int>(std::lround(T / h)); ++k) {
    const double t = k * h;
    const auto k1 = rp.rhs(t, x, Vec<2>::Zero(), Vec<2>::Zero());
    const auto k2 = rp.rhs(t, decltype(x)(x + h / 2 * k1), Vec<2>::Zero(), Vec<2>::Zero());
    const auto k3 = rp.rhs(t, decltype(x)(x + h / 2 * k2), Vec<2>::Zero(), Vec<2>::Zero());
    const auto k4 = rp.rhs(t, decltype(x)(x + h * k3), Vec<2>::Zero(), Vec<2>::Zero());
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(x[8], 0.01, 1e-5);  // one full period later, back at the start
}

// Disturbance magnitudes as specified, and the random kind reproducible from its seed.
TEST(Disturbance, MagnitudesAsSpecified) {
  Disturbance<2> c;
  c.kind = DisturbanceKind::constant;
  c.value = Vec<2>(1.5, -0.5);
  EXPECT_EQ(DisturbanceTerm<2>::realise(c, 7, 0, 0, 0)(3.0, Vec<2>(1, 1), Vec<2>(1, 1)), c.value);

  Disturbance<2> s;
  s.kind = DisturbanceKind::sinusoids;
  s.sinusoids = {{Vec<2>(2.0, 0.0), 5.0, 0.3}, {Vec<2>(0.0, 1.0), 2.0, 0.0}};
  const auto st = DisturbanceTerm<2>::realise(s, 7, 0, 0, 0);
  double m0 = 0, m1 = 0;
  for (int k = 0; k < 100000; ++k) {
    const Vec<2> f = st(k * 1e-5, Vec<2>::Zero(), Vec<2>::Zero());
    m0 = std::max(m0, std::abs(f[0]));
    m1 = std::max(m1, std::abs(f[1]));
  }
  EXPECT_NEAR(m0, 2.0, 1e-6);
  EXPECT_NEAR(m1, 1.0, 1e-6);

  Disturbance<2> r;
  r.kind = DisturbanceKind::random;
  r.rms = Vec<2>(3.0, 0.5);
  r.band_lo_hz = 1.0;
  r.band_hi_hz = 20.0;
  r.components = 64;
  const auto rt = DisturbanceTerm<2>::realise(r, 7, 42, 0, 0);
  Vec<2> sq = Vec<2>::Zero();
  const int K = 200000;
  for (int k = 0; k < K; ++k) sq += rt(k * 1e-3, Vec<2>::Zero(), Vec<2>::Zero()).cwiseAbs2();
  const Vec<2> rms = (sq / K).cwiseSqrt();
  EXPECT_NEAR(rms[0], 3.0, 0.15);
  EXPECT_NEAR(rms[1], 0.5, 0.025);
  const auto same = DisturbanceTerm<2>::realise(r, 7, 42, 0, 0), other = DisturbanceTerm<2>::realise(r, 7, 43, 0, 0);
  EXPECT_EQ(same(1.234, Vec<2>::Zero(), Vec<2>::Zero()), rt(1.234, Vec<2>::Zero(), Vec<2>::Zero()));
  EXPECT_NE(other(1.234, Vec<2>::Zero(), Vec<2>::Zero()), rt(1.234, Vec<2>::Zero(), Vec<2>::Zero()));

  Disturbance<2> p;
  p.kind = DisturbanceKind::proportional;
  p.coefficient = Vec<2>(0.5, -2.0);
  EXPECT_EQ(DisturbanceTerm<2>::realise(p, 7, 0, 0, 0)(0.0, Vec<2>(2.0, 1.0), Vec<2>::Zero()), Vec<2>(1.0, -2.0));

  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.8;
  const auto wt = DisturbanceTerm<2>::realise(w, 7.0, 0, 0, 0);
  const Vec<2> xi(0.3, -0.4);
  const Vec<2> f = wt(0.0, Vec<2>::Zero(), xi);
  EXPECT_NEAR(f.norm(), 0.8 * 7.0, 1e-12);  // ‖f̃‖ = ρ h_f
  EXPECT_NEAR(f.dot(xi) / (f.norm() * xi.norm()), -1.0, 1e-12);  // on the left of (1): opposes ξ's decay
  EXPECT_EQ(wt(0.0, Vec<2>::Zero(), Vec<2>::Zero()), Vec<2>::Zero());
}

// The worst case pushes ξ outward: SSMC I(i) with ρ = 1 ends with a larger max‖ξ‖ than with ρ = 0.
TEST(Disturbance, WorstCaseOpposesTheController) {
  const PaperSim sim = paper_sim();
  auto run = [&](double rho) {
    Plant<Scara2> plant = sim.plant;
    Disturbance<2> w;
    w.kind = DisturbanceKind::worst_case;
    w.rho = rho;
    plant.effects.disturbances = {w};
    SimOptions opt;
    opt.T_f = 3.0;
    return simulate(plant, Controller<Scara2>(scara_preset("SSMC I(i)", GainSet::simulation)), sim.trajectory,
                    sim.q0, sim.q0_dot, opt);
  };
  const auto a = run(0.0), b = run(1.0);
  ASSERT_EQ(b.status, RunStatus::ok);
  EXPECT_GT(b.indices.xi_max, a.indices.xi_max);
  EXPECT_GT(b.indices.L2_e, a.indices.L2_e);
}

// Remark 8: a payload step; the adaptive law follows it (continuous time, PE trajectory).
TEST(PayloadStep, AdaptiveEstimateFollowsTheStep) {
  const PaperSim sim = paper_sim();
  Plant<Scara2> plant = sim.plant;
  plant.effects.payload_step = PayloadStep{4.0005, 3.0};  // inside a sample interval: the loop splits it
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.integrator.stepper = StepperKind::dopri5;
  opt.integrator.abs_tol = opt.integrator.rel_tol = 1e-10;
  opt.record = true;
  const auto r = simulate(plant, Controller<Scara2>(scara_preset("AC(ii)", GainSet::simulation)), sim.trajectory,
                          sim.q0, sim.q0_dot, opt);
  ASSERT_EQ(r.status, RunStatus::ok);
  EXPECT_NEAR(r.series[4000].beta_hat_E[0], 0.0, 1e-3);  // converged to 0 before the step
  EXPECT_NEAR(r.indices.beta_hat_E_final[0], 3.0, 1e-3);  // and to 3 kg after it
}

TEST(PlantEffects, InvalidValuesNameTheField) {
  auto expect_field = [](const PlantEffects<2>& e, const std::string& field) {
    try {
      e.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& x) {
      EXPECT_EQ(x.field(), field) << x.what();
    }
  };
  PlantEffects<2> e;
  auto b = e; b.flexible_mode = {true, 0.0, 0.05}; expect_field(b, "flexible_mode.omega_f");
  b = e; b.flexible_mode = {true, 600.0, -0.1}; expect_field(b, "flexible_mode.zeta_f");
  b = e; b.friction.F_c[1] = -1; expect_field(b, "friction.F_c[1]");
  b = e; b.friction.velocity_band = 0; expect_field(b, "friction.velocity_band");
  b = e; b.sensor.counts_per_rev = -5; expect_field(b, "sensor.counts_per_rev");
  b = e; b.actuator.tau_max[0] = -1; expect_field(b, "actuator.tau_max[0]");
  b = e; b.elasticity.enabled = true; b.elasticity.motor_inertia[1] = 0; expect_field(b, "joint_elasticity.motor_inertia[1]");
  Disturbance<2> w; w.kind = DisturbanceKind::worst_case; w.rho = -1;
  b = e; b.disturbances = {w}; expect_field(b, "disturbance[0].rho");
}

// The exact solution of mode (a) under a held input against the mode integrated as ODE states
// (RealPlant's flexible layout), over input steps at every "sample".
TEST(FlexibleMode, ExactSolutionMatchesIntegratedStates) {
  Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  plant.effects.flexible_mode = {true, 2 * pi * 100.0, 0.05};
  const RealPlant<Scara2, true> rp(plant, 7.0);
  TorquePathSolution<2> exact(plant.effects.flexible_mode);
  auto x = rp.initial(Vec<2>::Zero(), Vec<2>::Zero());
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {  // 20 samples of 1 ms, a new held input each
    const Vec<2> u(std::sin(0.7 * k) * 30.0, std::cos(1.3 * k) * 5.0);
    exact.restart(k * 1e-3, u);
    for (int j = 0; j < 1000; ++j) {
      const double t = k * 1e-3 + j * h;
      const auto k1 = rp.rhs(t, x, u, Vec<2>::Zero());
      const auto k2 = rp.rhs(t + h / 2, decltype(x)(x + h / 2 * k1), u, Vec<2>::Zero());
      const auto k3 = rp.rhs(t + h / 2, decltype(x)(x + h / 2 * k2), u, Vec<2>::Zero());
      const auto k4 = rp.rhs(t + h, decltype(x)(x + h * k3), u, Vec<2>::Zero());
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      const Vec<2> ta = exact.tau_a(t + h);
      worst = std::max(worst, (ta - x.segment<2>(4)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-9);
}
