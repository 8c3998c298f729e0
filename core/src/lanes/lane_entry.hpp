// The entry points of one lane translation unit (lanes_w*.cpp): that file defines SASMC_LANE_W,
// SASMC_LANE_FMA and SASMC_LANE_SUFFIX (w16, w8, w4, w1, w1_nofma) and includes this, so every
// width's run_batch_<suffix> and bench_kernel_<suffix> (batch.hpp) are the same kernel code; at W = 1 also
// run_batch_<suffix>_recorded, the same loop with the series recorder.
#pragma once

#include "lane_types.hpp"
#include "lane_kernel.hpp"

#define SASMC_LANE_CAT2(a, b) a##b
#define SASMC_LANE_CAT(a, b) SASMC_LANE_CAT2(a, b)

void sasmc::lanes::SASMC_LANE_CAT(run_batch_, SASMC_LANE_SUFFIX)(const BatchSpec& s, const LaneParams& p, double* scratch,
                                                                 LaneOutcome* out) noexcept {
  NoRecorder rec;
  run_batch_impl(s, p, scratch, out, rec);
}

#if SASMC_LANE_W == 1
long sasmc::lanes::SASMC_LANE_CAT(SASMC_LANE_CAT(run_batch_, SASMC_LANE_SUFFIX), _recorded)(const BatchSpec& s, const LaneParams& p,
                                                                                           double* scratch, LaneOutcome* out,
                                                                                           LaneSample* series) noexcept {
  SeriesRecorder rec{series};
  run_batch_impl(s, p, scratch, out, rec);
  return rec.n;
}
#endif

double sasmc::lanes::SASMC_LANE_CAT(bench_kernel_, SASMC_LANE_SUFFIX)(const BatchSpec& s, const LaneParams& p, long reps,
                                                                      int what) noexcept {
  return bench_impl(s, p, reps, what);
}
