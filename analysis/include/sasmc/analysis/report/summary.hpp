// `sasmc summary DB` and `sasmc compare OLD.db NEW.db`: statistics of a sweep's store (stats.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace sasmc {

struct SummaryOptions {
  // The paper's six indices of 6-2 per joint and the final payload estimate.
  std::vector<std::string> metrics = {"L2_e",  "eM[1]", "eM[2]", "eF[1]",  "eF[2]",  "Lef[1]",      "Lef[2]",
                                      "Lu[1]", "Lu[2]", "Ldu[1]", "Ldu[2]", "mp_hat_final"};
  // N·m: a run chatters when max_i L[Δu_i] exceeds it, when given (chatter_given); else the default of
  // chatter.hpp (5 x that of the controller's run on the sweep's median plant).
  double chatter_threshold = 1.0;
  bool chatter_given = false;
  bool full = false;  // every statistic, every pair, sensitivity from 10 samples (the long output)
  double level = 0.95;
  // --full: resamples of the mean's percentile-bootstrap interval (stats::bootstrap_mean_interval), the
  // only resampled statistic; the median's and p95's intervals are exact (order statistics).
  int bootstrap = 1000;
  // --by PARAM: each metric's median and interval, and the divergence rate, per value (or bin) of
  // that parameter, instead of over the whole sweep (by_parameter.hpp); --bins for a continuous one.
  std::string by;
  int bins = 5;
  std::string json_path;  // --json FILE: the figures of the report (as `results` of summary_command)
};

struct CompareOptions {
  std::vector<std::string> metrics = {"L2_e", "eM[1]", "eM[2]", "Lef[1]", "Lef[2]", "Ldu[1]", "Ldu[2]"};
  double alpha = 0.01;      // significance of the two-sample test
  double threshold = 0.10;  // a regression: the median grows by more than this fraction, significantly
  bool allow_missing = false;           // compare the common controllers when one store lacks some
  bool allow_different_sweeps = false;  // compare stores of different sweeps (the differences printed first)
  // Paired by sample: two runs of the same design points (e.g. one sweep on two
  // integrators), every index compared sample by sample: the median over the samples ok in both of
  // |new − old| / max(|new|, |old|) must be <= paired_max. The indices in by_distribution (those a
  // quantised sensor or DAC makes discontinuous in the state, where a count that flips moves a run
  // by more than any integrator error) are compared by their distributions instead (Mann-Whitney,
  // two-sided, alpha), and the table says so.
  bool paired = false;
  double paired_max = 1e-3;
  std::vector<std::string> by_distribution;
};

// Each prints to out and returns the exit code (0 ok; compare: 1 when a regression passes the
// threshold).
// With `results`, the printed figures at full precision: {"store": {...}, "metrics": {controller:
// {metric: {unit, n, mean, sd, p5, p50, p95, p99, max, median_ci: {lo, hi}}}}, "rates": {controller:
// {runs, chatter_threshold, diverged|failed|above_limit|chatter: {k, rate, ci}}}, "checks", "pairs",
// "sensitivity"} or, with --by, {"store", "by": {parameter, binned, labels, rows: [...]}}.
int summary_command(const std::string& db, const SummaryOptions& o, std::ostream& out, nlohmann::json* results = nullptr);
struct RunInfo;
// The differences that make two stores different sweeps (hash of sweep file + base scenario, seed,
// samples, parameters), one line each; empty when they are runs of one sweep.
std::vector<std::string> sweep_differences(const RunInfo& a, const RunInfo& b);
int compare_command(const std::string& old_db, const std::string& new_db, const CompareOptions& o, std::ostream& out);

}  // namespace sasmc
