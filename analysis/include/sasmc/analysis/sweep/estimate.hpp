// sasmc estimate: the probability that a sample of a sweep fails, by the sweep file's failure
// definition ([[failure]], [limits]; sweep.hpp), with three estimators in the standard normal space
// of the design axes (u = Φ(z) mapped through each distribution's inverse CDF):
//
//   monte_carlo     the sweep's own random samples, in batches, until the Clopper–Pearson interval's
//                   half-width is below rel_precision of the estimate, or Wald's sequential
//                   probability ratio test decides p <= p0 against p >= p1, or the budget ends.
//   subset          subset simulation (Au & Beck 2001) with adaptive conditional sampling
//                   (Papaioannou, Betz, Zwirglmaier & Straub 2015): levels of N points, each the
//                   p_level fraction of the last above its threshold, grown by chains whose proposal
//                   N(ρ z, σ²) (σ = min(1, λ σ̂) per axis, σ̂ the seeds' spread) keeps the standard
//                   normal density; λ adapted per step toward acceptance 0.44. `replicates`
//                   independent runs (lockstep, their chains' points evaluated together): p is their
//                   mean, the interval comes from their spread (Cox's interval for a lognormal mean
//                   with a t quantile), so it holds the correlation within and between levels.
//   cross_entropy   importance sampling with a defensive mixture α φ + (1 − α) Σ π_k N(μ_k, diag σ_k²)
//                   (Hesterberg 1995; K = ce_components Gaussians, Kurtz & Song 2013), fitted by the
//                   cross-entropy method until the failure threshold is reached; then a final batch
//                   with the weights φ/q. Diagnostics (Owen): effective sample size of the weighted
//                   failures and the largest weight's share; when they say the weights are
//                   degenerate no interval is reported.
//
// An estimate has a status: "estimate" (p and interval), or one of "not_reached" (the threshold
// was never reached within max_levels), "flat" (distinct points share a value across a level's
// split: the performance cannot rank them), "degenerate_weights" (cross-entropy's diagnostics),
// "refused" (cross-entropy with fewer Gaussians than the union's conditions, before any point):
// then no p and no interval, the exit code is 1 and the text says what to do instead.
//
// Every point is stored in a results store (its parameters, rows, stage, weight and performance
// y), and the estimate as JSON (meta key "estimate"). The estimators are deterministic given the
// sweep's seed, so --resume runs the same algorithm and reads the points the store already holds
// instead of running them again. The estimators themselves run on any performance through
// estimate_rare_event (no store, no sweep): the validation suite's known-probability cases.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/sweep.hpp"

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
  long level_size = 0;         // points per level (subset: per replicate) / iteration; 0: 300 subset, 1000 CE
  double p_level = 0.1;        // subset: conditional probability per level; CE: elite fraction
  int max_levels = 12;
  double confidence = 0.95;
  // subset
  int replicates = 0;          // independent runs, >= 2 (their spread is the interval); 0: 4
  double target_acceptance = 0.44;  // adaptive conditional sampling's target
  // cross_entropy
  int ce_components = 0;       // Gaussians of the fitted density (>= 2 for failures of several regions); 0: 1
  double ce_defensive = 0;     // the nominal density's share α of the mixture, in (0, 1); 0: 0.1
  double ce_min_ess = 30;      // diagnostics: fewest effective weighted failures for an interval
  double ce_max_share = 0.2;   // diagnostics: the largest weight's most share of their sum
  int resolved_replicates() const { return replicates > 0 ? replicates : 4; }
  int resolved_components() const { return ce_components > 0 ? ce_components : 1; }
  double resolved_defensive() const { return ce_defensive > 0 ? ce_defensive : 0.1; }
  long resolved_level_size() const { return level_size > 0 ? level_size : method == EstimateMethod::subset ? 300 : 1000; }
};

struct EstimateResult {
  std::string method;
  // "estimate" (p, lo, hi hold), "not_reached", "flat", "degenerate_weights", "refused" (no p, no interval).
  std::string status = "estimate";
  double p = 0, lo = 0, hi = 0;  // estimate and interval (MC: Clopper–Pearson; else p·(1 ± z·CoV) clipped)
  double cov = 0;                // coefficient of variation of the estimate
  long points = 0;               // parameter points evaluated
  long simulations = 0;          // of them, run through the controllers (0 when the failure is on parameters alone)
  long failures = 0;             // points at or above the failure threshold (weighted ones counted once)
  std::string stop;              // why it stopped
  std::string decision;          // SPRT: "p <= p0", "p >= p1" or "undecided"
  std::vector<double> thresholds;  // subset: the level thresholds b_k; CE: the γ_t
  double ess = 0;                // CE: effective sample size of the weighted failures
  // subset
  std::vector<double> replicate_p;       // each replicate's estimate
  std::vector<double> acceptance;        // mean acceptance rate of each level's chains (over replicates)
  std::vector<double> spread;            // the adapted λ at each level's end (mean over replicates)
  double highest = 0;                    // the highest performance seen (not_reached)
  // cross_entropy
  double max_weight_share = 0;           // the largest weighted failure's share of their sum
  struct Component {
    double weight = 0;
    std::vector<double> mean, sd;        // in the standard normal space of the design axes
  };
  std::vector<Component> density;        // the fitted density of the final batch (besides α φ)
  double defensive = 0;                  // α
  bool reported() const { return status == "estimate"; }
};

// A performance on the unit cube of `dim` axes for the estimators' core: eval gives y of each point
// (y >= 1: it fails), with the estimator's stage (level, iteration) and the point's weight for
// the record; random_point(i) the i-th plain random point (Monte Carlo's samples, subset's level 0;
// null: from (seed, i, "estimate/point")). Deterministic: the points asked for and their order
// depend on the seed and the options only.
struct RareEventProblem {
  std::size_t dim = 0;
  std::uint64_t seed = 0;
  std::function<std::vector<double>(const std::vector<std::vector<double>>& u, int stage, const std::vector<double>& weights)> eval;
  std::function<std::vector<double>(long i)> random_point;
  // The number of conditions the failure is a union of (failure = "any"), 1 otherwise: each can be a
  // region of its own, which cross-entropy needs one Gaussian for.
  std::size_t union_conditions = 1;
};
// InputError for options that do not fit the method (as the command refuses them).
void check_estimate_options(const EstimateOptions& o);
// The estimator o.method on p (o.db_path, resume, threads, lanes unused).
EstimateResult estimate_rare_event(const RareEventProblem& p, const EstimateOptions& o, std::ostream& progress);

// Parses "p0,p1,alpha,beta" (--sprt); InputError unless 0 < p0 < p1 < 1 and 0 < alpha, beta < 0.5.
void parse_sprt(const std::string& text, EstimateOptions& o);
EstimateMethod parse_estimate_method(const std::string& field, const std::string& text);

EstimateResult estimate(const Sweep& s, const EstimateOptions& o, std::ostream& progress);

}  // namespace sasmc
