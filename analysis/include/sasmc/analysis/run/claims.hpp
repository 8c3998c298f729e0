// The paper's claims 1-4 of section 6-4 (PAPER_NOTES, "Claims") as checks on the indices of the
// seven simulation cases. The thresholds that turn the paper's words into inequalities are fixed
// here, before any run, and printed with every verdict:
//   "almost zero final error"   e_i^F <= 0.1 × the smallest e_i^F of the SSMC cases, each joint
//   "estimate converges"        |m̂_p(T_f) − m_p| <= 0.06 kg (1% of m_p,max)
//   "beat" / "better"           strictly smaller, each joint
//   "about the same effort"     L[u_i] within ±10% of the median over the non-chattering cases
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sasmc/core/metrics.hpp"

namespace sasmc {

using ScaraIndices = Indices<2, 1>;
using CaseResults = std::map<std::string, ScaraIndices>;

struct ClaimThresholds {
  double final_error_ratio = 0.1;
  double estimate_tolerance = 0.06;  // kg
  double effort_band = 0.10;
  // Claim 5 (6-5)
  double experiment_final_ratio = 0.5;  // "less than half"
  double drift_threshold = 0.06;        // kg: beyond the tolerance of claim 1
  double chatter_factor = 5.0;          // L[Δu] against the same gains on the ideal plant
};

struct ClaimResult {
  int id;
  std::string statement;
  bool pass = true;
  std::vector<std::string> details;  // one line per inequality, with the numbers
};

// Throws InputError when a case the claims need is missing.
std::vector<ClaimResult> check_paper_claims(const CaseResults& r, double true_payload,
                                            const ClaimThresholds& th = {});

// Claim 5 (6-5): on the experiment plant (noise, friction, flexible mode)
//  a. SASMC I and II final errors L[e_if] less than half of SSMC I and II's, each joint;
//  b. the AC estimates drift from the true payload;
//  c. the simulation gains chatter (max_i L[Δu_i] >= chatter_factor × the same gains on the ideal
//     plant) or diverge (NaN indices).
// `experiment` holds the cases "SASMC I", "SSMC I", "SASMC II", "SSMC II", "AC(i)", "AC(ii)";
// `sim_gains_experiment` and `sim_gains_ideal` the 6-4 gains on both plants, same names.
ClaimResult check_claim5(const CaseResults& experiment, double true_payload, const CaseResults& sim_gains_experiment,
                         const CaseResults& sim_gains_ideal, const ClaimThresholds& th = {});

}  // namespace sasmc
