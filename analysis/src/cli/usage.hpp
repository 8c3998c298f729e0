// What `sasmc` says about a command line it cannot parse (usage.cpp): the nearest valid command or
// option to a typo, and a missing argument named in words with its description and the command's
// usage line.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace sasmc::cli {

// The candidate nearest to word, if it is near enough to be a typo of it; else "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
// The names of the commands of app.
std::vector<std::string> command_names(const CLI::App& app);
// The message of a usage error (after "sasmc: error: ").
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv);

}  // namespace sasmc::cli
