// parse_sweep (sweep.hpp): a sweep file's tables in a fixed order, each function with the keys it
// reads ([sweep], [limits], [[failure]]; [[parameter]] in sweep_parameters.cpp), with located
// messages (sweep_file_internal.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "short_number.hpp"
#include "sweep_file_internal.hpp"
#include "sasmc/core/names.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/analysis/sweep/sweep_schema.hpp"
#include "sasmc/proofs_checks/checks.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

namespace sweep_file {

toml::table read_tree(const Located& L, const std::string& text) {
  check_toml_text(text, L.path);
  toml::table root;
  try {
    root = toml::parse(text, L.path);
  } catch (const toml::parse_error& e) {
    throw InputError(L.path + ":" + std::to_string(line_of(e)) + ": TOML syntax", "(text)",
                     std::string(e.description()));
  }
  check_keys(L, root, "", sweep_file_keys(""));
  return root;
}

SweepTable sweep_table(const Located& L, const toml::table& root) {
  const auto* sw = root.get("sweep");
  if (!sw || !sw->is_table()) throw L.error(1, "sweep", "(missing)", "a [sweep] table");
  const auto& t = *sw->as_table();
  check_keys(L, t, "sweep.", sweep_file_keys("sweep"));
  return {t, line_of(*sw)};
}

namespace {

// A string key of [sweep]: non-empty; "" when absent and not required.
std::string sweep_string(const Located& L, const SweepTable& sw, const char* k, bool required) {
  const auto* n = sw.t.get(k);
  if (!n) {
    if (required) throw L.error(sw.line, std::string("sweep.") + k, "(missing)", "a string");
    return {};
  }
  if (!n->as_string() || n->as_string()->get().empty()) throw L.error(line_of(*n), std::string("sweep.") + k, show(*n), "a non-empty string");
  return n->as_string()->get();
}

}  // namespace

void parse_name(const Located& L, const SweepTable& sw, Sweep& s) {
  s.name = sweep_string(L, sw, "name", true);
  if (const auto at = control_char_at(s.name); at != std::string_view::npos)
    throw L.error(line_of(*sw.t.get("name")), "sweep.name", "\"" + show_escaped(s.name) + "\"",
                  "a name without control characters (character " + std::to_string(at + 1) + " is one)");
}

void parse_base(const Located& L, const SweepTable& sw, const StoredBase& stored, Sweep& s) {
  const std::string base = sweep_string(L, sw, "base", true);
  s.base_path = (std::filesystem::path(L.path).parent_path() / base).lexically_normal().string();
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
    throw InputError(L.path + ":" + std::to_string(line_of(*sw.t.get("base"))) + ": sweep.base", "\"" + base + "\"",
                     std::string("a valid scenario file (") + e.what() + ")");
  }
  // The reference on the base grid, once for every sample (core/reference_table.hpp); with the RK4
  // stage times, as a swept rho adds a worst-case term.
  if (s.base.model == "scara2") s.reference = paper_reference(s.base.sim, s.base.sim.integrator.stepper == StepperKind::rk4);
}

void parse_design(const Located& L, const SweepTable& sw, Sweep& s) {
  if (const auto* d = sw.t.get("design")) {
    static const std::map<std::string, Design> m = {{"random", Design::random}, {"lhs", Design::lhs},
                                                    {"sobol", Design::sobol}, {"grid", Design::grid}};
    if (!d->as_string() || !m.count(d->as_string()->get()))
      throw L.error(line_of(*d), "sweep.design", show(*d), "one of random, lhs, sobol, grid");
    s.design = m.at(d->as_string()->get());
  }
}

void parse_seed(const Located& L, const SweepTable& sw, Sweep& s) {
  if (const auto* n = sw.t.get("seed")) {
    auto i = n->as_integer();
    if (!i || i->get() < 0) throw L.error(line_of(*n), "sweep.seed", show(*n), "an integer >= 0");
    s.seed = static_cast<std::uint64_t>(i->get());
  }
}

// Controllers: names of the base scenario (default: all).
void parse_controllers(const Located& L, const SweepTable& sw, Sweep& s) {
  if (const auto* c = sw.t.get("controllers")) {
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
}

// Theorem checks (proofs_checks/): "all" or an array of names.
void parse_checks(const Located& L, const SweepTable& sw, Sweep& s) {
  if (const auto* c = sw.t.get("checks"); c && s.base.model != "scara2")
    throw L.error(line_of(*c), "sweep.checks", show(*c),
                  "no checks for robot.model = \"" + s.base.model + "\" (the sweep's theorem checks run on the SCARA; "
                  "a DFKI log's checks: sasmc replay --mode monitor)");
  if (const auto* c = sw.t.get("checks")) {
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
}

// Failure limits on the indices.
void parse_limits(const Located& L, const toml::table& root, Sweep& s) {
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
}

// Samples: given, or the grid's size.
void parse_samples(const Located& L, const SweepTable& sw, Sweep& s) {
  const auto* n = sw.t.get("samples");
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
    if (!n) throw L.error(sw.line, "sweep.samples", "(missing)", "an integer >= 1");
    auto i = n->as_integer();
    if (!i || i->get() < 1 || i->get() > kMaxSweepSamples) throw L.error(line_of(*n), "sweep.samples", show(*n), "an integer in [1, 1e8]");
    s.samples = static_cast<long>(i->get());
  }
}

namespace {

// One [[failure]] table, failure[fi]: exactly one of index (with above), status, check or parameter
// (with above), and for a run condition optionally controller.
Sweep::Failure parse_failure(const Located& L, const toml::node& e, int fi, const Sweep& s) {
  const std::vector<std::string>& index_names = sasmc::index_names(s.base.model);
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
  return c;
}

}  // namespace

// Failure definitions (sasmc estimate).
void parse_failures(const Located& L, const SweepTable& sw, const toml::table& root, Sweep& s) {
  if (const auto* f = sw.t.get("failure")) {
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
    int fi = 0;
    for (const auto& e : *arr) s.failures.push_back(parse_failure(L, e, fi++, s));
  }
}

}  // namespace sweep_file

Sweep parse_sweep(const std::string& text, const std::string& path) { return parse_sweep(text, path, StoredBase{}); }

Sweep parse_sweep(const std::string& text, const std::string& path, const StoredBase& stored) {
  using namespace sweep_file;
  const Located L{path};
  const toml::table root = read_tree(L, text);
  const SweepTable sw = sweep_table(L, root);
  Sweep s;
  s.path = path;
  s.text = text;
  parse_name(L, sw, s);
  parse_base(L, sw, stored, s);
  parse_design(L, sw, s);
  parse_seed(L, sw, s);
  parse_controllers(L, sw, s);
  parse_checks(L, sw, s);
  parse_limits(L, root, s);
  parse_parameters(L, root, s);
  parse_samples(L, sw, s);
  parse_failures(L, sw, root, s);
  // Every sample must be admissible at least at the nominal point: check sample 0 now.
  if (s.base.model == "dfki") (void)dfki_sample_setup(s, 0, sample_point(s, 0));
  else (void)sample_setup(s, 0, sample_point(s, 0));
  return s;
}

}  // namespace sasmc
