// sasmc compare OLD NEW: two sweeps' stores, exit 1 on a regression (summary.hpp; the tests and
// their text are report/summary.cpp's).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/report/summary.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string old_db, new_db;
  CompareOptions o;
};
}  // namespace

Action setup_compare(CLI::App& cmp) {
  auto p = std::make_shared<Options>();
  CompareOptions& o = p->o;
  cmp.add_option("old", p->old_db, "Older results store")->required();
  cmp.add_option("new", p->new_db, "Newer results store")->required();
  cmp.add_option("--metrics", o.metrics, "Metrics to compare")->delimiter(',');
  cmp.add_option("--alpha", o.alpha, "Significance level of the two-sample test")->capture_default_str();
  cmp.add_option("--threshold", o.threshold, "Relative median increase that counts as a regression")->capture_default_str();
  cmp.add_flag("--allow-missing", o.allow_missing, "Compare the common controllers when a store lacks some");
  cmp.add_flag("--paired", o.paired,
               "Also compare every index sample by sample (same design points, e.g. one sweep on two integrators): "
               "the median relative difference must be <= --paired-max");
  cmp.add_option("--paired-max", o.paired_max, "Limit of the paired median relative difference")->capture_default_str();
  cmp.add_option("--by-distribution", o.by_distribution,
                 "Indices --paired compares by distribution instead (Mann-Whitney), e.g. Ldu[1],Ldu[2],xi_max on a "
                 "quantised plant")
      ->delimiter(',');
  cmp.add_flag("--allow-different-sweeps", o.allow_different_sweeps,
               "Compare stores of different sweeps (sweep file, base scenario, seed, samples or parameters); "
               "the differences are printed first");
  return [p] { return compare_command(p->old_db, p->new_db, p->o, std::cout); };
}

}  // namespace sasmc::cli
