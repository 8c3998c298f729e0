// sasmc reproduce paper-sim | paper-experiment: the paper's cases and their claims (reproduce_cmd.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/reproduce_cmd.hpp"
#include "sasmc/analysis/source_paths.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string which;
  ReproduceOptions o;
  std::string stepper = "rk4", mode = "sampled";
  std::string experiment_file = default_scenario_dir() + "/paper-experiment.toml";
  CLI::App* conventions = nullptr;
};
}  // namespace

Action setup_reproduce(CLI::App& rep) {
  auto p = std::make_shared<Options>();
  auto& o = p->o;
  rep.add_option("case", p->which, "paper-sim (section 6-4) or paper-experiment (6-5, from a scenario file)")
      ->required()
      ->check(CLI::IsMember({"paper-sim", "paper-experiment"}));
  add_output_options(rep, o);
  rep.add_option("--scenario", p->experiment_file, "paper-experiment: the scenario file")->capture_default_str();
  auto* g = rep.add_option_group("paper-sim conventions", "Change one convention of 6-4 at a time (paper-sim only)");
  p->conventions = g;
  g->add_option("--mode", p->mode, "Loop: sampled (the paper's simulation) or continuous (controller inside the ODE)")
      ->capture_default_str();
  g->add_option("--stepper", p->stepper, "Odeint stepper: rk4 (fixed), rkck54, dopri5, rkf78 (controlled)")
      ->capture_default_str();
  g->add_option("--substeps", o.sim.integrator.substeps, "rk4 steps per sample interval")->capture_default_str();
  g->add_option("--abs-tol", o.sim.integrator.abs_tol, "Absolute tolerance of controlled steppers")->capture_default_str();
  g->add_option("--rel-tol", o.sim.integrator.rel_tol, "Relative tolerance of controlled steppers")->capture_default_str();
  g->add_option("--max-steps", o.sim.integrator.max_steps_per_sample, "Step budget per sample interval")
      ->capture_default_str();
  g->add_option("--dt", o.sim.dt, "Sample time dT [s]")->capture_default_str();
  g->add_option("--delay", o.sim.delay, "Delay in samples")->capture_default_str();
  g->add_option("--hf", o.design.h_f, "h_f used by the controllers (bound on ||f~||, (3))")->capture_default_str();
  g->add_option("--payload", o.true_payload, "True payload m_p of the plant [kg]")->capture_default_str();
  g->add_option("--mp-hat0", o.design.m_p_hat0, "Initial payload estimate [kg]")->capture_default_str();
  return [p] {
    p->o.sim.integrator.stepper = parse_stepper("--stepper", p->stepper);
    p->o.sim.mode = parse_loop_mode("--mode", p->mode);
    if (p->which == "paper-experiment") {
      if (p->conventions->count_all() > 0)
        throw InputError("reproduce paper-experiment", "a paper-sim convention option",
                         "no --mode/--stepper/--dt/... (edit the scenario file instead)");
      return reproduce_paper_experiment(p->experiment_file, p->o, std::cout);
    }
    return reproduce_paper_sim(p->o, std::cout);
  };
}

}  // namespace sasmc::cli
