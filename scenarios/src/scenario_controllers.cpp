// The scenario file parser's [[controller]] tables: the preset (the SCARA's of 6-4 or the DFKI arm's),
// the law's kinds, the gains they use, and core errors mapped back to the file's keys.
#include <algorithm>
#include <map>
#include <type_traits>

#include "scenario_parser.hpp"

namespace sasmc::scenario_parser {

// -- controllers ----------------------------------------------------------------------------

void Parser::parse_controllers(const toml::table& root, Scenario& s) {
  const std::vector<Table> tables = array_of_tables(root, "controller");
  std::string presets;
  for (const auto& n : preset_names()) presets += (presets.empty() ? "" : ", ") + quote(n);
  if (tables.empty()) {
    const toml::node* n = root.get("controller");
    fail(n ? line_of(*n) : 1, "controller", "(missing)",
         "at least one [[controller]] table with a preset (one of " + presets + ")");
  }
  std::map<std::string, std::string> names;  // name -> key of the controller that has it
  std::map<std::string, std::string> stems;  // file_stem -> name
  for (const Table& t : tables) {
    ControllerSpec c = parse_controller(t, s, presets);
    const int name_line = t.has("name") ? line_of(*t.get("name")) : t.line;
    if (const auto it = names.find(c.name); it != names.end())
      fail(name_line, t.sub("name"), quote(c.name),
           "a name unique among the controllers (" + it->second + " has it" +
               (t.has("name") ? std::string(")") : std::string("; the default name is the preset)")));
    names.emplace(c.name, t.key);
    // Two names that become one file name (run --csv, the report's data files) would overwrite
    // each other's files.
    if (const auto [it, fresh] = stems.emplace(file_stem(c.name), c.name); !fresh)
      fail(name_line, t.sub("name"), quote(c.name),
           "a name whose file name differs from the other controllers' (" + quote(it->second) + " also becomes \"" +
               it->first + "\")");
    s.controllers.push_back(std::move(c));
  }
}

ControllerSpec Parser::parse_controller(const Table& t, const Scenario& s, const std::string& presets) {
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
  if (!name(t, "name", c.name)) c.name = c.preset;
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
void Parser::apply_overrides(const Table& t, const Scenario& s, ControllerSpec& c, ControllerParams<Model>& p) {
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
void Parser::map_controller_error(const InputError& e, const Table& t, const ControllerSpec& c) const {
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

}  // namespace sasmc::scenario_parser
