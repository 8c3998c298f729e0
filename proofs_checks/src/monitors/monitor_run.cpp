// MonitorRun (sasmc/proofs_checks/monitors/monitor_run.hpp), compiled once per model.
#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks::monitors {
#define SASMC_INSTANTIATE(M, NC) template struct MonitorRun<M, NC>;
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks::monitors
