// The batch kernel at W = 1 (lane_types.hpp, lane_kernel.hpp); CMake sets this file's ISA flags.
#define SASMC_LANE_W 1
#define SASMC_LANE_FMA 1
#include "lane_types.hpp"
#include "lane_kernel.hpp"

void sasmc::lanes::run_batch_w1(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept {
  run_batch_impl(s, p, scratch, out);
}

double sasmc::lanes::bench_kernel_w1(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept {
  return bench_impl(s, p, reps, what);
}
