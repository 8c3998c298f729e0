// Recording in the lane kernel and the lanes' allow-list (core/include/sasmc/core/lanes.hpp):
//  - a recorded and an unrecorded lane run give the same bits: the recorder is a compile-time
//    policy of the loop that only reads, and run_case takes the lanes either way;
//  - the recorded series is the generic loop's (run_sampled's SampleRecord) at every sample, every
//    field, to the bound test_lanes.cpp holds the indices to;
//  - a kind the allow-list does not name is refused with a reason naming it, and never runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "lane_compare.hpp"
#include "lane_laws.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/lanes.hpp"
#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "source_dir.hpp"

namespace sasmc {
namespace {

using test::expect_same_bits;
using test::job_of;
using test::same_bits;

ScaraRun lane_run(const RunSetup& s, const RunCase& c, const SimOptions& o) {
  const auto j = job_of(s, c);
  return lanes::run(1, s.trajectory, o, std::span(&j, 1))[0];
}


// The fields of a SampleRecord<2, 2, 1> by name, as one flat list.
std::vector<std::pair<std::string, double>> fields(const SampleRecord<2, 2, 1>& r) {
  std::vector<std::pair<std::string, double>> v{{"t", r.t}};
  auto two = [&](const char* name, const Vec<2>& x) {
    v.emplace_back(std::string(name) + "[1]", x[0]);
    v.emplace_back(std::string(name) + "[2]", x[1]);
  };
  two("q", r.q); two("q_dot", r.q_dot); two("q_d", r.q_d); two("e", r.e); two("xi", r.xi);
  two("q_meas", r.q_meas); two("q_dot_meas", r.q_dot_meas); two("u", r.u); two("tau_cmd", r.tau_cmd);
  two("xi_true", r.xi_true); two("f_tilde", r.f_tilde);
  v.emplace_back("beta_hat_E", r.beta_hat_E[0]);
  v.emplace_back("beta_hat_E_dot", r.beta_hat_E_dot[0]);
  v.emplace_back("beta_clamp", r.beta_clamp[0]);
  two("z", r.z);
  return v;
}

// The 6-4 simulation, its seven cases and the laws of lane_laws.hpp.
RunSetup paper_sim_all_laws() {
  RunSetup s = paper_sim();
  test::add_extra_laws(s);
  return s;
}

// The experiment plant of 6-5 at RK4 x 4 with a worst-case f̃, 3 s (as test_lanes.cpp): noise,
// resolver, filtered velocity, DAC, saturation, the torque-path mode and friction in the series.
RunSetup experiment_plant() {
  RunSetup s = make_setup(load_scenario(test::source_dir() + "/scenarios/paper-experiment.toml"));
  s.options.integrator.stepper = StepperKind::rk4;
  s.options.integrator.substeps = 4;
  s.options.T_f = 3.0;
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.7;
  s.plant.effects.disturbances = {w};
  s.plant.effects.sample = 5;
  s.trajectory.table = paper_reference(s.options, true);
  return s;
}

// Every case of the 6-4 simulation (and the extra laws) and of the experiment plant: recorded and
// unrecorded lane runs give the same bits, the series has N + 1 samples at t_k = k ΔT, and run_case
// gives those bits with and without recording (it takes the lanes either way).
TEST(LanesRecord, ARecordedRunHasTheBitsOfAnUnrecordedOne) {
  std::size_t cases = 0, expected = 0;
  for (const RunSetup& s : {paper_sim_all_laws(), experiment_plant()}) {
    expected += s.cases.size();
    SimOptions plain = s.options, rec = s.options;
    plain.record = false;
    rec.record = true;
    for (const auto& c : s.cases) {
      ASSERT_EQ(lanes::unsupported(s.plant, c.controller, rec), "") << c.name;
      const ScaraRun a = lane_run(s, c, plain), b = lane_run(s, c, rec);
      expect_same_bits(a, b, c.name + " (recorded vs unrecorded lanes)");
      EXPECT_TRUE(a.series.empty());
      ASSERT_EQ(b.series.size(), static_cast<std::size_t>(s.options.samples() + 1)) << c.name;
      for (std::size_t k = 0; k < b.series.size(); ++k)
        ASSERT_TRUE(same_bits(b.series[k].t, static_cast<double>(k) * s.options.dt)) << c.name << " sample " << k;
      EXPECT_TRUE(same_bits(b.series.back().beta_hat_E[0], b.indices.beta_hat_E_final[0])) << c.name << ": beta_hat_E(T_f)";
      const ScaraRun via_plain = run_case(s, c, plain), via_rec = run_case(s, c, rec);
      expect_same_bits(via_plain, a, c.name + " (run_case unrecorded vs lanes)");
      expect_same_bits(via_rec, a, c.name + " (run_case recorded vs lanes)");
      EXPECT_EQ(via_rec.series.size(), b.series.size());
      ++cases;
    }
  }
  EXPECT_EQ(cases, expected);
  EXPECT_GE(expected, 10u + 5u) << "the seven laws of 6-4, SMC, two with (42), the cases of 6-5";
}

// A run that stops early keeps the samples before the stop, as the generic loop's: AC(i) under a
// worst-case ‖f̃‖ = 200 h_f leaves |q̇|∞ <= 50 rad/s.
TEST(LanesRecord, ADivergingRunKeepsTheSamplesBeforeItStopped) {
  RunSetup s = paper_sim();
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 200.0;
  s.plant.effects.disturbances = {w};
  s.options.q_dot_bound = 50.0;
  s.options.record = true;
  s.trajectory.table = paper_reference(s.options, true);
  const RunCase* c = nullptr;
  for (const auto& x : s.cases)
    if (x.name == "AC(i)") c = &x;
  ASSERT_NE(c, nullptr);
  const ScaraRun lane = lane_run(s, *c, s.options), generic = run_case_generic(s, *c, s.options);
  SimOptions plain = s.options;
  plain.record = false;
  expect_same_bits(lane, lane_run(s, *c, plain), "diverging AC(i), recorded vs unrecorded");
  ASSERT_EQ(lane.status, RunStatus::diverged);
  ASSERT_EQ(generic.status, RunStatus::diverged);
  EXPECT_EQ(lane.series.size(), generic.series.size());
  EXPECT_EQ(lane.series.size(), static_cast<std::size_t>(std::lround(lane.t_end / s.options.dt)));
}

// The series against the generic loop's at every sample and field: within a relative 1e-9 of the
// field's largest magnitude over the run (plus 1e-12), or, where the loop amplifies last-bit
// differences, within 10 times what the generic loop's own 1e-12 rad probe (state_jitter, as
// --verify-convergence uses it) has moved that field up to that sample. SSMC I(ii) chatters,
// SASMC I's projection switches at the edge of its box, (42)'s ramp over ε3 = 0.03 kg has the
// slope γ_β/ε3 = 333 1/s per kg, and the experiment plant's quantised sensor and DAC flip counts:
// each says which of its samples needed the probe.
TEST(LanesRecord, TheSeriesIsTheGenericLoopsAtEverySample) {
  struct Worst {
    double rel = 0.0;
    std::string where;
  } tight_worst, probe_worst;
  auto compare = [&](const RunSetup& s) {
    SimOptions rec = s.options, probe = s.options;
    rec.record = true;
    probe.record = true;
    probe.state_jitter = 1e-12;
    for (const auto& c : s.cases) {
      const bool sensitive = true;
      long beyond_tight = 0;
      const ScaraRun lane = lane_run(s, c, rec), generic = run_case_generic(s, c, rec);
      ASSERT_EQ(lane.status, RunStatus::ok) << c.name;
      ASSERT_EQ(generic.series.size(), lane.series.size()) << c.name;
      const std::size_t K = lane.series.size(), F = fields(lane.series[0]).size();
      std::vector<double> scale(F, 0.0);
      for (const auto& r : generic.series) {
        const auto g = fields(r);
        for (std::size_t f = 0; f < F; ++f) scale[f] = std::max(scale[f], std::abs(g[f].second));
      }
      std::vector<double> probe_env(F, 0.0);  // max over samples <= k of |probe − generic|
      const ScaraRun p = sensitive ? run_case_generic(s, c, probe) : ScaraRun{};
      int failures = 0;
      for (std::size_t k = 0; k < K && failures < 5; ++k) {
        const auto l = fields(lane.series[k]), g = fields(generic.series[k]);
        const auto pr = sensitive ? fields(p.series[k]) : l;
        for (std::size_t f = 0; f < F; ++f) {
          const double diff = std::abs(l[f].second - g[f].second), tight = 1e-9 * scale[f] + 1e-12;
          if (sensitive) probe_env[f] = std::max(probe_env[f], std::abs(pr[f].second - g[f].second));
          const std::string where = c.name + " " + l[f].first + " at t = " + std::to_string(g[0].second);
          if (diff <= tight) {
            const double rel = diff / (scale[f] + 1e-300);
            if (rel > tight_worst.rel) tight_worst = {rel, where};
            continue;
          }
          ++beyond_tight;
          const double ratio = diff / probe_env[f];
          if (sensitive && ratio > probe_worst.rel) probe_worst = {ratio, where};
          if (!sensitive || diff > 10.0 * probe_env[f]) {
            ++failures;
            ADD_FAILURE() << where << ": lanes " << l[f].second << " generic " << g[f].second << " (|diff| " << diff
                          << ", field scale " << scale[f] << (sensitive ? ", probe envelope " + std::to_string(probe_env[f]) : "")
                          << ")";
          }
        }
      }
      std::printf("  %s: %ld of %zu values beyond 1e-9 of their field's scale\n", c.name.c_str(), beyond_tight, K * F);
    }
  };
  compare(paper_sim_all_laws());
  compare(experiment_plant());
  std::printf("recorded series, lanes vs generic loop: within 1e-9 of the field's scale: worst %.3g (%s); beyond: worst "
              "|lanes - generic| / probe envelope %.3g (%s)\n",
              tight_worst.rel, tight_worst.where.c_str(), probe_worst.rel, probe_worst.where.c_str());
}

// The allow-list names every enum value; one outside it (a kind added later, or a corrupted value)
// is refused with a reason naming the part and its value, and lanes::run refuses a law it does
// not list rather than run it as another.
TEST(LanesAllowList, RefusesAKindItDoesNotList) {
  const RunSetup base = paper_sim();
  const RunCase& c0 = base.cases[0];
  auto why = [&](auto edit) {
    RunSetup s = base;
    ControllerParams<Scara2> c = c0.controller;
    edit(s, c);
    return lanes::unsupported(s.plant, c, s.options);
  };
  auto expect_named = [](const std::string& got, const std::string& part, int value) {
    EXPECT_NE(got.find("unknown " + part), std::string::npos) << got;
    EXPECT_NE(got.find("enum value " + std::to_string(value)), std::string::npos) << got;
  };
  expect_named(why([](RunSetup&, ControllerParams<Scara2>& c) { c.robust.kind = static_cast<RobustKind>(17); }), "robust term kind", 17);
  expect_named(why([](RunSetup&, ControllerParams<Scara2>& c) { c.adaptation.kind = static_cast<AdaptationKind>(9); }), "adaptation kind", 9);
  expect_named(why([](RunSetup& s, ControllerParams<Scara2>&) { s.options.mode = static_cast<LoopMode>(5); }), "loop mode", 5);
  expect_named(why([](RunSetup& s, ControllerParams<Scara2>&) { s.options.integrator.stepper = static_cast<StepperKind>(42); }), "stepper", 42);
  expect_named(why([](RunSetup& s, ControllerParams<Scara2>&) {
                 Disturbance<2> d;
                 d.kind = static_cast<DisturbanceKind>(11);
                 s.plant.effects.disturbances = {d};
               }),
               "disturbance kind", 11);
  expect_named(why([](RunSetup& s, ControllerParams<Scara2>&) { s.plant.effects.sensor.velocity = static_cast<VelocitySource>(3); }),
               "velocity source", 3);
  // Every listed law is in.
  for (RobustKind r : {RobustKind::none, RobustKind::ideal, RobustKind::smoothing1, RobustKind::smoothing2})
    for (AdaptationKind a : {AdaptationKind::none, AdaptationKind::gradient, AdaptationKind::projection, AdaptationKind::continuous_modification})
      EXPECT_EQ(why([&](RunSetup&, ControllerParams<Scara2>& c) {
                  c.robust.kind = r;
                  c.adaptation.kind = a;
                }),
                "")
          << to_string(r) << ", " << to_string(a);
  // lanes::run does not run a law it does not list.
  ControllerParams<Scara2> bad = c0.controller;
  bad.robust.kind = static_cast<RobustKind>(4);
  const lanes::Job j{&base.plant, &bad, base.q0, base.q0_dot};
  try {
    lanes::run(1, base.trajectory, base.options, std::span(&j, 1));
    ADD_FAILURE() << "a robust term kind outside the allow-list ran in the lanes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown robust term kind (enum value 4"), std::string::npos) << e.what();
  }
  // The series is kept at W = 1 only.
  SimOptions rec = base.options;
  rec.record = true;
  const lanes::Job ok{&base.plant, &c0.controller, base.q0, base.q0_dot};
  EXPECT_THROW(lanes::run(4, base.trajectory, rec, std::span(&ok, 1)), InputError);
}

}  // namespace
}  // namespace sasmc
