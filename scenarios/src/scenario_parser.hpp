// The scenario file parser's class (scenarios/README.md documents every key), shared by the files
// that define its parts: scenario_toml.cpp (the tables, the entry points) and scenario_controllers.cpp
// (the [[controller]] tables). toml++ parses the text; the parser walks the tables in a fixed order,
// checks every key for type and range, and fills the Scenario. Nothing is skipped: an unknown table or
// key, a key that the chosen kind does not use, a missing required key and every out-of-range value is
// an InputError whose message is
//   FILE:LINE: KEY = VALUE: expected WHAT
// with KEY the dotted path (controller[2].K_xi, disturbance[0].rho) and LINE that of the key, or of
// its table header when the key is missing. The core's own validate() functions run last, as a
// backstop; their errors are rethrown with the same prefix. Private to scenarios/.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sasmc/core/names.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "sasmc/scenarios/toml_read.hpp"
#include "scenario_tree.hpp"
#include "toml_text.hpp"

namespace sasmc::scenario_parser {

// An InputError whose message is not of the "field = value: expected ..." form: TOML syntax
// errors and unreadable files. The base object carries an equivalent field/value/expected.
class ScenarioFileError : public InputError {
 public:
  ScenarioFileError(const std::string& field, const std::string& value, const std::string& expected,
                    std::string message)
      : InputError(field, value, expected), message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

// ---------------------------------------------------------------------------------------------
// Formatting values for messages: as written where TOML keeps it (strings quoted, integers as
// integers, reals in their shortest round-trip form with a ".0" when integral), through the TOML
// readers' helpers (sasmc/scenarios/toml_read.hpp).

using toml_read::line_of;
using toml_read::quote;

inline std::string fmt_real(double v) { return toml_read::format_real(v); }
inline std::string fmt(const toml::node& n) { return toml_read::show(n, toml_read::Shown::as_written); }

inline std::string quoted_list(const std::vector<std::string_view>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += (i + 1 == items.size()) ? " or " : ", ";
    s += quote(items[i]);
  }
  return s;
}

inline std::string with_unit(std::string s, std::string_view unit) {
  if (!unit.empty()) s += " [" + std::string(unit) + "]";
  return s;
}

// ---------------------------------------------------------------------------------------------
// A table of the file (possibly absent: t == nullptr) with its dotted key and header line.
struct Table {
  const toml::table* t = nullptr;
  std::string key;     // "robot", "controller[1]", "disturbance[0].sinusoids[2]"
  std::string header;  // for messages: "[robot]", "[[controller]]"
  int line = 1;

  bool present() const noexcept { return t != nullptr; }
  const toml::node* get(std::string_view k) const { return t ? t->get(k) : nullptr; }
  bool has(std::string_view k) const { return get(k) != nullptr; }
  std::string sub(std::string_view k) const { return key + "." + std::string(k); }
};

enum class Bound { finite, positive, nonnegative };

inline std::string expect_real(Bound b, std::string_view unit) {
  switch (b) {
    case Bound::finite: return with_unit("a finite number", unit);
    case Bound::positive: return with_unit("a finite number > 0", unit);
    case Bound::nonnegative: return with_unit("a finite number >= 0", unit);
  }
  return "a number";
}

inline bool in_bound(double v, Bound b) {
  if (!std::isfinite(v)) return false;
  switch (b) {
    case Bound::finite: return true;
    case Bound::positive: return v > 0.0;
    case Bound::nonnegative: return v >= 0.0;
  }
  return false;
}

using toml_read::as_number;

constexpr std::string_view table_names[] = {"scenario",      "robot",         "payload_step",     "design",
                                            "trajectory",    "initial",       "simulation",       "integrator",
                                            "friction",      "disturbance",   "flexible_mode",    "joint_elasticity",
                                            "sensor",        "actuator",      "controller"};

inline const char* robust_name(RobustKind k) {
  switch (k) {
    case RobustKind::none: return "none";
    case RobustKind::ideal: return "ideal";
    case RobustKind::smoothing1: return "smoothing1";
    case RobustKind::smoothing2: return "smoothing2";
  }
  return "?";
}

inline const char* adaptation_name(AdaptationKind k) {
  switch (k) {
    case AdaptationKind::none: return "none";
    case AdaptationKind::gradient: return "gradient";
    case AdaptationKind::projection: return "projection";
    case AdaptationKind::continuous_modification: return "continuous_modification";
  }
  return "?";
}

using detail::AsciiProblem;
using detail::non_ascii_outside_strings;

class Parser {
 public:
  explicit Parser(std::string path) : path_(std::move(path)) {}

  static toml::table read(const std::string& text, const std::string& path_) {
    toml::table root;
    if (const AsciiProblem bad = non_ascii_outside_strings(text); bad.line > 0) {
      const std::string where = path_ + ":" + std::to_string(bad.line) + ": TOML syntax";
      const std::string desc = bad.what;
      throw ScenarioFileError(where, "(invalid)", "valid TOML: " + desc, where + ": " + desc);
    }
    try {
      root = toml::parse(std::string_view(text), std::string_view(path_));
    } catch (const toml::parse_error& e) {
      const int line = line_of(e);
      const std::string where = path_ + ":" + std::to_string(line) + ": TOML syntax";
      const std::string desc(e.description());
      throw ScenarioFileError(where, "(invalid)", "valid TOML: " + desc, where + ": " + desc);
    }
    return root;
  }

  Scenario parse(const std::string& text) { return parse(read(text, path_)); }

  // The tree of a scenario file (read()), parsed and validated. With `schema`, every key the parser
  // reads or allows is recorded there with its kind and the value it had before the file's (the
  // default), whether or not the file gives it (scenarios/key_path.hpp).
  Scenario parse(const toml::table& root, detail::KeySchema* schema = nullptr) {
    schema_ = schema;
    Scenario s;
    s.path = path_;
    check_root(root);
    parse_scenario_table(root, s);
    parse_robot(root, s);
    parse_design(root, s);
    parse_payload_step(root, s);
    parse_trajectory(root, s);
    parse_initial(root, s);
    parse_simulation(root, s);
    parse_integrator(root, s);
    parse_friction(root, s);
    parse_disturbances(root, s);
    parse_flexible_mode(root, s);
    parse_joint_elasticity(root, s);
    parse_sensor(root, s);
    parse_actuator(root, s);
    parse_controllers(root, s);
    backstop(s);
    return s;
  }

 private:
  std::string path_;
  detail::KeySchema* schema_ = nullptr;

  void note(const Table& t, std::string_view k, detail::KeyKind kind, std::vector<double> def = {}) const {
    if (!schema_) return;
    auto& e = (*schema_)[t.sub(k)];
    if (e.kind == detail::KeyKind::forbidden) return;  // forbid() came first: the key does not apply
    e.kind = kind;
    e.defaults = std::move(def);
  }
  std::map<std::string, int> lines_;  // dotted key (or table key) -> line, for rethrown core errors

  std::string loc(int line) const { return path_ + ":" + std::to_string(line) + ": "; }

  [[noreturn]] void fail(int line, const std::string& key, const std::string& value, const std::string& expected) const {
    throw InputError(loc(line) + key, value, expected);
  }

  [[noreturn]] void missing(const Table& t, std::string_view k, const std::string& expected) const {
    fail(t.line, t.sub(k), "(missing)", expected + " (required in " + t.header + ")");
  }

  // Rethrow a core InputError ("field = value: expected what") under our key and line.
  [[noreturn]] void rethrow(const InputError& e, int line, const std::string& key, const std::string& context = {}) const {
    const std::string what = e.what();
    const std::string& f = e.field();
    std::string value = "?", expected = what;
    if (what.compare(0, f.size(), f) == 0 && what.compare(f.size(), 3, " = ") == 0) {
      const std::string rest = what.substr(f.size() + 3);
      const auto pos = rest.find(": expected ");
      if (pos != std::string::npos) {
        value = rest.substr(0, pos);
        expected = rest.substr(pos + 11);
      }
    }
    fail(line, key, value, expected + context);
  }

  // Line of a dotted key recorded while parsing: the key itself, else (for an indexed or
  // nested key) its parent, else 1.
  int line_for(std::string key) const {
    while (!key.empty()) {
      if (const auto it = lines_.find(key); it != lines_.end()) return it->second;
      const auto cut = key.find_last_of(".[");
      if (cut == std::string::npos) break;
      key.erase(cut);
    }
    return 1;
  }

  void record(const std::string& key, const toml::node& n) { lines_[key] = line_of(n); }

  // -- tables ---------------------------------------------------------------------------------

  // GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
  // inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
  void check_root(const toml::table& root) const {
    if (const auto worst = toml_read::unknown_key(root, table_names, toml_read::Pick::first_line)) {
      std::string allowed;
      for (const auto& n : table_names) {
        if (!allowed.empty()) allowed += ", ";
        allowed += (n == "disturbance" || n == "controller") ? "[[" + std::string(n) + "]]" : "[" + std::string(n) + "]";
      }
      fail(line_of(*worst.node), std::string(worst.key), fmt(*worst.node), "one of the tables " + allowed);
    }
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

  Table table(const toml::table& root, std::string_view k) {
    Table t;
    t.key = std::string(k);
    t.header = "[" + t.key + "]";
    const toml::node* n = root.get(k);
    if (!n) return t;
    if (!n->is_table()) fail(line_of(*n), t.key, fmt(*n), "a table " + t.header);
    t.t = n->as_table();
    t.line = line_of(*n);
    record(t.key, *n);
    return t;
  }

  std::vector<Table> array_of_tables(const toml::table& root, std::string_view k) {
    std::vector<Table> out;
    const toml::node* n = root.get(k);
    if (!n) return out;
    const std::string header = "[[" + std::string(k) + "]]";
    const auto* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables()) {
      if (arr && arr->empty()) return out;
      fail(line_of(*n), std::string(k), fmt(*n), "an array of tables " + header + " (one table per entry)");
    }
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& e = *arr->get(i);
      Table t;
      t.t = e.as_table();
      t.key = std::string(k) + "[" + std::to_string(i) + "]";
      t.header = header;
      t.line = line_of(e);
      record(t.key, e);
      out.push_back(t);
    }
    return out;
  }

  // Unknown keys: the first one in the file is the error.
  void check_keys(const Table& t, std::initializer_list<std::string_view> allowed, const std::string& what = {}) const {
    if (schema_)
      for (const auto k : allowed) schema_->emplace(t.sub(k), detail::KeyInfo{});
    if (!t.t) return;
    toml_read::check_keys(path_, *t.t, t.key + ".", allowed,
                          {toml_read::Pick::first_line, toml_read::Shown::as_written,
                           "one of the keys of " + (what.empty() ? t.header : what) + ": "});
  }

  // A key that is valid in the table but not used by the kind chosen: an error, never ignored.
  void forbid(const Table& t, std::string_view k, const std::string& why) const {
    if (schema_) {
      auto& e = (*schema_)[t.sub(k)];
      e.kind = detail::KeyKind::forbidden;
      e.why = why;
    }
    if (const toml::node* n = t.get(k)) fail(line_of(*n), t.sub(k), fmt(*n), why);
  }

  // -- scalar keys ----------------------------------------------------------------------------

  bool real(const Table& t, std::string_view k, double& out, Bound b, std::string_view unit = {}) {
    note(t, k, detail::KeyKind::real, {out});
    const toml::node* n = t.get(k);
    if (!n) return false;
    const auto v = as_number(*n);
    if (!v || !in_bound(*v, b)) fail(line_of(*n), t.sub(k), fmt(*n), expect_real(b, unit));
    record(t.sub(k), *n);
    out = *v;
    return true;
  }

  void required_real(const Table& t, std::string_view k, double& out, Bound b, std::string_view unit = {}) {
    if (!real(t, k, out, b, unit)) missing(t, k, expect_real(b, unit));
  }

  bool integer(const Table& t, std::string_view k, std::int64_t& out, std::int64_t lo, std::int64_t hi,
               const std::string& expected) {
    note(t, k, detail::KeyKind::integer, {static_cast<double>(out)});
    const toml::node* n = t.get(k);
    if (!n) return false;
    const auto* i = n->as_integer();
    if (!i || i->get() < lo || i->get() > hi) fail(line_of(*n), t.sub(k), fmt(*n), expected);
    record(t.sub(k), *n);
    out = i->get();
    return true;
  }

  bool string(const Table& t, std::string_view k, std::string& out, bool non_empty = false) {
    note(t, k, detail::KeyKind::text);
    const toml::node* n = t.get(k);
    if (!n) return false;
    const auto* s = n->as_string();
    if (!s || (non_empty && s->get().empty()))
      fail(line_of(*n), t.sub(k), fmt(*n), non_empty ? "a non-empty string" : "a string");
    record(t.sub(k), *n);
    out = s->get();
    return true;
  }

  // A name (of the scenario, a controller): a non-empty string without control characters, because
  // names are shown in reports, figure scripts and file names (core/names.hpp).
  bool name(const Table& t, std::string_view k, std::string& out) {
    if (!string(t, k, out, true)) return false;
    if (const auto at = control_char_at(out); at != std::string_view::npos)
      fail(line_of(*t.get(k)), t.sub(k), "\"" + show_escaped(out) + "\"",
           "a name without control characters (character " + std::to_string(at + 1) + " is one)");
    return true;
  }

  // One of the listed strings; returns its index, or -1 when absent.
  int choice(const Table& t, std::string_view k, const std::vector<std::string_view>& choices) {
    note(t, k, detail::KeyKind::text);
    const toml::node* n = t.get(k);
    if (!n) return -1;
    const auto* s = n->as_string();
    const std::string expected = "one of " + quoted_list(choices);
    if (!s) fail(line_of(*n), t.sub(k), fmt(*n), expected);
    for (std::size_t i = 0; i < choices.size(); ++i)
      if (s->get() == choices[i]) {
        record(t.sub(k), *n);
        return static_cast<int>(i);
      }
    fail(line_of(*n), t.sub(k), fmt(*n), expected);
  }

  // An array of exactly two numbers, each within the bound.
  bool vec2(const Table& t, std::string_view k, Vec<2>& out, Bound b, std::string_view unit = {}) {
    note(t, k, detail::KeyKind::vector, {out[0], out[1]});
    const toml::node* n = t.get(k);
    if (!n) return false;
    const auto* arr = n->as_array();
    std::string shape = "an array of 2 numbers";
    if (b == Bound::positive) shape += ", each > 0";
    if (b == Bound::nonnegative) shape += ", each >= 0";
    shape = with_unit(shape, unit);
    if (!arr || arr->size() != 2) fail(line_of(*n), t.sub(k), fmt(*n), shape);
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& e = *arr->get(i);
      const auto v = as_number(e);
      if (!v) fail(line_of(e), t.sub(k), fmt(*n), shape);
      if (!in_bound(*v, b)) fail(line_of(e), t.sub(k) + "[" + std::to_string(i) + "]", fmt(e), expect_real(b, unit));
      out[static_cast<Eigen::Index>(i)] = *v;
    }
    record(t.sub(k), *n);
    return true;
  }

  void required_vec2(const Table& t, std::string_view k, Vec<2>& out, Bound b, std::string_view unit = {}) {
    if (!vec2(t, k, out, b, unit)) {
      std::string shape = "an array of 2 numbers";
      if (b == Bound::positive) shape += ", each > 0";
      if (b == Bound::nonnegative) shape += ", each >= 0";
      missing(t, k, with_unit(shape, unit));
    }
  }

  // [a, b] (diagonal) or [[a, b], [c, d]] (full), symmetric positive definite.
  bool spd2(const Table& t, std::string_view k, Mat<2, 2>& out) {
    // The default as its diagonal [a, b] when `out` is diagonal (an element [i] of K_xi is then settable).
    if (out(0, 1) == 0.0 && out(1, 0) == 0.0) note(t, k, detail::KeyKind::vector, {out(0, 0), out(1, 1)});
    else note(t, k, detail::KeyKind::matrix);
    const toml::node* n = t.get(k);
    if (!n) return false;
    const std::string shape = "[a, b] (the diagonal) or [[a, b], [c, d]] (the full matrix), symmetric positive definite";
    const auto* arr = n->as_array();
    if (!arr || arr->size() != 2) fail(line_of(*n), t.sub(k), fmt(*n), shape);
    Mat<2, 2> m = Mat<2, 2>::Zero();
    if (as_number(*arr->get(0)) && as_number(*arr->get(1))) {
      m(0, 0) = *as_number(*arr->get(0));
      m(1, 1) = *as_number(*arr->get(1));
    } else {
      for (Eigen::Index r = 0; r < 2; ++r) {
        const auto* row = arr->get(static_cast<std::size_t>(r))->as_array();
        if (!row || row->size() != 2) fail(line_of(*n), t.sub(k), fmt(*n), shape);
        for (Eigen::Index c = 0; c < 2; ++c) {
          const auto v = as_number(*row->get(static_cast<std::size_t>(c)));
          if (!v) fail(line_of(*n), t.sub(k), fmt(*n), shape);
          m(r, c) = *v;
        }
      }
    }
    try {
      require_spd(t.sub(k), m);
    } catch (const InputError& e) {
      rethrow(e, line_of(*n), t.sub(k));
    }
    record(t.sub(k), *n);
    out = m;
    return true;
  }

  // -- the tables -----------------------------------------------------------------------------

  void parse_scenario_table(const toml::table& root, Scenario& s);

  void parse_robot(const toml::table& root, Scenario& s);

  void parse_design(const toml::table& root, Scenario& s);

  void parse_payload_step(const toml::table& root, Scenario& s);

  void parse_trajectory(const toml::table& root, Scenario& s);

  void parse_initial(const toml::table& root, Scenario& s);

  void parse_simulation(const toml::table& root, Scenario& s);

  void parse_integrator(const toml::table& root, Scenario& s);

  void parse_friction(const toml::table& root, Scenario& s);

  void parse_disturbances(const toml::table& root, Scenario& s);

  void parse_sinusoids(const Table& t, Disturbance<2>& d, const std::string& what);

  void parse_flexible_mode(const toml::table& root, Scenario& s);

  void parse_joint_elasticity(const toml::table& root, Scenario& s);

  void parse_sensor(const toml::table& root, Scenario& s);

  void parse_actuator(const toml::table& root, Scenario& s);

  // -- controllers ----------------------------------------------------------------------------

  void parse_controllers(const toml::table& root, Scenario& s);

  ControllerSpec parse_controller(const Table& t, const Scenario& s, const std::string& presets);

  // The keys of a [[controller]] table after its preset: the law's kinds, then the gains they use.
  template <typename Model>
  void apply_overrides(const Table& t, const Scenario& s, ControllerSpec& c, ControllerParams<Model>& p);

  // A core error about a controller, rethrown under the key of the file that sets the value.
  [[noreturn]] void map_controller_error(const InputError& e, const Table& t, const ControllerSpec& c) const;

  // -- the core's checks, last ----------------------------------------------------------------

  void backstop(const Scenario& s) const;
};

}  // namespace sasmc::scenario_parser
