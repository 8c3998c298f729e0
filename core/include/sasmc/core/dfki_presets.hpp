// Controllers for the DFKI arm (dfki_arm.hpp). The paper tuned its gains for the SCARA only; this
// is the regulation case used by the hardware replay, its tests and benchmarks: SASMC I (section
// 5) with the box projection (36) over the six inertial and gravity parameters β_E, q_d = 0
// (hanging). β̂_E(0) = (1 + nominal_error) β_E of `truth`, box [0.5, 1.5] × β_E per component
// (ordered when a component is negative), β_max = ‖β_E‖ (≥ ‖β̂_E − β_E‖ over the box: its
// half-width vector has norm 0.5‖β_E‖, its far corner 1.5‖β_E‖ from 0, so ‖β̃‖ ≤ ‖β_E‖).
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/controller.hpp"
#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/trajectory.hpp"

namespace sasmc {

inline ControllerParams<DfkiArm> dfki_sasmc1(const DfkiArm& truth, double nominal_error = 0.3) {
  ControllerParams<DfkiArm> p;
  p.name = "SASMC I (DFKI)";
  p.compensator = CompensatorParams<2, 2>::pi_form(100.0, 20.0);
  p.K_xi = Vec<2>(2.0, 1.0).asDiagonal();
  p.robust.kind = RobustKind::smoothing1;
  p.robust.h_f = 0.5;
  p.robust.alpha1 = 0.01;
  p.robust.phi = {2.0, 0.0};
  p.beta_nominal = truth.beta();
  Vec<DfkiArm::kE> bE;
  for (int j = 0; j < DfkiArm::kE; ++j) {
    bE[j] = truth.beta()[DfkiArm::estimated[static_cast<std::size_t>(j)]];
    p.beta_nominal[DfkiArm::estimated[static_cast<std::size_t>(j)]] *= 1.0 + nominal_error;
  }
  p.adaptation.kind = AdaptationKind::projection;
  p.adaptation.Gamma = Vec<DfkiArm::kE>::Constant(0.05).asDiagonal();
  for (int j = 0; j < DfkiArm::kE; ++j) {
    p.adaptation.beta_min[j] = std::min(0.5 * bE[j], 1.5 * bE[j]);
    p.adaptation.beta_max[j] = std::max(0.5 * bE[j], 1.5 * bE[j]);
  }
  p.robust.beta_max = bE.norm();
  return p;
}

// What a DFKI scenario's controllers know ([design] of a scenario with robot.model = "dfki"): the
// bound h_f, the relative error of β̂_E(0) and the compensator's PI gains (dfki_sasmc1's values).
struct DfkiDesign {
  double h_f = 0.5;
  double nominal_error = 0.3;
  double k_i = 100.0, k_p = 20.0;
};

// The preset `name` (one of preset_names(), presets.hpp) for the DFKI arm whose parameters the
// controller knows (`nominal`, unloaded). The paper tuned gains for the SCARA only; a DFKI preset is
// dfki_sasmc1 with the preset's robust term and adaptation law, its gains dfki_sasmc1's scaled by the
// ratios 6-4 gives between that preset and SASMC I (K_ξ, φ, K_τs against K_ξ; Γ the same). Only the
// simulation gain set exists. Throws InputError for an unknown name or h_f, nominal_error out of range.
ControllerParams<DfkiArm> dfki_preset(std::string_view name, const DfkiArm& nominal, const DfkiDesign& design = {});

// DfkiSwing and DfkiHanging, the DFKI arm's references, are in trajectory.hpp.

// The sampled loop the DFKI streams run in: 1 ms without the sample of delay (dfki_sasmc1
// tracking DfkiSwing with one sample of delay diverges at t = 0.94 s; regulation does not).
inline SimOptions dfki_swing_options() {
  SimOptions opt;
  opt.delay = 0;
  return opt;
}

}  // namespace sasmc
