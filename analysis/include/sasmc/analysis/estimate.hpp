// sasmc estimate (issue 18, item 4): the probability that a sample of a sweep fails, by the sweep
// file's failure definition ([[failure]], [limits]; sweep.hpp), with three estimators:
//
//   monte_carlo     the sweep's own random samples, in batches, until the Clopper–Pearson interval's
//                   half-width is below rel_precision of the estimate, or Wald's sequential
//                   probability ratio test decides p <= p0 against p >= p1, or the budget ends.
//   subset          subset simulation (Au & Beck 2001): levels of N points, each the p_level
//                   fraction of the last level above its threshold, grown by modified Metropolis
//                   chains in the standard normal space of the parameters' own distributions
//                   (u = Φ(z) mapped through each distribution's inverse CDF); CoV by Au & Beck's
//                   chain-correlation factor.
//   cross_entropy   importance sampling with a Gaussian density in that space, fitted by the
//                   cross-entropy method (elite fraction 0.1) until the failure threshold is
//                   reached, then a final batch with the weights φ(z)/q(z); CoV and the effective
//                   sample size of the weighted failures.
//
// Every point is stored in a results store (its parameters, rows, stage, weight and performance
// y), and the estimate as JSON (meta key "estimate"). The estimators are deterministic given the
// sweep's seed, so --resume runs the same algorithm and reads the points the store already holds
// instead of running them again.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep.hpp"

namespace sasmc {

enum class EstimateMethod { monte_carlo, subset, cross_entropy };

struct EstimateOptions {
  std::string db_path;
  bool resume = false;
  bool quiet = false;
  int threads = 0;  // 0: oneTBB's default
  int lanes = 0;
  EstimateMethod method = EstimateMethod::monte_carlo;
  long budget = 0;             // monte_carlo: most points to evaluate (0: the sweep's samples)
  // monte_carlo
  double rel_precision = 0.0;  // > 0: stop when the interval's half-width <= rel_precision · p̂
  bool sprt = false;
  double p0 = 0, p1 = 0, alpha = 0.05, beta = 0.05;
  long batch = 1000;           // points between stopping decisions
  // subset, cross_entropy
  long level_size = 1000;      // points per level / iteration
  double p_level = 0.1;        // subset: conditional probability per level; CE: elite fraction
  int max_levels = 12;
  double confidence = 0.95;
};

struct EstimateResult {
  std::string method;
  double p = 0, lo = 0, hi = 0;  // estimate and interval (MC: Clopper–Pearson; else p·(1 ± z·CoV) clipped)
  double cov = 0;                // coefficient of variation of the estimate
  long points = 0;               // parameter points evaluated
  long simulations = 0;          // of them, run through the controllers (0 when the failure is on parameters alone)
  long failures = 0;             // points at or above the failure threshold (weighted ones counted once)
  std::string stop;              // why it stopped
  std::string decision;          // SPRT: "p <= p0", "p >= p1" or "undecided"
  std::vector<double> thresholds;  // subset: the level thresholds b_k; CE: the γ_t
  double ess = 0;                // CE: effective sample size of the weighted failures
};

// Parses "p0,p1,alpha,beta" (--sprt); InputError unless 0 < p0 < p1 < 1 and 0 < alpha, beta < 0.5.
void parse_sprt(const std::string& text, EstimateOptions& o);
EstimateMethod parse_estimate_method(const std::string& field, const std::string& text);

EstimateResult estimate(const Sweep& s, const EstimateOptions& o, std::ostream& progress);
// The command: prints the estimate; returns the exit code.
int estimate_command(const std::string& sweep_file, const EstimateOptions& o, std::ostream& out, std::ostream& progress);

}  // namespace sasmc
