// The paper's SCARA on its trajectory (6-2), sampled loop: compiled once (closed_loop.hpp).
#include "sasmc/core/closed_loop.hpp"

namespace sasmc {
SASMC_RUN_LOOP_INSTANCE(, run_sampled, Scara2, PaperTrajectory, false)
SASMC_RUN_LOOP_INSTANCE(, run_sampled, Scara2, PaperTrajectory, true)
}  // namespace sasmc
