// sasmc summary DB: the statistics of a sweep's store (summary.hpp; the statistics and their text
// are report/summary.cpp's).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/report/summary.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::string db;
  SummaryOptions o;
  CLI::Option* chatter = nullptr;
};
}  // namespace

Action setup_summary(CLI::App& sum) {
  auto p = std::make_shared<Options>();
  SummaryOptions& o = p->o;
  sum.add_option("db", p->db, "Results store")->required();
  sum.add_option("--metrics", o.metrics, "Metrics to report")->delimiter(',');
  p->chatter = sum.add_option("--chatter-threshold", o.chatter_threshold,
                              "max_i L[du_i] above which a run chatters [N*m] (default: 5 x the sweep's median plant's)");
  sum.add_option("--by", o.by, "A parameter of the sweep (e.g. actuator.delay): the metrics per value or bin of it");
  sum.add_option("--bins", o.bins, "Bins of equal counts for --by on a parameter with more than 12 values")->capture_default_str();
  sum.add_option("--json", o.json_path, "The figures of the report to this JSON file (full precision; NaN as null)");
  sum.add_flag("--full", o.full, "Every statistic (mean, sd, quantiles), every controller pair, sensitivity from 10 samples");
  return [p] {
    p->o.chatter_given = p->chatter->count() > 0;
    return summary_command(p->db, p->o, std::cout);
  };
}

}  // namespace sasmc::cli
