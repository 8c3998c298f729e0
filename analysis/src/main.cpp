// The `sasmc` command: the top layer (DESIGN.md). Exit codes: 0 ok, 1 a claim or check failed,
// 2 usage or input error.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "sasmc/analysis/reproduce.hpp"
#include "sasmc/core/errors.hpp"

#ifndef SASMC_VERSION
#define SASMC_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"sasmc: Monte Carlo robustness analysis and verification of the controllers of\n"
               "Yao & Tomizuka (1996), Smooth Robust Adaptive Sliding Mode Control of Manipulators"};
  app.set_version_flag("--version", std::string("sasmc ") + SASMC_VERSION);
  app.require_subcommand(1);

  auto* rep = app.add_subcommand("reproduce", "Reproduce a case of the paper and check its claims");
  std::string which;
  rep->add_option("case", which, "Which reproduction")->required()->check(CLI::IsMember({"paper-sim"}));
  sasmc::ReproduceOptions o;
  std::string stepper = "rk4", mode = "sampled";
  rep->add_option("--json", o.json_path, "Write {case: {index: value}} to this JSON file");
  rep->add_option("--csv", o.csv_dir, "Write the time series of every case as CSV into this directory");
  rep->add_flag("--verify-convergence", o.verify_convergence,
                "Rerun every case at tenfold tighter tolerance (or half the step) and report the worst relative "
                "difference of the indices");
  rep->add_option("--mode", mode, "Loop: sampled (the paper's simulation) or continuous (controller inside the ODE)")
      ->capture_default_str();
  rep->add_option("--stepper", stepper, "Odeint stepper: rk4 (fixed), rkck54, dopri5, rkf78 (controlled)")
      ->capture_default_str();
  rep->add_option("--substeps", o.sim.integrator.substeps, "rk4 steps per sample interval")->capture_default_str();
  rep->add_option("--abs-tol", o.sim.integrator.abs_tol, "Absolute tolerance of controlled steppers")->capture_default_str();
  rep->add_option("--rel-tol", o.sim.integrator.rel_tol, "Relative tolerance of controlled steppers")->capture_default_str();
  rep->add_option("--max-steps", o.sim.integrator.max_steps_per_sample, "Step budget per sample interval")
      ->capture_default_str();
  rep->add_option("--dt", o.sim.dt, "Sample time dT [s]")->capture_default_str();
  rep->add_option("--delay", o.sim.delay, "Delay in samples")->capture_default_str();
  rep->add_option("--hf", o.design.h_f, "h_f used by the controllers (bound on ||f~||, (3))")->capture_default_str();
  rep->add_option("--payload", o.true_payload, "True payload m_p of the plant [kg]")->capture_default_str();
  rep->add_option("--mp-hat0", o.design.m_p_hat0, "Initial payload estimate [kg]")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    o.sim.integrator.stepper = sasmc::parse_stepper("--stepper", stepper);
    o.sim.mode = sasmc::parse_loop_mode("--mode", mode);
    if (rep->parsed()) return sasmc::reproduce_paper_sim(o, std::cout);
  } catch (const sasmc::InputError& e) {
    std::cerr << "sasmc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sasmc: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}
