// Falsification (`sasmc falsify`): search, with a derivative-free optimizer (NLopt), over the true
// payload, the initial state and a disturbance family for the smallest margin of one check; compare
// with random sampling at the same number of simulations; write the worst case as a scenario file.
//
// The search vector, each coordinate scaled to [0, 1]:
//   payload m_p in [payload_lo, payload_hi]; e(0) in [−e0_max, e0_max]²; ė(0) in [−e0_dot_max, e0_dot_max]²;
//   f̃(t) = d + a sin(2π f t + ψ) with ‖d‖ = r1 ρ h_f at angle θ1, ‖a‖ = r2 (1 − r1) ρ h_f at angle θ2,
//   f in [0.1, 20] Hz, ψ in [0, 2π): so ‖f̃‖ <= ρ h_f (ρ = disturbance_scale; 1 keeps (3)).
// These disturbances replace the scenario's [[disturbance]] terms; every other effect stays.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "sasmc/proofs_checks/run_checks.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc::checks {

constexpr int falsify_dims = 11;

struct FalsifyOptions {
  std::string check;                 // a name of check_catalogue()
  std::string controller;            // empty: the scenario's only controller (error if several)
  LoopMode mode = LoopMode::continuous;
  int evaluations = 200;             // simulations for the optimizer, and again for random sampling
  std::uint64_t seed = 1;
  std::string algorithm = "crs2";    // crs2 (NLopt GN_CRS2_LM), direct (GN_DIRECT_L), sbplx (LN_SBPLX)
  double payload_lo = 0.0, payload_hi = 6.0;
  double e0_max = 0.05, e0_dot_max = 0.5;
  double disturbance_scale = 1.0;    // ρ
  bool random_baseline = true;
  // Count only simulations where the check applies (continuous loop: inside every assumption, the
  // integration resolved). Off, every margin counts (the sampled loop's robustness search).
  bool require_applicable = true;
  // What is minimised: the check's min margin, or −(max tightness), observed/bound (a bound that is
  // smallest at t -> 0, like the ξ-balls with ξ(0) = 0, makes the margin an early-time measure).
  std::string objective = "margin";
};

// One point of the search space in physical units.
struct FalsifyPoint {
  double payload = 0.0;
  Vec<2> e0 = Vec<2>::Zero(), e0_dot = Vec<2>::Zero();
  Vec<2> d = Vec<2>::Zero(), a = Vec<2>::Zero();
  double frequency_hz = 1.0, phase = 0.0;
};

struct FalsifyEval {
  FalsifyPoint point;
  double margin = 0.0;       // the check's min margin (+inf when it has none)
  double t_min = 0.0;
  double tightness = 0.0;    // max observed/bound (NaN when the check has none)
  double objective = 0.0;    // what the search minimised
  Verdict verdict = Verdict::not_applicable;
  std::string reason;
};

struct FalsifyResult {
  std::string check, controller, units;
  FalsifyEval nominal;                // the scenario as given (its own disturbances)
  FalsifyEval optimizer, random;      // best found by each
  int optimizer_evals = 0, random_evals = 0;
  std::vector<double> optimizer_trace, random_trace;  // best-so-far after each simulation
  std::string nlopt_status;
  int optimizer_skipped = 0, random_skipped = 0;  // simulations where the check did not apply
};

FalsifyPoint decode(const std::array<double, falsify_dims>& x, const FalsifyOptions& o, double h_f);
// The scenario with a point applied (payload, initial state, disturbances) and only the one controller.
Scenario apply_point(const Scenario& base, const FalsifyPoint& p, const std::string& controller, LoopMode mode);

FalsifyResult falsify(const Scenario& base, const FalsifyOptions& o);

// The scenario file of a point: the original file's tables with payload, [initial], [[disturbance]],
// [simulation].mode and the one [[controller]] replaced (toml++ writes it).
std::string worst_case_toml(const std::string& original_path, const FalsifyPoint& p, const std::string& controller,
                            LoopMode mode, const std::string& note);

}  // namespace sasmc::checks
