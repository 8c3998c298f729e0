// A sample's scenario (sweep.hpp): the base with the sample's parameter values (key paths through the
// scenario parser, then the aliases), its set-ups for the SCARA and the DFKI arm, and its scenario
// file (sasmc sample).
#include <algorithm>
#include <memory>
#include <sstream>

#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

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
