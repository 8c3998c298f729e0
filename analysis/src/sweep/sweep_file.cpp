// Sweep files (sweep.hpp): parsing with toml++, validation with located messages, the design
// (random, Latin hypercube, Sobol, grid) and the mapping of design points to parameter values.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>
#include <toml++/toml.h>

#include "short_number.hpp"
#include "sasmc/core/names.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/analysis/sweep/sweep_schema.hpp"
#include "sasmc/proofs_checks/checks.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc {

const std::vector<std::string>& sweep_parameter_names() {
  static const std::vector<std::string> names = {"payload", "m_p_hat0", "h_f", "rho", "noise_std",
                                                 "omega_f", "zeta_f", "friction_scale", "velocity_cutoff_hz"};
  return names;
}

namespace {

struct Located {
  const std::string& path;
  InputError error(int line, const std::string& key, const std::string& value, const std::string& expected) const {
    return InputError(path + ":" + std::to_string(line) + ": " + key, value, expected);
  }
};

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string show(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string()) os << '"' << s->get() << '"';
  else if (n.is_table()) os << "(a table)";
  else if (n.is_array()) os << "(an array)";
  else if (auto i = n.as_integer()) os << i->get();
  else if (auto d = n.as_floating_point()) {
    os.precision(17);
    os << d->get();
    if (d->get() == std::floor(d->get()) && std::abs(d->get()) < 1e15) os << ".0";
  } else if (auto b = n.as_boolean()) os << (b->get() ? "true" : "false");
  else os << "(a value)";
  return os.str();
}

// A table whose keys are checked against the allowed set.
void check_keys(const Located& L, const toml::table& t, const std::string& where, const std::set<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (!allowed.count(key)) {
      std::string all;
      for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
      throw L.error(line_of(v), where + key, "(unknown key)", "one of " + all);
    }
  }
}

double number(const Located& L, const toml::node& n, const std::string& key) {
  if (auto d = n.as_floating_point()) return d->get();
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  throw L.error(line_of(n), key, show(n), "a number");
}

std::optional<double> opt_number(const Located& L, const toml::table& t, const std::string& where, const char* k) {
  if (auto n = t.get(k)) return number(L, *n, where + k);
  return std::nullopt;
}

// Sweep files and their base scenarios are text of a few kB.
constexpr std::uintmax_t kMaxScenarioBytes = 16u << 20;

std::string read_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(path, "(not a regular file)", "a sweep file");
  if (std::filesystem::exists(st) && std::filesystem::file_size(path, ec) > kMaxScenarioBytes)
    throw InputError(path, std::to_string(std::filesystem::file_size(path, ec)) + " bytes", "a sweep file of at most 16 MiB");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "(file)", "a readable sweep file (cannot open)");
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

Distribution parse_distribution(const Located& L, const toml::node& n, const std::string& key) {
  static const std::map<std::string, Distribution> m = {
      {"fixed", Distribution::fixed},         {"uniform", Distribution::uniform},
      {"normal", Distribution::normal},       {"truncated_normal", Distribution::truncated_normal},
      {"log_uniform", Distribution::log_uniform}, {"choice", Distribution::choice}, {"grid", Distribution::grid},
      {"integer_uniform", Distribution::integer_uniform}};
  auto s = n.as_string();
  if (!s || !m.count(s->get()))
    throw L.error(line_of(n), key, show(n),
                  "one of fixed, uniform, normal, truncated_normal, log_uniform, choice, grid, integer_uniform");
  return m.at(s->get());
}

// Whether every value of p's distribution is an integer.
bool integer_valued(const SweepParameter& p) {
  auto integral = [](double x) { return std::floor(x) == x; };
  return p.distribution == Distribution::integer_uniform || (p.distribution == Distribution::fixed && integral(p.value)) ||
         ((p.distribution == Distribution::choice || p.distribution == Distribution::grid) &&
          std::all_of(p.values.begin(), p.values.end(), integral));
}

// A key path rather than an alias: it has a '.' or an index.
bool is_key_path(const std::string& name) { return name.find_first_of(".[") != std::string::npos; }

SweepParameter parse_parameter(const Located& L, const toml::table& t, int index, int table_line,
                               const ScenarioTree& tree) {
  const std::string where = "parameter[" + std::to_string(index) + "].";
  check_keys(L, t, where, sweep_file_keys("parameter"));
  SweepParameter p;
  p.line = table_line;
  const auto* name = t.get("name");
  if (!name) throw L.error(table_line, where + "name", "(missing)", "a parameter name");
  const auto& names = sweep_parameter_names();
  const auto* name_s = name->as_string();
  if (!name_s || (!is_key_path(name_s->get()) && std::find(names.begin(), names.end(), name_s->get()) == names.end())) {
    std::string all;
    for (const auto& a : names) all += (all.empty() ? "" : ", ") + a;
    throw L.error(line_of(*name), where + "name", show(*name),
                  "a key path of the base scenario (e.g. simulation.dt, actuator.delay, controller.*.K_xi[0]) or one of " + all);
  }
  p.name = name_s->get();
  if (is_key_path(p.name)) {
    try {
      p.target = std::make_shared<const KeyTarget>(tree.resolve(p.name));
    } catch (const std::invalid_argument& e) {
      throw L.error(line_of(*name), where + "name", show(*name), std::string("a key path of the base scenario (") + e.what() + ")");
    }
  }
  if (const auto* tie = t.get("same_as")) {
    if (!tie->as_string()) throw L.error(line_of(*tie), where + "same_as", show(*tie), "the name of another parameter");
    for (const char* k : {"distribution", "value", "low", "high", "mean", "sd", "values"})
      if (const auto* n = t.get(k))
        throw L.error(line_of(*n), where + k, show(*n), "no distribution for a tied parameter (same_as takes the other's value)");
    p.same_as = tie->as_string()->get();
    return p;
  }
  const auto* dist = t.get("distribution");
  if (!dist) throw L.error(table_line, where + "distribution", "(missing)", "a distribution");
  p.distribution = parse_distribution(L, *dist, where + "distribution");
  const int dl = line_of(*dist);
  auto need = [&](const char* k) {
    auto v = opt_number(L, t, where, k);
    if (!v) throw L.error(table_line, where + k, "(missing)", std::string("a number (required by ") + show(*dist) + ")");
    if (!std::isfinite(*v)) throw L.error(line_of(*t.get(k)), where + k, format_value(*v), "a finite number");
    return *v;
  };
  auto forbid = [&](std::initializer_list<const char*> ks) {
    for (const char* k : ks)
      if (auto n = t.get(k)) throw L.error(line_of(*n), where + k, show(*n), std::string("no such key for ") + show(*dist));
  };
  switch (p.distribution) {
    case Distribution::fixed: p.value = need("value"); forbid({"low", "high", "mean", "sd", "values"}); break;
    case Distribution::uniform:
    case Distribution::log_uniform:
      p.low = need("low");
      p.high = need("high");
      forbid({"value", "mean", "sd", "values"});
      if (!(p.high > p.low)) throw L.error(line_of(*t.get("high")), where + "high", format_value(p.high), "high > low = " + format_value(p.low));
      if (p.distribution == Distribution::log_uniform && !(p.low > 0))
        throw L.error(line_of(*t.get("low")), where + "low", format_value(p.low), "low > 0 for log_uniform");
      break;
    case Distribution::normal:
      p.mean = need("mean");
      p.sd = need("sd");
      forbid({"value", "low", "high", "values"});
      if (!(p.sd > 0)) throw L.error(line_of(*t.get("sd")), where + "sd", format_value(p.sd), "sd > 0");
      break;
    case Distribution::truncated_normal:
      p.mean = need("mean");
      p.sd = need("sd");
      p.low = need("low");
      p.high = need("high");
      forbid({"value", "values"});
      if (!(p.sd > 0)) throw L.error(line_of(*t.get("sd")), where + "sd", format_value(p.sd), "sd > 0");
      if (!(p.high > p.low)) throw L.error(line_of(*t.get("high")), where + "high", format_value(p.high), "high > low = " + format_value(p.low));
      break;
    case Distribution::integer_uniform: {
      forbid({"value", "mean", "sd", "values"});
      p.low = need("low");
      p.high = need("high");
      for (const char* k : {"low", "high"})
        if (!t.get(k)->is_integer()) throw L.error(line_of(*t.get(k)), where + k, show(*t.get(k)), "an integer for integer_uniform");
      if (!(p.high >= p.low)) throw L.error(line_of(*t.get("high")), where + "high", format_value(p.high), "high >= low = " + format_value(p.low));
      break;
    }
    case Distribution::choice:
    case Distribution::grid: {
      forbid({"value", "low", "high", "mean", "sd"});
      const auto* v = t.get("values");
      if (!v) throw L.error(table_line, where + "values", "(missing)", "a non-empty array of numbers");
      const auto* arr = v->as_array();
      if (!arr || arr->empty()) throw L.error(line_of(*v), where + "values", show(*v), "a non-empty array of numbers");
      for (const auto& e : *arr) {
        const double x = number(L, e, where + "values");
        if (!std::isfinite(x)) throw L.error(line_of(e), where + "values", format_value(x), "finite numbers");
        p.values.push_back(x);
      }
      break;
    }
  }
  if (p.target && p.target->integer) {
    if (!integer_valued(p))
      throw L.error(dl, where + "distribution", show(*dist),
                    "an integer distribution for the integer key " + p.name +
                        " (integer_uniform, or fixed, choice or grid with integer values)");
  }
  return p;
}

}  // namespace

Sweep parse_sweep(const std::string& text, const std::string& path) { return parse_sweep(text, path, StoredBase{}); }

Sweep parse_sweep(const std::string& text, const std::string& path, const StoredBase& stored) {
  const Located L{path};
  check_toml_text(text, path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": TOML syntax", "(text)",
                     std::string(e.description()));
  }
  check_keys(L, root, "", sweep_file_keys(""));
  const auto* sw = root.get("sweep");
  if (!sw || !sw->is_table()) throw L.error(1, "sweep", "(missing)", "a [sweep] table");
  const auto& t = *sw->as_table();
  const int tl = line_of(*sw);
  check_keys(L, t, "sweep.", sweep_file_keys("sweep"));
  Sweep s;
  s.path = path;
  s.text = text;
  auto str = [&](const char* k, bool required) -> std::string {
    const auto* n = t.get(k);
    if (!n) {
      if (required) throw L.error(tl, std::string("sweep.") + k, "(missing)", "a string");
      return {};
    }
    if (!n->as_string() || n->as_string()->get().empty()) throw L.error(line_of(*n), std::string("sweep.") + k, show(*n), "a non-empty string");
    return n->as_string()->get();
  };
  s.name = str("name", true);
  if (const auto at = control_char_at(s.name); at != std::string_view::npos)
    throw L.error(line_of(*t.get("name")), "sweep.name", "\"" + show_escaped(s.name) + "\"",
                  "a name without control characters (character " + std::to_string(at + 1) + " is one)");
  const std::string base = str("base", true);
  s.base_path = (std::filesystem::path(path).parent_path() / base).lexically_normal().string();
  try {
    if (!stored.text.empty()) {  // the store's copy
      s.base_path = stored.path;
      s.base_text = stored.text;
      s.base = parse_scenario(s.base_text, s.base_path);
    } else {
      // A regular file of a scenario's size: not a device, FIFO or folder a sweep file from elsewhere
      // may name (base = "/dev/zero" would be read until memory runs out, a FIFO would block).
      std::error_code ec;
      const auto st = std::filesystem::status(s.base_path, ec);
      if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
        throw InputError(s.base_path, "(not a regular file)", "a scenario file");
      if (std::filesystem::exists(st) && std::filesystem::file_size(s.base_path, ec) > kMaxScenarioBytes)
        throw InputError(s.base_path, std::to_string(std::filesystem::file_size(s.base_path, ec)) + " bytes",
                         "a scenario file of at most 16 MiB");
      s.base = load_scenario(s.base_path);
      std::ifstream bf(s.base_path, std::ios::binary);
      s.base_text.assign(std::istreambuf_iterator<char>(bf), std::istreambuf_iterator<char>());
      if (!bf && !bf.eof()) throw InputError(s.base_path, "(unreadable)", "a readable scenario file");
    }
  } catch (const InputError& e) {
    throw InputError(path + ":" + std::to_string(line_of(*t.get("base"))) + ": sweep.base", "\"" + base + "\"",
                     std::string("a valid scenario file (") + e.what() + ")");
  }
  // The reference on the base grid, once for every sample (core/reference_table.hpp); with the RK4
  // stage times, as a swept rho adds a worst-case term.
  if (s.base.model == "scara2") s.reference = paper_reference(s.base.sim, s.base.sim.integrator.stepper == StepperKind::rk4);
  if (const auto* d = t.get("design")) {
    static const std::map<std::string, Design> m = {{"random", Design::random}, {"lhs", Design::lhs},
                                                    {"sobol", Design::sobol}, {"grid", Design::grid}};
    if (!d->as_string() || !m.count(d->as_string()->get()))
      throw L.error(line_of(*d), "sweep.design", show(*d), "one of random, lhs, sobol, grid");
    s.design = m.at(d->as_string()->get());
  }
  if (const auto* n = t.get("seed")) {
    auto i = n->as_integer();
    if (!i || i->get() < 0) throw L.error(line_of(*n), "sweep.seed", show(*n), "an integer >= 0");
    s.seed = static_cast<std::uint64_t>(i->get());
  }
  // Controllers: names of the base scenario (default: all).
  if (const auto* c = t.get("controllers")) {
    const auto* arr = c->as_array();
    if (!arr || arr->empty()) throw L.error(line_of(*c), "sweep.controllers", show(*c), "a non-empty array of controller names");
    for (const auto& e : *arr) {
      const auto* es = e.as_string();
      bool known = false;
      std::string all;
      for (const auto& bc : s.base.controllers) {
        all += (all.empty() ? "" : ", ") + bc.name;
        known = known || (es && es->get() == bc.name);
      }
      if (!known) throw L.error(line_of(e), "sweep.controllers", show(e), "a controller of the base scenario: " + all);
      if (std::find(s.controllers.begin(), s.controllers.end(), es->get()) != s.controllers.end())
        throw L.error(line_of(e), "sweep.controllers", show(e), "each controller once");
      s.controllers.push_back(es->get());
    }
  } else {
    for (const auto& bc : s.base.controllers) s.controllers.push_back(bc.name);
  }
  // Theorem checks (proofs_checks/): "all" or an array of names.
  if (const auto* c = t.get("checks"); c && s.base.model != "scara2")
    throw L.error(line_of(*c), "sweep.checks", show(*c),
                  "no checks for robot.model = \"" + s.base.model + "\" (the sweep's theorem checks run on the SCARA; "
                  "a DFKI log's checks: sasmc replay --mode monitor)");
  if (const auto* c = t.get("checks")) {
    std::string all;
    for (const auto& ci : checks::check_catalogue()) all += (all.empty() ? "" : ", ") + std::string(ci.name);
    if (const auto* all_str = c->as_string()) {
      if (all_str->get() != "all") throw L.error(line_of(*c), "sweep.checks", show(*c), "\"all\" or an array of check names");
      for (const auto& ci : checks::check_catalogue()) s.checks.push_back(ci.name);
    } else if (const auto* arr = c->as_array(); arr && !arr->empty()) {
      for (const auto& e : *arr) {
        const auto* es = e.as_string();
        if (!es || !checks::find_check(es->get())) throw L.error(line_of(e), "sweep.checks", show(e), "a check name: " + all);
        if (std::find(s.checks.begin(), s.checks.end(), es->get()) != s.checks.end())
          throw L.error(line_of(e), "sweep.checks", show(e), "each check once");
        s.checks.push_back(es->get());
      }
    } else {
      throw L.error(line_of(*c), "sweep.checks", show(*c), "\"all\" or a non-empty array of check names");
    }
  }
  // Failure limits on the indices.
  if (const auto* lt = root.get("limits")) {
    if (!lt->is_table()) throw L.error(line_of(*lt), "limits", show(*lt), "a [limits] table of index = limit");
    const std::vector<std::string>& names = index_names(s.base.model);
    std::string all;
    for (const auto& k : names) all += (all.empty() ? "" : ", ") + k;
    for (const auto& [key, node] : *lt->as_table()) {
      const std::string k(key.str());
      const std::string field = "limits." + (k.find('[') == std::string::npos ? k : "\"" + k + "\"");
      const auto v = node.value<double>();
      if (!v || !std::isfinite(*v) || *v < 0.0 || node.is_boolean())
        throw L.error(line_of(node), field, show(node), "a finite limit >= 0 (the index's unit)");
      std::vector<std::string> metrics;
      if (std::find(names.begin(), names.end(), k) != names.end()) metrics.push_back(k);
      for (const auto& n : names)  // an index without [j]: every joint
        if (n.rfind(k + "[", 0) == 0) metrics.push_back(n);
      if (metrics.empty()) throw L.error(line_of(node), field, "(unknown index)", "an index of the store: " + all);
      for (const auto& m : metrics) {
        for (const auto& l : s.limits)
          if (l.metric == m)
            throw L.error(line_of(node), field, format_value(*v), "one limit per index (" + m + " has limits." + l.key + ")");
        s.limits.push_back({m, *v, k, line_of(node)});
      }
    }
  }
  // Parameters.
  if (const auto* ps = root.get("parameter")) {
    const auto* arr = ps->as_array();
    if (!arr) throw L.error(line_of(*ps), "parameter", show(*ps), "[[parameter]] tables");
    int i = 0;
    const auto tree = std::make_shared<const ScenarioTree>(s.base_text, s.base_path, s.controllers);
    // The scenario key an alias sets, so that a key path cannot set it a second time.
    static const std::map<std::string, std::string> alias_key = {
        {"payload", "robot.payload"}, {"m_p_hat0", "design.m_p_hat0"}, {"h_f", "design.h_f"},
        {"omega_f", "flexible_mode.omega_f"}, {"zeta_f", "flexible_mode.zeta_f"},
        {"velocity_cutoff_hz", "sensor.velocity_cutoff_hz"}};
    std::map<std::string, std::string> set_by;  // parser key (element) -> the parameter that sets it
    for (const auto& e : *arr) {
      if (!e.is_table()) throw L.error(line_of(e), "parameter[" + std::to_string(i) + "]", show(e), "a table");
      auto p = parse_parameter(L, *e.as_table(), i, line_of(e), *tree);
      for (const auto& q : s.parameters)
        if (q.name == p.name) throw L.error(p.line, "parameter[" + std::to_string(i) + "].name", "\"" + p.name + "\"", "each parameter once");
      if (p.name == "m_p_hat0" && s.base.model != "scara2")
        throw L.error(p.line, "parameter[" + std::to_string(i) + "].name", "\"m_p_hat0\"",
                      "an alias of robot.model = \"scara2\" (the base is \"" + s.base.model +
                          "\"; its initial estimate: design.nominal_error)");
      std::vector<std::string> keys;
      if (p.target)
        for (const auto& k : p.target->keys) keys.push_back(k + (p.target->element >= 0 ? "[" + std::to_string(p.target->element) + "]" : ""));
      else if (alias_key.count(p.name))
        keys.push_back(alias_key.at(p.name));
      for (const auto& k : keys) {
        if (const auto it = set_by.find(k); it != set_by.end())
          throw L.error(p.line, "parameter[" + std::to_string(i) + "].name", "\"" + p.name + "\"",
                        "a key no other parameter sets (" + k + " is set by " + it->second + ")");
        set_by.emplace(k, p.name);
      }
      if (p.target) s.tree = tree;
      if (s.design == Design::grid && p.distribution != Distribution::grid && p.distribution != Distribution::fixed)
        throw L.error(p.line, "parameter[" + std::to_string(i) + "].distribution", "(not grid)", "grid or fixed with design = \"grid\"");
      if (s.design != Design::grid && p.distribution == Distribution::grid)
        throw L.error(p.line, "parameter[" + std::to_string(i) + "].distribution", "\"grid\"", "design = \"grid\" in [sweep] for grid parameters");
      s.parameters.push_back(std::move(p));
      ++i;
    }
    // Ties: to a parameter with a distribution of its own.
    for (std::size_t j = 0; j < s.parameters.size(); ++j) {
      auto& p = s.parameters[j];
      if (p.same_as.empty()) continue;
      std::string all;
      for (std::size_t k = 0; k < s.parameters.size(); ++k) {
        if (k == j || !s.parameters[k].same_as.empty()) continue;
        all += (all.empty() ? "" : ", ") + s.parameters[k].name;
        if (s.parameters[k].name == p.same_as) p.tied_to = static_cast<int>(k);
      }
      if (p.tied_to < 0)
        throw L.error(p.line, "parameter[" + std::to_string(j) + "].same_as", "\"" + p.same_as + "\"",
                      "the name of another parameter with a distribution" + (all.empty() ? std::string() : " (" + all + ")"));
      if (p.target && p.target->integer && !integer_valued(s.parameters[static_cast<std::size_t>(p.tied_to)]))
        throw L.error(p.line, "parameter[" + std::to_string(j) + "].same_as", "\"" + p.same_as + "\"",
                      "a parameter with integer values for the integer key " + p.name);
    }
  }
  // Samples: given, or the grid's size.
  const auto* n = t.get("samples");
  if (s.design == Design::grid) {
    long size = 1;
    for (std::size_t j = 0; j < s.parameters.size(); ++j) {
      const auto& p = s.parameters[j];
      if (p.distribution != Distribution::grid) continue;
      const long m = static_cast<long>(p.values.size());
      long next = 0;
      const bool overflow = __builtin_mul_overflow(size, m, &next);
      if (overflow || next > kMaxSweepSamples)
        throw L.error(p.line, "parameter[" + std::to_string(j) + "].values", std::to_string(m) + " values",
                      "a grid of at most 1e8 points (the limit of sweep.samples), the product of the grid "
                      "parameters' value counts: here " +
                          (overflow ? std::string("more than 2^63") : std::to_string(next)) + " points so far");
      size = next;
    }
    if (n) throw L.error(line_of(*n), "sweep.samples", show(*n), "no samples with design = \"grid\" (it has " + std::to_string(size) + " points)");
    s.samples = size;
  } else {
    if (!n) throw L.error(tl, "sweep.samples", "(missing)", "an integer >= 1");
    auto i = n->as_integer();
    if (!i || i->get() < 1 || i->get() > kMaxSweepSamples) throw L.error(line_of(*n), "sweep.samples", show(*n), "an integer in [1, 1e8]");
    s.samples = static_cast<long>(i->get());
  }
  // Failure definitions (sasmc estimate).
  if (const auto* f = t.get("failure")) {
    const auto* fs = f->as_string();
    if (!fs || (fs->get() != "any" && fs->get() != "all")) throw L.error(line_of(*f), "sweep.failure", show(*f), "\"any\" or \"all\" (how the [[failure]] conditions combine)");
    s.failure_all = fs->get() == "all";
  }
  for (const auto& l : s.limits) {
    Sweep::Failure c;
    c.kind = Sweep::Failure::Kind::index;
    c.metric = l.metric;
    c.above = l.above;
    c.line = l.line;
    c.text = l.metric + " > " + short_value(l.above) + " (limits." + l.key + ")";
    s.failures.push_back(c);
  }
  if (const auto* fa = root.get("failure")) {
    const auto* arr = fa->as_array();
    if (!arr) throw L.error(line_of(*fa), "failure", show(*fa), "[[failure]] tables");
    const std::vector<std::string>& index_names = sasmc::index_names(s.base.model);
    int fi = 0;
    for (const auto& e : *arr) {
      const std::string where = "failure[" + std::to_string(fi) + "].";
      if (!e.is_table()) throw L.error(line_of(e), "failure[" + std::to_string(fi) + "]", show(e), "a table");
      const auto& ft = *e.as_table();
      check_keys(L, ft, where, sweep_file_keys("failure"));
      Sweep::Failure c;
      c.line = line_of(e);
      int kinds = 0;
      for (const char* k : {"index", "status", "check", "parameter"}) kinds += ft.get(k) != nullptr;
      if (kinds != 1)
        throw L.error(c.line, where + "index", kinds == 0 ? "(missing)" : "(several)",
                      "exactly one of index (with above), status, check or parameter (with above)");
      auto text_of = [&](const char* k) -> std::string {
        const auto* node = ft.get(k);
        if (!node->as_string() || node->as_string()->get().empty()) throw L.error(line_of(*node), where + k, show(*node), "a non-empty string");
        return node->as_string()->get();
      };
      auto above = [&]() {
        const auto* node = ft.get("above");
        if (!node) throw L.error(c.line, where + "above", "(missing)", "a finite number (the failure is a value above it)");
        const double v = number(L, *node, where + "above");
        if (!std::isfinite(v)) throw L.error(line_of(*node), where + "above", show(*node), "a finite number");
        return v;
      };
      if (ft.get("index")) {
        c.kind = Sweep::Failure::Kind::index;
        c.metric = text_of("index");
        if (std::find(index_names.begin(), index_names.end(), c.metric) == index_names.end()) {
          std::string all;
          for (const auto& k : index_names) all += (all.empty() ? "" : ", ") + k;
          throw L.error(line_of(*ft.get("index")), where + "index", show(*ft.get("index")), "an index of the store: " + all);
        }
        c.above = above();
        c.text = c.metric + " > " + short_value(c.above);
      } else if (ft.get("status")) {
        c.kind = Sweep::Failure::Kind::status;
        c.status = text_of("status");
        if (c.status != "diverged" && c.status != "failed")
          throw L.error(line_of(*ft.get("status")), where + "status", show(*ft.get("status")), "\"diverged\" or \"failed\"");
        if (ft.get("above")) throw L.error(line_of(*ft.get("above")), where + "above", show(*ft.get("above")), "no above with status");
        c.text = "status " + c.status;
      } else if (ft.get("check")) {
        c.kind = Sweep::Failure::Kind::check;
        c.check = text_of("check");
        if (!checks::find_check(c.check)) {
          std::string all;
          for (const auto& ci : checks::check_catalogue()) all += (all.empty() ? "" : ", ") + std::string(ci.name);
          throw L.error(line_of(*ft.get("check")), where + "check", show(*ft.get("check")), "a check name: " + all);
        }
        if (std::find(s.checks.begin(), s.checks.end(), c.check) == s.checks.end())
          throw L.error(line_of(*ft.get("check")), where + "check", show(*ft.get("check")),
                        "a check the sweep runs (add it to sweep.checks)");
        if (ft.get("above")) throw L.error(line_of(*ft.get("above")), where + "above", show(*ft.get("above")), "no above with check");
        c.text = c.check + " violated";
      } else {
        c.kind = Sweep::Failure::Kind::parameter;
        const std::string name = text_of("parameter");
        std::string all;
        for (std::size_t j = 0; j < s.parameters.size(); ++j) {
          all += (all.empty() ? "" : ", ") + s.parameters[j].name;
          if (s.parameters[j].name == name) c.parameter = static_cast<int>(j);
        }
        if (c.parameter < 0)
          throw L.error(line_of(*ft.get("parameter")), where + "parameter", show(*ft.get("parameter")),
                        "a parameter of the sweep" + (all.empty() ? std::string() : " (" + all + ")"));
        c.above = above();
        c.text = name + " > " + short_value(c.above);
      }
      if (const auto* cn = ft.get("controller")) {
        if (c.kind == Sweep::Failure::Kind::parameter)
          throw L.error(line_of(*cn), where + "controller", show(*cn), "no controller for a parameter condition");
        c.controller = text_of("controller");
        if (std::find(s.controllers.begin(), s.controllers.end(), c.controller) == s.controllers.end()) {
          std::string all;
          for (const auto& n2 : s.controllers) all += (all.empty() ? "" : ", ") + n2;
          throw L.error(line_of(*cn), where + "controller", show(*cn), "a controller of the sweep: " + all);
        }
        c.text += " (" + c.controller + ")";
      }
      s.failures.push_back(std::move(c));
      ++fi;
    }
  }
  // Every sample must be admissible at least at the nominal point: check sample 0 now.
  if (s.base.model == "dfki") (void)dfki_sample_setup(s, 0, sample_point(s, 0));
  else (void)sample_setup(s, 0, sample_point(s, 0));
  return s;
}

Sweep load_sweep(const std::string& path) { return parse_sweep(read_file(path), path); }

std::string limits_exceeded(const Sweep& s, const std::vector<std::pair<std::string, double>>& metrics) {
  std::string out;
  for (const auto& l : s.limits)
    for (const auto& [k, v] : metrics)
      if (k == l.metric && std::isfinite(v) && v > l.above)
        out += (out.empty() ? "" : "; ") + k + " = " + format_value(v) + " > " + format_value(l.above) + " (limits." + l.key + ")";
  return out;
}

bool failure_on_parameters_only(const Sweep& s) {
  return !s.failures.empty() && std::all_of(s.failures.begin(), s.failures.end(), [](const Sweep::Failure& f) {
           return f.kind == Sweep::Failure::Kind::parameter;
         });
}

namespace {
// 1 + (v − above) / |above| (1 exactly at the threshold; |above| = 1 for a threshold of 0).
double relative_to(double v, double above) { return 1.0 + (v - above) / (above != 0.0 ? std::abs(above) : 1.0); }
}  // namespace

double failure_performance(const Sweep& s, const std::vector<double>& values, const std::vector<ResultRow>& rows) {
  if (s.failures.empty())
    throw InputError(s.path, "(no failure defined)", "[[failure]] tables or [limits] saying what a failed sample is");
  const double inf = std::numeric_limits<double>::infinity();
  double combined = s.failure_all ? inf : -inf;
  for (const auto& f : s.failures) {
    double y = -inf;
    if (f.kind == Sweep::Failure::Kind::parameter) {
      y = relative_to(values[static_cast<std::size_t>(f.parameter)], f.above);
    } else {
      for (const auto& r : rows) {
        if (!f.controller.empty() && r.controller != f.controller) continue;
        double yr = 0.0;
        switch (f.kind) {
          case Sweep::Failure::Kind::index: {
            if (r.status != "ok" && r.status != "failed_limit") { yr = inf; break; }  // no indices to bound
            const auto m = std::find_if(r.metrics.begin(), r.metrics.end(), [&](const auto& p) { return p.first == f.metric; });
            yr = m == r.metrics.end() || std::isnan(m->second) ? inf : relative_to(m->second, f.above);
            break;
          }
          case Sweep::Failure::Kind::status: yr = r.status == f.status ? 1.0 : 0.0; break;
          case Sweep::Failure::Kind::check: {
            double verdict = std::numeric_limits<double>::quiet_NaN(), margin = verdict;
            for (const auto& [k, v] : r.metrics) {
              if (k == "check." + f.check + ".verdict") verdict = v;
              if (k == "check." + f.check + ".margin") margin = v;
            }
            if (verdict == 1.0) yr = 1.0 + std::tanh(std::isnan(margin) ? 1.0 : std::max(0.0, -margin));
            else yr = std::min(1.0 - 1e-12, std::isnan(margin) ? 0.0 : 1.0 - std::tanh(std::max(0.0, margin)));
            break;
          }
          case Sweep::Failure::Kind::parameter: break;
        }
        y = std::max(y, yr);
      }
    }
    combined = s.failure_all ? std::min(combined, y) : std::max(combined, y);
  }
  return combined;
}

std::string sweep_hash(const Sweep& s) { return digest_hex(s.text + std::string("\0base scenario\0", 15) + s.base_text); }

namespace {

// Inverse CDF of a parameter's distribution at u ∈ [0, 1).
double map_unit(const SweepParameter& p, double u) {
  switch (p.distribution) {
    case Distribution::fixed: return p.value;
    case Distribution::uniform: return p.low + u * (p.high - p.low);
    case Distribution::log_uniform: return std::exp(std::log(p.low) + u * (std::log(p.high) - std::log(p.low)));
    case Distribution::normal: {
      const boost::math::normal_distribution<double> nd(p.mean, p.sd);
      return boost::math::quantile(nd, std::clamp(u, 1e-16, 1.0 - 1e-16));
    }
    case Distribution::truncated_normal: {
      const boost::math::normal_distribution<double> nd(p.mean, p.sd);
      const double a = boost::math::cdf(nd, p.low), b = boost::math::cdf(nd, p.high);
      return std::clamp(boost::math::quantile(nd, std::clamp(a + u * (b - a), 1e-16, 1.0 - 1e-16)), p.low, p.high);
    }
    case Distribution::integer_uniform: {
      const double n = p.high - p.low + 1.0;
      return p.low + std::min(n - 1.0, std::floor(u * n));
    }
    case Distribution::choice:
    case Distribution::grid: {
      const auto k = std::min(p.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(p.values.size())));
      return p.values[k];
    }
  }
  return p.value;
}

}  // namespace

namespace {
void tie(const Sweep& s, std::vector<double>& out) {
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to >= 0) out[j] = out[static_cast<std::size_t>(s.parameters[j].tied_to)];
}
}  // namespace

std::vector<double> sample_point(const Sweep& s, long i) {
  std::vector<double> out(s.parameters.size());
  if (s.design == Design::grid) {
    long r = i;  // mixed-radix index, the first parameter varying fastest
    for (std::size_t j = 0; j < s.parameters.size(); ++j) {
      const auto& p = s.parameters[j];
      if (p.tied_to >= 0) continue;
      if (p.distribution == Distribution::fixed) { out[j] = p.value; continue; }
      const long m = static_cast<long>(p.values.size());
      out[j] = p.values[static_cast<std::size_t>(r % m)];
      r /= m;
    }
    tie(s, out);
    return out;
  }
  // The design's axes: the parameters with a distribution of their own (ties copy theirs).
  std::size_t axes = 0;
  for (const auto& p : s.parameters) axes += p.tied_to < 0;
  const auto d = static_cast<unsigned>(std::max<std::size_t>(1, axes));
  std::vector<double> u(s.parameters.size());
  if (s.design == Design::sobol) {
    // Point i of Sobol's sequence (skipping the origin), randomly shifted by the seed
    // (Cranley–Patterson rotation), so that different seeds give different designs.
    boost::random::sobol q(d);
    q.seed(static_cast<boost::uintmax_t>(i + 1));
    for (std::size_t j = 0; j < u.size(); ++j) {
      if (s.parameters[j].tied_to >= 0) continue;
      const double x = static_cast<double>(q()) / 18446744073709551616.0;  // 2^64
      const double shift = RandomStream(s.seed, 0, "sobol/" + s.parameters[j].name).uniform(0);
      u[j] = std::fmod(x + shift, 1.0);
    }
  } else if (s.design == Design::lhs) {
    // Latin hypercube: stratum π_j(i) of n for parameter j, π_j a seeded permutation computed
    // from sorting per-stratum keys (independent of thread and order), jittered in the stratum.
    for (std::size_t j = 0; j < u.size(); ++j) {
      if (s.parameters[j].tied_to >= 0) continue;
      const RandomStream perm(s.seed, 0, "lhs/" + s.parameters[j].name);
      // rank of key(i) among keys(0..n-1): O(n) per call
      const std::uint64_t ki = perm.bits(static_cast<std::uint64_t>(i));
      long rank = 0;
      for (long m = 0; m < s.samples; ++m) {
        const std::uint64_t km = perm.bits(static_cast<std::uint64_t>(m));
        rank += (km < ki) || (km == ki && m < i);
      }
      const double jitter = RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0);
      u[j] = (static_cast<double>(rank) + jitter) / static_cast<double>(s.samples);
    }
  } else {
    for (std::size_t j = 0; j < u.size(); ++j)
      if (s.parameters[j].tied_to < 0)
        u[j] = RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0);
  }
  for (std::size_t j = 0; j < u.size(); ++j)
    if (s.parameters[j].tied_to < 0) out[j] = map_unit(s.parameters[j], u[j]);
  tie(s, out);
  return out;
}

std::vector<std::size_t> design_axes(const Sweep& s) {
  std::vector<std::size_t> a;
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to < 0 && s.parameters[j].distribution != Distribution::fixed) a.push_back(j);
  return a;
}

std::vector<double> values_at(const Sweep& s, const std::vector<double>& u_axes) {
  const auto axes = design_axes(s);
  std::vector<double> out(s.parameters.size());
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to < 0) out[j] = s.parameters[j].value;  // fixed (the axes are set below)
  for (std::size_t a = 0; a < axes.size(); ++a) out[axes[a]] = map_unit(s.parameters[axes[a]], u_axes[a]);
  tie(s, out);
  return out;
}

std::vector<double> random_unit_point(const Sweep& s, long i) {
  std::vector<double> u;
  for (std::size_t j : design_axes(s))
    u.push_back(RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0));
  return u;
}

namespace {

// The scenario of sample i: the key paths through the scenario parser, then the aliases on its
// result, the sweep's seed and the sample's stream, and only the sweep's controllers, in its order.
Scenario sample_scenario(const Sweep& s, long i, const std::vector<double>& values) {
  // Key paths first, through the scenario parser; the aliases then act on its result.
  std::vector<const KeyTarget*> targets;
  std::vector<double> target_values;
  std::vector<std::size_t> target_param;
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].target) {
      targets.push_back(s.parameters[j].target.get());
      target_values.push_back(values[j]);
      target_param.push_back(j);
    }
  Scenario sc = s.base;
  if (!targets.empty()) {
    try {
      sc = s.tree->with(targets, target_values);
    } catch (const KeyValueError& e) {
      const int line = s.parameters[target_param[e.target() < targets.size() ? e.target() : 0]].line;
      throw InputError(s.path + ":" + std::to_string(line) + ": sample " + std::to_string(i) + ": " + e.field(), e.value(),
                       e.expected());
    }
  }
  sc.effects.seed = s.seed;  // common random numbers: every controller of sample i sees one realisation
  sc.effects.sample = static_cast<std::uint64_t>(i);
  bool redo_controllers = false;
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const std::string& k = s.parameters[j].name;
    const double v = values[j];
    const std::string field = "sample " + std::to_string(i) + ": " + k;
    if (k == "payload") { require_nonnegative(field, v); sc.payload = v; }
    else if (k == "m_p_hat0") { sc.design.m_p_hat0 = v; redo_controllers = true; }
    else if (k == "h_f") { require_nonnegative(field, v); sc.design.h_f = v; sc.dfki_design.h_f = v; redo_controllers = true; }
    else if (k == "rho") {
      require_nonnegative(field, v);
      auto it = std::find_if(sc.effects.disturbances.begin(), sc.effects.disturbances.end(),
                             [](const auto& d) { return d.kind == DisturbanceKind::worst_case; });
      if (it == sc.effects.disturbances.end()) {
        Disturbance<2> w;
        w.kind = DisturbanceKind::worst_case;
        sc.effects.disturbances.push_back(w);
        it = sc.effects.disturbances.end() - 1;
      }
      it->rho = v;
    } else if (k == "noise_std") { require_nonnegative(field, v); sc.effects.sensor.noise_std.setConstant(v); }
    else if (k == "omega_f") { require_positive(field, v); sc.effects.flexible_mode.enabled = true; sc.effects.flexible_mode.omega_f = v; }
    else if (k == "zeta_f") { require_nonnegative(field, v); sc.effects.flexible_mode.enabled = true; sc.effects.flexible_mode.zeta_f = v; }
    else if (k == "friction_scale") { require_nonnegative(field, v); sc.effects.friction.F_v *= v; sc.effects.friction.F_c *= v; }
    else if (k == "velocity_cutoff_hz") { require_positive(field, v); sc.effects.sensor.velocity_cutoff_hz = v; }
  }
  // Design changes reach the controllers, also where the scenario overrides h_f or the estimate.
  if (redo_controllers) {
    for (auto& c : sc.controllers) {
      for (std::size_t j = 0; j < s.parameters.size(); ++j) {
        if (s.parameters[j].name == "h_f") {
          c.params.robust.h_f = values[j];
          c.dfki_params.robust.h_f = values[j];
        }
        if (s.parameters[j].name == "m_p_hat0") c.params.beta_nominal[Scara2::estimated[0]] = values[j];
      }
      if (sc.model == "dfki") c.dfki_params.validate();
      else c.params.validate();
    }
  }
  // Keep only the sweep's controllers, in the sweep's order.
  std::vector<ControllerSpec> kept;
  for (const auto& name : s.controllers)
    for (const auto& c : sc.controllers)
      if (c.name == name) kept.push_back(c);
  sc.controllers = std::move(kept);
  return sc;
}

}  // namespace

RunSetup sample_setup(const Sweep& s, long i, const std::vector<double>& values) {
  return make_setup(sample_scenario(s, i, values), s.reference);
}

DfkiRunSetup dfki_sample_setup(const Sweep& s, long i, const std::vector<double>& values) {
  return make_dfki_setup(sample_scenario(s, i, values));
}

}  // namespace sasmc

namespace sasmc {

std::string sample_scenario_text(const Sweep& s, long i, const std::vector<double>& values) {
  // The tree the key paths act on; a sweep of aliases alone has none yet.
  std::shared_ptr<const ScenarioTree> tree = s.tree;
  if (!tree) tree = std::make_shared<const ScenarioTree>(s.base_text, s.base_path, s.controllers);
  // The key paths first, as sample_setup applies them; the aliases act on what they give.
  std::vector<const KeyTarget*> targets;
  std::vector<double> vals;
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].target) {
      targets.push_back(s.parameters[j].target.get());
      vals.push_back(values[j]);
    }
  const Scenario sc = targets.empty() ? s.base : tree->with(targets, vals);
  std::vector<KeyTarget> alias_targets;  // owned here; `targets` points into it after the loop
  std::vector<double> alias_vals;
  std::string appended;
  auto key = [&](const std::string& k, int element, double v) {
    alias_targets.push_back(KeyTarget{k, {k}, element, false});
    alias_vals.push_back(v);
  };
  auto full = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    std::string t = os.str();
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  };
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const auto& p = s.parameters[j];
    if (p.target) continue;
    const double v = values[j];
    const std::string& k = p.name;
    if (k == "payload") key("robot.payload", -1, v);
    else if (k == "m_p_hat0") key("design.m_p_hat0", -1, v);
    else if (k == "h_f") {
      key("design.h_f", -1, v);
      // sample_setup sets every controller's h_f, also where the scenario overrides it.
      try {
        const KeyTarget every = tree->resolve("controller.*.h_f");
        for (const auto& ck : every.keys) key(ck, -1, v);
      } catch (const std::invalid_argument&) {
      }
    } else if (k == "rho") {
      const auto& ds = sc.effects.disturbances;
      const auto it = std::find_if(ds.begin(), ds.end(), [](const auto& d) { return d.kind == DisturbanceKind::worst_case; });
      if (it != ds.end()) key("disturbance[" + std::to_string(it - ds.begin()) + "].rho", -1, v);
      else appended += "[[disturbance]]\nkind = \"worst_case\"\nrho = " + full(v) + "\n";
    } else if (k == "noise_std") {
      key("sensor.noise_std", 0, v);
      key("sensor.noise_std", 1, v);
    } else if (k == "omega_f" || k == "zeta_f") {
      key("flexible_mode." + k, -1, v);
      const bool other_swept = std::any_of(s.parameters.begin(), s.parameters.end(), [&](const SweepParameter& q) {
        return q.name == (k == "omega_f" ? "zeta_f" : "omega_f");
      });
      if (!other_swept && !sc.effects.flexible_mode.enabled) {  // the alias enables the mode with the other's default
        if (k == "zeta_f") key("flexible_mode.omega_f", -1, sc.effects.flexible_mode.omega_f);
      }
    } else if (k == "friction_scale") {
      const auto& f = sc.effects.friction;
      for (int e = 0; e < 2; ++e) {
        key("friction.F_v", e, f.F_v[e] * v);
        key("friction.F_c", e, f.F_c[e] * v);
      }
    } else if (k == "velocity_cutoff_hz") {
      // Without a filtered velocity the cutoff has no effect (and the scenario file may not name it).
      if (sc.effects.sensor.velocity == VelocitySource::filtered_difference) key("sensor.velocity_cutoff_hz", -1, v);
    }
  }
  for (std::size_t a = 0; a < alias_targets.size(); ++a) {
    targets.push_back(&alias_targets[a]);
    vals.push_back(alias_vals[a]);
  }
  std::string text;
  try {
    text = tree->text_with(targets, vals,
                           {{"simulation.seed", static_cast<std::int64_t>(s.seed)}, {"simulation.sample", static_cast<std::int64_t>(i)}},
                           appended);
  } catch (const KeyValueError& e) {
    throw InputError(s.path + ": sample " + std::to_string(i) + ": " + e.field(), e.value(), e.expected());
  }
  std::ostringstream head;
  head.precision(17);
  head << "# Sample " << i << " of sweep \"" << s.name << "\" (" << s.path << "), seed " << s.seed
       << ", written by sasmc sample.\n# The base scenario " << s.base_path << " with";
  for (std::size_t j = 0; j < s.parameters.size(); ++j) head << (j ? ", " : " ") << s.parameters[j].name << " = " << values[j];
  head << (s.parameters.empty() ? " nothing changed" : "") << ";\n# `sasmc run` of this file gives the sample's rows of the store.\n\n";
  return head.str() + text;
}

}  // namespace sasmc
