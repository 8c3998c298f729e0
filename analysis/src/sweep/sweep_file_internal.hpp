// Internal to analysis/src/sweep/: what the files of the sweep-file reader share.
//   sweep_file.cpp        the number readers, reading the file, the limits, the failure performance, the hash
//   sweep_parse.cpp       parse_sweep: the [sweep] table, [limits], [[failure]]
//   sweep_parameters.cpp  the [[parameter]] tables
//   sweep_design.cpp      the design (random, Latin hypercube, Sobol, grid) and its points' values
//   sweep_setup.cpp       a sample's scenario, its set-ups for both robot models, its scenario file
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include <toml++/toml.h>

#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/toml_read.hpp"

namespace sasmc::sweep_file {

// Errors located in the sweep file: "PATH:LINE: KEY = VALUE: expected WHAT".
struct Located {
  const std::string& path;
  InputError error(int line, const std::string& key, const std::string& value, const std::string& expected) const {
    return toml_read::located(path, line, key, value, expected);
  }
};

// -- TOML helpers: the TOML readers' (sasmc/scenarios/toml_read.hpp) in the sweep file's forms ---------

using toml_read::line_of;
// A value for a message: strings in quotes, reals with 17 digits, "(a table)", "(an array)".
inline std::string show(const toml::node& n) { return toml_read::show(n, toml_read::Shown::brief); }
// A table whose keys are checked against the allowed set (`where`: the keys' prefix, "sweep."): the
// first unknown key by name, as "(unknown key)", expected "one of " the allowed keys.
inline void check_keys(const Located& L, const toml::table& t, const std::string& where, const std::set<std::string>& allowed) {
  toml_read::check_keys(L.path, t, where, allowed, {toml_read::Pick::first_name, std::nullopt, "one of "});
}
// A number (integer or real) as a double, else the error "a number" (sweep_file.cpp).
double number(const Located& L, const toml::node& n, const std::string& key);
std::optional<double> opt_number(const Located& L, const toml::table& t, const std::string& where, const char* k);

// Sweep files and their base scenarios are text of a few kB.
inline constexpr std::uintmax_t kMaxScenarioBytes = 16u << 20;

// -- the tables, in the order parse_sweep reads them (sweep_parse.cpp unless noted) -------------------
// The order is that of the checks: of two errors in a file, the one reported is the first in it.

// The [sweep] table and its header's line.
struct SweepTable {
  const toml::table& t;
  int line;
};

// The TOML tree: the text checked for what toml++ mishandles, parsed ("TOML syntax"), its top-level
// keys ([sweep], [[parameter]], [[failure]], [limits]) and those of [sweep] checked.
toml::table read_tree(const Located& L, const std::string& text);
SweepTable sweep_table(const Located& L, const toml::table& root);
// sweep.name
void parse_name(const Located& L, const SweepTable& sw, Sweep& s);
// sweep.base: the scenario file (or the store's copy), parsed, and the SCARA's reference table.
void parse_base(const Located& L, const SweepTable& sw, const StoredBase& stored, Sweep& s);
// sweep.design, sweep.seed
void parse_design(const Located& L, const SweepTable& sw, Sweep& s);
void parse_seed(const Located& L, const SweepTable& sw, Sweep& s);
// sweep.controllers (default: every controller of the base), sweep.checks
void parse_controllers(const Located& L, const SweepTable& sw, Sweep& s);
void parse_checks(const Located& L, const SweepTable& sw, Sweep& s);
// [limits]: index = limit.
void parse_limits(const Located& L, const toml::table& root, Sweep& s);
// [[parameter]]: name, distribution, value, low, high, mean, sd, values, same_as; then the ties
// (sweep_parameters.cpp).
void parse_parameters(const Located& L, const toml::table& root, Sweep& s);
// sweep.samples: given, or the grid's size.
void parse_samples(const Located& L, const SweepTable& sw, Sweep& s);
// sweep.failure, the [limits] as failure conditions, then [[failure]]: index, above, status, check,
// parameter, controller.
void parse_failures(const Located& L, const SweepTable& sw, const toml::table& root, Sweep& s);

}  // namespace sasmc::sweep_file
