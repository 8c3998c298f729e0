#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::checks {
template std::vector<CheckResult> evaluate_checks<Scara2, 2>(const CheckContext<Scara2, 2>&, const RunResult<2, 2, 1>&,
                                                             const MonitorOptions&);
}  // namespace sasmc::checks
