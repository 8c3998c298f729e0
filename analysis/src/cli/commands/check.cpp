// sasmc check SCENARIO: every theorem check on a scenario (check_cmd.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/check_cmd.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string file;
  CheckCommandOptions o;
  double k_prime = 0.0, k_double_prime = 0.0;
  CLI::Option *k_prime_given = nullptr, *k_double_prime_given = nullptr;
};
}  // namespace

Action setup_check(CLI::App& chk) {
  auto p = std::make_shared<Options>();
  CheckCommandOptions& o = p->o;
  chk.add_option("scenario", p->file, "Scenario file (TOML)")->required();
  chk.add_option("--mode", o.mode, "Loops to check: both, continuous (the theorems as stated) or sampled")->capture_default_str();
  chk.add_option("--controller", o.controllers, "Only these controllers (by name; repeatable)");
  chk.add_option("--json", o.json_path, "Write every verdict and margin to this JSON file");
  chk.add_flag("--all", o.show_all, "Also list the checks that do not fit a controller's law");
  p->k_prime_given = chk.add_option("--k-prime", p->k_prime, "State k' instead of computing it (tests the monitors)");
  p->k_double_prime_given = chk.add_option("--k-double-prime", p->k_double_prime, "State k'' instead of computing it");
  return [p] {
    if (p->k_prime_given->count() > 0) p->o.k_prime = p->k_prime;
    if (p->k_double_prime_given->count() > 0) p->o.k_double_prime = p->k_double_prime;
    return check_command(p->file, p->o, std::cout);
  };
}

}  // namespace sasmc::cli
