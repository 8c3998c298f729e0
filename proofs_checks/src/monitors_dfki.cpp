#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::checks {
template std::vector<CheckResult> evaluate_checks<DfkiArm, 2>(const CheckContext<DfkiArm, 2>&, const RunResult<2, 2, 6>&,
                                                              const MonitorOptions&);
}  // namespace sasmc::checks
