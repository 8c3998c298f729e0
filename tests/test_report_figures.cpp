// The reports' time-series figures keep every sample (envelope, report.hpp) and write the paper's
// symbols as UTF-8 text. End-to-end checks of the drawn reports are in tests/report_test.sh.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sasmc/analysis/report/report.hpp"

namespace {

using sasmc::report::Envelope;
using sasmc::report::envelope;

// Property: every sample in [t0, t1] lies inside the band of the column it falls in, and each
// column's smallest and largest values are values of samples in that column: nothing is thinned
// away and nothing is invented, in linear and in logarithmic time.
void check_envelope(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int bins, bool log_time) {
  const Envelope e = envelope(t, v, t0, t1, bins, log_time);
  ASSERT_EQ(e.t.size(), e.lo.size());
  ASSERT_EQ(e.t.size(), e.hi.size());
  std::size_t inside = 0;
  for (double x : t) inside += x >= t0 && x <= t1;
  if (inside <= static_cast<std::size_t>(bins)) {  // the samples themselves
    ASSERT_EQ(e.t.size(), inside);
    std::size_t j = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 && t[k] <= t1) {
        EXPECT_EQ(e.t[j], t[k]);
        EXPECT_EQ(e.lo[j], v[k]);
        EXPECT_EQ(e.hi[j], v[k]);
        ++j;
      }
    return;
  }
  ASSERT_EQ(e.t.size(), static_cast<std::size_t>(bins));
  const double span = log_time ? std::log(t1 / t0) : t1 - t0;
  std::vector<bool> lo_seen(e.t.size()), hi_seen(e.t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(t[k] >= t0 && t[k] <= t1)) continue;
    const double x = (log_time ? std::log(t[k] / t0) : t[k] - t0) / span * bins;
    const auto i = std::min<std::size_t>(e.t.size() - 1, static_cast<std::size_t>(std::max(0.0, x)));
    EXPECT_LE(e.lo[i], v[k]) << "sample " << k << " below its column's band";
    EXPECT_GE(e.hi[i], v[k]) << "sample " << k << " above its column's band";
    lo_seen[i] = lo_seen[i] || e.lo[i] == v[k];
    hi_seen[i] = hi_seen[i] || e.hi[i] == v[k];
  }
  for (std::size_t i = 0; i < e.t.size(); ++i) {
    if (std::isnan(e.lo[i])) {
      EXPECT_TRUE(std::isnan(e.hi[i]));
      continue;
    }
    EXPECT_TRUE(lo_seen[i]) << "column " << i << "'s minimum is no sample's value";
    EXPECT_TRUE(hi_seen[i]) << "column " << i << "'s maximum is no sample's value";
  }
}

RC_GTEST_PROP(ReportEnvelope, EverySampleInsideItsColumnAndEveryExtremeASample, ()) {
  const int n = *rc::gen::inRange(1, 3000);
  const int bins = *rc::gen::inRange(1, 400);
  const bool log_time = *rc::gen::arbitrary<bool>();
  const double dt = 1e-3;
  std::vector<double> t(static_cast<std::size_t>(n)), v(t.size());
  const auto noise = *rc::gen::container<std::vector<int>>(t.size(), rc::gen::inRange(-1000, 1000));
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = static_cast<double>(k) * dt;
    v[k] = std::sin(3.0 * t[k]) + (k % 2 ? 1e-3 : -1e-3) * noise[k];  // a chattering signal
  }
  const double t0 = log_time ? dt : 0.0, t1 = std::max(t0 + dt, t.back());  // t1 > t0 even for n = 1
  check_envelope(t, v, t0, t1, bins, log_time);
}

TEST(ReportEnvelope, ChatteringAtTheSampleRateStaysABand) {
  // ±1 alternating at every sample: the thinned series (every 10th sample) is a constant line, the
  // envelope spans [-1, 1] in every column.
  std::vector<double> t(10001), v(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 1e-3 * static_cast<double>(k), v[k] = k % 2 ? 1.0 : -1.0;
  const Envelope e = envelope(t, v, 0.0, 10.0, 1000);
  for (std::size_t i = 0; i < e.t.size(); ++i) {
    EXPECT_EQ(e.lo[i], -1.0);
    EXPECT_EQ(e.hi[i], 1.0);
  }
}

TEST(ReportEnvelope, NaNSamplesAreSkippedAndEmptyColumnsAreNaN) {
  std::vector<double> t, v;
  for (int k = 0; k < 100; ++k) t.push_back(k * 0.01), v.push_back(k < 50 ? 1.0 * k : std::nan(""));
  const Envelope e = envelope(t, v, 0.0, 0.99, 10);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_FALSE(std::isnan(e.lo[i]));
  for (std::size_t i = 5; i < 10; ++i) EXPECT_TRUE(std::isnan(e.lo[i]) && std::isnan(e.hi[i]));
}

TEST(ReportText, DecadesAndSymbolsAreUnicode) {
  EXPECT_EQ(sasmc::report::superscript(-3), "⁻³");
  EXPECT_EQ(sasmc::report::superscript(12), "¹²");
  const std::string tics = sasmc::report::log_tics('y', 2e-4, 3e-1);
  EXPECT_NE(tics.find("'10⁻⁴' 1e-4"), std::string::npos) << tics;
  EXPECT_NE(tics.find("'10⁰' 1e0"), std::string::npos) << tics;
  EXPECT_EQ(tics.find("^{"), std::string::npos) << "enhanced-text markup in " << tics;
  const std::string blank = sasmc::report::log_tics('x', 1e-3, 10, false);
  EXPECT_NE(blank.find("'' 1e-3"), std::string::npos) << blank;
}

TEST(ReportPanels, OnePanelPerFamilyOfThePapersControllers) {
  const std::vector<std::string> paper{"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II", "SSMC II", "AC(i)", "AC(ii)"};
  const auto g = sasmc::report::panel_groups(paper);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0], (std::vector<std::size_t>{0, 3}));     // SASMC I, SASMC II
  EXPECT_EQ(g[1], (std::vector<std::size_t>{1, 2, 4}));  // the SSMCs
  EXPECT_EQ(g[2], (std::vector<std::size_t>{5, 6}));     // the ACs
  // Names without families: threes in order.
  const auto h = sasmc::report::panel_groups({"a", "b", "c", "d", "e", "f", "g"});
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[2], (std::vector<std::size_t>{6}));
}

TEST(ReportPanels, NiceSteps) {
  EXPECT_DOUBLE_EQ(sasmc::report::nice_step(240.0, 4), 50.0);
  EXPECT_DOUBLE_EQ(sasmc::report::nice_step(9.0, 4), 2.0);
  EXPECT_DOUBLE_EQ(sasmc::report::nice_step(0.004, 4), 1e-3);
}

}  // namespace
