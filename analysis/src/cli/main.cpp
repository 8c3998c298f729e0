// The `sasmc` command: the top layer (DESIGN.md). The commands come from the table (command.hpp,
// commands.cpp); here the app is built from it, the command line parsed, and every error mapped to
// its exit code (command.hpp: 0 ok, 1 a claim or check failed, 2 usage or input error, 3 internal
// error, 130 interrupted).
#include <exception>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "usage.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/mutation.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"

#ifndef SASMC_VERSION
#define SASMC_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace sasmc::cli;
  CLI::App app{"sasmc: Monte Carlo robustness analysis and verification of the controllers of\n"
               "Yao & Tomizuka (1996), Smooth Robust Adaptive Sliding Mode Control of Manipulators\n"
               "With Guaranteed Transient Performance"};
  app.set_version_flag("--version", std::string("sasmc ") + SASMC_VERSION +
                                         (sasmc::mutation::build ? " (MUTATION BUILD: seeded faults, not for use)" : "") +
                                         "\nmath path: " + sasmc::math_path_description());
  app.require_subcommand(1);
  // Every command is listed; only the one the command line names (and, for `help`, the command it
  // asks about) declares its options: start-up does not build fifteen option sets it never reads.
  std::vector<std::string> named;
  for (int i = 1; i < argc && named.size() < 2; ++i)
    if (argv[i][0] != '-') named.emplace_back(argv[i]);
  auto wanted = [&](const std::string& name) {
    return (!named.empty() && named[0] == name) || (named.size() == 2 && named[0] == "help" && named[1] == name);
  };
  std::vector<std::pair<CLI::App*, Action>> actions;
  for (const Command& c : commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    if (wanted(c.name)) actions.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << "sasmc: error: " << usage_error(app, e, argc, argv) << "\n"
              << "Run 'sasmc help' or 'sasmc help COMMAND' for the options.\n";
    return exit_bad_input;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
    throw std::logic_error("no command parsed");
  } catch (const sasmc::InputError& e) {
    std::cerr << "sasmc: error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "sasmc: internal error: " << e.what() << "\n";
    return exit_internal;
  }
}
