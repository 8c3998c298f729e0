// Statistics for Monte Carlo sweeps (see stats.hpp). Distribution functions come from Boost.Math
// (beta quantiles for Clopper–Pearson, the standard normal for z-tests); randomness only from the
// counter-based sasmc::RandomStream, so every result is a pure function of its arguments.
#include "sasmc/analysis/stats/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double to_d(std::size_t v) { return static_cast<double>(v); }

void require_nonempty(const std::string& field, const std::vector<double>& x) {
  if (x.empty()) throw InputError(field, "[] (empty)", "a non-empty sample");
}

void require_all_finite(const std::string& field, const std::vector<double>& x) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw InputError(field + "[" + std::to_string(i) + "]", format_value(x[i]), "a finite number");
}

void require_same_length(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size())
    throw InputError("y", "a vector of length " + std::to_string(y.size()),
                     "the length of x (" + std::to_string(x.size()) + ")");
}

// Non-empty, finite, equal-length pairs.
void require_pairs(const std::vector<double>& x, const std::vector<double>& y) {
  require_nonempty("x", x);
  require_same_length(x, y);
  require_all_finite("x", x);
  require_all_finite("y", y);
}

void require_level(double level) {
  if (!(std::isfinite(level) && level > 0.0 && level < 1.0))
    throw InputError("level", format_value(level), "a number in (0, 1)");
}

// Type-7 quantile of an already sorted, non-empty sample.
double quantile_sorted(const std::vector<double>& s, double p) {
  const double h = to_d(s.size() - 1) * p;
  const double fl = std::floor(h);
  const auto lo = static_cast<std::size_t>(fl);
  if (lo + 1 >= s.size()) return s.back();
  return s[lo] + (h - fl) * (s[lo + 1] - s[lo]);
}

// Median (type 7) of a non-empty sample, reordering it.
double median_inplace(std::vector<double>& v) {
  const std::size_t n = v.size();
  const std::size_t mid = (n - 1) / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double a = v[mid];
  if (n % 2 == 1) return a;
  const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(mid + 1), v.end());
  return a + 0.5 * (b - a);
}

// Mid-ranks (1-based) of v and the order that sorts it (ties by index: a stable order); `tie_term`
// receives sum over tie groups of (t^3 - t). The order is 4 bytes per value (the summary's
// sensitivity ranks 1e6-value columns: its peak memory is these vectors).
Ranks ranks_of(const std::vector<double>& v, double* tie_term = nullptr, bool with_order = true) {
  const std::size_t n = v.size();
  if (n >= (std::size_t{1} << 32)) throw InputError("x", std::to_string(n) + " values", "fewer than 2^32 values to rank");
  Ranks out;
  out.order.resize(n);
  std::iota(out.order.begin(), out.order.end(), std::uint32_t{0});
  std::sort(out.order.begin(), out.order.end(), [&](std::uint32_t a, std::uint32_t b) { return v[a] < v[b] || (v[a] == v[b] && a < b); });
  const std::vector<std::uint32_t>& byv = out.order;
  out.rank.resize(n);
  double ties = 0.0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && v[byv[j]] == v[byv[i]]) ++j;
    const double rank = 0.5 * (to_d(i + 1) + to_d(j));  // mean of ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) out.rank[byv[k]] = rank;
    const double t = to_d(j - i);
    ties += t * t * t - t;
    i = j;
  }
  if (tie_term) *tie_term = ties;
  if (!with_order) std::vector<std::uint32_t>().swap(out.order);
  return out;
}

std::vector<double> midranks(const std::vector<double>& v, double* tie_term = nullptr) {
  return ranks_of(v, tie_term).rank;
}

// Two-sided p-value of a normal score (already continuity-corrected).
double two_sided_normal_p(double z) {
  const boost::math::normal_distribution<double> N01(0.0, 1.0);
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(N01, std::fabs(z))));
}

// Two-sided exact p-value from a null frequency table counts[s] (s = 0..max) of an integer
// statistic symmetric about its mean: 2 min(P(S <= s_obs), P(S >= s_obs)), capped at 1 (R's rule).
double two_sided_exact_p(const std::vector<double>& counts, std::size_t s_obs) {
  double total = 0.0, le = 0.0, ge = 0.0;
  for (std::size_t s = 0; s < counts.size(); ++s) {
    total += counts[s];
    if (s <= s_obs) le += counts[s];
    if (s >= s_obs) ge += counts[s];
  }
  return std::min(1.0, 2.0 * std::min(le, ge) / total);
}

}  // namespace

double quantile(std::vector<double> x, double p) {
  require_nonempty("x", x);
  if (!(p >= 0.0 && p <= 1.0)) throw InputError("p", format_value(p), "a number in [0, 1]");
  require_all_finite("x", x);
  const double h = to_d(x.size() - 1) * p;
  const double fl = std::floor(h);
  const auto lo = static_cast<std::size_t>(fl);
  const auto lo_it = x.begin() + static_cast<std::ptrdiff_t>(lo);
  std::nth_element(x.begin(), lo_it, x.end());
  const double a = *lo_it;
  if (lo + 1 >= x.size() || h == fl) return a;
  const double b = *std::min_element(lo_it + 1, x.end());
  return a + (h - fl) * (b - a);
}

double binomial_cdf(std::size_t k, std::size_t n, double p) {
  if (k >= n) return 1.0;
  return boost::math::cdf(boost::math::binomial_distribution<double>(to_d(n), p), to_d(k));
}

namespace {

// P(B >= k) = 1 - F(k - 1), as its own tail (no cancellation when it is small).
double binomial_upper(std::size_t k, std::size_t n, double p) {
  if (k == 0) return 1.0;
  if (k > n) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::binomial_distribution<double>(to_d(n), p), to_d(k - 1)));
}

// The largest x in [lo, hi] with ok(x), given ok(lo) and ok monotone (true, then false).
template <typename Ok>
std::size_t last_true(std::size_t lo, std::size_t hi, Ok ok) {
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo + 1) / 2;
    if (ok(mid)) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// Reorders v so that v[r] is its r-th order statistic (0-based) for every r in ranks[a, b) (sorted,
// distinct, inside [first, last)): nth_element on the middle rank, then each side. O(n log k).
void select_ranks(std::vector<double>& v, std::size_t first, std::size_t last, const std::vector<std::size_t>& ranks,
                  std::size_t a, std::size_t b) {
  if (a >= b) return;
  const std::size_t m = a + (b - a) / 2, r = ranks[m];
  const auto base = v.begin();
  std::nth_element(base + static_cast<std::ptrdiff_t>(first), base + static_cast<std::ptrdiff_t>(r),
                   base + static_cast<std::ptrdiff_t>(last));
  select_ranks(v, first, r, ranks, a, m);
  select_ranks(v, r + 1, last, ranks, m + 1, b);
}

// The 0-based ranks a type-7 p-quantile reads (floor(h) and the next one).
void type7_ranks(std::size_t n, double p, std::vector<std::size_t>& out) {
  const double h = to_d(n - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  out.push_back(lo);
  if (lo + 1 < n) out.push_back(lo + 1);
}

// Type-7 quantile of v after select_ranks placed its ranks.
double type7_selected(const std::vector<double>& v, double p) {
  const double h = to_d(v.size() - 1) * p;
  const double fl = std::floor(h);
  const auto lo = static_cast<std::size_t>(fl);
  if (lo + 1 >= v.size() || h == fl) return v[lo];
  return v[lo] + (h - fl) * (v[lo + 1] - v[lo]);
}

// Ranks clamped to the sample, 0-based: (l' - 1, u' - 1).
std::pair<std::size_t, std::size_t> clamped0(const OrderRanks& r, std::size_t n) {
  return {std::max<std::size_t>(r.l, 1) - 1, std::min(r.u, n) - 1};
}

}  // namespace

OrderRanks order_statistic_ranks(std::size_t n, double p, double level) {
  if (n == 0) throw InputError("n", "0", "a sample of at least one value");
  if (!(p > 0.0 && p < 1.0)) throw InputError("p", format_value(p), "a probability in (0, 1)");
  require_level(level);
  const double half = 0.5 * (1.0 - level);
  OrderRanks r;
  // l: the largest in [0, n] with F(l - 1) = P(B < l) <= alpha/2 (l = 0 always qualifies: P(B < 0) = 0).
  r.l = last_true(0, n, [&](std::size_t l) { return l == 0 || binomial_cdf(l - 1, n, p) <= half; });
  // u: the smallest in [1, n + 1] with P(B >= u) <= alpha/2 (u = n + 1 always qualifies). With
  // v = n + 1 - u, that is the largest v in [0, n] with P(B >= n + 1 - v) <= alpha/2.
  r.u = n + 1 - last_true(0, n, [&](std::size_t v) { return v == 0 || binomial_upper(n + 1 - v, n, p) <= half; });
  const std::size_t l = std::max<std::size_t>(r.l, 1), u = std::min(r.u, n);
  // P(l <= B < u) = 1 - P(B < l) - P(B >= u), each tail on its own.
  r.coverage = u <= l ? 0.0 : std::max(0.0, 1.0 - (l == 0 ? 0.0 : binomial_cdf(l - 1, n, p)) - binomial_upper(u, n, p));
  return r;
}

QuantileInterval quantile_interval(std::vector<double> x, double p, double level) {
  require_nonempty("x", x);
  require_all_finite("x", x);
  const OrderRanks r = order_statistic_ranks(x.size(), p, level);
  const auto [l, u] = clamped0(r, x.size());
  std::vector<std::size_t> ranks{l};
  if (u != l) ranks.push_back(u);
  select_ranks(x, 0, x.size(), ranks, 0, ranks.size());
  return {{x[l], x[u]}, r.coverage};
}

Summary summarize(std::vector<double> x, double level) {
  require_nonempty("x", x);
  require_all_finite("x", x);
  require_level(level);

  Summary s;
  const std::size_t n = x.size();
  s.n = n;
  // Two-pass mean and variance, in the order given.
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / to_d(n);
  if (n > 1) {
    double ss = 0.0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / to_d(n - 1));
  }
  // Every rank any statistic reads, selected in one pass.
  const OrderRanks rm = order_statistic_ranks(n, 0.5, level), r95 = order_statistic_ranks(n, 0.95, level);
  const auto [ml, mu] = clamped0(rm, n);
  const auto [ql, qu] = clamped0(r95, n);
  std::vector<std::size_t> ranks{ml, mu, ql, qu, n - 1};
  for (const double p : {0.05, 0.5, 0.95, 0.99}) type7_ranks(n, p, ranks);
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
  select_ranks(x, 0, n, ranks, 0, ranks.size());
  s.p5 = type7_selected(x, 0.05);
  s.p50 = type7_selected(x, 0.50);
  s.p95 = type7_selected(x, 0.95);
  s.p99 = type7_selected(x, 0.99);
  s.max = x[n - 1];
  s.median_ci = {x[ml], x[mu]};
  s.median_ci_coverage = rm.coverage;
  s.p95_ci = {x[ql], x[qu]};
  s.p95_ci_coverage = r95.coverage;
  return s;
}

Interval bootstrap_mean_interval(const std::vector<double>& x, double level, int n_boot, std::uint64_t seed,
                                 const std::string& statistic) {
  require_nonempty("x", x);
  require_all_finite("x", x);
  require_level(level);
  if (n_boot < 1) throw InputError("n_boot", std::to_string(n_boot), "an integer >= 1");
  const RandomStream rs(seed, 0, "bootstrap/" + statistic);
  const std::size_t n = x.size();
  const double nd = to_d(n);
  std::vector<double> means(static_cast<std::size_t>(n_boot));
  // Each resample is a pure function of b: the partition into tasks does not change a bit.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, means.size()), [&](const tbb::blocked_range<std::size_t>& br) {
    for (std::size_t b = br.begin(); b != br.end(); ++b) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double u = rs.uniform(static_cast<std::uint64_t>(b) * static_cast<std::uint64_t>(n) + i);
        sum += x[std::min(static_cast<std::size_t>(u * nd), n - 1)];
      }
      means[b] = sum / nd;
    }
  });
  std::sort(means.begin(), means.end());
  const double alpha = 1.0 - level;
  return {quantile_sorted(means, 0.5 * alpha), quantile_sorted(means, 1.0 - 0.5 * alpha)};
}

Interval clopper_pearson(std::size_t k, std::size_t n, double level) {
  if (k > n) throw InputError("k", std::to_string(k), "k <= n (n = " + std::to_string(n) + ")");
  require_level(level);
  if (n == 0) return {0.0, 1.0};  // no trials: no information
  const double alpha = 1.0 - level;
  const double kd = to_d(k), nd = to_d(n);
  Interval ci{0.0, 1.0};
  if (k > 0) ci.lo = boost::math::quantile(boost::math::beta_distribution<double>(kd, nd - kd + 1.0), 0.5 * alpha);
  if (k < n)
    ci.hi = boost::math::quantile(boost::math::beta_distribution<double>(kd + 1.0, nd - kd), 1.0 - 0.5 * alpha);
  return ci;
}

Interval spearman_interval(double rho, std::size_t n, double level) {
  require_level(level);
  if (n < 4) throw InputError("n", std::to_string(n), "at least 4 pairs for an interval of a rank correlation");
  if (!(rho >= -1.0 && rho <= 1.0)) throw InputError("rho", format_value(rho), "a correlation in [-1, 1]");
  const double z = std::atanh(rho), se = std::sqrt(1.06 / (to_d(n) - 3.0));
  const double q = boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 * (1.0 + level));
  return {std::tanh(z - q * se), std::tanh(z + q * se)};
}

double fisher_exact_greater(std::size_t k_old, std::size_t n_old, std::size_t k_new, std::size_t n_new) {
  if (n_old == 0) throw InputError("n_old", "0", "at least one run");
  if (n_new == 0) throw InputError("n_new", "0", "at least one run");
  if (k_old > n_old) throw InputError("k_old", std::to_string(k_old), "k_old <= n_old (" + std::to_string(n_old) + ")");
  if (k_new > n_new) throw InputError("k_new", std::to_string(k_new), "k_new <= n_new (" + std::to_string(n_new) + ")");
  if (k_new == 0) return 1.0;
  // The support of X starts at max(0, k_old + k_new - n_old): at or below it P(X >= k_new) = 1.
  if (k_old + k_new > n_old && k_new - 1 < k_old + k_new - n_old) return 1.0;
  const boost::math::hypergeometric_distribution<double> h(static_cast<unsigned>(k_old + k_new), static_cast<unsigned>(n_new),
                                                           static_cast<unsigned>(n_old + n_new));
  return std::min(1.0, boost::math::cdf(boost::math::complement(h, static_cast<unsigned>(k_new - 1))));
}

WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y) {
  require_pairs(x, y);
  std::vector<double> d;
  d.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double di = x[i] - y[i];
    if (!std::isfinite(di))
      throw InputError("x[" + std::to_string(i) + "] - y[" + std::to_string(i) + "]", format_value(di),
                       "a finite difference");
    if (di != 0.0) d.push_back(di);
  }
  WilcoxonResult r;
  r.n = d.size();
  if (r.n == 0) return r;  // every pair tied: no evidence, p = 1
  std::vector<double> ad(r.n);
  for (std::size_t i = 0; i < r.n; ++i) ad[i] = std::fabs(d[i]);
  double tie_term = 0.0;
  const std::vector<double> rk = midranks(ad, &tie_term);
  for (std::size_t i = 0; i < r.n; ++i)
    if (d[i] > 0.0) r.w_plus += rk[i];

  const double nd = to_d(r.n);
  if (r.n <= 25 && tie_term == 0.0) {
    // Null distribution of W+ = sum of a random subset of {1..n}: subset-sum counts.
    const std::size_t max_sum = r.n * (r.n + 1) / 2;
    std::vector<double> counts(max_sum + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t k = 1; k <= r.n; ++k)
      for (std::size_t s = max_sum; s >= k; --s) counts[s] += counts[s - k];
    r.exact = true;
    r.p_value = two_sided_exact_p(counts, static_cast<std::size_t>(std::llround(r.w_plus)));
    return r;
  }
  const double mean = nd * (nd + 1.0) / 4.0;
  const double var = nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0;
  const double diff = r.w_plus - mean;
  const double corr = diff > 0.0 ? 0.5 : (diff < 0.0 ? -0.5 : 0.0);
  r.z = (diff - corr) / std::sqrt(var);
  r.p_value = two_sided_normal_p(r.z);
  return r;
}

WinRate win_rate(const std::vector<double>& x, const std::vector<double>& y, double level) {
  require_pairs(x, y);
  require_level(level);
  WinRate w;
  w.n = x.size();
  for (std::size_t i = 0; i < w.n; ++i) {
    if (x[i] < y[i]) ++w.wins;
    else if (x[i] == y[i]) ++w.ties;
  }
  // Ties carry no information on which is better: the rate and its interval both use the decided pairs.
  const std::size_t decided = w.n - w.ties;
  w.rate = decided > 0 ? to_d(w.wins) / to_d(decided) : 0.5;
  w.ci = clopper_pearson(w.wins, w.n - w.ties, level);
  return w;
}

double median_paired_ratio(const std::vector<double>& x, const std::vector<double>& y) {
  require_pairs(x, y);
  std::vector<double> r;
  r.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    if (y[i] != 0.0) r.push_back(x[i] / y[i]);
  if (r.empty()) return kNaN;
  return median_inplace(r);
}

Ranks rank(const std::vector<double>& x, bool order) {
  require_all_finite("x", x);
  return ranks_of(x, nullptr, order);
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  require_pairs(x, y);
  return spearman_ranked(ranks_of(x), ranks_of(y));
}

double spearman_ranked(const Ranks& x, const Ranks& y) {
  if (x.rank.size() != y.rank.size() || x.rank.empty())
    throw InputError("y", "ranks of " + std::to_string(y.rank.size()) + " values",
                     "ranks of as many values as x (" + std::to_string(x.rank.size()) + "), at least one");
  const std::vector<double>& rx = x.rank;
  const std::vector<double>& ry = y.rank;
  const double mean = (to_d(rx.size()) + 1.0) / 2.0;  // mid-ranks always average (n + 1) / 2
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    const double a = rx[i] - mean, b = ry[i] - mean;
    sxy += a * b;
    sxx += a * a;
    syy += b * b;
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

double sobol_first_order(const std::vector<double>& xi, const std::vector<double>& y, int bins) {
  require_nonempty("xi", xi);
  require_all_finite("xi", xi);
  return sobol_first_order_ranked(xi, ranks_of(xi), y, bins);
}

double sobol_first_order_ranked(const std::vector<double>& xi, const Ranks& rxi, const std::vector<double>& y, int bins) {
  require_nonempty("xi", xi);
  if (rxi.order.size() != xi.size())
    throw InputError("rxi", "the order of " + std::to_string(rxi.order.size()) + " values",
                     "the order of xi (" + std::to_string(xi.size()) + " values)");
  if (xi.size() != y.size())
    throw InputError("y", "a vector of length " + std::to_string(y.size()),
                     "the length of xi (" + std::to_string(xi.size()) + ")");
  require_all_finite("xi", xi);
  require_all_finite("y", y);
  const std::size_t n = xi.size();
  if (n < 2) throw InputError("xi", "a sample of size 1", "at least 2 samples");
  if (bins < 0 || static_cast<std::size_t>(bins) >= n)
    throw InputError("bins", std::to_string(bins),
                     "0 (sqrt(n)) or an integer in [1, n - 1] (n = " + std::to_string(n) + ")");
  std::size_t B = static_cast<std::size_t>(bins);
  if (B == 0) B = std::clamp<std::size_t>(static_cast<std::size_t>(std::llround(std::sqrt(to_d(n)))), 1, n - 1);

  const std::vector<std::uint32_t>& idx = rxi.order;

  double ybar = 0.0;
  for (double v : y) ybar += v;
  ybar /= to_d(n);
  double sst = 0.0;
  for (double v : y) sst += (v - ybar) * (v - ybar);
  if (sst == 0.0) return kNaN;  // constant output: the index is undefined

  // Equal-count bins in the order of xi; a boundary never splits a run of tied xi values.
  double ssb = 0.0, ssw = 0.0;
  std::size_t groups = 0;
  std::size_t start = 0;
  for (std::size_t b = 1; b <= B && start < n; ++b) {
    std::size_t end = b == B ? n : std::max(start + 1, (b * n) / B);
    while (end < n && xi[idx[end]] == xi[idx[end - 1]]) ++end;
    double m = 0.0;
    for (std::size_t k = start; k < end; ++k) m += y[idx[k]];
    const double cnt = to_d(end - start);
    m /= cnt;
    for (std::size_t k = start; k < end; ++k) ssw += (y[idx[k]] - m) * (y[idx[k]] - m);
    ssb += cnt * (m - ybar) * (m - ybar);
    ++groups;
    start = end;
  }
  // Under no effect, E[SSB] = (G − 1) σ²_within; subtract that with σ² estimated by SSW / (n − G).
  const double g = to_d(groups);
  const double bias = groups > 1 && n > groups ? (g - 1.0) * ssw / (to_d(n) - g) : 0.0;
  return std::clamp((ssb - bias) / sst, 0.0, 1.0);
}

TwoSampleResult mann_whitney(const std::vector<double>& a, const std::vector<double>& b) {
  require_nonempty("a", a);
  require_nonempty("b", b);
  require_all_finite("a", a);
  require_all_finite("b", b);
  const std::size_t na = a.size(), nb = b.size(), N = na + nb;
  std::vector<double> all(a);
  all.insert(all.end(), b.begin(), b.end());
  double tie_term = 0.0;
  const std::vector<double> rk = midranks(all, &tie_term);
  double ra = 0.0;
  for (std::size_t i = 0; i < na; ++i) ra += rk[i];

  TwoSampleResult r;
  const double nad = to_d(na), nbd = to_d(nb), Nd = to_d(N);
  r.u = ra - nad * (nad + 1.0) / 2.0;  // #{a_i > b_j} + ½ #{a_i = b_j}
  r.cliffs_delta = 1.0 - 2.0 * r.u / (nad * nbd);

  if (na <= 20 && nb <= 20 && tie_term == 0.0) {
    // Null distribution of the rank sum of a: w[j][s] = #subsets of j ranks with sum s.
    const std::size_t max_sum = N * (N + 1) / 2;
    std::vector<std::vector<double>> w(na + 1, std::vector<double>(max_sum + 1, 0.0));
    w[0][0] = 1.0;
    for (std::size_t rank = 1; rank <= N; ++rank)
      for (std::size_t j = std::min(rank, na); j >= 1; --j)
        for (std::size_t s = max_sum; s >= rank; --s) w[j][s] += w[j - 1][s - rank];
    // Counts of U = S − na(na+1)/2, u = 0 .. na·nb.
    const std::size_t off = na * (na + 1) / 2;
    std::vector<double> counts(na * nb + 1, 0.0);
    for (std::size_t u = 0; u < counts.size(); ++u) counts[u] = w[na][u + off];
    r.exact = true;
    r.p_value = two_sided_exact_p(counts, static_cast<std::size_t>(std::llround(r.u)));
  } else {
    const double sigma2 = nad * nbd / 12.0 * ((Nd + 1.0) - tie_term / (Nd * (Nd - 1.0)));
    const double diff = r.u - nad * nbd / 2.0;
    if (sigma2 > 0.0) {
      const double corr = diff > 0.0 ? 0.5 : (diff < 0.0 ? -0.5 : 0.0);
      r.p_value = two_sided_normal_p((diff - corr) / std::sqrt(sigma2));
    } else {
      r.p_value = 1.0;  // every value tied: no evidence of a shift
    }
  }

  std::vector<double> ca(a), cb(b);
  const double ma = median_inplace(ca), mb = median_inplace(cb);
  r.median_shift = mb - ma;
  if (ma != 0.0) r.relative_shift = r.median_shift / std::fabs(ma);
  else if (r.median_shift != 0.0) r.relative_shift = std::copysign(std::numeric_limits<double>::infinity(), r.median_shift);
  else r.relative_shift = 0.0;
  return r;
}

}  // namespace sasmc::stats
