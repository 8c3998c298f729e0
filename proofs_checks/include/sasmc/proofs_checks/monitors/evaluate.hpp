// evaluate_checks (checks.hpp): one MonitorRun of the run, every group of checks on it, the
// results in catalogue order. The groups' definitions are in their headers (all.hpp).
#pragma once

#include "sasmc/proofs_checks/monitors/monitor_run.hpp"

namespace sasmc::checks {

template <RobotModel Model, int Nc>
std::vector<CheckResult> evaluate_checks(const CheckContext<Model, Nc>& ctx, const RunResult<Model::n, Nc, Model::kE>& run,
                                         const MonitorOptions& mo) {
  monitors::MonitorRun<Model, Nc> R(ctx, run, mo);
  R.properties_and_assumptions();
  R.sliding_checks();
  R.adaptive_checks();
  R.conformance_checks();
  std::vector<CheckResult> ordered;
  for (const auto& ci : check_catalogue())
    for (auto& r : R.results)
      if (r.name == ci.name) ordered.push_back(std::move(r));
  return ordered;
}

}  // namespace sasmc::checks
