// Samples in SIMD lanes (core/include/sasmc/core/lanes.hpp).
//  - every width gives the same bits as W = 1, whatever the neighbours in the batch;
//  - a lane that diverges ends as it does alone, and its neighbours are unaffected;
//  - the lanes agree with the generic loop of closed_loop.hpp to a tolerance (the math library and
//    the evaluation order differ in the last bits; the bound is per law, with the reason);
//  - what the lanes do not cover is named, and the CPU's width is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sasmc/analysis/run/output.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/lanes.hpp"
#include "sasmc/core/random.hpp"
#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "lane_compare.hpp"
#include "lane_laws.hpp"
#include "source_dir.hpp"

namespace sasmc {
namespace {

using test::expect_same_bits;
using test::job_of;
using test::same_bits;

struct Sample {
  RunSetup setup;
  double payload = 0, m_p_hat0 = 0, rho = 0;
};

// The samples of the throughput sweep (bench/sweeps/paper_sim_sasmc2.toml): payload, m̂_p(0) in
// [0, 6] kg, a worst-case ‖f̃‖ = ρ h_f with ρ in [0, 1].
std::vector<Sample> samples(int count, std::uint64_t seed, double T_f) {
  std::vector<Sample> out;
  const RandomStream rs(seed, 0, "test/lanes");
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.payload = 6.0 * rs.uniform(static_cast<std::uint64_t>(3 * i));
    s.m_p_hat0 = 6.0 * rs.uniform(static_cast<std::uint64_t>(3 * i + 1));
    s.rho = rs.uniform(static_cast<std::uint64_t>(3 * i + 2));
    ScaraDesign d;
    d.m_p_hat0 = s.m_p_hat0;
    s.setup = paper_sim(d, s.payload);
    s.setup.options.T_f = T_f;
    Disturbance<2> w;
    w.kind = DisturbanceKind::worst_case;
    w.rho = s.rho;
    s.setup.plant.effects.disturbances = {w};
    s.setup.trajectory.table = paper_reference(s.setup.options, true);
    test::add_extra_laws(s.setup);
    out.push_back(std::move(s));
  }
  return out;
}

const RunCase& case_named(const RunSetup& s, const std::string& name) {
  for (const auto& c : s.cases)
    if (c.name == name) return c;
  throw std::runtime_error("no case " + name);
}


// The seven laws of 6-4, the ideal SMC (11) and SASMC I and II with (42) (lane_laws.hpp): every
// robust term and adaptation law the lanes implement.
const char* const kLaws[] = {"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II", "SSMC II", "AC(i)", "AC(ii)",
                             "SMC", "SASMC I (42)", "SASMC II (42)"};

// Every width gives the bits of W = 1, for every law of 6-4 and any neighbours: 8 samples run
// alone (W = 1), in two batches of 4, in one of 8, and in a batch of 8 in reverse order.
// The experiment plant of 6-5 at RK4 x 2 (noise, resolver, filtered velocity, DAC, saturation,
// the torque-path mode, friction) with 8 samples: noise streams, payloads and modes of their own.
std::vector<Sample> experiment_samples(int count, double T_f) {
  const Scenario sc = load_scenario(test::source_dir() + "/scenarios/paper-experiment.toml");
  std::vector<Sample> out;
  for (int i = 0; i < count; ++i) {
    Sample s;
    s.payload = 0.7 * i;
    Scenario v = sc;
    v.payload = s.payload;
    s.setup = make_setup(v);
    s.setup.options.integrator.stepper = StepperKind::rk4;
    s.setup.options.integrator.substeps = 2;
    s.setup.options.T_f = T_f;
    s.setup.plant.effects.sample = static_cast<std::uint64_t>(i);
    s.setup.plant.effects.flexible_mode.omega_f = 2.0 * 3.141592653589793 * (60.0 + 25.0 * i);
    s.setup.plant.effects.flexible_mode.zeta_f = 0.02 + 0.02 * i;
    s.setup.trajectory.table = paper_reference(s.setup.options, false);
    out.push_back(std::move(s));
  }
  return out;
}

TEST(Lanes, EveryWidthGivesTheBitsOfOneLane) {
  const int widest = lanes::widest_supported();
  const auto paper = samples(16, 161, 1.0);
  const auto experiment = experiment_samples(16, 1.0);
  int laws_run = 0;
  for (const auto* set : {&paper, &experiment})
    for (const char* law : kLaws) {
      const auto& ss = *set;
      bool found = false;
      for (const auto& c : ss[0].setup.cases) found = found || c.name == law;
      if (!found) continue;
      ++laws_run;
      std::vector<lanes::Job> jobs, reversed;
      for (const auto& s : ss) jobs.push_back(job_of(s.setup, case_named(s.setup, law)));
      reversed.assign(jobs.rbegin(), jobs.rend());
      const auto& o = ss[0].setup.options;
      const auto& traj = ss[0].setup.trajectory;
      std::vector<ScaraRun> one;
      for (const auto& j : jobs) one.push_back(lanes::run(1, traj, o, std::span(&j, 1))[0]);
      const std::string what = std::string(law) + (set == &paper ? " (6-4 plant)" : " (6-5 plant)");
      for (int W : {4, 8, 16}) {
        if (W > widest) continue;
        for (int b = 0; b < 16 / W; ++b) {
          const auto got = lanes::run(W, traj, o, std::span(jobs).subspan(static_cast<std::size_t>(W * b), static_cast<std::size_t>(W)));
          for (int i = 0; i < W; ++i)
            expect_same_bits(got[static_cast<std::size_t>(i)], one[static_cast<std::size_t>(W * b + i)], what + " W=" + std::to_string(W) + " lane " + std::to_string(i));
        }
        // The same jobs in reverse order, and a partial batch (3 jobs in W lanes).
        const auto rev = lanes::run(W, traj, o, std::span(reversed).subspan(0, static_cast<std::size_t>(W)));
        for (int i = 0; i < W; ++i)
          expect_same_bits(rev[static_cast<std::size_t>(i)], one[static_cast<std::size_t>(15 - i)], what + " W=" + std::to_string(W) + " reversed, lane " + std::to_string(i));
        const auto part = lanes::run(W, traj, o, std::span(jobs).subspan(5, 3));
        for (int i = 0; i < 3; ++i)
          expect_same_bits(part[static_cast<std::size_t>(i)], one[static_cast<std::size_t>(5 + i)], what + " W=" + std::to_string(W) + ", 3 jobs, lane " + std::to_string(i));
      }
    }
  EXPECT_EQ(laws_run, 10 + 5) << "the ten laws of kLaws on 6-4 and the five of 6-5 that share their names";
  if (widest < 16) GTEST_SKIP() << "this CPU runs at most " << widest << " lanes (" << lanes::cpu_features() << "): wider batches not tested";
}

// The lanes against the generic loop (glibc libm, Eigen's evaluation order) on the 10-s paper
// simulation with the worst-case f̃: every index within a relative 1e-9 (plus 1e-12 absolute), or,
// where the loop itself amplifies last-bit differences, within 10 times what the generic loop's
// own sensitivity probe moves it (SimOptions::state_jitter = 1e-12 rad, as --verify-convergence
// uses it). SSMC I(ii), the chattering case of 6-4, is such a case: its indices move by up to 1 %
// under the probe, and the lanes stay inside that; so is SASMC I on the simulation of 6-4, whose
// projection switches at the edge of its box (--verify-convergence: "sensitive", 1.4 % on eF[2]).
// The ideal law (11) under the worst-case f̃ chatters on ξ = 0, where the law's sign and f̃'s
// direction ξ/‖ξ‖ both turn with the last bits: the probe's q and the lanes' q leave the generic
// loop's alike (1e-4 rad after 1 s), and an index is one draw from that spread (its 10-probe ratio
// reached 1.7e3 on xi_max). Its yardstick is the whole run instead: max over the samples of
// |q_lanes − q_generic| within 10 times max |q_probe − q_generic|, on the recorded series.
TEST(Lanes, AgreeWithTheGenericLoop) {
  auto ss = samples(4, 162, 10.0);
  // And the simulation of 6-4 itself: no disturbance, m̂_p(0) = 6 kg at the edge of the box of (36).
  ss.push_back({paper_sim(), 0.0, 6.0, 0.0});
  test::add_extra_laws(ss.back().setup);
  double worst_smooth = 0.0, worst_ratio = 0.0;
  std::string where_smooth, where_ratio;
  for (const auto& s : ss)
    for (const char* law : kLaws) {
      const RunCase& c = case_named(s.setup, law);
      const auto j = job_of(s.setup, c);
      const auto lane = lanes::run(1, s.setup.trajectory, s.setup.options, std::span(&j, 1))[0];
      const auto ref = run_case_generic(s.setup, c, s.setup.options);
      SimOptions probe_o = s.setup.options;
      probe_o.state_jitter = 1e-12;
      const auto probe = run_case_generic(s.setup, c, probe_o);
      ASSERT_EQ(lane.status, ref.status) << law;
      EXPECT_EQ(lane.integrator_steps, ref.integrator_steps);
      if (c.controller.robust.kind == RobustKind::ideal && s.rho > 0.0) {
        SimOptions rec = s.setup.options, rec_probe = probe_o;
        rec.record = rec_probe.record = true;
        const auto l = lanes::run(1, s.setup.trajectory, rec, std::span(&j, 1))[0];
        const auto g = run_case_generic(s.setup, c, rec), p = run_case_generic(s.setup, c, rec_probe);
        ASSERT_EQ(l.series.size(), g.series.size());
        double dl = 0.0, dp = 0.0;
        for (std::size_t k = 0; k < g.series.size(); ++k) {
          dl = std::max(dl, (l.series[k].q - g.series[k].q).cwiseAbs().maxCoeff());
          dp = std::max(dp, (p.series[k].q - g.series[k].q).cwiseAbs().maxCoeff());
        }
        EXPECT_LE(dl, 10.0 * dp) << law << " payload " << s.payload << " rho " << s.rho << ": max |q_lanes - q_generic| " << dl
                                 << ", max |q_probe - q_generic| " << dp;
        std::printf("%s payload %.3g rho %.3g: max |q_lanes - q_generic| %.3g rad, max |q_probe - q_generic| %.3g rad\n", law,
                    s.payload, s.rho, dl, dp);
        continue;
      }
      const auto fa = flatten(lane.indices), fb = flatten(ref.indices), fp = flatten(probe.indices);
      for (std::size_t i = 0; i < fa.size(); ++i) {
        const double diff = std::abs(fa[i].second - fb[i].second);
        const double tight = 1e-9 * std::abs(fb[i].second) + 1e-12;
        const double sensitivity = std::abs(fp[i].second - fb[i].second);
        if (diff <= tight) {
          const double d = diff / (1e-12 + std::abs(fb[i].second));
          if (d > worst_smooth) { worst_smooth = d; where_smooth = std::string(law) + " " + fa[i].first; }
          continue;
        }
        const double ratio = diff / sensitivity;
        if (ratio > worst_ratio) { worst_ratio = ratio; where_ratio = std::string(law) + " " + fa[i].first; }
        EXPECT_LE(diff, 10.0 * sensitivity)
            << law << " payload " << s.payload << " rho " << s.rho << ": " << fa[i].first << " lanes " << fa[i].second
            << " generic " << fb[i].second << " probe " << fp[i].second;
      }
    }
  std::printf("lanes vs generic loop: within 1e-9: worst relative %.3g (%s); beyond: worst |lanes - generic| / "
              "|probe - generic| = %.3g (%s)\n", worst_smooth, where_smooth.c_str(), worst_ratio, where_ratio.c_str());
}

// (22)'s three regions and (42)'s, visited and agreeing with the generic loop: SASMC II with
// φ = 0.3 (6-4 has φ = 20, whose layer ‖ξ‖ <= φ_h holds the whole run) under a worst-case f̃, so
// ‖ξ‖ crosses φ_h and (1 + ε2) φ_h; and SASMC II (42) from m̂_p(0) = 6.2 kg, beyond δ_β + ε3 of
// Ω's centre, so β̂_E passes outside, the ramp and inside. The regions are counted on the generic
// loop's recorded series (h from Controller::evaluate at each sample); the lanes' indices are held
// to AgreeWithTheGenericLoop's bound, their recorded ‖ξ‖ to 1e-9 of its largest value or 10 times
// the probe's envelope.
TEST(Lanes, SmoothingTwoAndModificationVisitEveryRegion) {
  RunSetup s = paper_sim({}, 2.0);
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.5;
  s.plant.effects.disturbances = {w};
  s.trajectory.table = paper_reference(s.options, true);
  test::add_extra_laws(s);
  SimOptions rec = s.options;
  rec.record = true;
  SimOptions probe_o = rec;
  probe_o.state_jitter = 1e-12;
  for (const char* law : {"SASMC II", "SASMC II (42)"}) {
    RunCase c = case_named(s, law);
    const bool s2 = std::string(law) == "SASMC II";
    if (s2) c.controller.robust.phi.phi0 = 0.3;
    else c.controller.beta_nominal[3] = 6.2;  // m̂_p(0): β̂_E(0)
    const Controller<Scara2> ctrl(c.controller);
    const auto g = run_case_generic(s, c, rec), p = run_case_generic(s, c, probe_o);
    const auto j = job_of(s, c);
    const auto l = lanes::run(1, s.trajectory, rec, std::span(&j, 1))[0];
    ASSERT_EQ(g.status, RunStatus::ok) << law;
    ASSERT_EQ(l.status, RunStatus::ok) << law;
    long regions[3] = {0, 0, 0};  // (22): inner, band, outer; (42): inside, ramp, outside
    const auto& a = c.controller.adaptation;
    for (const auto& r : g.series) {
      if (s2) {
        const auto out = ctrl.evaluate(r.t, {r.z, r.beta_hat_E}, r.q_meas, r.q_dot_meas, s.trajectory(r.t));
        const double phi_h = c.controller.robust.phi(r.t) / (out.h + c.controller.robust.epsilon1), nx = r.xi.norm();  // (22)
        ++regions[nx <= phi_h ? 0 : nx <= (1.0 + c.controller.robust.epsilon2) * phi_h ? 1 : 2];
      } else {
        const double dist = std::abs(a.Gamma_w(0, 0) * (r.beta_hat_E[0] - a.beta_a[0]));  // (42)
        ++regions[dist <= a.delta_beta ? 0 : dist <= a.delta_beta + a.epsilon3 ? 1 : 2];
      }
    }
    std::printf("%s: samples in the regions %ld, %ld, %ld\n", law, regions[0], regions[1], regions[2]);
    for (long n : regions) EXPECT_GT(n, 0) << law << ": a region not visited";
    const auto fa = flatten(l.indices), fb = flatten(g.indices), fp = flatten(p.indices);
    for (std::size_t i = 0; i < fa.size(); ++i) {
      const double diff = std::abs(fa[i].second - fb[i].second);
      if (diff <= 1e-9 * std::abs(fb[i].second) + 1e-12) continue;
      EXPECT_LE(diff, 10.0 * std::abs(fp[i].second - fb[i].second))
          << law << " " << fa[i].first << " lanes " << fa[i].second << " generic " << fb[i].second << " probe " << fp[i].second;
    }
    ASSERT_EQ(l.series.size(), g.series.size());
    double scale = 0.0, env = 0.0;
    for (const auto& r : g.series) scale = std::max(scale, r.xi.norm());
    for (std::size_t k = 0; k < g.series.size(); ++k) {
      env = std::max(env, std::abs(p.series[k].xi.norm() - g.series[k].xi.norm()));
      const double diff = std::abs(l.series[k].xi.norm() - g.series[k].xi.norm());
      if (diff > 1e-9 * scale + 1e-12 && diff > 10.0 * env) {
        ADD_FAILURE() << law << " |xi| at t = " << g.series[k].t << ": lanes " << l.series[k].xi.norm() << " generic " << g.series[k].xi.norm();
        break;
      }
    }
  }
}

// A lane that diverges ends with the status and time it has alone (W = 1) and that the generic loop
// reports; the lanes beside it keep their bits. AC(i) has no robust term: under a worst-case
// ‖f̃‖ = 200 h_f it leaves the divergence guard (|q̇|∞ <= 50 rad/s here).
TEST(Lanes, ADivergingLaneLeavesItsNeighboursAlone) {
  auto ss = samples(16, 163, 10.0);
  ss[2].setup.plant.effects.disturbances[0].rho = 200.0;
  ASSERT_GE(ss.size(), 16u);
  ss[2].setup.options.q_dot_bound = 50.0;
  const int W = lanes::widest_supported();
  std::vector<lanes::Job> jobs;
  for (int i = 0; i < W; ++i) jobs.push_back(job_of(ss[static_cast<std::size_t>(i)].setup, case_named(ss[static_cast<std::size_t>(i)].setup, "AC(i)")));
  // One grid per batch: every lane gets the diverging sample's q_dot_bound.
  for (auto& s : ss) s.setup.options.q_dot_bound = 50.0;
  const auto& o = ss[0].setup.options;
  const auto batch = lanes::run(W, ss[0].setup.trajectory, o, jobs);
  ASSERT_EQ(batch[2].status, RunStatus::diverged) << "the sample meant to diverge did not";
  EXPECT_LT(batch[2].t_end, o.T_f);
  EXPECT_EQ(batch[2].reason, "state non-finite or beyond bounds");
  EXPECT_TRUE(std::isnan(batch[2].indices.L2_e));
  for (int i = 0; i < W; ++i) {
    const auto alone = lanes::run(1, ss[0].setup.trajectory, o, std::span(&jobs[static_cast<std::size_t>(i)], 1))[0];
    expect_same_bits(batch[static_cast<std::size_t>(i)], alone, "lane " + std::to_string(i));
    if (i != 2) {
      EXPECT_EQ(batch[static_cast<std::size_t>(i)].status, RunStatus::ok) << "lane " << i;
    }
  }
  const RunCase& c = case_named(ss[2].setup, "AC(i)");
  const auto generic = run_case_generic(ss[2].setup, c, o);
  EXPECT_EQ(generic.status, batch[2].status);
  EXPECT_EQ(generic.t_end, batch[2].t_end) << "the generic loop stops at another sample";
  EXPECT_EQ(generic.integrator_steps, batch[2].integrator_steps);
}

// What the lanes do not cover is named; the rest of the effects are in.
TEST(Lanes, UnsupportedNamesWhatIsOutside) {
  const RunSetup base = paper_sim();
  const auto& c = base.cases[0].controller;
  EXPECT_EQ(lanes::unsupported(base.plant, c, base.options), "");
  auto with = [&](auto edit) {
    RunSetup s = base;
    edit(s);
    return lanes::unsupported(s.plant, c, s.options);
  };
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.friction.F_v << 1.0, 0.5; }), "");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.sensor.noise_std << 1e-4, 1e-4; }), "");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.sensor.counts_per_rev = 4096; }), "");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.sensor.velocity = VelocitySource::filtered_difference; }), "");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.flexible_mode.enabled = true; }), "");
  EXPECT_EQ(with([](RunSetup& s) {
              s.plant.effects.actuator.dac_bits = 12;
              s.plant.effects.actuator.dac_full_scale << 245.0, 39.2;
            }),
            "");
  EXPECT_EQ(with([](RunSetup& s) { s.options.mode = LoopMode::continuous; }), "the continuous-time loop");
  EXPECT_EQ(with([](RunSetup& s) { s.options.integrator.stepper = StepperKind::dopri5; }), "the adaptive stepper dopri5");
  EXPECT_EQ(with([](RunSetup& s) { s.options.record = true; }), "");  // recorded at W = 1 (test_lanes_record.cpp)
  EXPECT_EQ(with([](RunSetup& s) { s.options.state_jitter = 1e-12; }), "the sensitivity probe (state_jitter)");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.elasticity.enabled = true; }), "joint elasticity");
  EXPECT_EQ(with([](RunSetup& s) {
              s.plant.effects.flexible_mode.enabled = true;
              s.plant.effects.flexible_mode.zeta_f = 1.5;
            }),
            "an overdamped torque-path mode");
  EXPECT_EQ(with([](RunSetup& s) { s.plant.effects.payload_step = PayloadStep{1.0, 2.0}; }), "a payload step");
  EXPECT_EQ(with([](RunSetup& s) {
              Disturbance<2> d;
              d.kind = DisturbanceKind::random;
              s.plant.effects.disturbances = {d};
            }),
            "a sinusoidal or random disturbance");
}

// The experiment plant of 6-5 (friction, resolver, noise, filtered velocity, 12-bit DAC,
// saturation, the 100 Hz mode) at RK4 x 4 with a worst-case f̃: the lanes against the generic loop
// at the same steps. Quantisation makes the indices discontinuous in the state (a count flips), so
// the yardstick is the generic loop's own 1e-12 rad probe, as in AgreeWithTheGenericLoop.
TEST(Lanes, ExperimentPlantAgreesWithTheGenericLoop) {
  const Scenario sc = load_scenario(test::source_dir() + "/scenarios/paper-experiment.toml");
  RunSetup s = make_setup(sc);
  s.options.integrator.stepper = StepperKind::rk4;
  s.options.integrator.substeps = 4;
  s.options.T_f = 3.0;
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.7;
  s.plant.effects.disturbances = {w};
  s.plant.effects.sample = 5;
  s.trajectory.table = paper_reference(s.options, true);
  double worst = 0.0;
  std::string where;
  for (const auto& c : s.cases) {
    ASSERT_EQ(lanes::unsupported(s.plant, c.controller, s.options), "");
    const auto j = job_of(s, c);
    const auto lane = lanes::run(1, s.trajectory, s.options, std::span(&j, 1))[0];
    const auto ref = run_case_generic(s, c, s.options);
    SimOptions po = s.options;
    po.state_jitter = 1e-12;
    const auto probe = run_case_generic(s, c, po);
    ASSERT_EQ(lane.status, ref.status) << c.name;
    const auto fa = flatten(lane.indices), fb = flatten(ref.indices), fp = flatten(probe.indices);
    for (std::size_t i = 0; i < fa.size(); ++i) {
      const double diff = std::abs(fa[i].second - fb[i].second);
      const double rel = diff / (1e-300 + std::abs(fb[i].second));
      if (rel > worst) { worst = rel; where = c.name + " " + fa[i].first; }
      if (diff <= 1e-9 * std::abs(fb[i].second) + 1e-12) continue;
      EXPECT_LE(diff, 10.0 * std::abs(fp[i].second - fb[i].second))
          << c.name << " " << fa[i].first << " lanes " << fa[i].second << " generic " << fb[i].second << " probe " << fp[i].second;
    }
  }
  std::printf("experiment plant, lanes vs generic loop at RK4 x 4: worst relative difference %.3g (%s)\n", worst, where.c_str());
}

// Friction, constant and proportional f̃ in the lanes agree with the generic loop too.
TEST(Lanes, FrictionAndOtherDisturbancesAgreeWithTheGenericLoop) {
  RunSetup s = paper_sim({}, 2.0);
  s.options.T_f = 3.0;
  s.plant.effects.friction.F_v << 2.0, 0.5;
  s.plant.effects.friction.F_c << 1.5, 0.3;
  Disturbance<2> k, p;
  k.kind = DisturbanceKind::constant;
  k.value << 1.0, -0.5;
  p.kind = DisturbanceKind::proportional;
  p.coefficient << 0.3, 0.1;
  s.plant.effects.disturbances = {k, p};
  s.plant.effects.actuator.tau_max << 245.0, 39.2;  // the SCARA's limits (6-1)
  for (const auto& c : s.cases) {
    if (c.name == "SSMC I(ii)") continue;  // the chattering case: see AgreeWithTheGenericLoop
    const auto j = job_of(s, c);
    ASSERT_EQ(lanes::unsupported(s.plant, c.controller, s.options), "");
    const auto lane = lanes::run(1, s.trajectory, s.options, std::span(&j, 1))[0];
    const auto ref = run_case_generic(s, c, s.options);
    ASSERT_EQ(lane.status, ref.status) << c.name;
    const auto fa = flatten(lane.indices), fb = flatten(ref.indices);
    for (std::size_t i = 0; i < fa.size(); ++i)
      EXPECT_LE(std::abs(fa[i].second - fb[i].second), 1e-9 * std::abs(fb[i].second) + 1e-12)
          << c.name << " " << fa[i].first << " lanes " << fa[i].second << " generic " << fb[i].second;
  }
}

// --lanes against the CPU: 0 is the widest; 8 or 16 without AVX-512F and 4 without AVX2 are errors that
// name the option, the value and what the CPU has; other counts are refused.
TEST(Lanes, ResolveChecksTheCpu) {
  EXPECT_EQ(lanes::resolve(0, "--lanes", 4), 4);
  EXPECT_EQ(lanes::resolve(16, "--lanes", 16), 16);
  EXPECT_THROW(lanes::resolve(16, "--lanes", 4), InputError);
  EXPECT_EQ(lanes::resolve(1, "--lanes", 1), 1);
  EXPECT_EQ(lanes::resolve(4, "--lanes", 8), 4);
  try {
    lanes::resolve(8, "--lanes", 4);
    ADD_FAILURE() << "8 lanes accepted on a 4-lane CPU";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--lanes"), std::string::npos) << m;
    EXPECT_NE(m.find("AVX-512F"), std::string::npos) << m;
    EXPECT_NE(m.find("it has"), std::string::npos) << m;
  }
  EXPECT_THROW(lanes::resolve(4, "--lanes", 1), InputError);
  EXPECT_THROW(lanes::resolve(2, "--lanes", 8), InputError);
  EXPECT_THROW(lanes::resolve(-1, "--lanes", 8), InputError);
  EXPECT_EQ(lanes::resolve(0), lanes::widest_supported());
}

}  // namespace
}  // namespace sasmc
