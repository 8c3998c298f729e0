// The latency harness (bench/): the clocks, their calibration and overhead, and the timed loop of
// one control step, used by `sasmc latency` (analysis/src/cli/latency_cmd.cpp). Header-only: the
// timed loop is a template over the controller's model and the clock, and it must inline into the
// caller so that nothing but the step itself sits between the two clock reads. A timed step is
//   [q_d(t) from the trajectory, when EvalRef]  Controller::evaluate  advance_euler
#pragma once

#include <x86intrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "sasmc/core/controller.hpp"
#include "sasmc/core/trajectory.hpp"

namespace sasmc::bench {

// The measurements the controller sees, step by step (and the reference at those times).
struct Stream {
  std::vector<double> t, dt;
  std::vector<Vec<2>> q, q_dot;
  std::vector<Desired<2>> d;
  std::vector<Vec<2>> tau;  // simulated stream: the torque the run computed from each sample
  std::string what;
};

struct TscClock {
  static std::uint64_t begin() noexcept {
    _mm_lfence();
    const std::uint64_t c = __rdtsc();
    _mm_lfence();
    return c;
  }
  static std::uint64_t end() noexcept {
    unsigned aux;
    const std::uint64_t c = __rdtscp(&aux);
    _mm_lfence();
    return c;
  }
};
struct SteadyClock {
  static std::uint64_t now() noexcept {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
  }
  static std::uint64_t begin() noexcept { return now(); }
  static std::uint64_t end() noexcept { return now(); }
};

// TSC ticks per ns, measured against steady_clock over ~50 ms.
inline double calibrate_tsc() {
  using sc = std::chrono::steady_clock;
  const auto s0 = sc::now();
  const std::uint64_t c0 = __rdtsc();
  while (sc::now() - s0 < std::chrono::milliseconds(50)) {
  }
  const auto s1 = sc::now();
  const std::uint64_t c1 = __rdtsc();
  return static_cast<double>(c1 - c0) / static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(s1 - s0).count());
}

template <typename T>
inline void escape(const T& x) noexcept {
  asm volatile("" : : "r"(&x) : "memory");
}

struct LoopResult {
  long allocations = 0;
  bool finite = true;
  long compared = 0, mismatched = 0;  // first pass against the recorded torques
  double sink = 0.0;
};

// Every step of [−warmup, steps) runs the same code; from step 0 on its ticks are stored.
// heap_allocations: a counter every global operator new of the binary increments (the allocations
// of the loop are its difference).
template <typename Clock, bool EvalRef, RobotModel Model, typename Traj>
LoopResult timed_loop(const Controller<Model>& ctrl, const Traj& traj, const Stream& s, long warmup, long steps,
                      std::vector<std::uint64_t>& ticks, const std::atomic<long>& heap_allocations) {
  LoopResult r;
  const std::size_t len = s.t.size();
  std::size_t i = 0;
  bool first_pass = true;
  auto cs = ctrl.initial_state(s.q[0], s.q_dot[0], s.d[0]);  // (17)
  const long before = heap_allocations.load(std::memory_order_relaxed);
  for (long k = -warmup; k < steps; ++k) {
    const double t = s.t[i];
    const std::uint64_t c0 = Clock::begin();
    const Desired<2> d = EvalRef ? traj(t) : s.d[i];
    const auto out = ctrl.evaluate(t, cs, s.q[i], s.q_dot[i], d);
    ctrl.advance_euler(cs, out, s.dt[i]);
    escape(out);
    escape(cs);
    const std::uint64_t c1 = Clock::end();
    if (k >= 0) ticks[static_cast<std::size_t>(k)] = c1 - c0;
    if (!out.tau.allFinite()) r.finite = false;
    if (first_pass && !s.tau.empty()) {
      ++r.compared;
      if (out.tau[0] != s.tau[i][0] || out.tau[1] != s.tau[i][1]) ++r.mismatched;
    }
    r.sink += out.tau[0];
    if (++i == len) {  // restart the stream and the controller (not timed)
      i = 0;
      first_pass = false;
      cs = ctrl.initial_state(s.q[0], s.q_dot[0], s.d[0]);
    }
  }
  r.allocations = heap_allocations.load(std::memory_order_relaxed) - before;
  return r;
}

// Median ticks of an empty timed interval: what the clock itself adds to every figure.
template <typename Clock>
std::uint64_t timer_overhead() {
  std::vector<std::uint64_t> v(100000);
  for (auto& x : v) {
    const std::uint64_t c0 = Clock::begin();
    const std::uint64_t c1 = Clock::end();
    x = c1 - c0;
  }
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The smallest step between two consecutive reads: the clock's resolution (a VM may coarsen the TSC).
template <typename Clock>
std::uint64_t clock_resolution() {
  std::uint64_t best = ~std::uint64_t{0}, prev = Clock::begin();
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t c = Clock::begin();
    if (c > prev) best = std::min(best, c - prev);
    prev = c;
  }
  return best;
}

}  // namespace sasmc::bench
