// sasmc report --db DB... --out DIR: the HTML report of sweep stores (report.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/report/report.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  std::vector<std::string> dbs;
  std::string out;
  report::SweepReportOptions o;
  CLI::Option* chatter = nullptr;
};
}  // namespace

Action setup_report(CLI::App& rpt) {
  auto p = std::make_shared<Options>();
  report::SweepReportOptions& o = p->o;
  rpt.add_option("--db", p->dbs, "Results store; repeat for older runs (the nightly trend), newest first")->required();
  rpt.add_option("--out", p->out, "Report directory")->required();
  rpt.add_option("--metrics", o.metrics, "Metrics to plot")->delimiter(',');
  p->chatter = rpt.add_option("--chatter-threshold", o.chatter_threshold,
                              "max_i L[du_i] above which a run chatters [N*m] (default: 5 x the sweep's median plant's)");
  rpt.add_flag("--allow-different-sweeps", o.allow_different_sweeps, "A trend over stores of different sweeps");
  rpt.add_option("--by", o.by, "A parameter of the sweep: each metric and the divergence rate against it");
  rpt.add_option("--bins", o.bins, "Bins of equal counts for --by on a parameter with more than 12 values")->capture_default_str();
  rpt.add_option("--worst-samples", o.worst_samples,
                 "Per controller this many samples of largest L2_e as scenario files (sasmc sample) linked from the page")
      ->capture_default_str();
  return [p] {
    p->o.chatter_given = p->chatter->count() > 0;
    const std::string index = report::sweep_report(p->dbs, p->out, p->o);  // before anything is printed
    std::cout << "report: " << index << "\n";
    return exit_ok;
  };
}

}  // namespace sasmc::cli
