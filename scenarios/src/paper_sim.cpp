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
  if (reference_needs_stages(s.plant.effects, s.options)) s.trajectory.table = paper_reference(s.options, true);
  for (const auto& name : paper_sim_cases()) s.cases.push_back({name, scara_preset(name, GainSet::simulation, design)});
  return s;
}

std::shared_ptr<const PaperReference> paper_reference(const SimOptions& o, bool stages) {
  // No table for a grid the loop will refuse (simulate() says why) or one too large to keep: at
  // most 2^18 slots (about 31 MB; the paper's 10 s at 1 ms with stages take 20,002).
  if (!(o.dt > 0.0 && o.T_f > 0.0 && o.integrator.substeps >= 1)) return nullptr;
  const double slots = 2.0 * o.integrator.substeps * (o.T_f / o.dt) + 2.0;
  if (!(slots <= 262144.0)) return nullptr;
  const auto exact = [](double t) { return PaperTrajectory::exact(t); };
  return std::make_shared<const PaperReference>(exact, o.dt, o.samples(), o.integrator.substeps, stages);
}

bool reference_needs_stages(const PlantEffects<2>& fx, const SimOptions& o) {
  if (o.integrator.stepper != StepperKind::rk4) return false;  // adaptive steps: other times each run
  if (o.mode == LoopMode::continuous) return true;              // the controller runs in every stage
  for (const auto& d : fx.disturbances)
    if (d.kind == DisturbanceKind::worst_case) return true;    // ξ(t) in every stage
  return false;
}

RunSetup make_setup(const Scenario& sc, std::shared_ptr<const PaperReference> shared) {
  if (sc.model != "scara2")
    throw InputError((sc.path.empty() ? std::string() : sc.path + ": ") + "robot.model", "\"" + sc.model + "\"",
                     "\"scara2\" for this command (a DFKI scenario runs with sasmc run and sasmc sweep)");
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
  const bool stages = reference_needs_stages(s.plant.effects, s.options);
  const bool fits = shared && shared->dt() == s.options.dt && shared->samples() == s.options.samples() &&
                    shared->substeps() == s.options.integrator.substeps && (shared->stages() || !stages);
  // A set-up of its own keeps a table only when its runs ask for the stage times: for the sample
  // times alone, computing q_d in each of its few runs costs less than first touching a table of
  // 2.4 MB (it cost 8 ms of `reproduce paper-sim`). A sweep's shared table serves all samples.
  if (fits) s.trajectory.table = std::move(shared);
  else if (stages) s.trajectory.table = paper_reference(s.options, true);
  for (const auto& c : sc.controllers) s.cases.push_back({c.name, c.params});
  return s;
}

DfkiRunSetup make_dfki_setup(const Scenario& sc) {
  if (sc.model != "dfki") throw InputError("robot.model", "\"" + sc.model + "\"", "\"dfki\" (make_dfki_setup)");
  DfkiRunSetup s;
  s.name = sc.name;
  s.true_payload = sc.payload;
  s.plant.model = DfkiArm::from_physical(sc.dfki.with_tip_payload(sc.payload));
  s.plant.effects = sc.effects;
  s.hanging = sc.trajectory == "hanging";
  const Desired<2> d0 = s.hanging ? DfkiHanging{}(0.0) : DfkiSwing{}(0.0);
  s.q0 = d0.q_d + sc.e0;
  s.q0_dot = d0.q_d_dot + sc.e0_dot;
  s.options = sc.sim;
  for (const auto& c : sc.controllers) s.cases.push_back({c.name, c.dfki_params});
  return s;
}

DfkiRun run_dfki_case(const DfkiRunSetup& setup, const DfkiRunCase& c, const SimOptions& opt) {
  const Controller<DfkiArm> ctrl(c.controller);
  return setup.hanging ? simulate(setup.plant, ctrl, DfkiHanging{}, setup.q0, setup.q0_dot, opt)
                       : simulate(setup.plant, ctrl, DfkiSwing{}, setup.q0, setup.q0_dot, opt);
}

}  // namespace sasmc
