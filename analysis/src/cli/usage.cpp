#include "usage.hpp"

#include <algorithm>
#include <cctype>

#include <CLI/CLI.hpp>

#include "sasmc/scenarios/key_path.hpp"

namespace sasmc::cli {

namespace {

// The option names of a command, with its option groups' (CLI11 keeps those as unnamed subcommands).
void option_names(const CLI::App* app, std::vector<std::string>& out) {
  for (const CLI::Option* o : app->get_options()) {
    for (const auto& l : o->get_lnames()) out.push_back("--" + l);
    for (const auto& s : o->get_snames()) out.push_back("-" + s);
  }
  for (const CLI::App* g : app->get_subcommands([](const CLI::App* a) { return a->get_name().empty(); }))
    option_names(g, out);
}

// " (did you mean ...?)" for the first unknown command or option on the command line, or "".
std::string suggestion(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  const std::vector<std::string> commands = command_names(app);
  const std::string first = argv[1];
  const CLI::App* cmd = nullptr;
  if (std::find(commands.begin(), commands.end(), first) != commands.end()) {
    cmd = app.get_subcommand(first);
  } else if (!first.empty() && first[0] != '-') {
    const std::string n = nearest(first, commands);
    return n.empty() ? "; the commands are: " + CLI::detail::join(commands, ", ") : " (did you mean " + n + "?)";
  }
  std::vector<std::string> known;
  option_names(&app, known);
  if (cmd) option_names(cmd, known);
  for (int i = cmd ? 2 : 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") break;
    if (a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9') || a[1] == '.') continue;  // values, negative numbers
    if (const auto eq = a.find('='); eq != std::string::npos) a.resize(eq);
    if (std::find(known.begin(), known.end(), a) != known.end()) continue;
    const std::string n = nearest(a, known);
    return "; unknown option " + a + (n.empty() ? std::string() : " (did you mean " + n + "?)");
  }
  return "";
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A positional as the usage line writes it (SWEEP), an option with its value (--db DB).
std::string shown(const CLI::Option* o) {
  if (o->get_lnames().empty()) return upper(o->get_name()) + (o->get_items_expected_max() > 1 ? "..." : "");
  const std::string n = o->get_lnames().front();
  return "--" + n + (o->get_expected_min() > 0 || o->get_type_size() > 0 ? " " + upper(n) : std::string());
}

// "sweep needs more arguments[typo]:", then "missing SWEEP: Sweep file (TOML), ..." for every
// required argument the command line of a command lacks, and the command's usage line; "" when no
// command lacks one.
std::string missing_arguments(const CLI::App& app, const std::string& typo) {
  for (const CLI::App* cmd : app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); })) {
    if (!cmd->parsed()) continue;
    std::string missing, usage = "sasmc " + cmd->get_name();
    for (const CLI::Option* o : cmd->get_options()) {
      if (!o->get_required()) continue;
      usage += " " + shown(o);
      if (o->count() == 0) missing += "\n  missing " + shown(o) + ": " + o->get_description();
    }
    if (missing.empty()) return "";
    return cmd->get_name() + " needs more arguments" + typo + ":" + missing + "\n  usage: " + usage + " [OPTIONS]";
  }
  return "";
}

}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);  // scenarios/key_path.hpp
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); }))
    names.push_back(c->get_name());
  return names;
}

std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const std::string typo = suggestion(app, argc, argv);
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
    if (std::string m = missing_arguments(app, typo); !m.empty()) return m;
  return e.what() + typo;
}

}  // namespace sasmc::cli
