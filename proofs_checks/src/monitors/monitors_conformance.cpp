// The conformance checks: the law, the loop and the plant as the theorems take them: compiled once per model.
#include "sasmc/proofs_checks/monitors/conformance.hpp"

namespace sasmc::checks::monitors {
#define SASMC_INSTANTIATE(M, NC) template void MonitorRun<M, NC>::conformance_checks();
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks::monitors
