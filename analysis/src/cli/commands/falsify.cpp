// sasmc falsify SCENARIO --check NAME: the smallest margin of one check (falsify_cmd.hpp).
#include <cstdint>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/falsify_cmd.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string file;
  FalsifyCommandOptions o;
  std::vector<double> payload_range;
};
}  // namespace

Action setup_falsify(CLI::App& fal) {
  auto p = std::make_shared<Options>();
  FalsifyCommandOptions& fo = p->o;
  fal.add_option("scenario", p->file, "Scenario file (TOML)")->required();
  fal.add_option("--check", fo.search.check, "The check to falsify (see sasmc check --all)")->required();
  fal.add_option("--controller", fo.search.controller, "The controller (required when the scenario has several)");
  fal.add_option("--mode", fo.mode, "Loop: continuous (the theorems as stated) or sampled")->capture_default_str();
  fal.add_option("--evals", fo.search.evaluations, "Simulations for the optimizer, and again for random sampling")
      ->capture_default_str();
  fal.add_option("--seed", fo.search.seed, "Seed of the optimizer and of the random sampling")->capture_default_str();
  fal.add_option("--algorithm", fo.search.algorithm, "crs2 (NLopt GN_CRS2_LM), direct (GN_DIRECT_L) or sbplx (LN_SBPLX)")
      ->capture_default_str();
  fal.add_option("--payload-range", p->payload_range, "True payload range lo,hi [kg] (default 0,6)")->delimiter(',')->expected(2);
  fal.add_option("--e0-max", fo.search.e0_max, "Largest |e_i(0)| [rad]")->capture_default_str();
  fal.add_option("--e0-dot-max", fo.search.e0_dot_max, "Largest |e_dot_i(0)| [rad/s]")->capture_default_str();
  fal.add_option("--disturbance-scale", fo.search.disturbance_scale, "rho: |f~| <= rho h_f (1 keeps assumption (3))")
      ->capture_default_str();
  fal.add_flag("--no-random", [s = &fo.search](std::int64_t) { s->random_baseline = false; }, "Skip the random-sampling baseline");
  fal.add_option("--objective", fo.search.objective, "What to minimise: margin, or tightness (maximise observed/bound)")
      ->capture_default_str();
  fal.add_flag("--count-outside", fo.count_outside,
               "Count every simulation, also where the check does not apply (default in the sampled loop)");
  fal.add_option("--out", fo.out_path, "Worst-case scenario file to write (default falsify-CHECK.toml)");
  fal.add_option("--json", fo.json_path, "Write the search results to this JSON file");
  return [p] {
    if (p->payload_range.size() == 2) {
      p->o.search.payload_lo = p->payload_range[0];
      p->o.search.payload_hi = p->payload_range[1];
    }
    return falsify_command(p->file, p->o, std::cout);
  };
}

}  // namespace sasmc::cli
