// The scenario file parser: the tables other than [[controller]] (scenario_controllers.cpp), in the
// order the parser walks them, and the entry points (scenario.hpp). The class and its key helpers are
// in scenario_parser.hpp.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenario_parser.hpp"

namespace sasmc::scenario_parser {

// -- the tables -----------------------------------------------------------------------------

void Parser::parse_scenario_table(const toml::table& root, Scenario& s) {
  const Table t = table(root, "scenario");
  check_keys(t, {"name", "description"});
  if (!name(t, "name", s.name)) missing(t, "name", "a non-empty string naming the scenario");
  string(t, "description", s.description);
}

void Parser::parse_robot(const toml::table& root, Scenario& s) {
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
  std::error_code ec;  // a name the file system refuses (too long, say) is this field's error, not a throw
  if (!fs::is_regular_file(s.robot_parameters, ec))
    fail(line, t.sub("parameters"), quote(file),
         "a readable DFKI parameter file (" + s.robot_parameters + (ec ? ": " + ec.message() : std::string(" does not exist")) + ")");
  try {
    s.dfki = load_dfki_parameters(s.robot_parameters);
  } catch (const InputError& e) {  // it names that file's line
    fail(line, t.sub("parameters"), quote(file), std::string("a DFKI parameter file (") + e.what() + ")");
  }
}

void Parser::parse_design(const toml::table& root, Scenario& s) {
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

void Parser::parse_payload_step(const toml::table& root, Scenario& s) {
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

void Parser::parse_trajectory(const toml::table& root, Scenario& s) {
  const Table t = table(root, "trajectory");
  check_keys(t, {"kind"});
  if (s.model == "dfki") {
    s.trajectory = "swing";
    if (choice(t, "kind", {"swing", "hanging"}) == 1) s.trajectory = "hanging";
    return;
  }
  if (choice(t, "kind", {"paper"}) >= 0) s.trajectory = "paper";
}

void Parser::parse_initial(const toml::table& root, Scenario& s) {
  const Table t = table(root, "initial");
  check_keys(t, {"e0", "e0_dot"});
  vec2(t, "e0", s.e0, Bound::finite, "rad");
  vec2(t, "e0_dot", s.e0_dot, Bound::finite, "rad/s");
}

void Parser::parse_simulation(const toml::table& root, Scenario& s) {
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

void Parser::parse_integrator(const toml::table& root, Scenario& s) {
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

void Parser::parse_friction(const toml::table& root, Scenario& s) {
  const Table t = table(root, "friction");
  check_keys(t, {"F_v", "F_c", "velocity_band"});
  auto& f = s.effects.friction;
  vec2(t, "F_v", f.F_v, Bound::nonnegative, "N·m·s/rad");
  vec2(t, "F_c", f.F_c, Bound::nonnegative, "N·m");
  real(t, "velocity_band", f.velocity_band, Bound::positive, "rad/s");
}

void Parser::parse_disturbances(const toml::table& root, Scenario& s) {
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

void Parser::parse_sinusoids(const Table& t, Disturbance<2>& d, const std::string& what) {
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

void Parser::parse_flexible_mode(const toml::table& root, Scenario& s) {
  const Table t = table(root, "flexible_mode");
  check_keys(t, {"omega_f", "zeta_f"});
  if (!t.present()) return;
  auto& f = s.effects.flexible_mode;
  f.enabled = true;
  required_real(t, "omega_f", f.omega_f, Bound::positive, "rad/s");
  real(t, "zeta_f", f.zeta_f, Bound::nonnegative);
}

void Parser::parse_joint_elasticity(const toml::table& root, Scenario& s) {
  const Table t = table(root, "joint_elasticity");
  check_keys(t, {"motor_inertia", "stiffness", "damping"});
  if (!t.present()) return;
  auto& j = s.effects.elasticity;
  j.enabled = true;
  required_vec2(t, "motor_inertia", j.motor_inertia, Bound::positive, "kg·m²");
  required_vec2(t, "stiffness", j.stiffness, Bound::positive, "N·m/rad");
  required_vec2(t, "damping", j.damping, Bound::nonnegative, "N·m·s/rad");
}

void Parser::parse_sensor(const toml::table& root, Scenario& s) {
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

void Parser::parse_actuator(const toml::table& root, Scenario& s) {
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

// -- the core's checks, last ----------------------------------------------------------------

void Parser::backstop(const Scenario& s) const {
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

}  // namespace sasmc::scenario_parser

namespace sasmc {

using scenario_parser::Parser;
using scenario_parser::ScenarioFileError;
using detail::AsciiProblem;
using detail::non_ascii_outside_strings;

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