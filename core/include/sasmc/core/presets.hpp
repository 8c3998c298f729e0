// The controllers of section 6 as named presets over the composition (DESIGN.md: presets are
// data, not classes). Gains: simulation (6-4) and experiment (6-5), PAPER_NOTES conventions.
//   SASMC I    (32)+(33), adaptation (36)           SSMC I(i)  SASMC I without adaptation
//   SSMC I(ii) SSMC I(i) with φ = 0.5               SASMC II   (22) (Remark 9) with (36)
//   SSMC II    SASMC II without adaptation          AC(i)/(ii) (26)+(27), no projection
//   SMC        the ideal law (11) (project choice: ε = 1, K_ξ of SASMC I, no adaptation; the
//              paper runs no ideal SMC case)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sasmc/core/controller.hpp"
#include "sasmc/core/scara.hpp"

namespace sasmc {

enum class GainSet { simulation, experiment };

// What the designer knows of the SCARA (6-1): h_f, the payload box Ω, the initial estimate.
struct ScaraDesign {
  double h_f = 7.0;                 // (3), friction lumped into f̃
  double m_p_hat0 = 6.0;            // initial payload estimate [kg]
  double m_p_min = -0.00001;        // Ω for m_p (6-1)
  double m_p_max_box = 6.00001;
  double beta_max = 6.0;            // β_max = m_p,max in h_β = ‖Y_E‖ β_max (10)
  double k_i = 400.0, k_p = 40.0;   // compensator (6-3): B_z = k_i I, D_z = k_p I
};

// The case names of 6-4, in the paper's order, then the ideal SMC.
const std::vector<std::string>& preset_names();
// The seven simulation cases of 6-4 (no SMC).
const std::vector<std::string>& paper_sim_cases();

// Throws InputError naming the preset when the name is unknown or the gain set does not define it
// (6-5 has no SSMC I(ii)).
ControllerParams<Scara2> scara_preset(std::string_view name, GainSet set, const ScaraDesign& design = {});

// The continuous modification (42) as an alternative to (36) for a preset that adapts: Ω_βE is the
// design box written as ‖Γ_w(β_E − β_a)‖ < δ_β with Γ_w = 1, β_a the box centre, δ_β its half
// width; ε3 = 1% of δ_β; γ_β given.
void use_continuous_modification(ControllerParams<Scara2>& p, const ScaraDesign& design, double gamma_beta);

}  // namespace sasmc
