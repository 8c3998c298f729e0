// `sasmc reproduce paper-sim`: the seven cases of 6-4, their indices, the claim checks and the
// accuracy contract (--verify-convergence).
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "sasmc/analysis/claims.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

struct ReproduceOptions {
  ScaraDesign design;            // controller-side knowledge (h_f, Ω, m̂_p(0))
  double true_payload = 0.0;
  SimOptions sim;                // loop mode, ΔT, delay, integrator
  bool verify_convergence = false;
  double contract = 1e-6;        // relative agreement of every index with the refined run
  std::string json_path;
  std::string csv_dir;
};

using ScaraRun = RunResult<2, 2, 1>;

// One named scalar per index entry ("eM[1]", ...), in a fixed order: the accuracy contract and
// the tables work on this flat view.
std::vector<std::pair<std::string, double>> flatten(const ScaraIndices& x);

struct ConvergenceReport {
  std::string case_name;
  double worst_rel = 0.0;          // worst relative difference against the refined run
  std::string worst_index;
  std::string verdict;             // "converged", "sensitive", "not converged", "failed"
  std::vector<std::string> sensitive_indices;     // beyond the contract, also under a 1e-12 perturbation
  std::vector<std::string> unconverged_indices;   // beyond the contract, not explained by sensitivity
};

// Relative difference |a − b| / max(|a|, |b|), 0 when both are 0; inf when either is NaN.
double relative_difference(double a, double b);

ScaraRun run_case(const PaperSim& sim, const PaperSimCase& c, const SimOptions& opt);

// Compare with a run at tenfold tighter tolerance (or half the step) and classify indices that
// miss the contract: "sensitive" when a 1e-12 rad perturbation of q(0) moves them beyond the
// contract too (the run amplifies tiny differences, PAPER_NOTES), else "not converged".
ConvergenceReport verify_convergence(const PaperSim& sim, const PaperSimCase& c, const SimOptions& opt,
                                     const ScaraRun& base, double contract);

// Runs everything, prints to out; returns the exit code (0 ok, 1 a claim or check failed).
int reproduce_paper_sim(const ReproduceOptions& o, std::ostream& out);

}  // namespace sasmc
