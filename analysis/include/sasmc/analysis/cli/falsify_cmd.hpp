// `sasmc falsify --check NAME SCENARIO.toml`: the smallest margin of one check found by NLopt and by
// random sampling at the same number of simulations; the worst case written as a scenario file and
// re-run from that file to show it reproduces.
#pragma once

#include <ostream>
#include <string>

#include "sasmc/proofs_checks/falsify.hpp"

namespace sasmc {

struct FalsifyCommandOptions {
  checks::FalsifyOptions search;
  std::string mode = "continuous";
  std::string out_path;  // default: falsify-<check>.toml
  std::string json_path;
  bool count_outside = false;  // also count simulations outside the check's assumptions
};

// 0 when the worst case found keeps the check's margin >= −tolerance, 1 when it violates a check
// that applies there (a counterexample), 2 on input errors (thrown).
int falsify_command(const std::string& scenario_path, FalsifyCommandOptions o, std::ostream& out);

}  // namespace sasmc
