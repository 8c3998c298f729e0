// Run the theorem checks on a set-up (a scenario or paper-sim): each case in the continuous-time
// loop (the theorems as stated) and in the sampled-data loop (robustness), recorded and observed by
// the monitors of checks.hpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sasmc/proofs_checks/checks.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc::checks {

struct CheckRunOptions {
  bool continuous = true;
  bool sampled = true;
  std::vector<std::string> cases;          // empty: all
  std::optional<double> k_prime, k_double_prime;  // stated instead of computed (to test the monitors)
  MonitorOptions monitor;
};

struct CaseCheck {
  std::string case_name;
  LoopMode mode = LoopMode::continuous;
  RunStatus status = RunStatus::ok;
  double t_end = 0.0;
  std::string run_reason;
  Indices<2, 1> indices;  // the run's indices (6-2)
  InertiaBounds computed{}, stated{};
  TheoremConstants constants;
  std::vector<CheckResult> checks;
};

// k', k'' of the true plant over all q, for its payload and a payload step's payload.
InertiaBounds true_inertia_bounds(const RunSetup& s);

CaseCheck check_case(const RunSetup& s, const RunCase& c, LoopMode mode, const CheckRunOptions& o,
                     const InertiaBounds& computed);
std::vector<CaseCheck> run_checks(const RunSetup& s, const CheckRunOptions& o);

// Verdict counts; `violated` counts checks that apply and fail.
struct CheckTally {
  int holds = 0, violated = 0, not_applicable = 0, failed_outside = 0;
};
CheckTally tally(const std::vector<CaseCheck>& v);

}  // namespace sasmc::checks
