// evaluate_checks (checks.hpp), compiled once per model sasmc has.
#include "sasmc/proofs_checks/monitors/evaluate.hpp"

namespace sasmc::checks {
#define SASMC_INSTANTIATE(M, NC)                                                                                        \
  template std::vector<CheckResult> evaluate_checks<M, NC>(const CheckContext<M, NC>&, const RunResult<M::n, NC, M::kE>&, \
                                                           const MonitorOptions&);
SASMC_MONITORS_FOR_EACH_MODEL(SASMC_INSTANTIATE)
#undef SASMC_INSTANTIATE
}  // namespace sasmc::checks
