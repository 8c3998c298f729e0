// The batch kernel at W = 1 on a CPU without FMA: SLEEF's portable functions (other last bits).
#define SASMC_LANE_W 1
#define SASMC_LANE_FMA 0
#include "lane_types.hpp"
#include "lane_kernel.hpp"

void sasmc::lanes::run_batch_w1_nofma(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept {
  run_batch_impl(s, p, scratch, out);
}

double sasmc::lanes::bench_kernel_w1_nofma(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept {
  return bench_impl(s, p, reps, what);
}
