// Statistics of sasmc::stats against known answers; each number says where it comes from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

using namespace sasmc;
using namespace sasmc::stats;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The call must throw InputError naming `field`.
void expect_input_error(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "expected InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

// P(X >= k) and P(X <= k) for X ~ Binomial(n, p), by direct summation (independent of Boost).
double binom_ge(int k, int n, double p) {
  double s = 0.0;
  for (int i = k; i <= n; ++i) s += std::tgamma(n + 1.0) / (std::tgamma(i + 1.0) * std::tgamma(n - i + 1.0)) *
                                    std::pow(p, i) * std::pow(1.0 - p, n - i);
  return s;
}
double binom_le(int k, int n, double p) { return 1.0 - binom_ge(k + 1, n, p); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// quantile (Hyndman & Fan type 7: h = (n − 1) p, x_(⌊h⌋+1) + (h − ⌊h⌋)(x_(⌊h⌋+2) − x_(⌊h⌋+1)))

TEST(StatsQuantile, RQuantileOfOneToTen) {
  // R: quantile(1:10) → 1.00 3.25 5.50 7.75 10.00 (R's printed default output);
  // p = 0.1: h = 0.9 → 1 + 0.9 · 1 = 1.9.
  std::vector<double> x{7, 3, 10, 1, 5, 9, 2, 8, 4, 6};  // 1:10 shuffled
  EXPECT_DOUBLE_EQ(quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.25), 3.25);
  EXPECT_DOUBLE_EQ(quantile(x, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(quantile(x, 0.75), 7.75);
  EXPECT_DOUBLE_EQ(quantile(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.1), 1.9);
}

TEST(StatsQuantile, SampleWithRepeats) {
  // x = c(10, 2, 38, 23, 38, 23, 21), sorted 2 10 21 23 23 38 38 (n = 7, h = 6p):
  //   p = 0.3: h = 1.8 → 10 + 0.8 (21 − 10) = 18.8
  //   p = 0.5: h = 3   → 23
  //   p = 0.9: h = 5.4 → 38 + 0.4 (38 − 38) = 38
  //   p = 0.6: h = 3.6 → 23 + 0.6 (23 − 23) = 23;  p = 0.75: h = 4.5 → 23 + 0.5 · 15 = 30.5
  const std::vector<double> x{10, 2, 38, 23, 38, 23, 21};
  EXPECT_NEAR(quantile(x, 0.3), 18.8, 1e-12);
  EXPECT_DOUBLE_EQ(quantile(x, 0.5), 23.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.9), 38.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.6), 23.0);
  EXPECT_DOUBLE_EQ(quantile(x, 0.75), 30.5);
  EXPECT_DOUBLE_EQ(quantile({4.25}, 0.37), 4.25);
}

TEST(StatsQuantile, BadInput) {
  expect_input_error([] { quantile({}, 0.5); }, "x");
  expect_input_error([] { quantile({1.0, 2.0}, -0.01); }, "p");
  expect_input_error([] { quantile({1.0, 2.0}, 1.5); }, "p");
  expect_input_error([] { quantile({1.0, 2.0}, kNaN); }, "p");
  expect_input_error([] { quantile({1.0, kNaN, 3.0}, 0.5); }, "x[1]");
  expect_input_error([] { quantile({1.0, 2.0, kInf}, 0.5); }, "x[2]");
}

// ---------------------------------------------------------------------------------------------
// summarize

TEST(StatsSummary, KnownSample) {
  // x = c(3.1, -2, 7.5, 0, 4.4, 10, 1.2): mean = 24.2 / 7 = 3.457142857142857,
  // sd(x) = sqrt(Σ(x − x̄)² / 6) = 4.222896771513264 (R's sd; Python statistics.stdev).
  // Type-7 quantiles (sorted −2 0 1.2 3.1 4.4 7.5 10, h = 6p):
  //   p5: h = 0.3 → −2 + 0.3 · 2 = −1.4;  p50: h = 3 → 3.1;
  //   p95: h = 5.7 → 7.5 + 0.7 · 2.5 = 9.25;  p99: h = 5.94 → 7.5 + 0.94 · 2.5 = 9.85.
  const std::vector<double> x{3.1, -2, 7.5, 0, 4.4, 10, 1.2};
  const Summary s = summarize(x);
  EXPECT_EQ(s.n, 7u);
  EXPECT_NEAR(s.mean, 3.457142857142857, 1e-12);
  EXPECT_NEAR(s.sd, 4.222896771513264, 1e-12);
  EXPECT_NEAR(s.p5, -1.4, 1e-12);
  EXPECT_NEAR(s.p50, 3.1, 1e-12);
  EXPECT_NEAR(s.p95, 9.25, 1e-12);
  EXPECT_NEAR(s.p99, 9.85, 1e-12);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  // The exact 95% interval of the median at n = 7: Binomial(7, 1/2) has F(0) = 1/128 <= 0.025 <
  // F(1) = 8/128, so l = 1 and u = 7: [x_(1), x_(7)] = [-2, 10], coverage 1 - 2/128.
  EXPECT_EQ(s.median_ci.lo, -2.0);
  EXPECT_EQ(s.median_ci.hi, 10.0);
  EXPECT_DOUBLE_EQ(s.median_ci_coverage, 126.0 / 128.0);

  const Summary one = summarize({5.0});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.median_ci.lo, 5.0);
  EXPECT_EQ(one.median_ci.hi, 5.0);
  EXPECT_EQ(one.median_ci_coverage, 0.0);  // one value cannot bracket the median
}

TEST(StatsSummary, SelectionGivesTheSortedSampleQuantiles) {
  // summarize selects ranks instead of sorting: its numbers equal those of the sorted sample.
  const RandomStream rs(11, 0, "test-selection");
  for (const std::size_t n : {2u, 3u, 10u, 101u, 1000u, 4097u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::floor(rs.uniform(n * 7 + i) * 50.0);  // with ties
    std::vector<double> sorted = x;
    std::sort(sorted.begin(), sorted.end());
    const Summary s = summarize(x);
    EXPECT_EQ(s.p5, quantile(x, 0.05)) << n;
    EXPECT_EQ(s.p50, quantile(x, 0.5)) << n;
    EXPECT_EQ(s.p95, quantile(x, 0.95)) << n;
    EXPECT_EQ(s.p99, quantile(x, 0.99)) << n;
    EXPECT_EQ(s.max, sorted.back()) << n;
    const OrderRanks r = order_statistic_ranks(n, 0.5, 0.95);
    EXPECT_EQ(s.median_ci.lo, sorted[std::max<std::size_t>(r.l, 1) - 1]) << n;
    EXPECT_EQ(s.median_ci.hi, sorted[std::min(r.u, n) - 1]) << n;
    const OrderRanks r95 = order_statistic_ranks(n, 0.95, 0.95);
    EXPECT_EQ(s.p95_ci.lo, sorted[std::max<std::size_t>(r95.l, 1) - 1]) << n;
    EXPECT_EQ(s.p95_ci.hi, sorted[std::min(r95.u, n) - 1]) << n;
  }
}

TEST(StatsSummary, BadInput) {
  expect_input_error([] { summarize({}); }, "x");
  expect_input_error([] { summarize({1.0, kNaN}); }, "x[1]");
  expect_input_error([] { summarize({1.0, 2.0}, 1.0); }, "level");
  expect_input_error([] { summarize({1.0, 2.0}, 0.0); }, "level");
  expect_input_error([] { summarize({1.0, 2.0}, kNaN); }, "level");
  expect_input_error([] { bootstrap_mean_interval({1.0, 2.0}, 0.95, 0, 1, "m"); }, "n_boot");
}

// ---------------------------------------------------------------------------------------------
// clopper_pearson

TEST(StatsClopperPearson, TabulatedValues) {
  // k = 0: hi = 1 − (α/2)^(1/n) = 1 − 0.025^0.1 = 0.30850; k = n: lo = 0.025^0.1 = 0.69150.
  // k = 5, n = 10: [0.18709, 0.81291] (R: binom.test(5, 10)$conf.int = 0.1870860 0.8129140).
  // k = 3, n = 4: [0.19412, 0.99369] (binom.test(3, 4); hi = 0.975^(1/4) = 0.9936905).
  // k = 1, n = 20: [0.0012651, 0.24873] (binom.test(1, 20)).
  Interval ci = clopper_pearson(0, 10);
  EXPECT_EQ(ci.lo, 0.0);
  EXPECT_NEAR(ci.hi, 0.3085, 1e-4);
  ci = clopper_pearson(5, 10);
  EXPECT_NEAR(ci.lo, 0.1871, 1e-4);
  EXPECT_NEAR(ci.hi, 0.8129, 1e-4);
  ci = clopper_pearson(10, 10);
  EXPECT_NEAR(ci.lo, 0.6915, 1e-4);
  EXPECT_EQ(ci.hi, 1.0);
  ci = clopper_pearson(3, 4);
  EXPECT_NEAR(ci.lo, 0.19412, 1e-5);
  EXPECT_NEAR(ci.hi, 0.99369, 1e-5);
  ci = clopper_pearson(1, 20);
  EXPECT_NEAR(ci.lo, 0.0012651, 1e-7);
  EXPECT_NEAR(ci.hi, 0.24873, 1e-5);
  // No trials: no information.
  ci = clopper_pearson(0, 0);
  EXPECT_EQ(ci.lo, 0.0);
  EXPECT_EQ(ci.hi, 1.0);
}

TEST(StatsClopperPearson, DefiningTailEquations) {
  // By definition P(X >= k | lo) = α/2 and P(X <= k | hi) = α/2 for X ~ Binomial(n, p).
  for (int n : {7, 30}) {
    for (int k = 1; k < n; k += 3) {
      for (double level : {0.9, 0.99}) {
        const Interval ci = clopper_pearson(static_cast<std::size_t>(k), static_cast<std::size_t>(n), level);
        const double a2 = 0.5 * (1.0 - level);
        EXPECT_NEAR(binom_ge(k, n, ci.lo), a2, 1e-9) << "k=" << k << " n=" << n;
        EXPECT_NEAR(binom_le(k, n, ci.hi), a2, 1e-9) << "k=" << k << " n=" << n;
      }
    }
  }
}

TEST(StatsClopperPearson, BadInput) {
  expect_input_error([] { clopper_pearson(11, 10); }, "k");
  expect_input_error([] { clopper_pearson(1, 10, 0.0); }, "level");
  expect_input_error([] { clopper_pearson(1, 10, 1.0); }, "level");
  expect_input_error([] { clopper_pearson(1, 10, kNaN); }, "level");
}

// ---------------------------------------------------------------------------------------------
// wilcoxon_signed_rank

// Fisher's exact test, one-sided (compare's status rates).
TEST(StatsFisherExact, TabulatedAndEnumerated) {
  // Fisher's tea tasting: 3 of 4 against 1 of 4, one-sided p = 17/70.
  EXPECT_NEAR(stats::fisher_exact_greater(1, 4, 3, 4), 17.0 / 70.0, 1e-12);
  // Divergence in every new run (8/8) and in none of the old (0/8): p = 1/C(16, 8).
  EXPECT_NEAR(stats::fisher_exact_greater(0, 8, 8, 8), 1.0 / 12870.0, 1e-15);
  EXPECT_EQ(stats::fisher_exact_greater(3, 8, 0, 8), 1.0);
  EXPECT_EQ(stats::fisher_exact_greater(8, 8, 3, 8), 1.0);  // at the bottom of the support
  // Against the hypergeometric tail summed from binomial coefficients.
  auto choose = [](int n, int k) {
    long double c = 1;
    for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
    return c;
  };
  for (int n_old : {1, 5, 12, 40})
    for (int n_new : {1, 7, 30})
      for (int k_old = 0; k_old <= n_old; k_old += std::max(1, n_old / 4))
        for (int k_new = 0; k_new <= n_new; k_new += std::max(1, n_new / 5)) {
          const int K = k_old + k_new, N = n_old + n_new;
          long double tail = 0;
          for (int x = k_new; x <= std::min(K, n_new); ++x)
            if (K - x <= n_old) tail += choose(n_new, x) * choose(n_old, K - x) / choose(N, K);
          EXPECT_NEAR(stats::fisher_exact_greater(static_cast<std::size_t>(k_old), static_cast<std::size_t>(n_old),
                                                  static_cast<std::size_t>(k_new), static_cast<std::size_t>(n_new)),
                      static_cast<double>(std::min<long double>(1, tail)), 1e-9)
              << k_old << "/" << n_old << " vs " << k_new << "/" << n_new;
        }
  EXPECT_THROW(stats::fisher_exact_greater(0, 0, 1, 2), InputError);
  EXPECT_THROW(stats::fisher_exact_greater(3, 2, 1, 2), InputError);
}

TEST(StatsWilcoxon, HollanderWolfeDepressionExact) {
  // Hollander & Wolfe (1973), Nonparametric Statistical Methods, p. 29f: Hamilton depression
  // scale, first (x) and second (y) visit, 9 patients; the example of R's ?wilcox.test, where
  // wilcox.test(x, y, paired = TRUE, alternative = "greater") gives V = 40, p = 0.01953.
  // d = x − y: ranks of |d| are 1..9, negatives −0.147 (rank 3) and −0.08 (rank 2), so
  // W+ = 45 − 5 = 40; P(W+ >= 40) = P(W+ <= 5) = #{subsets of 1..9 with sum <= 5} / 2^9 = 10/512,
  // two-sided p = 20/512 = 0.0390625.
  const std::vector<double> x{1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y{0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  const WilcoxonResult r = wilcoxon_signed_rank(x, y);
  EXPECT_EQ(r.n, 9u);
  EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.z, 0.0);
  EXPECT_NEAR(r.p_value, 20.0 / 512.0, 1e-12);
  // Swapping the samples mirrors W+ (45 − 40 = 5) and keeps the two-sided p.
  const WilcoxonResult s = wilcoxon_signed_rank(y, x);
  EXPECT_DOUBLE_EQ(s.w_plus, 5.0);
  EXPECT_NEAR(s.p_value, 20.0 / 512.0, 1e-12);
}

TEST(StatsWilcoxon, WikipediaExampleNormalApproximationWithTiesAndZero) {
  // Wikipedia, "Wilcoxon signed-rank test", example with 10 pairs (x2 − x1):
  // d = 15 −7 5 20 0 −9 17 −12 5 −10. The zero is dropped (n = 9); |d| = 5, 5 tie (ranks 1.5);
  // W+ = 1.5 + 1.5 + 7 + 8 + 9 = 27. Ties → normal approximation:
  //   mean = 9 · 10 / 4 = 22.5, var = 9 · 10 · 19 / 24 − (2³ − 2)/48 = 71.25 − 0.125 = 71.125,
  //   z = (27 − 22.5 − 0.5) / √71.125 = 4 / 8.43357 = 0.474295, p = 2 (1 − Φ(0.474295)) = 0.635289
  //   (R: wilcox.test(x2, x1, paired = TRUE) → V = 27, p-value = 0.6353).
  const std::vector<double> x2{125, 115, 130, 140, 140, 115, 140, 125, 140, 135};
  const std::vector<double> x1{110, 122, 125, 120, 140, 124, 123, 137, 135, 145};
  const WilcoxonResult r = wilcoxon_signed_rank(x2, x1);
  EXPECT_EQ(r.n, 9u);
  EXPECT_DOUBLE_EQ(r.w_plus, 27.0);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, 4.0 / std::sqrt(71.125), 1e-12);
  EXPECT_NEAR(r.p_value, 0.635289, 1e-6);
}

TEST(StatsWilcoxon, LargeSampleNormalApproximation) {
  // d_i = i, i = 1..30 (no ties, n > 25): W+ = 465, mean = 232.5, var = 30 · 31 · 61 / 24 = 2363.75,
  // z = (465 − 232.5 − 0.5) / √2363.75 = 4.771855, p = 2 Φ(−4.771855) = 1.825371e−6.
  std::vector<double> x(30), y(30, 0.0);
  for (int i = 0; i < 30; ++i) x[static_cast<std::size_t>(i)] = i + 1.0;
  const WilcoxonResult r = wilcoxon_signed_rank(x, y);
  EXPECT_EQ(r.n, 30u);
  EXPECT_DOUBLE_EQ(r.w_plus, 465.0);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, 4.771854730335432, 1e-9);
  EXPECT_NEAR(r.p_value / 1.825371456e-6, 1.0, 1e-6);
}

TEST(StatsWilcoxon, ExactAgreesWithEnumerationOfAllSignPatterns) {
  // n = 12 distinct |d|: the exact p-value is the share of the 2^12 sign patterns whose W+ is at
  // least as far from 39 (= 12 · 13 / 4) as the observed one.
  const RandomStream rs(5, 0, "test-wilcoxon");
  std::vector<double> x(12), y(12);
  for (std::size_t i = 0; i < 12; ++i) {
    x[i] = rs.normal(i) + 0.4;
    y[i] = 0.0;
  }
  const WilcoxonResult r = wilcoxon_signed_rank(x, y);
  ASSERT_TRUE(r.exact);
  std::vector<int> rank(12);
  for (std::size_t i = 0; i < 12; ++i) {
    int rk = 1;
    for (std::size_t j = 0; j < 12; ++j) rk += std::fabs(x[j]) < std::fabs(x[i]);
    rank[i] = rk;
  }
  int w_obs = 0;
  for (std::size_t i = 0; i < 12; ++i) w_obs += x[i] > 0 ? rank[i] : 0;
  EXPECT_DOUBLE_EQ(r.w_plus, w_obs);
  int extreme = 0;
  for (unsigned mask = 0; mask < 4096u; ++mask) {
    int w = 0;
    for (unsigned i = 0; i < 12; ++i) w += (mask >> i) & 1u ? rank[i] : 0;
    extreme += std::abs(2 * w - 78) >= std::abs(2 * w_obs - 78);
  }
  EXPECT_NEAR(r.p_value, std::min(1.0, extreme / 4096.0), 1e-12);
  EXPECT_LT(r.p_value, 1.0);
}

TEST(StatsWilcoxon, ExactUpTo25AndAllTied) {
  std::vector<double> x(26), y(26, 0.0);
  for (std::size_t i = 0; i < 26; ++i) x[i] = (i % 3 == 0 ? -1.0 : 1.0) * (1.0 + static_cast<double>(i));
  EXPECT_FALSE(wilcoxon_signed_rank(x, y).exact);
  x.pop_back();
  y.pop_back();
  EXPECT_TRUE(wilcoxon_signed_rank(x, y).exact);
  const WilcoxonResult t = wilcoxon_signed_rank({1.0, 2.0}, {1.0, 2.0});
  EXPECT_EQ(t.n, 0u);
  EXPECT_EQ(t.p_value, 1.0);
}

TEST(StatsWilcoxon, BadInput) {
  expect_input_error([] { wilcoxon_signed_rank({}, {}); }, "x");
  expect_input_error([] { wilcoxon_signed_rank({1.0, 2.0}, {1.0}); }, "y");
  expect_input_error([] { wilcoxon_signed_rank({1.0, 2.0}, {1.0, kNaN}); }, "y[1]");
  expect_input_error([] { wilcoxon_signed_rank({-kInf, 2.0}, {1.0, 3.0}); }, "x[0]");
}

// ---------------------------------------------------------------------------------------------
// mann_whitney

TEST(StatsMannWhitney, HollanderWolfeExact) {
  // Hollander & Wolfe (1973), p. 69 (the two-sample example of R's ?wilcox.test): permeability
  // constants, x (at term, a) and y (12-26 weeks, b). R: wilcox.test(x, y, alternative = "g") →
  // W = 35, p-value = 0.1272; exactly P(U >= 35) = 382 / C(15, 5) = 382/3003 (enumeration of the
  // 3003 rank sets), so two-sided p = 764/3003 = 0.254412.
  // Cliff's delta = 1 − 2 U/(n_a n_b) = 1 − 70/50 = −0.4 (b tends to be smaller);
  // med(a) = (1.38 + 1.45)/2 = 1.415, med(b) = 0.90 → shift −0.515, relative −0.515/1.415.
  const std::vector<double> a{0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> b{1.15, 0.88, 0.90, 0.74, 1.21};
  const TwoSampleResult r = mann_whitney(a, b);
  EXPECT_DOUBLE_EQ(r.u, 35.0);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p_value, 764.0 / 3003.0, 1e-12);
  EXPECT_NEAR(r.cliffs_delta, -0.4, 1e-12);
  EXPECT_NEAR(r.median_shift, -0.515, 1e-12);
  EXPECT_NEAR(r.relative_shift, -0.515 / 1.415, 1e-12);
  // Swapped: U' = 50 − 35 = 15, same two-sided p, delta flips.
  const TwoSampleResult s = mann_whitney(b, a);
  EXPECT_DOUBLE_EQ(s.u, 15.0);
  EXPECT_NEAR(s.p_value, 764.0 / 3003.0, 1e-12);
  EXPECT_NEAR(s.cliffs_delta, 0.4, 1e-12);
}

TEST(StatsMannWhitney, TiesNormalApproximationByHand) {
  // a = 1 2 2 3 4, b = 2 3 3 5 6. Joint mid-ranks: 1→1, 2 (×3)→3, 3 (×3)→6, 4→8, 5→9, 6→10.
  // R_a = 1 + 3 + 3 + 6 + 8 = 21, U = 21 − 15 = 6. Tie term Σ(t³ − t) = 24 + 24 = 48.
  // σ² = 25/12 · (11 − 48/(10 · 9)) = 21.805556; z = (6 − 12.5 + 0.5)/√21.805556 = −1.284895,
  // p = 2 Φ(−1.284895) = 0.198829. delta = 1 − 12/25 = 0.52; med(a) = 2, med(b) = 3.
  const TwoSampleResult r = mann_whitney({1, 2, 2, 3, 4}, {2, 3, 3, 5, 6});
  EXPECT_DOUBLE_EQ(r.u, 6.0);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.p_value, 0.198829, 1e-6);
  EXPECT_NEAR(r.cliffs_delta, 0.52, 1e-12);
  EXPECT_DOUBLE_EQ(r.median_shift, 1.0);
  EXPECT_DOUBLE_EQ(r.relative_shift, 0.5);
}

TEST(StatsMannWhitney, ExactLimitAndZeroMedian) {
  std::vector<double> a(21), b(20);
  for (std::size_t i = 0; i < 21; ++i) a[i] = static_cast<double>(2 * i);
  for (std::size_t i = 0; i < 20; ++i) b[i] = static_cast<double>(2 * i + 1);
  EXPECT_FALSE(mann_whitney(a, b).exact);
  a.pop_back();
  const TwoSampleResult e = mann_whitney(a, b);
  EXPECT_TRUE(e.exact);
  // Interleaved 0 1 2 … 39: U_a = Σ_i #{b_j < a_i} = 0 + 1 + … + 19 = 190 = n_a n_b / 2 − 10.
  EXPECT_DOUBLE_EQ(e.u, 190.0);
  EXPECT_GT(e.p_value, 0.5);
  // med(a) = 0 and a positive shift: +inf; no shift: 0.
  EXPECT_EQ(mann_whitney({-1, 0, 1}, {1, 2, 3}).relative_shift, kInf);
  EXPECT_EQ(mann_whitney({-1, 0, 1}, {-2, 0, 2}).relative_shift, 0.0);
  // Negative baseline: relative to |med(a)|, so a rise from −3 to −1 is +2/3.
  EXPECT_NEAR(mann_whitney({-4, -2, -3}, {-1, -2, 0}).relative_shift, 2.0 / 3.0, 1e-15);
  // All values equal: no evidence.
  EXPECT_EQ(mann_whitney({1, 1, 1}, {1, 1}).p_value, 1.0);
}

TEST(StatsMannWhitney, BadInput) {
  expect_input_error([] { mann_whitney({}, {1.0}); }, "a");
  expect_input_error([] { mann_whitney({1.0}, {}); }, "b");
  expect_input_error([] { mann_whitney({1.0, kNaN}, {1.0}); }, "a[1]");
  expect_input_error([] { mann_whitney({1.0}, {kInf}); }, "b[0]");
}

// ---------------------------------------------------------------------------------------------
// spearman

TEST(StatsSpearman, WikipediaIqTelevision) {
  // Wikipedia, "Spearman's rank correlation coefficient", example: IQ vs hours of TV per week,
  // Σ d² = 194, ρ = 1 − 6 · 194 / (10 (10² − 1)) = −29/165 = −0.175758.
  const std::vector<double> iq{106, 100, 86, 101, 99, 103, 97, 113, 112, 110};
  const std::vector<double> tv{7, 27, 2, 50, 28, 29, 20, 12, 6, 17};
  EXPECT_NEAR(spearman(iq, tv), -29.0 / 165.0, 1e-12);
  EXPECT_NEAR(spearman(tv, iq), -29.0 / 165.0, 1e-12);
}

TEST(StatsSpearman, TiesUseMidRanks) {
  // x = 1 2 2 3 → ranks 1 2.5 2.5 4; y = 1 2 3 4. Centred: (−1.5 0 0 1.5), (−1.5 −0.5 0.5 1.5):
  // Sxy = 4.5, Sxx = 4.5, Syy = 5 → ρ = 4.5/√(4.5 · 5) = √0.9 = 0.948683.
  // (The no-ties formula 1 − 6Σd²/(n(n²−1)) would give 1 − 6 · 0.5/60 = 0.95.)
  EXPECT_NEAR(spearman({1, 2, 2, 3}, {1, 2, 3, 4}), std::sqrt(0.9), 1e-12);
  // Monotone but non-linear: 1; reversed: −1.
  EXPECT_NEAR(spearman({0.1, 0.5, 2.0, 3.0, 7.0}, {1e-3, 0.125, 8.0, 27.0, 343.0}), 1.0, 1e-12);
  EXPECT_NEAR(spearman({1, 2, 3, 4}, {9, 5, 2, -1}), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(spearman({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3}, {4, 4, 4})));
}

TEST(StatsSpearman, BadInput) {
  expect_input_error([] { spearman({}, {}); }, "x");
  expect_input_error([] { spearman({1, 2, 3}, {1, 2}); }, "y");
  expect_input_error([] { spearman({1, 2, kNaN}, {1, 2, 3}); }, "x[2]");
}

// ---------------------------------------------------------------------------------------------
// sobol_first_order

TEST(StatsSobol, LinearModelAnalyticIndices) {
  // Y = X1 + 0.1 X2 (+ a dummy X3 Y does not depend on), X_i ~ U(0, 1) independent:
  // Var(Y) = 1/12 + 0.01/12, so S1 = 1/1.01 = 0.990099, S2 = 0.01/1.01 = 0.009901, S3 = 0.
  // n = 20000, 141 bins. Sampling error (delta method on the between-bin variance): S1 ≈ 1e-4,
  // S2 ≈ 1.6e-3, S3 ≈ 8e-4 (one SD); 60 replications with other seeds gave RMSE 1.0e-4, 1.35e-3
  // and 6e-4 (S3 clamped at 0, largest 1.7e-3). Without the bias correction every index would be
  // inflated by (B − 1)/n · σ²_within / Var(Y) ≈ 7e-3 (S3 ≈ 0.007, S2 ≈ 0.017).
  constexpr std::size_t n = 20000;
  std::vector<double> x1(n), x2(n), x3(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = RandomStream(2024, i, "x1").uniform(0);
    x2[i] = RandomStream(2024, i, "x2").uniform(0);
    x3[i] = RandomStream(2024, i, "x3").uniform(0);
    y[i] = x1[i] + 0.1 * x2[i];
  }
  EXPECT_NEAR(sobol_first_order(x1, y), 1.0 / 1.01, 1e-3);
  EXPECT_NEAR(sobol_first_order(x2, y), 0.01 / 1.01, 5e-3);
  EXPECT_LT(sobol_first_order(x3, y), 3e-3);
}

TEST(StatsSobol, TiedInputsAreNotSplitAcrossBins) {
  // A 3-level input that determines Y: the correlation ratio is exactly 1 when each level is one
  // group (bins = 0 asks for √n ≈ 24.5 → 24 bins, but tied values share a bin: 3 groups).
  std::vector<double> xi(600), y(600);
  for (std::size_t i = 0; i < 600; ++i) {
    xi[i] = static_cast<double>(i % 3);
    y[i] = 2.0 * xi[i] - 1.0;
  }
  EXPECT_DOUBLE_EQ(sobol_first_order(xi, y), 1.0);
  // bins = 2: the boundary at 300 moves to the end of the tie run (400), groups {0, 1} and {2}:
  // ȳ = 1, SSB = 400 (0 − 1)² + 200 (3 − 1)² = 1200, SSW = 400 · 1² = 400, SST = 1600, G = 2;
  // S = (SSB − (G − 1) SSW/(n − G)) / SST = (1200 − 400/598)/1600 = 0.749582.
  EXPECT_NEAR(sobol_first_order(xi, y, 2), (1200.0 - 400.0 / 598.0) / 1600.0, 1e-12);
  // Y constant: undefined.
  EXPECT_TRUE(std::isnan(sobol_first_order(xi, std::vector<double>(600, 3.0))));
}

TEST(StatsSobol, BadInput) {
  expect_input_error([] { sobol_first_order({}, {}); }, "xi");
  expect_input_error([] { sobol_first_order({1, 2, 3}, {1, 2}); }, "y");
  expect_input_error([] { sobol_first_order({1, kNaN, 3}, {1, 2, 3}); }, "xi[1]");
  expect_input_error([] { sobol_first_order({1, 2, 3}, {1, 2, kInf}); }, "y[2]");
  expect_input_error([] { sobol_first_order({1, 2, 3}, {1, 2, 3}, -1); }, "bins");
  expect_input_error([] { sobol_first_order({1, 2, 3}, {1, 2, 3}, 3); }, "bins");
}

// ---------------------------------------------------------------------------------------------
// win_rate and median_paired_ratio

TEST(StatsWinRate, Counts) {
  // x < y at pairs 0, 3, 5 (wins 3), equal at 1, 4 (ties 2), x > y at 2 (loss 1):
  // rate = 3 wins of 4 decided pairs (2 ties set aside) = 3/4; CI = Clopper–Pearson(3 of 4) =
  // [0.19412, 0.99369] (binom.test(3, 4)), so the rate lies inside its interval.
  const WinRate w = win_rate({1, 2, 3, 4, 5, 6}, {2, 2, 1, 5, 5, 7});
  EXPECT_EQ(w.n, 6u);
  EXPECT_EQ(w.wins, 3u);
  EXPECT_EQ(w.ties, 2u);
  EXPECT_NEAR(w.rate, 3.0 / 4.0, 1e-15);
  EXPECT_GE(w.rate, w.ci.lo);
  EXPECT_LE(w.rate, w.ci.hi);
  EXPECT_NEAR(w.ci.lo, 0.19412, 1e-5);
  EXPECT_NEAR(w.ci.hi, 0.99369, 1e-5);
  // All ties: rate 1/2, no information on wins vs losses.
  const WinRate t = win_rate({1, 2}, {1, 2});
  EXPECT_EQ(t.wins, 0u);
  EXPECT_EQ(t.ties, 2u);
  EXPECT_DOUBLE_EQ(t.rate, 0.5);
  EXPECT_EQ(t.ci.lo, 0.0);
  EXPECT_EQ(t.ci.hi, 1.0);
}

TEST(StatsWinRate, BadInput) {
  expect_input_error([] { win_rate({}, {}); }, "x");
  expect_input_error([] { win_rate({1.0}, {1.0, 2.0}); }, "y");
  expect_input_error([] { win_rate({1.0}, {kNaN}); }, "y[0]");
  expect_input_error([] { win_rate({1.0}, {2.0}, 1.5); }, "level");
}

TEST(StatsMedianPairedRatio, SkipsZeroDenominators) {
  // Ratios 2/1 = 2, (3/0 skipped), 10/4 = 2.5, 4/8 = 0.5 → median of {0.5, 2, 2.5} = 2;
  // with a fourth ratio 9/3 = 3: median of {0.5, 2, 2.5, 3} = 2.25.
  EXPECT_DOUBLE_EQ(median_paired_ratio({2, 3, 10, 4}, {1, 0, 4, 8}), 2.0);
  EXPECT_DOUBLE_EQ(median_paired_ratio({2, 3, 10, 4, 9}, {1, 0, 4, 8, 3}), 2.25);
  EXPECT_TRUE(std::isnan(median_paired_ratio({1, 2}, {0, 0})));
  expect_input_error([] { median_paired_ratio({}, {}); }, "x");
  expect_input_error([] { median_paired_ratio({1, 2}, {1}); }, "y");
  expect_input_error([] { median_paired_ratio({1, 2}, {1, kNaN}); }, "y[1]");
}
