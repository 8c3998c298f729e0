// No heap allocation in a control step (issue: controller step kernels). Two independent checks:
// a counting global operator new in this binary, and EIGEN_RUNTIME_NO_MALLOC (Eigen asserts on
// any allocation while it is forbidden).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sasmc/core/closed_loop.hpp"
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

TEST(NoAlloc, EveryPresetStepAndUpdate) {
  const PaperTrajectory traj;
  for (const auto& name : preset_names()) {
    const Controller<Scara2> ctrl(scara_preset(name, GainSet::simulation));
    const auto d0 = traj(0.0);
    auto s = ctrl.initial_state(d0.q_d, d0.q_d_dot, d0);
    const Plant<Scara2> plant{Scara2::with_payload(0.0), {}};
    Vec<4> x;
    x << d0.q_d + Vec<2>(1e-3, -1e-3), d0.q_d_dot;
    const long before = g_allocations.load();
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(false);
#endif
    double sink = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const double t = k * 1e-3;
      const auto d = traj(t);
      const auto out = ctrl.evaluate(t, s, x.head<2>(), x.tail<2>(), d);
      ctrl.advance_euler(s, out, 1e-3);
      x += 1e-3 * plant.rhs(x, out.tau);
      sink += out.tau[0];
    }
#ifdef EIGEN_RUNTIME_NO_MALLOC
    Eigen::internal::set_is_malloc_allowed(true);
#endif
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
    EXPECT_TRUE(std::isfinite(sink)) << name;
  }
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
