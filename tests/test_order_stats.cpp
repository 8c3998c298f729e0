// Exact distribution-free intervals of quantiles from order statistics (stats.hpp:
// order_statistic_ranks, quantile_interval) and the one bootstrap left (the mean's): brute-force
// binomial sums, a published table value, RapidCheck properties, thread-count independence.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/core/random.hpp"

using namespace sasmc;
using namespace sasmc::stats;

namespace {

// P(B <= k), B ~ Binomial(n, p), by summing the pmf in long double (lgamma for the coefficient).
long double brute_cdf(long k, std::size_t n, double p) {
  if (k < 0) return 0.0L;
  long double s = 0.0L;
  for (long j = 0; j <= k && j <= static_cast<long>(n); ++j) {
    const long double lc = std::lgamma(static_cast<long double>(n) + 1) - std::lgamma(static_cast<long double>(j) + 1) -
                           std::lgamma(static_cast<long double>(n - static_cast<std::size_t>(j)) + 1);
    s += std::exp(lc + j * std::log(static_cast<long double>(p)) +
                  static_cast<long double>(n - static_cast<std::size_t>(j)) * std::log1p(-static_cast<long double>(p)));
  }
  return s;
}

// The ranks by their definition, by a linear scan of brute-force sums.
OrderRanks brute_ranks(std::size_t n, double p, double level) {
  const long double half = 0.5L * (1.0L - static_cast<long double>(level));
  std::vector<long double> F(n + 2);  // F[k + 1] = P(B <= k), F[0] = P(B <= -1) = 0
  for (std::size_t k = 0; k <= n; ++k) F[k + 1] = brute_cdf(static_cast<long>(k), n, p);
  OrderRanks r;
  for (std::size_t l = 0; l <= n; ++l)
    if (F[l] <= half) r.l = l;
  r.u = n + 1;
  for (std::size_t u = n + 1; u >= 1; --u)
    if (1.0L - F[u] <= half) r.u = u;
  const std::size_t l = std::max<std::size_t>(r.l, 1), u = std::min(r.u, n);
  r.coverage = u <= l ? 0.0 : static_cast<double>(F[u] - F[l]);
  return r;
}

// Exponential(1) sample: median ln 2, p-quantile -ln(1 - p).
std::vector<double> exponential_sample(std::size_t n, std::uint64_t seed, std::uint64_t replicate) {
  const RandomStream rs(seed, replicate, "test-exponential");
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = -std::log1p(-rs.uniform(i));
  return x;
}

// Share of `replicates` exponential samples of size n whose interval [x_(l + shrink), x_(u - shrink)]
// holds the true median ln 2 (shrink = 0: the interval quantile_interval returns).
double median_coverage(std::size_t n, double level, int replicates, std::uint64_t seed, std::size_t shrink) {
  const OrderRanks r = order_statistic_ranks(n, 0.5, level);
  const std::size_t l = std::max<std::size_t>(r.l, 1) - 1 + shrink, u = std::min(r.u, n) - 1 - shrink;
  int hits = 0;
  for (int k = 0; k < replicates; ++k) {
    auto x = exponential_sample(n, seed, static_cast<std::uint64_t>(k));
    if (shrink == 0) {
      const QuantileInterval qi = quantile_interval(x, 0.5, level);
      hits += qi.ci.lo <= std::log(2.0) && std::log(2.0) <= qi.ci.hi;
    } else {
      std::sort(x.begin(), x.end());
      hits += x[l] <= std::log(2.0) && std::log(2.0) <= x[u];
    }
  }
  return static_cast<double>(hits) / replicates;
}

}  // namespace

TEST(OrderStatisticRanks, EqualBruteForceBinomialSums) {
  for (std::size_t n = 1; n <= 60; ++n)
    for (const double p : {0.01, 0.05, 0.25, 0.5, 0.9, 0.95, 0.99})
      for (const double level : {0.5, 0.8, 0.9, 0.95, 0.99}) {
        const OrderRanks a = order_statistic_ranks(n, p, level), b = brute_ranks(n, p, level);
        EXPECT_EQ(a.l, b.l) << "n " << n << " p " << p << " level " << level;
        EXPECT_EQ(a.u, b.u) << "n " << n << " p " << p << " level " << level;
        EXPECT_NEAR(a.coverage, b.coverage, 1e-12) << "n " << n << " p " << p << " level " << level;
        if (a.l >= 1 && a.u <= n) {
          EXPECT_GE(a.coverage, level);
        }
      }
}

TEST(OrderStatisticRanks, PublishedTableValues) {
  // Conover, Practical Nonparametric Statistics (3rd ed.), the median's 95% interval: n = 10 gives
  // (x_(2), x_(9)) with coverage 1 - 2 (1 + 10) / 2^10 = 0.978515625; n = 100 gives (x_(40), x_(61)),
  // coverage 0.9648.
  const OrderRanks a = order_statistic_ranks(10, 0.5, 0.95);
  EXPECT_EQ(a.l, 2u);
  EXPECT_EQ(a.u, 9u);
  EXPECT_DOUBLE_EQ(a.coverage, 0.978515625);
  const OrderRanks b = order_statistic_ranks(100, 0.5, 0.95);
  EXPECT_EQ(b.l, 40u);
  EXPECT_EQ(b.u, 61u);
  EXPECT_NEAR(b.coverage, 0.9648, 5e-5);
}

TEST(OrderStatisticRanks, LargeNAgreesWithTheNormalLimitAndIsTight) {
  // n = 1e7: l - 1 is the alpha/2 binomial quantile, within a few ranks of n p - z sqrt(n p (1 - p)),
  // and the interval is just wide enough: the coverage exceeds the level by less than one rank's mass.
  for (const double p : {0.5, 0.95, 0.99}) {
    const std::size_t n = 10'000'000;
    const OrderRanks r = order_statistic_ranks(n, p, 0.95);
    const double sd = std::sqrt(n * p * (1 - p)), z = 1.959963984540054;
    EXPECT_NEAR(static_cast<double>(r.l), n * p - z * sd, 5.0) << p;
    EXPECT_NEAR(static_cast<double>(r.u), n * p + z * sd, 5.0) << p;
    EXPECT_GE(r.coverage, 0.95) << p;
    EXPECT_LT(r.coverage, 0.95 + 2.0 * 0.4 / sd) << p;  // pmf near the tails < 0.4 / sd, one rank each side
    // The defining inequalities at the ranks found, and their failure one rank further.
    EXPECT_LE(binomial_cdf(r.l - 1, n, p), 0.025);
    EXPECT_GT(binomial_cdf(r.l, n, p), 0.025);
    EXPECT_LE(1.0 - binomial_cdf(r.u - 1, n, p), 0.025 + 1e-12);
    EXPECT_GT(1.0 - binomial_cdf(r.u - 2, n, p), 0.025);
  }
}

TEST(OrderStatisticRanks, CoverageHarnessCatchesAShrunkInterval) {
  // The Monte Carlo check below must be able to fail: the interval one rank narrower on each side
  // (n = 20: coverage 0.885 instead of 0.959) falls below the level by more than 4 standard errors.
  const int R = 2000;
  const double se = std::sqrt(0.95 * 0.05 / R);
  EXPECT_GE(median_coverage(20, 0.95, R, 5, 0), 0.95 - 4 * se);
  EXPECT_LT(median_coverage(20, 0.95, R, 5, 1), 0.95 - 4 * se);
}

// Property (the exact interval's claim, P(x_(l) <= m < x_(u)) = P(l <= B < u) >= level): on samples
// of a continuous distribution (exponential, median ln 2), the share of intervals that hold the
// median is at least the level, within 4 standard errors of R = 400 replicates.
RC_GTEST_PROP(OrderStatisticRanks, MedianIntervalCoversAtTheLevel, ()) {
  const auto n = static_cast<std::size_t>(*rc::gen::inRange(6, 120));
  const double level = *rc::gen::element(0.8, 0.9, 0.95, 0.99);
  const auto seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000);
  const int R = 400;
  const OrderRanks r = order_statistic_ranks(n, 0.5, level);
  RC_PRE(r.l >= 1 && r.u <= n);  // a sample big enough for the level
  const double target = std::min(level, r.coverage);
  const double cov = median_coverage(n, level, R, seed, 0);
  RC_ASSERT(cov >= target - 4.0 * std::sqrt(target * (1 - target) / R));
}

// Property: a higher level never narrows the interval (l falls, u rises), for any quantile.
RC_GTEST_PROP(OrderStatisticRanks, RanksAreMonotoneInTheLevel, ()) {
  const auto n = static_cast<std::size_t>(*rc::gen::inRange(1, 5000));
  const double p = *rc::gen::inRange(1, 999) / 1000.0;
  const double a = *rc::gen::inRange(1, 998) / 1000.0;
  const double b = *rc::gen::inRange(static_cast<int>(a * 1000) + 1, 999) / 1000.0;
  const OrderRanks ra = order_statistic_ranks(n, p, a), rb = order_statistic_ranks(n, p, b);
  RC_ASSERT(rb.l <= ra.l);
  RC_ASSERT(rb.u >= ra.u);
  RC_ASSERT(rb.coverage >= ra.coverage - 1e-12);
}

// Property: the median's interval always holds the sample median (type 7), whatever the sample.
RC_GTEST_PROP(OrderStatisticRanks, MedianIntervalHoldsTheSampleMedian, (const std::vector<int>& raw)) {
  RC_PRE(!raw.empty());
  std::vector<double> x(raw.begin(), raw.end());
  const double level = *rc::gen::element(0.5, 0.9, 0.95, 0.999);
  const Summary s = summarize(x, level);
  RC_ASSERT(s.median_ci.lo <= s.p50);
  RC_ASSERT(s.p50 <= s.median_ci.hi);
  RC_ASSERT(s.p50 == quantile(x, 0.5));
}

TEST(BootstrapMean, SameBitsForAnyThreadCount) {
  const auto x = exponential_sample(3001, 9, 0);
  auto in_arena = [&](int threads) {
    tbb::task_arena arena(threads);
    Interval r;
    arena.execute([&] { r = bootstrap_mean_interval(x, 0.95, 400, 42, "mean/SASMC II/L2_e"); });
    return r;
  };
  const Interval one = in_arena(1), two = in_arena(2);
  EXPECT_EQ(one.lo, two.lo);
  EXPECT_EQ(one.hi, two.hi);
  // Seeded by the statistic too: another statistic's stream gives other resamples.
  const Interval other = bootstrap_mean_interval(x, 0.95, 400, 42, "mean/SASMC II/L2_f");
  EXPECT_TRUE(other.lo != one.lo || other.hi != one.hi);
  // The mean of Exponential(1) is 1 with sd 1: the 95% interval is about 2 * 1.96 / sqrt(3001) = 0.072 wide
  // around the sample mean.
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  EXPECT_LT(one.lo, mean);
  EXPECT_GT(one.hi, mean);
  EXPECT_NEAR(one.hi - one.lo, 0.0716, 0.012);
}
