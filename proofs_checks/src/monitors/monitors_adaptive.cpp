// The checks of the adaptive results: Theorems 4 and 5, PE (28), Ω_β invariance (36), conditions i, ii, iv (37) and (41), Remark 9: compiled once per model.
#include "sasmc/proofs_checks/monitors/adaptive.hpp"

namespace sasmc::checks::monitors {
#define SASMC_INSTANTIATE(M, NC) template void MonitorRun<M, NC>::adaptive_checks();
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks::monitors
