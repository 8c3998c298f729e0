// The sweep report (report.hpp): Monte Carlo distributions, paired ratios, rates with intervals,
// theorem-check tightness, sensitivity, the most influential parameter's scatter and the nightly
// trend, from one or more results stores. This file puts the page together, section by section;
// the numbers are computed in report_sweep_stats.cpp and the figures drawn in report_sweep_figures.cpp.
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include "report_sweep_internal.hpp"
#include "sasmc/analysis/report/mutation_table.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/analysis/sweep/sample_cmd.hpp"

namespace sasmc::report {

using namespace report_sweep_detail;

namespace {

// The sweep's definition at the top of the page: name, base scenario, design, seed, samples, and a
// table of the parameters and their ranges; then what the distributions and rates are over.
void header_section(Page& page, const SweepTable& t, const std::string& store, const std::string& what) {
  const SweepDefinition d = sweep_definition(t, store);
  std::string controllers;
  for (const auto& x : t.info.controllers) controllers += (controllers.empty() ? "" : ", ") + x;
  page.paragraph("Sweep \"" + html_escape(d.name) + "\" (store " + html_escape(store) + "): base scenario " +
                 html_escape(t.info.base_path.empty() ? std::string("(not recorded in this store)") : t.info.base_path) +
                 ", design " + html_escape(d.design) + ", seed " + std::to_string(t.info.seed) + ", " +
                 std::to_string(t.samples.size()) + "/" + std::to_string(t.info.n_samples) + " samples, controllers " +
                 html_escape(controllers) + ", sweep hash " + html_escape(t.info.sweep_hash) + ".");
  if (!d.parameters.empty()) page.table({"parameter", "distribution", "range"}, d.parameters, "The sweep's parameters");
  page.paragraph("The " + html_escape(what) + ", status " + html_escape(t.info.status) + ", controllers " +
                 std::to_string(t.info.controllers.size()) +
                 ". Distributions are over the runs that ran to the end (ok, failed_limit); rates over every run.");
}

// Rates with Clopper–Pearson intervals: the figure, and the table of k/n = rate [interval].
void rates_section(Page& page, const SweepTable& t, const ChatterThreshold& chatter, double level, const std::string& what) {
  const std::vector<ControllerRates> rates = controller_rates(t, chatter, level);
  std::vector<std::vector<std::string>> table;
  for (const auto& r : rates) {
    std::vector<std::string> row{r.controller};
    for (const auto& x : r.rates)
      row.push_back(std::to_string(x.k) + "/" + std::to_string(x.n) + " = " + g4(x.rate) + " [" + g4(x.ci.lo) + ", " +
                    g4(x.ci.hi) + "]");
    table.push_back(row);
  }
  const Figure f = rates_figure(rates, chatter.how, level, what);
  page.heading("Rates");
  page.figure(f);
  page.table({"controller", "diverged", "failed", "chatter"}, table, "Rates (k/n = rate [interval])");
}

void distributions_section(Page& page, const SweepTable& t, const std::vector<std::string>& metrics, const std::string& what) {
  page.heading("Distributions per metric");
  for (const auto& m : metrics) {
    const std::vector<ControllerValues> d = metric_distribution(t, m);
    page.figure(box_figure(m, d, what));
    page.figure(ecdf_figure(m, d, what));
  }
}

// Paired ratios against the first controller.
void ratios_section(Page& page, const SweepTable& t, const std::vector<std::string>& metrics, const std::string& what) {
  const std::string& reference = t.info.controllers.front();
  page.heading("Paired ratios (against " + reference + ")");
  for (const auto& m : metrics) {
    const std::vector<PairedRatio> r = paired_ratios(t, m);
    if (r.empty()) continue;
    std::vector<std::vector<std::string>> table;
    for (const auto& x : r) table.push_back({x.controller, std::to_string(x.ratio.size()), g4(x.p5), g4(x.p50), g4(x.p95)});
    page.figure(ratio_figure(m, reference, r, what));
    page.table({"controller", "pairs", "p5", "median", "p95"}, table, m + " / " + reference + " (paired)");
  }
}

// What each stored check states and whether a seeded fault has been seen to make it fail (the last
// mutation table kept in the repository, tests/mutation/kills.json).
void check_statements_section(Page& page, const SweepTable& t) {
  const MutationTable mt = load_mutation_table();
  std::vector<std::vector<std::string>> rows;
  for (const checks::CheckInfo* ci : stored_checks(t)) {
    std::string shown = "no mutation table found (" + mt.path + ")";
    if (mt.found) {
      const auto* k = mt.killed_by(ci->name);
      shown = k ? "yes: " + std::to_string(k->size()) + " of the seeded faults (" + k->front() + (k->size() > 1 ? ", ..." : "") + ")"
                : "not yet: no seeded fault made it fail";
    }
    rows.push_back({ci->name, ci->source, ci->statement, shown});
  }
  page.heading("Theorem checks: what each states, and whether it was shown able to fail");
  page.table({"check", "paper", "statement", "shown able to fail"}, rows,
             mt.found ? "mutation table " + mt.table + " of " + mt.generated + ", score " + g4(100 * mt.score) + " %"
                      : std::string("no mutation table"));
}

// Theorem checks: what they state, their violation rates, and tightness (observed / bound) histograms.
void checks_section(Page& page, const SweepTable& t, double level, const std::string& what) {
  check_statements_section(page, t);
  page.heading("Theorem checks: violation rates");
  for (const bool outside : {false, true}) {
    const std::vector<CheckRates> rates = check_rates(t, outside, level);
    if (rates.empty()) continue;
    page.figure(check_rates_figure(outside, rates, t.info.controllers, level, what));
  }
  page.heading("Theorem checks: tightness (observed / bound)");
  for (const auto& ci : checks::check_catalogue())
    if (const auto h = tightness_histogram(t, ci)) page.figure(tightness_figure(*h, what));
}

// Sensitivity: Spearman ρ of each metric with each varied parameter; scatter against the most influential.
void sensitivity_section(Page& page, const SweepTable& t, const std::vector<std::string>& metrics, const std::string& what) {
  page.heading("Sensitivity");
  const auto& ps = t.info.parameters;
  for (const auto& m : metrics) {
    const Sensitivity s = sensitivity(t, m);
    if (s.best < 0.0) {
      page.paragraph("Sensitivity of " + html_escape(m) + ": not computable (fewer than 10 ok runs per controller, or "
                     "constant values).");
      continue;
    }
    page.figure(sensitivity_figure(m, ps, t.info.controllers, s, what));
    page.figure(scatter_figure(m, ps, t.info.controllers, s, what));
  }
}

// Nightly trend: the runs, and the median and its interval per store, oldest first.
void trend_section(Page& page, const std::vector<std::string>& stores, const std::vector<SweepTable>& tables,
                   const std::vector<std::string>& metrics, double level, const std::string& what) {
  const auto& cs = tables.front().info.controllers;
  page.heading("Trend across runs");
  std::vector<std::vector<std::string>> runs_table;
  for (std::size_t k = tables.size(); k-- > 0;)
    runs_table.push_back({std::to_string(tables.size() - k), stores[k], tables[k].info.sweep_hash, tables[k].info.started_at,
                          std::to_string(tables[k].samples.size())});
  page.table({"run", "store", "sweep", "started", "samples"}, runs_table, "The runs of the trend, oldest first");
  for (const auto& m : metrics) page.figure(trend_figure(m, cs, trend_medians(tables, cs, m, level), level, what));
}

// Sensitivity along a parameter (--by): each metric's median and the share diverged, per group.
void along_section(Page& page, const SweepTable& t, const std::vector<std::string>& metrics, const SweepReportOptions& o,
                   const std::string& what) {
  const auto& cs = t.info.controllers;
  const ParameterGroups gr = group_by(t, o.by, o.bins);
  const auto per_group = runs_per_group(t, gr);
  page.heading("Along " + o.by);
  page.paragraph("Each metric's median per " + std::string(gr.binned ? "bin (of equal counts)" : "value") + " of " +
                 html_escape(o.by) + ", with its exact order-statistic " + g4(100 * o.level) +
                 "% interval, per controller; and the share of runs that diverged.");
  for (const auto& m : metrics)
    page.figure(along_figure("by_" + stem(o.by) + "_" + stem(m), m + " against " + o.by, "median " + m + " [" + metric_unit(m) + "]",
                             o.by, gr, cs, median_along(t, gr, m, o.level), what));
  page.figure(along_figure("by_" + stem(o.by) + "_diverged", "Diverged runs against " + o.by, "share diverged [-]", o.by, gr, cs,
                           diverged_along(t, gr, per_group, o.level), what));
}

// The worst samples as files `sasmc run` reproduces (sasmc sample), linked from a table.
void worst_samples_section(Page& page, const SweepTable& t, const std::string& store, const std::string& dir, int per_controller) {
  std::vector<std::vector<Cell>> rows;
  std::set<long> written;
  std::filesystem::create_directories(std::filesystem::path(dir) / "samples");
  for (const WorstSample& w : worst_samples(t, per_controller)) {
    const long i = w.sample;
    const std::string file = "samples/sample_" + std::to_string(i) + ".toml";
    if (!written.count(i)) {
      SampleCommandOptions so;
      so.db = store;
      so.index = i;
      so.out = (std::filesystem::path(dir) / file).string();
      so.force = true;
      try {
        write_sample(so);
        written.insert(i);
      } catch (const std::exception& e) {
        page.paragraph("Sample " + std::to_string(i) + " could not be written: " + html_escape(e.what()));
        continue;
      }
    }
    rows.push_back({w.controller, std::to_string(i), g4(w.L2_e), Cell::link(file, file)});
  }
  if (!rows.empty()) {
    page.heading("The worst samples, to run alone");
    page.table({"controller", "sample", "L2_e [rad]", "scenario file (sasmc run FILE)"}, rows,
               "Per controller the samples of largest L2_e, each written by sasmc sample: sasmc run of the file gives the "
               "sample's rows.");
  }
}

// The nominal run (the base scenario, unchanged) of every controller, as time series.
void nominal_section(Page& page, const SweepTable& t) {
  try {
    const std::vector<NamedRun> runs = nominal_runs(t);
    page.heading("The nominal run of every controller");
    time_series_figures(page, runs, "the nominal run (the base scenario " + t.info.base_path + " unchanged)", "nominal_");
  } catch (const std::exception& e) {
    page.paragraph("No nominal run figures: " + html_escape(e.what()) + ".");
  }
}

// The numbers of `sasmc summary DB` (its default options, the report's --chatter-threshold and
// level): the same function, and its --json beside the page (summary.json).
void summary_section(Page& page, const std::string& store, const std::string& dir, const SweepReportOptions& o,
                     const std::string& chatter_how) {
  SummaryOptions so;
  so.chatter_threshold = o.chatter_threshold;
  so.chatter_given = o.chatter_given;
  so.level = o.level;
  so.json_path = (std::filesystem::path(dir) / "summary.json").string();
  const std::string command = "sasmc summary " + store + (o.chatter_given ? " --chatter-threshold " + g4(o.chatter_threshold) : "") +
                              " --json summary.json";
  page.heading("Summary (the numbers of " + command + ")");
  std::ostringstream sum;
  std::filesystem::create_directories(dir);
  summary_command(store, so, sum);
  page.paragraph("The text of " + html_escape(command) + "; its figures at full precision are in summary.json. Chatter: max_i L[du_i] > " +
                 html_escape(chatter_how) + ".");
  page.preformatted(sum.str());
}

}  // namespace

std::string sweep_report(const std::vector<std::string>& stores, const std::string& dir, const SweepReportOptions& o) {
  const SweepInput in = load_sweep_input(stores, o);
  const SweepTable& t = in.tables.front();
  Page page(dir, "sasmc sweep report: " + stores.front());
  header_section(page, t, stores.front(), in.what);
  // Chatter by the one definition (chatter.hpp), as summary.
  const ChatterThreshold chatter =
      chatter_threshold(t, o.chatter_given ? std::optional<double>(o.chatter_threshold) : std::nullopt);
  rates_section(page, t, chatter, o.level, in.what);
  distributions_section(page, t, in.metrics, in.what);
  if (t.info.controllers.size() >= 2) ratios_section(page, t, in.metrics, in.what);
  if (!t.checks.empty()) checks_section(page, t, o.level, in.what);
  if (!t.info.parameters.empty()) sensitivity_section(page, t, in.metrics, in.what);
  if (in.tables.size() >= 2) trend_section(page, stores, in.tables, in.metrics, o.level, in.what);
  if (!o.by.empty()) along_section(page, t, in.metrics, o, in.what);
  if (o.worst_samples > 0 && !t.info.base_text.empty()) worst_samples_section(page, t, stores.front(), dir, o.worst_samples);
  if (!t.info.base_text.empty()) nominal_section(page, t);
  summary_section(page, stores.front(), dir, o, chatter.how);
  return page.write();
}

}  // namespace sasmc::report
