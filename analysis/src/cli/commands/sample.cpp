// sasmc sample DB INDEX --out FILE: one sample of a store as a scenario file (sample_cmd.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/sweep/sample_cmd.hpp"

namespace sasmc::cli {

Action setup_sample(CLI::App& smp) {
  auto o = std::make_shared<SampleCommandOptions>();
  smp.add_option("db", o->db, "Results store")->required();
  smp.add_option("index", o->index, "Sample index")->required();
  smp.add_option("--out", o->out, "Scenario file to write (TOML)")->required();
  smp.add_flag("--force", o->force, "Replace --out if it exists");
  return [o] {
    write_sample(*o);
    std::cout << "sample " << o->index << " of " << o->db << " -> " << o->out << " (sasmc run " << o->out
              << " reproduces its rows)\n";
    return exit_ok;
  };
}

}  // namespace sasmc::cli
