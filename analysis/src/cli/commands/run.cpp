// sasmc run SCENARIO: every controller of a scenario file (reproduce_cmd.hpp); and the output
// options it shares with reproduce.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"

namespace sasmc::cli {

void add_output_options(CLI::App& app, OutputOptions& o) {
  app.add_option("--json", o.json_path, "Write {case: {index: value}} to this JSON file");
  app.add_option("--csv", o.csv_dir, "Write the time series of every case as CSV into this directory");
  app.add_option("--report", o.report_dir, "Write a report (index.html, PNG/SVG figures by gnuplot) into this directory");
  app.add_flag("--verify-convergence", o.verify_convergence,
               "Rerun every case at tenfold tighter tolerance (or half the step) and report the worst relative "
               "difference of the indices");
}

namespace {
struct Options {
  std::string scenario_file;
  OutputOptions o;
};
}  // namespace

Action setup_run(CLI::App& run) {
  auto p = std::make_shared<Options>();
  run.add_option("scenario", p->scenario_file, "Scenario file (TOML), see scenarios/README.md")->required();
  add_output_options(run, p->o);
  run.add_option("--log", p->o.log_path,
                 "Write each controller's run log (CSV: time, q, q_dot, tau, u, q_d, xi, beta_hat_E, z, dt_ctrl); "
                 "several controllers: FILE.<name>.csv");
  return [p] { return run_scenario_file(p->scenario_file, p->o, std::cout); };
}

}  // namespace sasmc::cli
