// sasmc help [COMMAND | sweep-file]: the help of sasmc, of one command, or the keys of a sweep file.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "../usage.hpp"
#include "sasmc/analysis/sweep/sweep_schema.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::cli {

Action setup_help(CLI::App& hlp) {
  auto command = std::make_shared<std::string>();
  hlp.add_option("command", *command, "A command, or sweep-file: the keys of a sweep file with their types and defaults");
  CLI::App* app = hlp.get_parent();
  return [command, app] {
    if (command->empty()) {  // app->help() would print the selected command's (help's own)
      std::cout << app->get_formatter()->make_help(app, app->get_name(), CLI::AppFormatMode::Normal);
      return exit_ok;
    }
    if (*command == "sweep-file") {
      std::cout << sweep_file_help();
      return exit_ok;
    }
    auto names = command_names(*app);
    if (std::find(names.begin(), names.end(), *command) == names.end()) {
      names.push_back("sweep-file");
      const std::string n = nearest(*command, names);
      throw InputError("help", "\"" + *command + "\"",
                       n.empty() ? "one of " + CLI::detail::join(names, ", ") : "a command (did you mean " + n + "?)");
    }
    std::cout << app->get_subcommand(*command)->help();
    return exit_ok;
  };
}

}  // namespace sasmc::cli
