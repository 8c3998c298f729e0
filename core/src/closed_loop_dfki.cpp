// The DFKI arm on its swing and hanging references: the run loops compiled once (closed_loop.hpp).
#include "sasmc/core/closed_loop.hpp"

namespace sasmc {
SASMC_RUN_LOOP_INSTANCES(, DfkiArm, DfkiSwing)
SASMC_RUN_LOOP_INSTANCES(, DfkiArm, DfkiHanging)
}  // namespace sasmc
