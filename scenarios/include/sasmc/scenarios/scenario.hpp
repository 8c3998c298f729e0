// A scenario: everything one `sasmc run` needs, as plain structs in SI units (DESIGN.md). Parsed
// from scenarios/*.toml by load_scenario(); see scenarios/README.md for every key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/effects.hpp"
#include "sasmc/core/presets.hpp"

namespace sasmc {

struct ControllerSpec {
  std::string name;    // display name, unique within the scenario (default: the preset name)
  std::string preset;  // one of preset_names()
  GainSet gains = GainSet::simulation;
  ControllerParams<Scara2> params;  // the preset with the scenario's overrides applied, validated
  ControllerParams<DfkiArm> dfki_params;  // the same for robot.model = "dfki" (params is then unused)
};

struct Scenario {
  std::string path;                 // file it came from ("" when built in code)
  std::string name;                 // [scenario] name
  std::string description;
  // [robot]
  std::string model = "scara2";     // "scara2" (section 6-1) or "dfki" (dfki_arm.hpp)
  double payload = 0.0;             // scara2: true m_p [kg]; dfki: a point mass at the tip of link 2 [kg]
  // robot.model = "dfki": robot.parameters (upstream's model_parameters.yml, resolved against the
  // scenario file's folder) and its values, unloaded: the controllers know this arm, the plant carries
  // the payload (DfkiPhysical::with_tip_payload).
  std::string robot_parameters;
  DfkiPhysical dfki;
  // [design]: what every controller knows (h_f, Ω, m̂_p(0), β_max, compensator gains); for dfki
  // dfki_design (h_f, nominal_error, k_i, k_p) instead
  ScaraDesign design;
  DfkiDesign dfki_design;
  // [trajectory]: scara2 "paper" (6-2); dfki "swing" (DfkiSwing) or "hanging" (q_d = 0)
  std::string trajectory = "paper";
  // [initial]: initial tracking error e(0), ė(0); z(0) from (17) unless a controller sets z0
  Vec<2> e0 = Vec<2>::Zero();
  Vec<2> e0_dot = Vec<2>::Zero();
  // [simulation], [integrator], [actuator].delay
  SimOptions sim;
  // [friction], [[disturbance]], [flexible_mode], [joint_elasticity], [payload_step], [sensor],
  // [actuator], [simulation].seed
  PlantEffects<2> effects;
  // [[controller]]
  std::vector<ControllerSpec> controllers;
};

// Parse and validate a scenario file. Every error is an InputError whose message starts with
// "FILE:LINE: " and names the key, the value and what is allowed.
Scenario load_scenario(const std::string& path);
// The same from text (path is used in messages only).
Scenario parse_scenario(const std::string& text, const std::string& path);

// For other TOML readers (sweep files): rejects, as "PATH:LINE: TOML syntax", the text toml++ 3.3
// mishandles (non-ASCII outside strings and comments; see scenarios/README.md). Call before
// toml::parse.
void check_toml_text(const std::string& text, const std::string& path);

}  // namespace sasmc
