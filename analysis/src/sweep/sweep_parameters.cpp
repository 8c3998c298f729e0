// The [[parameter]] tables of a sweep file (sweep_file_internal.hpp): each table's name, its
// distribution and the keys that distribution takes, or same_as; then the checks across tables (each
// parameter and each scenario key once, grid parameters with the grid design) and the ties.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <utility>

#include "sweep_file_internal.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/analysis/sweep/sweep_schema.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::sweep_file {

namespace {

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

// Ties: to a parameter with a distribution of its own.
void tie_parameters(const Located& L, Sweep& s) {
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

}  // namespace

// Parameters.
void parse_parameters(const Located& L, const toml::table& root, Sweep& s) {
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
        for (const auto& k : p.target->keys) {
          // Appended piece by piece: "[" + std::to_string(...) trips GCC 12's -Wrestrict false
          // positive (bug 105651) in the inlined string insert.
          std::string key = k;
          if (p.target->element >= 0) key.append("[").append(std::to_string(p.target->element)).append("]");
          keys.push_back(std::move(key));
        }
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
    tie_parameters(L, s);
  }
}

}  // namespace sasmc::sweep_file
