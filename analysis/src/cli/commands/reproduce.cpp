// sasmc reproduce paper-sim | paper-experiment: the paper's cases and their claims (reproduce_cmd.hpp).
#include <iostream>
#include <map>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"
#include "sasmc/analysis/run/source_paths.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string which;
  ReproduceOptions o;
  std::map<std::string, std::string> texts;  // the named-choice conventions as given, by key
  std::string experiment_file = default_scenario_dir() + "/paper-experiment.toml";
  CLI::App* conventions = nullptr;
};
}  // namespace

Action setup_reproduce(CLI::App& rep) {
  auto p = std::make_shared<Options>();
  rep.add_option("case", p->which, "paper-sim (section 6-4) or paper-experiment (6-5, from a scenario file)")
      ->required()
      ->check(CLI::IsMember({"paper-sim", "paper-experiment"}));
  add_output_options(rep, p->o);
  rep.add_option("--scenario", p->experiment_file, "paper-experiment: the scenario file")->capture_default_str();
  auto* g = rep.add_option_group("paper-sim conventions", "Change one convention of 6-4 at a time (paper-sim only)");
  p->conventions = g;
  for (const Convention& c : reproduce_conventions()) {  // the Python reproduce()'s keywords too
    if (c.real) g->add_option(c.flag, c.real(p->o), c.help)->capture_default_str();
    else if (c.integer) g->add_option(c.flag, c.integer(p->o), c.help)->capture_default_str();
    else if (c.long_integer) g->add_option(c.flag, c.long_integer(p->o), c.help)->capture_default_str();
    else g->add_option(c.flag, p->texts[c.key] = c.get_text(p->o), c.help)->capture_default_str();
  }
  return [p] {
    for (const Convention& c : reproduce_conventions())
      if (c.set_text) c.set_text(p->o, p->texts.at(c.key));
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
