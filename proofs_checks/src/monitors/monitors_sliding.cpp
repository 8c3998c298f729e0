// The checks of the sliding-mode results: Theorems 1-3 (13), (15), (19), (20), (23), (24), Remarks 2, 8 and 3: compiled once per model.
#include "sasmc/proofs_checks/monitors/sliding.hpp"

namespace sasmc::checks::monitors {
#define SASMC_INSTANTIATE(M, NC) template void MonitorRun<M, NC>::sliding_checks();
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks::monitors
