// What a store metric is, for comparisons (summary's paired table, compare's verdicts).
#pragma once

#include <map>
#include <string>

#include "sasmc/analysis/sweep/store.hpp"

namespace sasmc {

// The indices of 6-2 are costs (errors, effort, chattering): "smaller is better" applies, a paired
// table may score a win and compare a regression. The final estimates (mp_hat_final, the DFKI arm's
// a_hat_final ... g2_hat_final) are values of the adapted parameter, not costs, and are estimates
// only for a law that adapts (one without adaptation keeps its initial estimate): no win, no
// regression on them. The theorem checks' fields are not costs either.
struct MetricTraits {
  bool smaller_is_better = true;
  bool estimate = false;  // a final parameter estimate: meaningful only for a controller that adapts
};
inline MetricTraits metric_traits(const std::string& m) {
  if (m.find("_hat_final") != std::string::npos) return {false, true};
  if (m.rfind("check.", 0) == 0) return {false, false};
  return {};
}

// Per controller of the store whether its law adapts (its adaptation law is not "none"), from the
// base scenario kept in the store; empty when the store has none or it does not parse.
std::map<std::string, bool> controllers_adapt(const RunInfo& info);

}  // namespace sasmc
