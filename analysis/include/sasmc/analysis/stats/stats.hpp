// Statistics for Monte Carlo sweeps (`sasmc summary`, `sasmc compare`): pure functions, no I/O.
// Conventions: "smaller is better" for every metric (errors, effort, chattering); NaN inputs are
// rejected with InputError unless a function says otherwise; every random resampling is seeded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sasmc::stats {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

// Sample quantile, linear interpolation between order statistics (Hyndman & Fan type 7, the
// default of R and NumPy). p in [0, 1]; x non-empty.
double quantile(std::vector<double> x, double p);

// Distribution-free interval of the p-quantile xi_p from order statistics (e.g. Conover, Practical
// Nonparametric Statistics, 3rd ed., 3.2): with B = #{X_i <= xi_p} ~ Binomial(n, p) for a continuous
// distribution, P(x_(l) <= xi_p < x_(u)) = P(l <= B < u) = F(u - 1) - F(l - 1), F the binomial CDF.
// The ranks (1-based) are equal-tailed: l the largest with F(l - 1) <= alpha/2, u the smallest with
// 1 - F(u - 1) <= alpha/2 (alpha = 1 - level), so the coverage is >= level. F is Boost.Math's
// binomial CDF (the regularized incomplete beta, exact to rounding for n up to 1e7 and beyond), the
// ranks found by bisection on it. When n is too small for the level, l = 0 or u = n + 1 (an end of
// the sample is not enough): the interval is then clamped to [x_(1), x_(n)] by
// quantile_interval, which reports the coverage that the clamped ranks achieve.
struct OrderRanks {
  std::size_t l = 0, u = 0;  // 1-based; 0 / n + 1 when no rank of the sample reaches the level
  double coverage = 0;       // F(u' - 1) - F(l' - 1) of the ranks clamped to [1, n]
};
OrderRanks order_statistic_ranks(std::size_t n, double p, double level);

// Binomial(n, p) CDF P(B <= k) (Boost.Math), for the tests and order_statistic_ranks.
double binomial_cdf(std::size_t k, std::size_t n, double p);

struct QuantileInterval {
  Interval ci;          // [x_(l), x_(u)], ranks clamped to [1, n]
  double coverage = 0;  // its exact coverage for a continuous distribution (>= level unless n is too small)
};
// The exact interval of the p-quantile of x (any order; reordered), by selection, not a sort.
QuantileInterval quantile_interval(std::vector<double> x, double p, double level = 0.95);

struct Summary {
  std::size_t n = 0;
  double mean = 0, sd = 0;  // sd with n − 1 (0 when n = 1)
  double p5 = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
  Interval median_ci;       // exact order-statistic interval of the median (order_statistic_ranks)
  double median_ci_coverage = 0;
  Interval p95_ci;          // the same for the 95th percentile
  double p95_ci_coverage = 0;
};
// Sample statistics of x (taken by value and reordered: one copy, no sort). Quantiles are type 7
// (quantile() above), all read off one multi-selection (nth_element over the needed ranks only,
// O(n log k)); the intervals are exact (order_statistic_ranks), no resampling. O(n).
Summary summarize(std::vector<double> x, double level = 0.95);

// Percentile-bootstrap interval of the mean: the one interval of the summary with no exact
// distribution-free counterpart (a mean has none without bounds on the support). n_boot resamples,
// in parallel (oneTBB, one task per block of resamples); resample b draws element i from
// RandomStream(seed, 0, "bootstrap/" + statistic) at counter b·n + i, indexing x in the order given,
// and sums in index order, so the bits depend on (x, seed, statistic, n_boot) only, not on the thread
// count. Interval: type-7 quantiles (1 ∓ level)/2 of the n_boot means. Cost O(n_boot · n).
Interval bootstrap_mean_interval(const std::vector<double>& x, double level, int n_boot, std::uint64_t seed,
                                 const std::string& statistic);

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

// Mid-ranks (1-based, ties averaged) of x and the stable order that sorts it: computed once and
// reused by spearman_ranked and sobol_first_order_ranked when one column meets many others (the
// summary's sensitivity table: each parameter against every metric).
struct Ranks {
  std::vector<double> rank;
  std::vector<std::uint32_t> order;  // order[k]: the index of the k-th smallest (ties by index); empty without `order`
};
// x of fewer than 2^32 values; `order` false: the ranks alone (all spearman_ranked needs).
Ranks rank(const std::vector<double>& x, bool order = true);

// Spearman rank correlation (Pearson correlation of mid-ranks). NaN when either side is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);
// The same from the ranks of x and y (the same bits as spearman(x, y)).
double spearman_ranked(const Ranks& x, const Ranks& y);

// First-order Sobol index S_i = Var(E[Y | X_i]) / Var(Y) of one input, estimated from any
// design with independent inputs by binning X_i into `bins` equal-count bins (correlation ratio),
// with the small-sample bias of the between-bin variance subtracted; clamped to [0, 1].
// Details: n >= 2; bins = 0 means round(sqrt(n)), otherwise bins in [1, n − 1]; a bin boundary never
// splits a run of tied x_i (a discrete input gets one group per level at most); with G groups,
// S = (SSB − (G − 1) SSW / (n − G)) / SST. NaN when y is constant.
double sobol_first_order(const std::vector<double>& xi, const std::vector<double>& y, int bins = 0 /* 0: sqrt(n) */);
// The same with the ranks of xi given (rank(xi); the same bits as sobol_first_order).
double sobol_first_order_ranked(const std::vector<double>& xi, const Ranks& rxi, const std::vector<double>& y, int bins = 0);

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
