// sasmc replay LOG: a robot log through the same kernels (replay_cmd.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/replay_cmd.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string log;
  ReplayCommandOptions o;
};
}  // namespace

Action setup_replay(CLI::App& rpl) {
  auto p = std::make_shared<Options>();
  ReplayCommandOptions& rpo = p->o;
  rpl.add_option("log", p->log, "Log file: CSV with a header row and a time column, or a ROS 2 bag (.mcap, .db3, a bag folder)")->required();
  rpl.add_option("--mode", rpo.modes, "Modes, comma-separated: controller, indices, residual, resim")
      ->delimiter(',')
      ->capture_default_str();
  rpl.add_option("--model", rpo.model, "Robot model: scara2 (plant and controller of --scenario) or dfki (--params)")
      ->capture_default_str();
  rpl.add_option("--params", rpo.params, "dfki: upstream's model_parameters.yml");
  rpl.add_option("--scenario", rpo.scenario, "scara2: the scenario file (plant, controller, q_d)");
  rpl.add_option("--controller", rpo.controller, "The controller (required when the scenario has several)");
  rpl.add_option("--map", rpo.map, "Column map: sasmc (logs of sasmc run --log), dfki, or a column-map file NAME.toml; for a bag its mapping file")
      ->capture_default_str();
  rpl.add_flag("--skip-bad-rows", rpo.skip_bad_rows, "Skip malformed data rows, and list every one skipped");
  rpl.add_flag("--indices", rpo.indices, "Also the indices mode (the same as adding it to --mode)");
  rpl.add_option("--out", rpo.out_path, "controller: write the replayed time, tau, xi, beta_hat_E, z per row to this CSV");
  rpl.add_option("--residual-out", rpo.residual_out, "residual: write time, q_dot, q_ddot, f_tilde per row to this CSV");
  rpl.add_option("--torque", rpo.torque,
                 "Logical torque columns for indices/residual/resim: u, tau or tau_meas (default u when the log has it, else tau)");
  rpl.add_option("--velocity", rpo.velocity, "residual/resim: q_dot from sg (Savitzky-Golay of q) or log")->capture_default_str();
  rpl.add_option("--sg-half-width", rpo.sg_half_width, "Savitzky-Golay window: samples on each side")->capture_default_str();
  rpl.add_option("--sg-degree", rpo.sg_degree, "Savitzky-Golay polynomial degree")->capture_default_str();
  rpl.add_option("--window", rpo.window, "residual: least-squares window [s]")->capture_default_str();
  rpl.add_option("--horizon", rpo.horizon, "resim: window length [s]")->capture_default_str();
  rpl.add_option("--stride", rpo.stride, "resim: time between window starts [s] (0: the horizon)")->capture_default_str();
  rpl.add_option("--reference", rpo.reference,
                 "The controller's q_d: log (q_d1.. columns; derivatives by Savitzky-Golay when absent), scenario, zero, "
                 "or auto (scara2: the scenario; dfki: the log's q_d when it has them, else zero)")
      ->capture_default_str();
  rpl.add_option("--json", rpo.json_path, "Every figure of the report, per mode, to this JSON file (NaN as null)");
  return [p] { return replay_command(p->log, p->o, std::cout); };
}

}  // namespace sasmc::cli
