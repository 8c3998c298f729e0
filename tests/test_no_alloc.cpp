// No heap allocation in a control step (the regression guard over every preset, both gain sets,
// the continuous modification (42) and the DFKI arm). Two
// independent checks: a counting global operator new in this binary, and EIGEN_RUNTIME_NO_MALLOC
// (Eigen asserts on any allocation while it is forbidden). Also: the input checks stay on in a
// Release build (they are exceptions, not asserts).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <cstdlib>
#include <new>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/trajectory.hpp"

// The replacement operator new/delete pair malloc/free by design.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace sasmc;

// Allocations during 1000 steps (evaluate, advance_euler, plant rhs) of ctrl on plant along traj,
// from a perturbed start; the sum of τ_1 must stay finite.
template <RobotModel Model, typename Traj>
long allocations_in_steps(const Controller<Model>& ctrl, const Plant<Model>& plant, const Traj& traj, double* sink) {
  const auto d0 = traj(0.0);
  auto s = ctrl.initial_state(d0.q_d, d0.q_d_dot, d0);
  Vec<4> x;
  x << d0.q_d + Vec<2>(1e-3, -1e-3), d0.q_d_dot;
  const long before = g_allocations.load();
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  *sink = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const auto d = traj(t);
    const auto out = ctrl.evaluate(t, s, x.template head<2>(), x.template tail<2>(), d);
    ctrl.advance_euler(s, out, 1e-3);
    ctrl.project(s);
    x += 1e-3 * plant.rhs(x, out.tau);
    *sink += out.tau[0];
  }
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  return g_allocations.load() - before;
}

TEST(NoAlloc, EveryPresetStepAndUpdate) {
  const PaperTrajectory traj;
  const Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  int runs = 0;
  for (const GainSet set : {GainSet::simulation, GainSet::experiment}) {
    for (const auto& name : preset_names()) {
      if (set == GainSet::experiment && name == "SSMC I(ii)") continue;  // 6-5 has no SSMC I(ii)
      const auto where = name + (set == GainSet::simulation ? " (6-4 gains)" : " (6-5 gains)");
      auto params = scara_preset(name, set);
      double sink = 0.0;
      EXPECT_EQ(allocations_in_steps(Controller<Scara2>(params), plant, traj, &sink), 0) << where;
      EXPECT_TRUE(std::isfinite(sink)) << where;
      ++runs;
      if (params.adaptation.kind != AdaptationKind::none) {  // the same preset with (42) instead
        use_continuous_modification(params, ScaraDesign{}, 10.0);
        EXPECT_EQ(allocations_in_steps(Controller<Scara2>(params), plant, traj, &sink), 0) << where << " with (42)";
        EXPECT_TRUE(std::isfinite(sink)) << where << " with (42)";
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, 8 + 7 + 4 + 4);  // 8 + 7 presets, 4 of each set adapt
}

// The DFKI arm (model 3.0 of design C.0, base parameters as DfkiArm::from_physical gives them; the
// file itself is read by hw_replay): dfki_sasmc1, k_E = 6, tracking a swing.
TEST(NoAlloc, DfkiArmStepAndUpdate) {
  DfkiArm arm;
  arm.a = 0.106823;
  arm.b = 0.0532819;
  arm.d = 0.0574556;
  arm.p3 = 0.0362348;
  arm.g1 = 2.36545;
  arm.g2 = 1.77732;
  arm.b1 = 0.001;
  arm.b2 = 0.001;
  arm.cf1 = 0.093;
  arm.cf2 = 0.078;
  const Controller<DfkiArm> ctrl(dfki_sasmc1(arm));
  Plant<DfkiArm> plant;
  plant.model = arm;
  struct Swing {
    Desired<2> operator()(double t) const noexcept {
      Desired<2> d;
      d.q_d << 0.5 * std::sin(2.0 * t), 0.8 * std::sin(2.0 * t + 0.5);
      d.q_d_dot << 1.0 * std::cos(2.0 * t), 1.6 * std::cos(2.0 * t + 0.5);
      d.q_d_ddot << -2.0 * std::sin(2.0 * t), -3.2 * std::sin(2.0 * t + 0.5);
      return d;
    }
  };
  double sink = 0.0;
  EXPECT_EQ(allocations_in_steps(ctrl, plant, Swing{}, &sink), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The counter itself works (a test that can fail).
TEST(NoAlloc, CounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  EXPECT_GE(g_allocations.load() - before, 2);
  delete v;
}

// A whole sampled-data run allocates only up front (the delay line), not per step: the count
// does not grow with the run length.
TEST(NoAlloc, ClosedLoopAllocationsDoNotGrowWithLength) {
  const PaperTrajectory traj;
  const Controller<Scara2> ctrl(scara_preset("SASMC I", GainSet::simulation));
  const Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  const auto d0 = traj(0.0);
  auto count = [&](double T_f) {
    SimOptions opt;
    opt.T_f = T_f;
    const long before = g_allocations.load();
    const auto r = simulate(plant, ctrl, traj, d0.q_d, d0.q_d_dot, opt);
    EXPECT_EQ(r.status, RunStatus::ok);
    return g_allocations.load() - before;
  };
  EXPECT_EQ(count(4.0), count(10.0));
}

// Release builds keep the input checks: they throw InputError naming the field, whether or not
// NDEBUG is defined. In a CMake Release build this binary is compiled with NDEBUG (checked), so an
// implementation through assert() would make these tests fail there.
TEST(ReleaseChecks, BuildTypeIsWhatItSays) {
#ifdef SASMC_RELEASE_BUILD
#ifndef NDEBUG
  ADD_FAILURE() << "a Release build without NDEBUG: this test would not show that the checks survive it";
#endif
#endif
  SUCCEED();
}

TEST(ReleaseChecks, InvalidControllerParamsThrow) {
  auto expect_field = [](ControllerParams<Scara2> p, const std::string& field) {
    try {
      const Controller<Scara2> c(std::move(p));
      ADD_FAILURE() << "no InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  auto p = scara_preset("SASMC I", GainSet::simulation);
  p.K_xi(0, 1) = 5.0;  // not symmetric
  expect_field(p, "K_xi");
  p = scara_preset("SASMC I", GainSet::simulation);
  p.robust.alpha1 = 0.0;
  expect_field(p, "alpha1");
  p = scara_preset("SASMC I", GainSet::simulation);
  p.adaptation.Gamma(0, 0) = -1.0;
  expect_field(p, "Gamma");
  p = scara_preset("SASMC II", GainSet::simulation);
  p.robust.epsilon2 = std::nan("");
  expect_field(p, "epsilon2");
  p = scara_preset("AC(i)", GainSet::simulation);
  p.beta_nominal[0] = std::numeric_limits<double>::infinity();
  expect_field(p, "beta_nominal");
}

TEST(ReleaseChecks, InvalidRunInputsThrow) {
  const PaperTrajectory traj;
  const Controller<Scara2> ctrl(scara_preset("SASMC I", GainSet::simulation));
  const Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
  const auto d0 = traj(0.0);
  SimOptions opt;
  opt.dt = -1e-3;
  EXPECT_THROW(simulate(plant, ctrl, traj, d0.q_d, d0.q_d_dot, opt), InputError);
  EXPECT_THROW(ctrl.initial_state(Vec<2>(std::nan(""), 0.0), d0.q_d_dot, d0), InputError);
  EXPECT_THROW(scara_preset("SASMC III", GainSet::simulation), InputError);
  EXPECT_THROW(Scara2::with_payload(std::nan("")), InputError);
}
