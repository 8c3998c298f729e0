// `sasmc reproduce paper-sim`, `sasmc reproduce paper-experiment` and `sasmc run FILE.toml`:
// run every controller of a set-up, print the indices, check the paper's claims, and the
// accuracy contract (--verify-convergence).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "sasmc/analysis/run/claims.hpp"
#include "sasmc/analysis/run/output.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

using ScaraRun = RunResult<2, 2, 1>;

struct OutputOptions {
  bool verify_convergence = false;
  double contract = 1e-6;        // relative agreement of every index with the refined run
  std::string json_path;
  std::string csv_dir;
  std::string report_dir;  // --report DIR: index.html and the figures (report.hpp)
  std::string log_path;  // `run --log`: the run log (hw_replay/run_log.hpp); one file per controller
  bool record = false;       // record the series even without --csv/--report (Python's record=True)
  bool check_claims = true;  // reproduce: check the paper's claims (Python's reproduce(claims=False) skips them)
};

struct ReproduceOptions : OutputOptions {
  ScaraDesign design;            // controller-side knowledge (h_f, Ω, m̂_p(0))
  double true_payload = 0.0;
  SimOptions sim;                // loop mode, ΔT, delay, integrator
};

// One named scalar per index entry ("eM[1]", ...), in a fixed order: the accuracy contract and
// the tables work on this flat view.
std::vector<std::pair<std::string, double>> flatten(const ScaraIndices& x);
// The DFKI arm's (robot.model = "dfki"): the same names, then β̂_E(T_f) by its parameters'
// names (dfki_arm.hpp): a_hat_final, b_hat_final, d_hat_final, p3_hat_final, g1_hat_final,
// g2_hat_final, then xi_max.
std::vector<std::pair<std::string, double>> flatten(const Indices<2, DfkiArm::kE>& x);
// The names flatten() gives a run of a scenario with this robot.model, in its order.
const std::vector<std::string>& index_names(const std::string& model);

struct ConvergenceReport {
  std::string case_name;
  double worst_rel = 0.0;          // worst relative difference against the refined run
  std::string worst_index;
  std::string verdict;             // "converged", "sensitive", "not converged", "failed"
  double perturbation = 1e-12;     // the probe's jitter δ [rad]
  bool quantised = false;          // sampled loop with a quantised sensor or DAC
  std::vector<std::string> sensitive_indices;     // beyond the contract, also under a q(0) perturbation
  std::vector<std::string> unconverged_indices;   // beyond the contract, not explained by sensitivity
};

// Relative difference |a − b| / max(|a|, |b|), 0 when both are 0; inf when either is NaN.
double relative_difference(double a, double b);

// One run of a case. A run in the SIMD lanes' subset (sasmc/core/lanes.hpp: sampled loop, RK4,
// rigid plant, ...) goes through the lane kernel at W = 1, whose bits equal every width's, so a run
// here gives the row a sweep stores for it; any other through simulate(). The choice does not depend
// on SimOptions::record: the lanes record at W = 1 with the bits of an unrecorded run, so asking for
// the series (--csv, --report, --log) changes no printed or written number.
ScaraRun run_case(const RunSetup& setup, const RunCase& c, const SimOptions& opt);
// Always simulate() (closed_loop.hpp, glibc's libm): the reference the lanes are tested against.
ScaraRun run_case_generic(const RunSetup& setup, const RunCase& c, const SimOptions& opt);
// Every case, run concurrently (oneTBB; the results do not depend on it), in the set-up's order.
std::vector<NamedRun> run_all(const RunSetup& setup, const SimOptions& opt);

// A run of any robot.model, its indices flattened (flatten()).
struct FlatRun {
  std::string name;
  RunStatus status = RunStatus::ok;
  double t_end = 0.0;
  std::string reason;
  std::vector<std::pair<std::string, double>> indices;
};
// The scenario's controllers named in `controllers` (all when empty, in the scenario's order), each
// run as a sweep runs it (run_case for scara2, run_dfki_case for dfki), concurrently.
std::vector<FlatRun> run_flat(const Scenario& sc, const std::vector<std::string>& controllers = {});

// Compare with a run at tenfold tighter tolerance (or half the step) and classify indices that
// miss the contract: "sensitive" when a probe run (q(0) moved by 1e-12 rad, and q jittered by
// ±δ after every sample interval, δ = the refined run's own error: 1e-12 rad for rk4, the refined
// absolute tolerance otherwise) moves them beyond the contract too, i.e. the loop amplifies
// differences below the integrator's resolution (chattering, quantisation; PAPER_NOTES);
// otherwise "not converged". With a quantised sensor or DAC every index beyond the contract is
// "sensitive": the indices are discontinuous in the plant state.
ConvergenceReport verify_convergence(const RunSetup& setup, const RunCase& c, const SimOptions& opt,
                                     const ScaraRun& base, double contract);

}  // namespace sasmc
