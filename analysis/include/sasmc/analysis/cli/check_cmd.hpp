// `sasmc check SCENARIO.toml`: every theorem check's verdict, minimum margin and time, per
// controller, in the continuous-time and the sampled-data loop (proofs_checks/).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sasmc/proofs_checks/run_checks.hpp"

namespace sasmc {

struct CheckCommandOptions {
  std::string mode = "both";  // both | continuous | sampled
  std::vector<std::string> controllers;
  std::string json_path;
  bool show_all = false;      // also list checks that do not fit the law
  std::optional<double> k_prime, k_double_prime;
};

// Prints the verdicts; returns 0, or 1 when a check that applies is violated.
int check_command(const std::string& scenario_path, const CheckCommandOptions& o, std::ostream& out);

// The table for one case (also used by `reproduce`-style callers and tests).
void print_case_checks(const checks::CaseCheck& cc, bool show_all, std::ostream& out);

}  // namespace sasmc
