// A run set-up: the plant with its effects, the trajectory and initial state, the loop options and
// the controllers to run. paper_sim() is the simulation of section 6-4 as data (PAPER_NOTES,
// conventions): true m_p = 0, no friction, disturbance or noise, q(0) = q_d(0), q̇(0) = q̇_d(0),
// ΔT = 1 ms, one sample of delay, T_f = 10 s, and the seven cases with the gains of 6-4.
// make_setup() turns a scenario file (scenario.hpp) into the same thing, so both run through
// the same code.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {

struct RunCase {
  std::string name;
  ControllerParams<Scara2> controller;
};

struct RunSetup {
  std::string name;
  ScaraDesign design;
  double true_payload = 0.0;
  Plant<Scara2> plant;
  PaperTrajectory trajectory;
  Vec<2> q0, q0_dot;
  SimOptions options;
  std::vector<RunCase> cases;
};

using PaperSim = RunSetup;
using PaperSimCase = RunCase;

RunSetup paper_sim(const ScaraDesign& design = {}, double true_payload = 0.0);

// The paper trajectory's values on the grid of `o`: the sample times, and the RK4 stage
// times when `stages` (a worst-case disturbance or the continuous loop asks for them). Shared
// read-only by the runs on that grid; a run gives the same bits with it as without it.
using PaperReference = ReferenceTable<Desired<2>>;
std::shared_ptr<const PaperReference> paper_reference(const SimOptions& o, bool stages);
// Whether runs of `s` on options `o` ask for q_d at the RK4 stage times.
bool reference_needs_stages(const PlantEffects<2>& fx, const SimOptions& o);

// A scenario's set-up (robot.model = "scara2"; an InputError naming robot.model otherwise). `shared` (a sweep's table for its base grid) is used when it fits the
// scenario's grid; otherwise the set-up gets a table of its own when its runs ask for q_d at the
// RK4 stage times (reference_needs_stages), and none for the sample times alone. paper_sim() too.
RunSetup make_setup(const Scenario& s, std::shared_ptr<const PaperReference> shared = nullptr);

// A scenario's set-up when robot.model = "dfki" (make_setup refuses those): the plant is the arm of
// robot.parameters carrying robot.payload at its tip, the controllers know the unloaded arm
// (dfki_preset), the reference is DfkiSwing or DfkiHanging; q(0) = q_d(0) + e0 as for the SCARA.
struct DfkiRunCase {
  std::string name;
  ControllerParams<DfkiArm> controller;
};

struct DfkiRunSetup {
  std::string name;
  double true_payload = 0.0;
  Plant<DfkiArm> plant;
  bool hanging = false;  // the reference: DfkiSwing, or DfkiHanging (q_d = 0)
  Vec<2> q0, q0_dot;
  SimOptions options;
  std::vector<DfkiRunCase> cases;
};

using DfkiRun = RunResult<2, 2, DfkiArm::kE>;

DfkiRunSetup make_dfki_setup(const Scenario& s);
// One run of a case (simulate(), the generic loop: the SIMD lanes cover the SCARA only).
DfkiRun run_dfki_case(const DfkiRunSetup& setup, const DfkiRunCase& c, const SimOptions& opt);

}  // namespace sasmc
