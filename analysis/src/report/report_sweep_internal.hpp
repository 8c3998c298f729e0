// Private to the sweep report (report.hpp's sweep_report): the plain structs of what the page shows,
// computed from the stores (report_sweep_stats.cpp), and the figures drawn from them
// (report_sweep_figures.cpp); report_sweep.cpp puts the page together in order.
#pragma once

#include <array>
#include <cctype>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sasmc/analysis/report/by_parameter.hpp"
#include "sasmc/analysis/report/chatter.hpp"
#include "sasmc/analysis/report/report.hpp"
#include "sasmc/analysis/report/sweep_table.hpp"
#include "sasmc/analysis/run/output.hpp"
#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::report::report_sweep_detail {

// A number as the page's text shows it (four significant digits).
inline std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// "eM[1]" -> "eM_1" (file names).
inline std::string stem(const std::string& m) {
  std::string s;
  for (char c : m) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

// A middle value and its interval (mid, lo, hi); NaN where there is none.
using Band = std::array<double, 3>;

// ---- What the page shows (report_sweep_stats.cpp) ----

// The stores loaded, newest first, and the metrics shown: those asked for that the first store has.
// Throws the InputError of no store, a store of another sweep (unless allowed) or an unknown metric.
struct SweepInput {
  std::vector<SweepTable> tables;
  std::vector<std::string> metrics;
  std::string what;  // the sweep in one phrase, for every caption
};
SweepInput load_sweep_input(const std::vector<std::string>& stores, const SweepReportOptions& o);

// The sweep's definition, read from the sweep file's text kept in the store; a text that cannot be
// parsed leaves what was read before the error (the defaults when nothing was).
struct SweepDefinition {
  std::string name = "(unnamed)", design = "random";
  std::vector<std::vector<std::string>> parameters;  // name, distribution, range
};
SweepDefinition sweep_definition(const SweepTable& t, const std::string& store);

// k events in n runs, with the Clopper-Pearson interval at `level`.
struct Rate {
  std::size_t k = 0, n = 0;
  double rate = 0;  // k / n, NaN when n = 0
  stats::Interval ci;
};
Rate rate_of(std::size_t k, std::size_t n, double level);

// Per controller the rates of runs that diverged, failed and chatter.
struct ControllerRates {
  std::string controller;
  long runs = 0;
  std::array<Rate, 3> rates;  // diverged, failed, chatter
};
std::vector<ControllerRates> controller_rates(const SweepTable& t, const ChatterThreshold& chatter, double level);

// One metric of one controller: the values of the runs that ran to the end, and the status counts
// that say why there are none.
struct ControllerValues {
  std::string controller;
  std::vector<double> values;  // in sample order
  long runs = 0, diverged = 0, failed = 0;
};
std::vector<ControllerValues> metric_distribution(const SweepTable& t, const std::string& m);

// The empirical distribution function of v: its values sorted, and the fraction of them <= each.
struct Ecdf {
  std::vector<double> x, fraction;
};
Ecdf ecdf(std::vector<double> v);

// The paired ratios m(controller) / m(first controller) over the samples both have (the first's
// value non-zero), for each other controller that has any, with their quantiles.
struct PairedRatio {
  std::string controller;
  std::vector<double> ratio;  // in sample order
  double p5 = 0, p50 = 0, p95 = 0;
};
std::vector<PairedRatio> paired_ratios(const SweepTable& t, const std::string& m);

// The checks of the catalogue that the store has for some controller, in catalogue order.
std::vector<const checks::CheckInfo*> stored_checks(const SweepTable& t);

// Per check the rate of violations among the runs inside its assumptions, or (`outside`) of bounds
// that fail among the runs outside them; per controller, none without such a run. Only the checks
// with a rate for some controller.
struct CheckRates {
  std::string check;
  std::vector<std::optional<Rate>> per_controller;
};
std::vector<CheckRates> check_rates(const SweepTable& t, bool outside, double level);

// The histogram of a check's finite tightness (observed / bound) per controller that has any.
struct TightnessHistogram {
  std::string check, source;
  std::vector<std::string> controllers;
  int bins = 20;
  double top = 0;                           // bins over [0, top]: the largest tightness, at least 1
  std::vector<std::vector<long>> count;     // count[b][i]: runs of controllers[i] in bin b
};
std::optional<TightnessHistogram> tightness_histogram(const SweepTable& t, const checks::CheckInfo& ci);

// A metric against the sweep's parameters: per parameter and controller the Spearman rho (NaN when
// constant or fewer than 10 runs), and the values against the parameter of largest |rho|.
struct XY {
  std::vector<double> x, y;
};
struct Sensitivity {
  std::vector<std::vector<double>> rho;  // rho[p][c]
  double best = -1.0;                    // the largest finite |rho|; -1: none
  std::size_t best_p = 0;
  std::vector<XY> scatter;               // per controller, against parameter best_p (when best >= 0)
};
Sensitivity sensitivity(const SweepTable& t, const std::string& m);

// Per run of the trend (oldest first) and controller: the median of m and its interval.
std::vector<std::vector<Band>> trend_medians(const std::vector<SweepTable>& tables, const std::vector<std::string>& cs,
                                             const std::string& m, double level);

// Per group of `gr` and controller: the median of m and its interval; the share of runs that
// diverged and its interval.
std::vector<std::vector<Band>> median_along(const SweepTable& t, const ParameterGroups& gr, const std::string& m,
                                            double level);
std::vector<std::vector<Band>> diverged_along(const SweepTable& t, const ParameterGroups& gr,
                                              const std::map<std::string, std::vector<GroupRuns>>& per_group, double level);

// Per controller its `per_controller` samples of largest L2_e, largest first.
struct WorstSample {
  std::string controller;
  long sample = 0;
  double L2_e = 0;
};
std::vector<WorstSample> worst_samples(const SweepTable& t, int per_controller);

// The base scenario run unchanged by each of the store's controllers, with its series. Throws for a
// base that cannot be parsed or run, or that is not the SCARA's.
std::vector<NamedRun> nominal_runs(const SweepTable& t);

// ---- The figures (report_sweep_figures.cpp) ----

bool all_positive(const std::vector<std::vector<double>>& cols);
// Horizontal bars: one line per row of f, one bar per controller (report_sweep_figures.cpp).
void horizontal_bars(Figure& f, const std::vector<std::string>& controllers, bool intervals, double x_lo, double x_hi);

Figure rates_figure(const std::vector<ControllerRates>& rates, const std::string& chatter_how, double level,
                    const std::string& what);
Figure box_figure(const std::string& m, const std::vector<ControllerValues>& d, const std::string& what);
Figure ecdf_figure(const std::string& m, const std::vector<ControllerValues>& d, const std::string& what);
Figure ratio_figure(const std::string& m, const std::string& reference, const std::vector<PairedRatio>& r,
                    const std::string& what);
Figure check_rates_figure(bool outside, const std::vector<CheckRates>& rates, const std::vector<std::string>& cs,
                          double level, const std::string& what);
Figure tightness_figure(const TightnessHistogram& h, const std::string& what);
Figure sensitivity_figure(const std::string& m, const std::vector<std::string>& ps, const std::vector<std::string>& cs,
                          const Sensitivity& s, const std::string& what);
Figure scatter_figure(const std::string& m, const std::vector<std::string>& ps, const std::vector<std::string>& cs,
                      const Sensitivity& s, const std::string& what);
Figure trend_figure(const std::string& m, const std::vector<std::string>& cs, const std::vector<std::vector<Band>>& medians,
                    double level, const std::string& what);
// A figure along --by: per group (at gr.centers) and controller a band.
Figure along_figure(const std::string& name, const std::string& title, const std::string& ylabel, const std::string& by,
                    const ParameterGroups& gr, const std::vector<std::string>& cs, const std::vector<std::vector<Band>>& bands,
                    const std::string& what);

}  // namespace sasmc::report::report_sweep_detail
