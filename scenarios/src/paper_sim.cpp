#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

RunSetup paper_sim(const ScaraDesign& design, double true_payload) {
  RunSetup s;
  s.name = "paper-sim (built in)";
  s.design = design;
  s.true_payload = true_payload;
  s.plant.model = Scara2::with_payload(true_payload);
  const auto d0 = s.trajectory(0.0);
  s.q0 = d0.q_d;          // zero initial error (6-2)
  s.q0_dot = d0.q_d_dot;
  s.options = SimOptions{};  // ΔT = 1 ms, T_f = 10 s, delay 1, rk4 one step per sample
  for (const auto& name : paper_sim_cases()) s.cases.push_back({name, scara_preset(name, GainSet::simulation, design)});
  return s;
}

RunSetup make_setup(const Scenario& sc) {
  RunSetup s;
  s.name = sc.name;
  s.design = sc.design;
  s.true_payload = sc.payload;
  s.plant.model = Scara2::with_payload(sc.payload);
  s.plant.effects = sc.effects;
  const auto d0 = s.trajectory(0.0);
  s.q0 = d0.q_d + sc.e0;
  s.q0_dot = d0.q_d_dot + sc.e0_dot;
  s.options = sc.sim;
  for (const auto& c : sc.controllers) s.cases.push_back({c.name, c.params});
  return s;
}

}  // namespace sasmc
