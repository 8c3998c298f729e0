// The entry points of one lane translation unit (lanes_w*.cpp): that file defines SASMC_LANE_W,
// SASMC_LANE_FMA and SASMC_LANE_SUFFIX (w16, w8, w4, w1, w1_nofma) and includes this, so every
// width's run_batch_<suffix> and bench_kernel_<suffix> (batch.hpp) are the same kernel code. With
// SASMC_LANE_RECORDED (lanes_w1_recorded.cpp, lanes_w1_nofma_recorded.cpp) the file holds
// run_batch_<suffix>_recorded instead, the same loop with the series recorder: a translation unit of
// its own, so that the unrecorded loop is compiled alone, as it was before the recorder existed
// (the same machine code: GCC's inlining in a unit depends on what else the unit holds).
#pragma once

#include "lane_types.hpp"
#include "lane_kernel.hpp"

#define SASMC_LANE_CAT2(a, b) a##b
#define SASMC_LANE_CAT(a, b) SASMC_LANE_CAT2(a, b)

#ifdef SASMC_LANE_RECORDED
static_assert(SASMC_LANE_W == 1, "the series is recorded at W = 1");
void sasmc::lanes::SASMC_LANE_CAT(SASMC_LANE_CAT(run_batch_, SASMC_LANE_SUFFIX), _recorded)(const BatchSpec& s, const LaneParams& p,
                                                                                           double* scratch, LaneOutcome* out) noexcept {
  run_batch_impl<SeriesRecorder>(s, p, scratch, out);
}
#else
void sasmc::lanes::SASMC_LANE_CAT(run_batch_, SASMC_LANE_SUFFIX)(const BatchSpec& s, const LaneParams& p, double* scratch,
                                                                 LaneOutcome* out) noexcept {
  run_batch_impl<NoRecorder>(s, p, scratch, out);
}

double sasmc::lanes::SASMC_LANE_CAT(bench_kernel_, SASMC_LANE_SUFFIX)(const BatchSpec& s, const LaneParams& p, long reps,
                                                                      int what) noexcept {
  return bench_impl(s, p, reps, what);
}
#endif
