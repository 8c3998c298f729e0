// `sasmc replay LOG [--mode controller,indices,residual,resim] ...`: a robot log through the same
// kernels the simulations use.
//   controller  the logged q, q̇ at the logged times through the controller: τ, ξ, β̂_E, the Ω_β
//               invariance check (36), the largest difference to the log's commanded torques;
//   indices     the paper's indices (6-2) from the log (q_d from the log when it has q_d columns,
//               else the scenario's, or q_d = 0 on the DFKI arm);
//   residual    f̃ = τ − (M q̈ + C q̇ + G + F_f) with a Savitzky–Golay q̈: ‖f̃‖ quantiles (the h_f
//               assumption (3) would need), per-window least-squares β_E with condition numbers;
//   resim       open-loop re-simulation of the model driven by the logged torques, the prediction
//               error against the horizon.
// Models: scara2 (the plant and the controller of --scenario) or dfki (--params, upstream's
// model_parameters.yml; the controller is the built-in SASMC I of core/dfki_presets.hpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace sasmc {

struct ReplayCommandOptions {
  std::vector<std::string> modes{"controller"};
  std::string model = "scara2";  // scara2 or dfki
  std::string params;            // dfki: upstream's model_parameters.yml
  std::string scenario;          // scara2: the scenario file (plant, controller, q_d)
  std::string controller;        // required when the scenario has several
  std::string map = "sasmc";     // sasmc (logs of `sasmc run --log`), dfki, or a column-map TOML file
  bool skip_bad_rows = false;
  std::string out_path;          // controller: per row time, tau, xi, beta_hat_E, z
  std::string residual_out;      // residual: per row time, q_dot, q_ddot, f_tilde
  bool indices = false;          // = adding "indices" to the modes (kept for the older flag)
  std::string torque;            // logical torque columns for indices/residual/resim (default u; tau on dfki)
  std::string velocity = "sg";   // sg or log
  int sg_half_width = 25, sg_degree = 3;
  double window = 1.0;           // residual: LS window [s]
  double horizon = 1.0;          // resim: window length [s]
  double stride = 0.0;           // resim: between window starts (0: the horizon)
  // Where the controller's q_d, q̇_d, q̈_d come from: log (columns q_d1.., q_d_dot1.., q_d_ddot1..;
  // the derivatives by the Savitzky-Golay fit when absent), scenario (scara2: its [trajectory]),
  // zero (q_d = 0), or auto: scara2 the scenario, dfki the log when it has q_d columns, else zero
  // (said next to the torques).
  std::string reference = "auto";
  // --json FILE: every number of the report (per mode, as `results` below) to this file; NaN and
  // infinities as null (JSON has neither).
  std::string json_path;
};

// 0 ok; 1 when Ω_β invariance fails or the replayed torques are not finite. With `results`, the
// report's numbers too, at full precision: {"log", "model", "map", "through" (the controller and its
// q_d), "bag" (the alignment, for a bag), and per mode run "controller" | "indices" | "residual" |
// "resim": an object of that mode's figures (README: Replay)}. NaN stays NaN in memory.
int replay_command(const std::string& log, const ReplayCommandOptions& o, std::ostream& out,
                   nlohmann::json* results = nullptr);

}  // namespace sasmc
