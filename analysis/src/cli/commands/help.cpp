// sasmc help [COMMAND]: the help of sasmc, or of one command.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "../usage.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

Action setup_help(CLI::App& hlp) {
  auto command = std::make_shared<std::string>();
  hlp.add_option("command", *command, "The command");
  CLI::App* app = hlp.get_parent();
  return [command, app] {
    if (command->empty()) {  // app->help() would print the selected command's (help's own)
      std::cout << app->get_formatter()->make_help(app, app->get_name(), CLI::AppFormatMode::Normal);
      return exit_ok;
    }
    const auto names = command_names(*app);
    if (std::find(names.begin(), names.end(), *command) == names.end()) {
      const std::string n = nearest(*command, names);
      throw InputError("help", "\"" + *command + "\"",
                       n.empty() ? "one of " + CLI::detail::join(names, ", ") : "a command (did you mean " + n + "?)");
    }
    std::cout << app->get_subcommand(*command)->help();
    return exit_ok;
  };
}

}  // namespace sasmc::cli
