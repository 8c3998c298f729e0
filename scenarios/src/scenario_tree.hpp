// Internal to scenarios/: the scenario parser's entry points on a TOML tree, and the schema it
// records while parsing (the keys it allows and reads, with their kinds and defaults). Used by
// key_path.cpp; not installed.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sasmc/scenarios/scenario.hpp"

namespace sasmc::detail {

enum class KeyKind { unknown, real, integer, vector, matrix, text, forbidden };

struct KeyInfo {
  KeyKind kind = KeyKind::unknown;  // unknown: allowed in its table, not read for this scenario
  std::vector<double> defaults;     // the value before the file's: 1 number, or 2 for a vector
  std::string why;                  // forbidden: why the key does not apply here (the parser's words)
};

// Parser key ("robot.payload", "controller[1].K_xi", "disturbance[0].sinusoids[2].frequency_hz") -> info.
using KeySchema = std::map<std::string, KeyInfo>;

// The TOML tree of a scenario's text; errors as parse_scenario's (TOML syntax).
toml::table read_scenario_tree(const std::string& text, const std::string& path);
// The tree parsed and validated as parse_scenario does; with `schema`, the keys are recorded there.
Scenario parse_scenario_tree(const toml::table& root, const std::string& path, KeySchema* schema = nullptr);

}  // namespace sasmc::detail
