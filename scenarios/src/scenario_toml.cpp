// The scenario file parser (scenarios/README.md documents every key). toml++ parses the text;
// this file walks the tables in a fixed order, checks every key for type and range, and fills
// the Scenario. Nothing is skipped: an unknown table or key, a key that the chosen kind does not
// use, a missing required key and every out-of-range value is an InputError whose message is
//   FILE:LINE: KEY = VALUE: expected WHAT
// with KEY the dotted path (controller[2].K_xi, disturbance[0].rho) and LINE that of the key,
// or of its table header when the key is missing. The core's own validate() functions run last,
// as a backstop; their errors are rethrown with the same prefix.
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

#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "scenario_tree.hpp"
#include "toml_text.hpp"

namespace sasmc {
namespace {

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
// integers, reals in their shortest round-trip form with a ".0" when integral).

std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char hex[] = "0123456789ABCDEF";
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 0xF];
    } else {
      out += c;
    }
  }
  out += '"';
  return out;
}

std::string fmt_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

constexpr std::size_t max_shown = 200;  // characters of a value shown in a message

std::string fmt(const toml::node& n) {
  std::string s;
  switch (n.type()) {
    case toml::node_type::string: s = quote(n.as_string()->get()); break;
    case toml::node_type::integer: s = std::to_string(n.as_integer()->get()); break;
    case toml::node_type::floating_point: s = fmt_real(n.as_floating_point()->get()); break;
    case toml::node_type::boolean: s = n.as_boolean()->get() ? "true" : "false"; break;
    case toml::node_type::date: {
      std::ostringstream os;
      os << n.as_date()->get();
      s = os.str();
      break;
    }
    case toml::node_type::time: {
      std::ostringstream os;
      os << n.as_time()->get();
      s = os.str();
      break;
    }
    case toml::node_type::date_time: {
      std::ostringstream os;
      os << n.as_date_time()->get();
      s = os.str();
      break;
    }
    case toml::node_type::array: {
      s = "[";
      bool first = true;
      for (const auto& e : *n.as_array()) {
        if (!first) s += ", ";
        first = false;
        s += fmt(e);
        if (s.size() > max_shown) break;
      }
      s += "]";
      break;
    }
    case toml::node_type::table: {
      const auto& t = *n.as_table();
      if (!t.is_inline()) return "(table)";
      s = "{";
      bool first = true;
      for (const auto& [k, v] : t) {
        if (!first) s += ", ";
        first = false;
        s += std::string(k.str()) + " = " + fmt(v);
        if (s.size() > max_shown) break;
      }
      s += "}";
      break;
    }
    case toml::node_type::none: s = "(none)"; break;
  }
  if (s.size() > max_shown) s = s.substr(0, max_shown) + "...";
  return s;
}

int line_of(const toml::node& n) {
  const auto l = n.source().begin.line;
  if (l == 0) return 1;
  return static_cast<int>(std::min<std::uint64_t>(l, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
}

std::string join(std::initializer_list<std::string_view> items, std::string_view sep = ", ") {
  std::string s;
  for (const auto& i : items) {
    if (!s.empty()) s += sep;
    s += i;
  }
  return s;
}

std::string quoted_list(const std::vector<std::string_view>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += (i + 1 == items.size()) ? " or " : ", ";
    s += quote(items[i]);
  }
  return s;
}

std::string with_unit(std::string s, std::string_view unit) {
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

std::string expect_real(Bound b, std::string_view unit) {
  switch (b) {
    case Bound::finite: return with_unit("a finite number", unit);
    case Bound::positive: return with_unit("a finite number > 0", unit);
    case Bound::nonnegative: return with_unit("a finite number >= 0", unit);
  }
  return "a number";
}

bool in_bound(double v, Bound b) {
  if (!std::isfinite(v)) return false;
  switch (b) {
    case Bound::finite: return true;
    case Bound::positive: return v > 0.0;
    case Bound::nonnegative: return v >= 0.0;
  }
  return false;
}

std::optional<double> as_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

constexpr std::string_view table_names[] = {"scenario",      "robot",         "payload_step",     "design",
                                            "trajectory",    "initial",       "simulation",       "integrator",
                                            "friction",      "disturbance",   "flexible_mode",    "joint_elasticity",
                                            "sensor",        "actuator",      "controller"};

const char* robust_name(RobustKind k) {
  switch (k) {
    case RobustKind::none: return "none";
    case RobustKind::ideal: return "ideal";
    case RobustKind::smoothing1: return "smoothing1";
    case RobustKind::smoothing2: return "smoothing2";
  }
  return "?";
}

const char* adaptation_name(AdaptationKind k) {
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
      const int line = e.source().begin.line == 0 ? 1 : static_cast<int>(std::min<std::uint64_t>(
                                                             e.source().begin.line, std::numeric_limits<int>::max()));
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

  void check_root(const toml::table& root) const {
    const toml::node* worst = nullptr;
    std::string worst_key;
    for (const auto& [k, v] : root) {
      const auto ks = k.str();
      if (std::find(std::begin(table_names), std::end(table_names), ks) != std::end(table_names)) continue;
      if (!worst || line_of(v) < line_of(*worst)) {
        worst = &v;
        worst_key = std::string(ks);
      }
    }
    if (worst) {
      std::string allowed;
      for (const auto& n : table_names) {
        if (!allowed.empty()) allowed += ", ";
        allowed += (n == "disturbance" || n == "controller") ? "[[" + std::string(n) + "]]" : "[" + std::string(n) + "]";
      }
      fail(line_of(*worst), worst_key, fmt(*worst), "one of the tables " + allowed);
    }
  }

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
    const toml::node* worst = nullptr;
    std::string worst_key;
    for (const auto& [k, v] : *t.t) {
      const auto ks = k.str();
      if (std::find(allowed.begin(), allowed.end(), ks) != allowed.end()) continue;
      if (!worst || line_of(v) < line_of(*worst)) {
        worst = &v;
        worst_key = std::string(ks);
      }
    }
    if (worst)
      fail(line_of(*worst), t.sub(worst_key), fmt(*worst),
           "one of the keys of " + (what.empty() ? t.header : what) + ": " + join(allowed));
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

  void parse_scenario_table(const toml::table& root, Scenario& s) {
    const Table t = table(root, "scenario");
    check_keys(t, {"name", "description"});
    if (!string(t, "name", s.name, true)) missing(t, "name", "a non-empty string naming the scenario");
    string(t, "description", s.description);
  }

  void parse_robot(const toml::table& root, Scenario& s) {
    const Table t = table(root, "robot");
    check_keys(t, {"model", "payload", "parameters"});
    if (choice(t, "model", {"scara2", "dfki"}) == 1) s.model = "dfki";
    real(t, "payload", s.payload, Bound::nonnegative, "kg");
    if (s.model != "dfki") {
      forbid(t, "parameters", "only with robot.model = \"dfki\" (the SCARA's parameters are those of (45))");
      return;
    }
    std::string file;
    if (!string(t, "parameters", file, true))
      missing(t, "parameters", "the DFKI arm's parameter file (upstream's model_parameters.yml), relative to this file's folder");
    namespace fs = std::filesystem;
    const fs::path p(file);
    s.robot_parameters = (p.is_absolute() || path_.empty() ? p : fs::path(path_).parent_path() / p).lexically_normal().string();
    const int line = line_of(*t.get("parameters"));
    if (!fs::is_regular_file(s.robot_parameters))
      fail(line, t.sub("parameters"), quote(file), "a readable DFKI parameter file (" + s.robot_parameters + " does not exist)");
    try {
      s.dfki = load_dfki_parameters(s.robot_parameters);
    } catch (const InputError& e) {  // it names that file's line
      fail(line, t.sub("parameters"), quote(file), std::string("a DFKI parameter file (") + e.what() + ")");
    }
  }

  void parse_design(const toml::table& root, Scenario& s) {
    const Table t = table(root, "design");
    check_keys(t, {"h_f", "m_p_hat0", "m_p_min", "m_p_max", "beta_max", "k_i", "k_p", "nominal_error"});
    if (s.model == "dfki") {
      const std::string why = "only with robot.model = \"scara2\" (the DFKI presets take beta_hat_E(0), the box and "
                              "beta_max from the parameter file and design.nominal_error; dfki_presets.hpp)";
      for (const auto k : {"m_p_hat0", "m_p_min", "m_p_max", "beta_max"}) forbid(t, k, why);
      auto& d = s.dfki_design;
      real(t, "h_f", d.h_f, Bound::nonnegative, "N·m");
      if (real(t, "nominal_error", d.nominal_error, Bound::finite) && !(d.nominal_error > -0.5 && d.nominal_error < 0.5))
        fail(line_of(*t.get("nominal_error")), t.sub("nominal_error"), fmt(*t.get("nominal_error")),
             "a number in (-0.5, 0.5): beta_hat_E(0) = (1 + nominal_error) beta_E, inside the box [0.5, 1.5] beta_E");
      real(t, "k_i", d.k_i, Bound::positive);
      real(t, "k_p", d.k_p, Bound::positive);
      return;
    }
    forbid(t, "nominal_error", "only with robot.model = \"dfki\" (for scara2: design.m_p_hat0)");
    auto& d = s.design;
    real(t, "h_f", d.h_f, Bound::nonnegative, "N·m");
    real(t, "m_p_hat0", d.m_p_hat0, Bound::finite, "kg");
    const bool has_min = real(t, "m_p_min", d.m_p_min, Bound::finite, "kg");
    const bool has_max = real(t, "m_p_max", d.m_p_max_box, Bound::finite, "kg");
    if (!(d.m_p_max_box > d.m_p_min)) {
      const std::string key = has_max || !has_min ? "m_p_max" : "m_p_min";
      const int line = t.has(key) ? line_of(*t.get(key)) : t.line;
      if (key == "m_p_max")
        fail(line, t.sub(key), fmt_real(d.m_p_max_box),
             "a finite number > design.m_p_min = " + fmt_real(d.m_p_min) + " [kg] (the box Ω of 6-1)");
      fail(line, t.sub(key), fmt_real(d.m_p_min),
           "a finite number < design.m_p_max = " + fmt_real(d.m_p_max_box) + " [kg] (the box Ω of 6-1)");
    }
    real(t, "beta_max", d.beta_max, Bound::nonnegative, "kg");
    real(t, "k_i", d.k_i, Bound::positive);
    real(t, "k_p", d.k_p, Bound::positive);
  }

  void parse_payload_step(const toml::table& root, Scenario& s) {
    const Table t = table(root, "payload_step");
    check_keys(t, {"time", "payload"});
    if (!t.present()) return;
    if (s.model == "dfki")
      fail(t.line, "payload_step", "(a table)", "no [payload_step] with robot.model = \"dfki\" (a step of the tip payload is not modelled)");
    PayloadStep p;
    required_real(t, "time", p.time, Bound::nonnegative, "s");
    required_real(t, "payload", p.payload, Bound::nonnegative, "kg");
    s.effects.payload_step = p;
  }

  void parse_trajectory(const toml::table& root, Scenario& s) {
    const Table t = table(root, "trajectory");
    check_keys(t, {"kind"});
    if (s.model == "dfki") {
      s.trajectory = "swing";
      if (choice(t, "kind", {"swing", "hanging"}) == 1) s.trajectory = "hanging";
      return;
    }
    if (choice(t, "kind", {"paper"}) >= 0) s.trajectory = "paper";
  }

  void parse_initial(const toml::table& root, Scenario& s) {
    const Table t = table(root, "initial");
    check_keys(t, {"e0", "e0_dot"});
    vec2(t, "e0", s.e0, Bound::finite, "rad");
    vec2(t, "e0_dot", s.e0_dot, Bound::finite, "rad/s");
  }

  void parse_simulation(const toml::table& root, Scenario& s) {
    const Table t = table(root, "simulation");
    check_keys(t, {"T_f", "dt", "mode", "seed", "sample", "q_bound", "q_dot_bound"});
    auto& o = s.sim;
    const bool has_T = real(t, "T_f", o.T_f, Bound::positive, "s");
    const bool has_dt = real(t, "dt", o.dt, Bound::positive, "s");
    const double ratio = o.T_f / o.dt;
    const double N = std::round(ratio);
    if (!(std::isfinite(N) && N >= 1.0 && std::abs(N * o.dt - o.T_f) <= 1e-9 * o.T_f)) {
      const char* key = (has_dt || !has_T) ? "dt" : "T_f";
      const int line = t.has(key) ? line_of(*t.get(key)) : t.line;
      if (std::string_view(key) == "dt")
        fail(line, t.sub(key), fmt_real(o.dt),
             "a sample interval that divides simulation.T_f = " + fmt_real(o.T_f) +
                 " [s] into an integer number >= 1 of samples (T_f / dt = " + fmt_real(ratio) + ")");
      fail(line, t.sub(key), fmt_real(o.T_f),
           "an integer number >= 1 of samples of simulation.dt = " + fmt_real(o.dt) + " [s] (T_f / dt = " +
               fmt_real(ratio) + ")");
    }
    if (const toml::node* n = t.get("mode")) {
      if (!n->is_string()) fail(line_of(*n), t.sub("mode"), fmt(*n), "sampled or continuous");
      o.mode = parse_loop_mode(loc(line_of(*n)) + t.sub("mode"), n->as_string()->get());
      record(t.sub("mode"), *n);
    }
    std::int64_t seed = 0;
    if (integer(t, "seed", seed, 0, std::numeric_limits<std::int64_t>::max(), "an integer >= 0"))
      s.effects.seed = static_cast<std::uint64_t>(seed);
    // The sample stream of the random effects (a sweep's sample index; sasmc sample writes it).
    std::int64_t sample = 0;
    if (integer(t, "sample", sample, 0, std::numeric_limits<std::int64_t>::max(), "an integer >= 0"))
      s.effects.sample = static_cast<std::uint64_t>(sample);
    real(t, "q_bound", o.q_bound, Bound::positive, "rad");
    real(t, "q_dot_bound", o.q_dot_bound, Bound::positive, "rad/s");
  }

  void parse_integrator(const toml::table& root, Scenario& s) {
    const Table t = table(root, "integrator");
    check_keys(t, {"stepper", "substeps", "abs_tol", "rel_tol", "max_steps_per_sample"});
    auto& o = s.sim.integrator;
    if (const toml::node* n = t.get("stepper")) {
      if (!n->is_string()) fail(line_of(*n), t.sub("stepper"), fmt(*n), "one of rk4, rkck54, dopri5, rkf78");
      o.stepper = parse_stepper(loc(line_of(*n)) + t.sub("stepper"), n->as_string()->get());
      record(t.sub("stepper"), *n);
    }
    std::int64_t v = 0;
    if (o.stepper == StepperKind::rk4) {
      const std::string why = "only with a controlled stepper (rkck54, dopri5, rkf78); rk4 takes integrator.substeps";
      forbid(t, "abs_tol", why);
      forbid(t, "rel_tol", why);
      forbid(t, "max_steps_per_sample", why);
      if (integer(t, "substeps", v, 1, std::numeric_limits<int>::max(), "an integer >= 1"))
        o.substeps = static_cast<int>(v);
    } else {
      forbid(t, "substeps",
             std::string("only with stepper = \"rk4\" (") + to_string(o.stepper) +
                 " controls its step by abs_tol and rel_tol)");
      real(t, "abs_tol", o.abs_tol, Bound::positive);
      real(t, "rel_tol", o.rel_tol, Bound::positive);
      if (integer(t, "max_steps_per_sample", v, 1, std::numeric_limits<long>::max(), "an integer >= 1"))
        o.max_steps_per_sample = static_cast<long>(v);
    }
  }

  void parse_friction(const toml::table& root, Scenario& s) {
    const Table t = table(root, "friction");
    check_keys(t, {"F_v", "F_c", "velocity_band"});
    auto& f = s.effects.friction;
    vec2(t, "F_v", f.F_v, Bound::nonnegative, "N·m·s/rad");
    vec2(t, "F_c", f.F_c, Bound::nonnegative, "N·m");
    real(t, "velocity_band", f.velocity_band, Bound::positive, "rad/s");
  }

  void parse_disturbances(const toml::table& root, Scenario& s) {
    static const std::vector<std::string_view> kinds = {"constant", "sinusoids", "random", "proportional",
                                                        "worst_case"};
    for (const Table& t : array_of_tables(root, "disturbance")) {
      Disturbance<2> d;
      const int k = choice(t, "kind", kinds);
      if (k < 0) missing(t, "kind", "one of " + quoted_list(kinds));
      d.kind = static_cast<DisturbanceKind>(k);
      const std::string what = "a " + quote(kinds[static_cast<std::size_t>(k)]) + " disturbance";
      switch (d.kind) {
        case DisturbanceKind::constant:
          check_keys(t, {"kind", "value"}, what);
          required_vec2(t, "value", d.value, Bound::finite, "N·m");
          break;
        case DisturbanceKind::sinusoids: parse_sinusoids(t, d, what); break;
        case DisturbanceKind::random:
          check_keys(t, {"kind", "rms", "band_lo_hz", "band_hi_hz", "components"}, what);
          required_vec2(t, "rms", d.rms, Bound::nonnegative, "N·m");
          real(t, "band_lo_hz", d.band_lo_hz, Bound::positive, "Hz");
          real(t, "band_hi_hz", d.band_hi_hz, Bound::positive, "Hz");
          if (!(d.band_hi_hz >= d.band_lo_hz)) {
            const char* key = t.has("band_hi_hz") ? "band_hi_hz" : "band_lo_hz";
            if (std::string_view(key) == "band_hi_hz")
              fail(line_of(*t.get(key)), t.sub(key), fmt_real(d.band_hi_hz),
                   "a finite number >= " + t.sub("band_lo_hz") + " = " + fmt_real(d.band_lo_hz) + " [Hz]");
            fail(line_of(*t.get(key)), t.sub(key), fmt_real(d.band_lo_hz),
                 "a finite number <= " + t.sub("band_hi_hz") + " = " + fmt_real(d.band_hi_hz) + " [Hz]");
          }
          {
            std::int64_t c = 0;
            if (integer(t, "components", c, 1, 4096, "an integer in [1, 4096]")) d.components = static_cast<int>(c);
          }
          break;
        case DisturbanceKind::proportional:
          check_keys(t, {"kind", "coefficient"}, what);
          required_vec2(t, "coefficient", d.coefficient, Bound::finite, "N·m·s/rad");
          break;
        case DisturbanceKind::worst_case:
          check_keys(t, {"kind", "rho"}, what);
          required_real(t, "rho", d.rho, Bound::nonnegative);
          break;
      }
      s.effects.disturbances.push_back(d);
    }
  }

  void parse_sinusoids(const Table& t, Disturbance<2>& d, const std::string& what) {
    check_keys(t, {"kind", "sinusoids"}, what);
    const std::string shape =
        "a non-empty array of inline tables {amplitude = [a1, a2], frequency_hz = f, phase = p}";
    const toml::node* n = t.get("sinusoids");
    if (!n) missing(t, "sinusoids", shape);
    const auto* arr = n->as_array();
    if (!arr || arr->empty() || !arr->is_array_of_tables()) fail(line_of(*n), t.sub("sinusoids"), fmt(*n), shape);
    record(t.sub("sinusoids"), *n);
    for (std::size_t j = 0; j < arr->size(); ++j) {
      const toml::node& e = *arr->get(j);
      Table w;
      w.t = e.as_table();
      w.key = t.sub("sinusoids") + "[" + std::to_string(j) + "]";
      w.header = "the sinusoid " + w.key;
      w.line = line_of(e);
      check_keys(w, {"amplitude", "frequency_hz", "phase"});
      Sinusoid<2> sn;
      required_vec2(w, "amplitude", sn.amplitude, Bound::finite, "N·m");
      required_real(w, "frequency_hz", sn.frequency_hz, Bound::nonnegative, "Hz");
      real(w, "phase", sn.phase, Bound::finite, "rad");
      d.sinusoids.push_back(sn);
    }
  }

  void parse_flexible_mode(const toml::table& root, Scenario& s) {
    const Table t = table(root, "flexible_mode");
    check_keys(t, {"omega_f", "zeta_f"});
    if (!t.present()) return;
    auto& f = s.effects.flexible_mode;
    f.enabled = true;
    required_real(t, "omega_f", f.omega_f, Bound::positive, "rad/s");
    real(t, "zeta_f", f.zeta_f, Bound::nonnegative);
  }

  void parse_joint_elasticity(const toml::table& root, Scenario& s) {
    const Table t = table(root, "joint_elasticity");
    check_keys(t, {"motor_inertia", "stiffness", "damping"});
    if (!t.present()) return;
    auto& j = s.effects.elasticity;
    j.enabled = true;
    required_vec2(t, "motor_inertia", j.motor_inertia, Bound::positive, "kg·m²");
    required_vec2(t, "stiffness", j.stiffness, Bound::positive, "N·m/rad");
    required_vec2(t, "damping", j.damping, Bound::nonnegative, "N·m·s/rad");
  }

  void parse_sensor(const toml::table& root, Scenario& s) {
    const Table t = table(root, "sensor");
    check_keys(t, {"counts_per_rev", "noise_std", "velocity", "velocity_cutoff_hz"});
    auto& m = s.effects.sensor;
    std::int64_t c = 0;
    if (integer(t, "counts_per_rev", c, 1, std::numeric_limits<long>::max(), "an integer >= 1"))
      m.counts_per_rev = static_cast<long>(c);
    vec2(t, "noise_std", m.noise_std, Bound::nonnegative, "rad");
    const int v = choice(t, "velocity", {"exact", "filtered_difference"});
    m.velocity = v == 1 ? VelocitySource::filtered_difference : VelocitySource::exact;
    if (m.velocity == VelocitySource::exact)
      forbid(t, "velocity_cutoff_hz", "only with sensor.velocity = \"filtered_difference\"");
    else
      real(t, "velocity_cutoff_hz", m.velocity_cutoff_hz, Bound::positive, "Hz");
  }

  void parse_actuator(const toml::table& root, Scenario& s) {
    const Table t = table(root, "actuator");
    check_keys(t, {"tau_max", "dac_bits", "dac_full_scale", "delay"});
    auto& a = s.effects.actuator;
    vec2(t, "tau_max", a.tau_max, Bound::positive, "N·m");
    std::int64_t v = 0;
    if (integer(t, "dac_bits", v, 1, 32, "an integer in [1, 32]")) {
      a.dac_bits = static_cast<int>(v);
      if (!vec2(t, "dac_full_scale", a.dac_full_scale, Bound::positive, "N·m"))
        missing(t, "dac_full_scale", "an array of 2 numbers, each > 0 [N·m] when actuator.dac_bits is given");
    } else {
      forbid(t, "dac_full_scale", "only together with actuator.dac_bits (absent: no DAC)");
    }
    if (integer(t, "delay", v, 0, 1000, "an integer in [0, 1000] [samples]")) s.sim.delay = static_cast<int>(v);
  }

  // -- controllers ----------------------------------------------------------------------------

  void parse_controllers(const toml::table& root, Scenario& s) {
    const std::vector<Table> tables = array_of_tables(root, "controller");
    std::string presets;
    for (const auto& n : preset_names()) presets += (presets.empty() ? "" : ", ") + quote(n);
    if (tables.empty()) {
      const toml::node* n = root.get("controller");
      fail(n ? line_of(*n) : 1, "controller", "(missing)",
           "at least one [[controller]] table with a preset (one of " + presets + ")");
    }
    std::map<std::string, std::string> names;  // name -> key of the controller that has it
    for (const Table& t : tables) {
      ControllerSpec c = parse_controller(t, s, presets);
      const int name_line = t.has("name") ? line_of(*t.get("name")) : t.line;
      if (const auto it = names.find(c.name); it != names.end())
        fail(name_line, t.sub("name"), quote(c.name),
             "a name unique among the controllers (" + it->second + " has it" +
                 (t.has("name") ? std::string(")") : std::string("; the default name is the preset)")));
      names.emplace(c.name, t.key);
      s.controllers.push_back(std::move(c));
    }
  }

  ControllerSpec parse_controller(const Table& t, const Scenario& s, const std::string& presets) {
    check_keys(t, {"preset", "name", "gains", "K_xi", "K_tau_s", "phi", "lambda_phi", "alpha1", "epsilon", "epsilon1",
                   "epsilon2", "Gamma", "h_f", "robust", "adaptation", "gamma_beta", "z0"});
    ControllerSpec c;
    // preset, name, gains
    {
      const toml::node* n = t.get("preset");
      if (!n) missing(t, "preset", "one of " + presets);
      const auto* str = n->as_string();
      const auto& all = preset_names();
      if (!str || std::find(all.begin(), all.end(), str->get()) == all.end())
        fail(line_of(*n), t.sub("preset"), fmt(*n), "one of " + presets);
      c.preset = str->get();
      record(t.sub("preset"), *n);
    }
    if (!string(t, "name", c.name, true)) c.name = c.preset;
    if (choice(t, "gains", {"simulation", "experiment"}) == 1) c.gains = GainSet::experiment;

    if (s.model == "dfki") {
      if (c.gains == GainSet::experiment)
        fail(line_of(*t.get("gains")), t.sub("gains"), "\"experiment\"",
             "\"simulation\": the DFKI presets have one gain set (dfki_presets.hpp)");
      try {
        c.dfki_params = dfki_preset(c.preset, DfkiArm::from_physical(s.dfki), s.dfki_design);
      } catch (const InputError& e) {
        map_controller_error(e, t, c);
      }
      apply_overrides(t, s, c, c.dfki_params);
    } else {
      try {
        c.params = scara_preset(c.preset, c.gains, s.design);
      } catch (const InputError& e) {
        map_controller_error(e, t, c);
      }
      apply_overrides(t, s, c, c.params);
    }
    return c;
  }

  // The keys of a [[controller]] table after its preset: the law's kinds, then the gains they use.
  template <typename Model>
  void apply_overrides(const Table& t, const Scenario& s, ControllerSpec& c, ControllerParams<Model>& p) {
    // The kinds first: they decide which overrides apply.
    const int rk = choice(t, "robust", {"none", "ideal", "smoothing1", "smoothing2"});
    if (rk >= 0) p.robust.kind = static_cast<RobustKind>(rk);
    const int ak = choice(t, "adaptation", {"none", "gradient", "projection", "continuous_modification"});
    if (ak >= 0) p.adaptation.kind = static_cast<AdaptationKind>(ak);
    const RobustKind robust = p.robust.kind;
    const AdaptationKind adapt = p.adaptation.kind;
    if (!std::is_same_v<Model, Scara2> && adapt == AdaptationKind::continuous_modification)
      fail(line_of(*t.get("adaptation")), t.sub("adaptation"), "\"continuous_modification\"",
           "\"none\", \"gradient\" or \"projection\": (42) is designed for robot.model = \"scara2\" only");

    const std::string robust_is = " (this controller has robust = " + quote(robust_name(robust)) + ")";
    const std::string adapt_is = " (this controller has adaptation = " + quote(adaptation_name(adapt)) + ")";
    if (robust == RobustKind::none) forbid(t, "h_f", "only with a robust term (robust = \"ideal\", \"smoothing1\" or \"smoothing2\")" + robust_is);
    if (robust != RobustKind::ideal) forbid(t, "epsilon", "only with robust = \"ideal\" (11)" + robust_is);
    if (robust != RobustKind::smoothing1) forbid(t, "alpha1", "only with robust = \"smoothing1\" (18)" + robust_is);
    if (robust != RobustKind::smoothing2) {
      const std::string why = "only with robust = \"smoothing2\" (22)" + robust_is;
      forbid(t, "K_tau_s", why);
      forbid(t, "epsilon1", why);
      forbid(t, "epsilon2", why);
    }
    if (robust != RobustKind::smoothing1 && robust != RobustKind::smoothing2) {
      const std::string why = "only with robust = \"smoothing1\" (18) or \"smoothing2\" (22)" + robust_is;
      forbid(t, "phi", why);
      forbid(t, "lambda_phi", why);
    }
    if (adapt == AdaptationKind::none) forbid(t, "Gamma", "only with an adaptation law" + adapt_is);
    if (adapt != AdaptationKind::continuous_modification)
      forbid(t, "gamma_beta", "only with adaptation = \"continuous_modification\" (42)" + adapt_is);

    spd2(t, "K_xi", p.K_xi);
    spd2(t, "K_tau_s", p.robust.K_tau_s);
    real(t, "phi", p.robust.phi.phi0, Bound::positive);
    real(t, "lambda_phi", p.robust.phi.lambda_phi, Bound::nonnegative, "1/s");
    real(t, "alpha1", p.robust.alpha1, Bound::positive);
    real(t, "epsilon", p.robust.epsilon, Bound::positive, "N·m");
    real(t, "epsilon1", p.robust.epsilon1, Bound::positive);
    real(t, "epsilon2", p.robust.epsilon2, Bound::positive);
    if (double g = p.adaptation.Gamma(0, 0); real(t, "Gamma", g, Bound::positive))  // Γ = g I
      p.adaptation.Gamma = decltype(p.adaptation.Gamma)::Identity() * g;
    real(t, "h_f", p.robust.h_f, Bound::nonnegative, "N·m");
    {
      Vec<2> z0;
      if (vec2(t, "z0", z0, Bound::finite)) p.z0 = z0;
    }
    double gamma_beta = 0.0;
    if (adapt == AdaptationKind::continuous_modification && !real(t, "gamma_beta", gamma_beta, Bound::positive))
      missing(t, "gamma_beta", "a finite number > 0 when adaptation = \"continuous_modification\" (42)");
    // Only core errors are mapped here: the parser's own are already located.
    try {
      if (adapt == AdaptationKind::continuous_modification) {
        // The law is chosen explicitly here, so a preset without adaptation may take it too.
        if (p.adaptation.kind == AdaptationKind::none || p.adaptation.kind == AdaptationKind::continuous_modification)
          p.adaptation.kind = AdaptationKind::gradient;
        if constexpr (std::is_same_v<Model, Scara2>) use_continuous_modification(p, s.design, gamma_beta);
      }
      p.validate();
    } catch (const InputError& e) {
      map_controller_error(e, t, c);
    }
  }

  // A core error about a controller, rethrown under the key of the file that sets the value.
  [[noreturn]] void map_controller_error(const InputError& e, const Table& t, const ControllerSpec& c) const {
    const std::string f = e.field();
    const std::string who = " (for " + t.key + " " + quote(c.name) + ", preset " + quote(c.preset) + ")";
    auto design_key = [&](const std::string& k) {
      const std::string key = "design." + k;
      rethrow(e, line_for(key), key, who);
    };
    if (f.rfind("beta_hat_E(0)", 0) == 0) design_key("m_p_hat0");
    if (f.rfind("beta_min", 0) == 0) design_key("m_p_min");
    if (f.rfind("beta_max[", 0) == 0 || f == "delta_beta" || f == "epsilon3" || f == "beta_a" || f == "Gamma_w")
      design_key("m_p_max");
    if (f == "beta_max") design_key("beta_max");
    if (f == "nominal_error") design_key("nominal_error");
    if (f == "A_z" || f == "B_z" || f == "C_z" || f == "D_z") design_key("k_i");
    if (f == "h_f" && !t.has("h_f")) design_key("h_f");
    std::string k = f;
    if (f == "preset") k = "preset";
    else if (f.rfind("adaptation of preset", 0) == 0) k = "adaptation";
    const std::string key = t.sub(k);
    if (t.has(k)) rethrow(e, line_of(*t.get(k)), key);
    rethrow(e, t.line, key, " (not set in the file: the value comes from preset " + quote(c.preset) + ")");
  }

  // -- the core's checks, last ----------------------------------------------------------------

  void backstop(const Scenario& s) const {
    try {
      s.sim.validate();
    } catch (const InputError& e) {
      static const std::map<std::string, std::string> keys = {
          {"dt", "simulation.dt"},
          {"T_f", "simulation.T_f"},
          {"T_f / dt", "simulation.dt"},
          {"delay", "actuator.delay"},
          {"q_bound", "simulation.q_bound"},
          {"q_dot_bound", "simulation.q_dot_bound"},
          {"substeps", "integrator.substeps"},
          {"abs_tol", "integrator.abs_tol"},
          {"rel_tol", "integrator.rel_tol"},
          {"max_steps_per_sample", "integrator.max_steps_per_sample"}};
      const auto it = keys.find(e.field());
      const std::string key = it != keys.end() ? it->second : "simulation." + e.field();
      rethrow(e, line_for(key), key);
    }
    try {
      s.effects.validate();
    } catch (const InputError& e) {
      rethrow(e, line_for(e.field()), e.field());
    }
  }
};

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& path) { return Parser(path).parse(text); }

namespace detail {
toml::table read_scenario_tree(const std::string& text, const std::string& path) { return Parser::read(text, path); }
Scenario parse_scenario_tree(const toml::table& root, const std::string& path, KeySchema* schema) {
  return Parser(path).parse(root, schema);
}
}  // namespace detail

void check_toml_text(const std::string& text, const std::string& path) {
  if (const AsciiProblem bad = non_ascii_outside_strings(text); bad.line > 0)
    throw InputError(path + ":" + std::to_string(bad.line) + ": TOML syntax", "(invalid)", std::string("valid TOML: ") + bad.what);
}

Scenario load_scenario(const std::string& path) {
  auto cannot = [&](const std::string& why) -> ScenarioFileError {
    return ScenarioFileError(path, "(cannot open)", "a readable scenario file (" + why + ")",
                             path + ": cannot open (" + why + ")");
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw cannot("a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw cannot(errno != 0 ? std::strerror(errno) : "unknown error");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw cannot("read error");
  return parse_scenario(text.str(), path);
}

}  // namespace sasmc
