// Statistics for Monte Carlo sweeps (`sasmc summary`, `sasmc compare`): pure functions, no I/O.
// Conventions: "smaller is better" for every metric (errors, effort, chattering); NaN inputs are
// rejected with InputError unless a function says otherwise; every random resampling is seeded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sasmc::stats {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

// Sample quantile, linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R and NumPy). p in [0, 1]; x non-empty.
double quantile(std::vector<double> x, double p);

struct Summary {
  std::size_t n = 0;
  double mean = 0, sd = 0;  // sd with n − 1 (0 when n = 1)
  double p5 = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
  Interval median_ci;       // percentile bootstrap CI of the median
};
// n_boot bootstrap resamples drawn from a counter-based stream seeded by `seed`.
// Details: n_boot >= 1; stream RandomStream(seed, 0, "bootstrap"), element i of resample b uses
// draw b·n + i and indexes the *sorted* sample (so the result does not depend on input order); the
// interval is the type-7 quantiles (1 ∓ level)/2 of the n_boot resample medians. Cost O(n_boot · n).
Summary summarize(const std::vector<double>& x, double level = 0.95, int n_boot = 2000, std::uint64_t seed = 1);

// Exact (Clopper–Pearson) interval for k successes in n trials; [0, 1] bounds at k = 0 and k = n.
// n = 0 (no trials) gives [0, 1].
Interval clopper_pearson(std::size_t k, std::size_t n, double level = 0.95);

// Approximate interval of a Spearman correlation rho of n pairs: Fisher's z = atanh(rho) with
// Fieller, Hartley & Pearson's variance 1.06 / (n − 3), back through tanh. Needs n >= 4.
Interval spearman_interval(double rho, std::size_t n, double level = 0.95);

// One-sided Fisher exact test that a rate rose: k_new events in n_new runs against k_old in n_old.
// p = P(X >= k_new) for X hypergeometric (k_old + k_new events among n_old + n_new runs, n_new of
// them drawn), Boost.Math's distribution; 1 when k_new = 0. Conservative for small counts (the
// exact conditional test). Both n must be >= 1 and k <= n.
double fisher_exact_greater(std::size_t k_old, std::size_t n_old, std::size_t k_new, std::size_t n_new);

// Wilcoxon signed-rank test of the paired differences d = x − y, two-sided. Zero differences are
// dropped (Wilcoxon's method), ties get mid-ranks. Exact null distribution when the remaining
// n <= 25 and there are no ties; otherwise the normal approximation with tie and continuity
// correction. Two-sided p = min(1, 2 min(P(W+ <= w), P(W+ >= w))) (R's rule). All differences
// zero: n = 0, p = 1.
struct WilcoxonResult {
  std::size_t n = 0;      // pairs with d != 0
  double w_plus = 0;      // sum of ranks of positive differences
  double z = 0;           // normal score (0 when exact)
  double p_value = 1.0;
  bool exact = false;
};
WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y);

// Paired win rate of x over y: a win is x < y (smaller is better). Ties carry no information on
// which is better and are set aside: rate = wins / (wins + losses), with its Clopper–Pearson
// interval on the same decided pairs (so the rate lies inside it); 0.5 when every pair ties.
struct WinRate {
  std::size_t n = 0, wins = 0, ties = 0;
  double rate = 0;
  Interval ci;
};
WinRate win_rate(const std::vector<double>& x, const std::vector<double>& y, double level = 0.95);

// Median of x_i / y_i over pairs with y_i != 0 (NaN when every y_i is 0).
double median_paired_ratio(const std::vector<double>& x, const std::vector<double>& y);

// Spearman rank correlation (Pearson correlation of mid-ranks). NaN when either side is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

// First-order Sobol index S_i = Var(E[Y | X_i]) / Var(Y) of one input, estimated from any
// design with independent inputs by binning X_i into `bins` equal-count bins (correlation ratio),
// with the small-sample bias of the between-bin variance subtracted; clamped to [0, 1].
// Details: n >= 2; bins = 0 means round(sqrt(n)), otherwise bins in [1, n − 1]; a bin boundary never
// splits a run of tied x_i (a discrete input gets one group per level at most); with G groups,
// S = (SSB − (G − 1) SSW / (n − G)) / SST. NaN when y is constant.
double sobol_first_order(const std::vector<double>& xi, const std::vector<double>& y, int bins = 0 /* 0: sqrt(n) */);

// Two-sample comparison of independent samples a (old) and b (new): Mann–Whitney U, two-sided,
// normal approximation with tie correction (exact when both n <= 20 and no ties); effect size
// Cliff's delta = P(b > a) − P(b < a) (positive: b larger, i.e. worse); median shift med(b) − med(a);
// relative shift (med(b) − med(a)) / |med(a)| (inf when med(a) = 0 and the shift is non-zero).
// u is R's W for wilcox.test(a, b): #{a_i > b_j} + ½ #{a_i = b_j} (so cliffs_delta = 1 − 2u/(n_a n_b));
// the infinite relative shift carries the sign of the shift (0 when both medians are 0); all values
// tied: p = 1.
struct TwoSampleResult {
  double u = 0;
  double p_value = 1.0;
  double cliffs_delta = 0;
  double median_shift = 0;
  double relative_shift = 0;
  bool exact = false;
};
TwoSampleResult mann_whitney(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace sasmc::stats
