// The checks of Properties 1-3, Corollary 1, the assumptions (3) and (9), and the reference's derivatives: compiled once per model.
#include "sasmc/proofs_checks/monitors/properties.hpp"

namespace sasmc::checks::monitors {
#define SASMC_INSTANTIATE(M, NC) template void MonitorRun<M, NC>::properties_and_assumptions();
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks::monitors
