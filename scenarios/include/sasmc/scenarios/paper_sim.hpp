// The simulation of section 6-4 as data (PAPER_NOTES, conventions): true m_p = 0, no friction,
// disturbance or noise, q(0) = q_d(0), q̇(0) = q̇_d(0), ΔT = 1 ms, one sample of delay, T_f = 10 s,
// and the seven cases with the gains of 6-4. Scenario files (scenarios/*.toml) come with the
// plant issue; this is the built-in reference case they must reproduce.
#pragma once

#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/trajectory.hpp"

namespace sasmc {

struct PaperSimCase {
  std::string name;
  ControllerParams<Scara2> controller;
};

struct PaperSim {
  ScaraDesign design;
  double true_payload = 0.0;
  Plant<Scara2> plant;
  PaperTrajectory trajectory;
  Vec<2> q0, q0_dot;
  SimOptions options;
  std::vector<PaperSimCase> cases;
};

PaperSim paper_sim(const ScaraDesign& design = {}, double true_payload = 0.0);

}  // namespace sasmc
