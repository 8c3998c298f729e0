// sasmc reproduce paper-sim | paper-experiment and sasmc run FILE (the commands over reproduce.hpp).
#pragma once

#include <iosfwd>
#include <string>

#include "sasmc/analysis/reproduce.hpp"

namespace sasmc {

// Each returns the exit code (0 ok, 1 a claim or check failed) and prints to out.
int reproduce_paper_sim(const ReproduceOptions& o, std::ostream& out);
int reproduce_paper_experiment(const std::string& scenario_path, const OutputOptions& o, std::ostream& out);
int run_scenario_file(const std::string& path, const OutputOptions& o, std::ostream& out);

}  // namespace sasmc
