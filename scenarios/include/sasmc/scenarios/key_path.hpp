// Key paths: any scalar of a scenario file named the way the file spells it, so that a sweep can
// set it:
//
//   simulation.dt                                a key of a table
//   actuator.delay                               an integer key (takes integer values only)
//   friction.F_c[1]                              one element of a 2-array (per joint)
//   disturbance[0].sinusoids[0].frequency_hz     keys of arrays of tables, by index
//   controller."SASMC II".phi                    a controller by its name (quoted if it has spaces)
//   controller.*.K_xi[0]                         every controller that has the key
//   controller[2].phi                            a controller by its index
//
// A value set at a path goes through the scenario parser itself, so it is validated exactly as the
// same value written in the file would be. A key the file does not give is added (a table too); an
// element of an array the file does not give starts from the parser's default for that array (for
// a controller, its preset's value). Arrays of tables are never created: their index must exist.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <memory>
#include <string>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {

// A key path resolved against one scenario: the parser keys it sets (several for controller.*).
struct KeyTarget {
  std::string path;               // as written, e.g. controller.*.K_xi[0]
  std::vector<std::string> keys;  // parser keys, e.g. controller[0].K_xi, controller[3].K_xi
  int element = -1;               // >= 0: the element [i] of an array key
  bool integer = false;           // the key takes integers only
};

// A value at a key path the scenario parser refused; `target` is the index of the target whose key
// the message is about (npos: another key of the scenario, e.g. T_f when dt does not divide it).
class KeyValueError : public InputError {
 public:
  KeyValueError(const InputError& e, std::size_t target) : InputError(e), target_(target) {}
  std::size_t target() const noexcept { return target_; }

 private:
  std::size_t target_;
};

// Levenshtein distance of two strings (the nearest key paths; the command line's "did you mean").
std::size_t edit_distance(const std::string& a, const std::string& b);

class ScenarioTree {
 public:
  // The scenario's text, parsed as parse_scenario() does (same errors). With `controllers`, only the
  // controllers of those names are kept (a sweep's; the others would be parsed for every sample).
  ScenarioTree(const std::string& text, const std::string& path, const std::vector<std::string>& controllers = {});
  ~ScenarioTree();
  ScenarioTree(const ScenarioTree&) = delete;
  ScenarioTree& operator=(const ScenarioTree&) = delete;

  // Resolves `path`; throws std::invalid_argument saying why (syntax, an unknown key with the
  // nearest valid paths, an array without [i], an index out of range, a key that is not a number).
  KeyTarget resolve(const std::string& path) const;

  // The scenario with values[j] set at targets[j], parsed and validated; throws KeyValueError with
  // the parser's message (its field without the file prefix) when the parser refuses it.
  Scenario with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values) const;

  // The scenario file with values[j] set at targets[j] and `appended` (TOML text) after it, as TOML
  // text that parses to what with() returns (checked; the same KeyValueError otherwise). Comments and
  // layout of the base are not kept.
  // `integers` sets integer keys exactly (parser keys, e.g. simulation.seed), after the targets.
  std::string text_with(const std::vector<const KeyTarget*>& targets, const std::vector<double>& values,
                        const std::vector<std::pair<std::string, std::int64_t>>& integers = {},
                        const std::string& appended = {}) const;

  // Every numeric key path of this scenario, as a sweep file spells it (for messages and docs).
  std::vector<std::string> paths() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sasmc
