// `sasmc replay LOG --scenario S.toml [--controller NAME]`: controller replay (issue 6, mode a) of a
// log through the scenario's controller; prints rows, timestamp jitter, skipped rows, the Ω_β
// invariance check and, when the log has commanded torques, the largest difference.
#pragma once

#include <ostream>
#include <string>

namespace sasmc {

struct ReplayCommandOptions {
  std::string scenario;
  std::string controller;  // required when the scenario has several
  std::string map = "sasmc";  // sasmc (logs of `sasmc run --log`) or dfki
  bool skip_bad_rows = false;
  std::string out_path;    // per row: time, tau, xi, beta_hat_E, z
  bool indices = false;    // also mode b: the paper's indices from the log (q_d of the scenario)
};

// 0 ok; 1 when Ω_β invariance fails or the replayed torques are not finite.
int replay_command(const std::string& log, const ReplayCommandOptions& o, std::ostream& out);

}  // namespace sasmc
