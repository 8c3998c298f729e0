// The sweep report (report.hpp): Monte Carlo distributions, paired ratios, rates with intervals,
// theorem-check tightness, sensitivity, the most influential parameter's scatter and the nightly
// trend, from one or more results stores; the numbers behind every figure are in its data file and
// the page's tables mirror `sasmc summary`.
#include <algorithm>
#include <map>
#include <optional>
#include <functional>
#include <filesystem>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "sasmc/analysis/report/mutation_table.hpp"
#include "sasmc/analysis/report/report.hpp"
#include "sasmc/analysis/report/by_parameter.hpp"
#include "sasmc/analysis/report/chatter.hpp"
#include "sasmc/analysis/sweep/sample_cmd.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/analysis/report/sweep_table.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::report {

namespace {

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// "eM[1]" -> "eM_1" (file names).
std::string stem(const std::string& m) {
  std::string s;
  for (char c : m) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s;
}

// The sweep's definition at the top of the page: name, base scenario, design,
// seed, samples, and a table of the parameters and their ranges, read from the sweep file's text
// kept in the store.
void sweep_header(Page& page, const SweepTable& t, const std::string& store) {
  std::string name = "(unnamed)", design = "random";
  std::vector<std::vector<std::string>> rows;
  try {
    const toml::table root = toml::parse(t.info.sweep_text, store);
    if (const auto v = root["sweep"]["name"].value<std::string>()) name = *v;
    if (const auto v = root["sweep"]["design"].value<std::string>()) design = *v;
    if (const auto* ps = root["parameter"].as_array())
      for (const auto& e : *ps) {
        const auto* p = e.as_table();
        if (!p) continue;
        auto num = [&](const char* k) {
          const auto v = (*p)[k].value<double>();
          return v ? g4(*v) : std::string();
        };
        const std::string dist = (*p)["distribution"].value<std::string>().value_or("fixed");
        std::string range;
        if (const auto* vs = (*p)["values"].as_array()) {
          for (const auto& x : *vs) range += (range.empty() ? "" : ", ") + (x.value<double>() ? g4(*x.value<double>()) : std::string("?"));
          range = "{" + range + "}";
        } else if (dist == "fixed") {
          range = num("value");
        } else if (dist == "normal") {
          range = "mean " + num("mean") + ", sd " + num("sd");
        } else if (dist == "truncated_normal") {
          range = "mean " + num("mean") + ", sd " + num("sd") + ", in [" + num("low") + ", " + num("high") + "]";
        } else {
          range = "[" + num("low") + ", " + num("high") + "]";
        }
        rows.push_back({(*p)["name"].value<std::string>().value_or("?"), dist, range});
      }
  } catch (const std::exception&) {
    // The store's sweep text was valid when the sweep ran; a header we cannot parse stays short.
  }
  page.paragraph("Sweep \"" + html_escape(name) + "\" (store " + html_escape(store) + "): base scenario " +
                 html_escape(t.info.base_path.empty() ? std::string("(not recorded in this store)") : t.info.base_path) +
                 ", design " + html_escape(design) + ", seed " + std::to_string(t.info.seed) + ", " +
                 std::to_string(t.samples.size()) + "/" + std::to_string(t.info.n_samples) + " samples, controllers " +
                 html_escape([&] {
                   std::string c;
                   for (const auto& x : t.info.controllers) c += (c.empty() ? "" : ", ") + x;
                   return c;
                 }()) + ", sweep hash " + html_escape(t.info.sweep_hash) + ".");
  if (!rows.empty()) page.table({"parameter", "distribution", "range"}, rows, "The sweep's parameters");
}

std::string xtics_of(const std::vector<std::string>& names) {
  std::string s = "set xtics (";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + gp_quote(names[i]) + " " + std::to_string(i + 1);
  return s + ")\nset xrange [0.3:" + std::to_string(names.size()) + ".7]\n";
}

// Columns of different lengths side by side, NaN-padded.
void wide(Figure& f, const std::vector<std::vector<double>>& cols) {
  std::size_t n = 0;
  for (const auto& c : cols) n = std::max(n, c.size());
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::string> row;
    for (const auto& c : cols) row.push_back(k < c.size() ? cell(c[k]) : "NaN");
    f.rows.push_back(row);
  }
}

// "plot @DATA@ using 1:2 STYLE title "a", @DATA@ using 3:4 STYLE title "b", …": one (x, y) column
// pair per name.
std::string pair_plot(const std::vector<std::string>& names, const std::string& style) {
  std::string p = "plot ";
  for (std::size_t i = 0; i < names.size(); ++i)
    p += (i ? ", " : "") + std::string("@DATA@ using ") + std::to_string(2 * i + 1) + ":" + std::to_string(2 * i + 2) + " " +
         style + " title " + gp_title(names[i]);
  return p;
}

bool all_positive(const std::vector<std::vector<double>>& cols) {
  for (const auto& c : cols)
    for (double v : c)
      if (!(v > 0.0)) return false;
  return true;
}

// Horizontal bars: one line per row of f (its label, rows[i][0], readable at any length, never
// rotated), one bar per controller about it, from 0 to the value; with `intervals` each controller
// has the columns value, lo, hi and its interval is drawn as an error bar. The value axis is x over
// [x_lo, x_hi] (f.ylabel becomes its label); the figure grows with the number of rows.
void horizontal_bars(Figure& f, const std::vector<std::string>& controllers, bool intervals, double x_lo, double x_hi) {
  const auto n_rows = static_cast<double>(f.rows.size());
  const double w = 0.8 / static_cast<double>(controllers.size());
  const std::size_t per = intervals ? 3 : 1;
  f.xlabel = f.ylabel;
  f.ylabel.clear();
  f.height_in = std::max(2.0, 1.0 + 0.3 * n_rows);
  f.setup = "set style fill solid 0.8 border -1\nset xrange [" + g4(x_lo) + ":" + g4(x_hi) + "]\nset yrange [" +
            g4(n_rows - 0.4) + ":-0.6]\nset ytics noenhanced scale 0\nset grid noytics\nset key outside right top vertical\n";
  f.plot = "plot @DATA@ using (0):($0):ytic(1) with points pt -1 notitle";  // the label at its line
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const double off = w * (static_cast<double>(i) - 0.5 * static_cast<double>(controllers.size() - 1));
    const std::string k = std::to_string(per * i + 2), y = "($0 + " + g4(off) + ")";
    f.plot += ", '' using (column(" + k + ")/2):" + y + ":(abs(column(" + k + "))/2):(" + g4(w / 2) +
              ") with boxxyerror lc " + std::to_string(i + 1) + " title " + gp_title(controllers[i]);
    if (intervals)
      f.plot += ", '' using " + k + ":" + y + ":" + std::to_string(per * i + 3) + ":" + std::to_string(per * i + 4) +
                " with xerrorbars lc rgb \"black\" pt -1 notitle";
  }
}

}  // namespace

std::string sweep_report(const std::vector<std::string>& stores, const std::string& dir, const SweepReportOptions& o) {
  if (stores.empty()) throw InputError("--db", "(none)", "at least one results store");
  std::vector<SweepTable> tables;
  for (const auto& s : stores) tables.push_back(load_sweep_table(s));
  // A trend is over runs of one sweep (sweep_differences says what makes two stores one sweep).
  for (std::size_t k = 1; k < tables.size(); ++k) {
    const auto diffs = sweep_differences(tables[0].info, tables[k].info);
    if (diffs.empty() || o.allow_different_sweeps) continue;
    std::string all;
    for (const auto& d : diffs) all += "\n  " + d;
    throw InputError("report --db " + stores[k], "a store of another sweep than " + stores[0] + ":" + all,
                     "runs of one sweep for a trend (or --allow-different-sweeps)");
  }
  const SweepTable& t = tables.front();
  const auto& cs = t.info.controllers;
  // Metrics: those asked for that the store has.
  std::set<std::string> known;
  for (const auto& [c, mm] : t.values)
    for (const auto& [k, v] : mm) known.insert(k);
  std::vector<std::string> metrics;
  for (const auto& m : o.metrics) {
    if (!known.count(m)) {
      if (known.empty()) continue;
      std::string all;
      for (const auto& k : known)
        if (k.rfind("check.", 0) != 0) all += (all.empty() ? "" : ", ") + k;
      throw InputError("--metrics", "\"" + m + "\"", "a metric of " + stores.front() + ": " + all);
    }
    metrics.push_back(m);
  }
  const std::string what = "sweep " + t.info.sweep_hash + " (" + stores.front() + "), " + std::to_string(t.samples.size()) +
                           "/" + std::to_string(t.info.n_samples) + " samples, seed " + std::to_string(t.info.seed);
  Page page(dir, "sasmc sweep report: " + stores.front());
  sweep_header(page, t, stores.front());
  page.paragraph("The " + html_escape(what) + ", status " + html_escape(t.info.status) + ", controllers " +
                 std::to_string(cs.size()) + ". Distributions are over the runs that ran to the end (ok, failed_limit); rates over every run.");

  // Rates with Clopper–Pearson intervals; chatter by the one definition (chatter.hpp), as summary.
  const ChatterThreshold chatter =
      chatter_threshold(t, o.chatter_given ? std::optional<double>(o.chatter_threshold) : std::nullopt);
  {
    Figure f;
    f.name = "rates";
    f.title = "Divergence, failure and chattering rates";
    f.ylabel = "rate [fraction of runs]";
    f.caption = "Per controller the fraction of runs that diverged, failed, or chatter (max_i L[du_i] > " + chatter.how +
                "), with Clopper-Pearson " + g4(100 * o.level) + "% intervals; " + what + ".";
    f.columns = {"controller", "diverged", "lo", "hi", "failed", "lo", "hi", "chatter", "lo", "hi", "runs"};
    std::vector<std::vector<std::string>> table;
    for (const auto& c : cs) {
      const long n = t.runs.count(c) ? t.runs.at(c) : 0;
      std::vector<std::string> row{text_cell(c)}, trow{c};
      for (const long k : {status_count(t, c, "diverged"), status_count(t, c, "failed"), chatter_count(t, c, chatter.per_controller.at(c))}) {
        const auto ci = stats::clopper_pearson(static_cast<std::size_t>(k), static_cast<std::size_t>(n), o.level);
        const double rate = n ? static_cast<double>(k) / static_cast<double>(n) : std::nan("");
        row.insert(row.end(), {cell(rate), cell(ci.lo), cell(ci.hi)});
        trow.push_back(std::to_string(k) + "/" + std::to_string(n) + " = " + g4(rate) + " [" + g4(ci.lo) + ", " + g4(ci.hi) + "]");
      }
      row.push_back(std::to_string(n));
      f.rows.push_back(row);
      table.push_back(trow);
    }
    f.setup = "set style data histograms\nset style histogram errorbars gap 2 lw 1\nset style fill solid 0.8 border -1\n"
              "set yrange [0:1.05]\nset xtics noenhanced scale 0\n";
    f.plot = "plot @DATA@ using 2:3:4:xtic(1) title \"diverged\", '' using 5:6:7 title \"failed\", '' using 8:9:10 title \"chatter\"";
    page.heading("Rates");
    page.figure(f);
    page.table({"controller", "diverged", "failed", "chatter"}, table, "Rates (k/n = rate [interval])");
  }

  page.heading("Distributions per metric");
  for (const auto& m : metrics) {
    std::vector<std::vector<double>> cols;
    std::vector<std::string> names;
    std::vector<std::string> tick;  // an empty box says why: the runs that did not run to the end
    for (const auto& c : cs) {
      names.push_back(c);
      cols.push_back(t.values.count(c) && t.values.at(c).count(m) ? column(t.values.at(c).at(m)) : std::vector<double>{});
      const long n = t.runs.count(c) ? t.runs.at(c) : 0;
      tick.push_back(cols.back().empty() ? c + " (none: diverged " + std::to_string(status_count(t, c, "diverged")) + "/" +
                                               std::to_string(n) + ", failed " + std::to_string(status_count(t, c, "failed")) +
                                               "/" + std::to_string(n) + ")"
                                         : c);
    }
    const bool log_y = all_positive(cols);
    Figure b;
    b.name = "box_" + stem(m);
    b.title = m + " per controller";
    b.ylabel = m + " [" + metric_unit(m) + "]";
    b.caption = "Box plots of " + m + " per controller (box: quartiles, whiskers: 1.5 IQR, points: outliers); " + what + "." +
                (log_y ? " Logarithmic axis." : "");
    b.columns = names;
    wide(b, cols);
    b.setup = "set style fill solid 0.4 border -1\nset style boxplot outliers pointtype 7\nset pointsize 0.4\nset key off\n" +
              xtics_of(tick) + (log_y ? "set logscale y\n" : "");
    b.plot = "plot for [i=1:" + std::to_string(names.size()) + "] @DATA@ using (i):(column(i)) with boxplot lc i";
    page.figure(b);
    Figure e;
    e.name = "ecdf_" + stem(m);
    e.title = "ECDF of " + m;
    e.xlabel = m + " [" + metric_unit(m) + "]";
    e.ylabel = "fraction of runs <= x [1]";
    e.caption = "Empirical distribution functions of " + m + " per controller; " + what + "." + (log_y ? " Logarithmic axis." : "");
    std::vector<std::vector<double>> ecols;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      auto v = cols[i];
      std::sort(v.begin(), v.end());
      std::vector<double> fr;
      for (std::size_t k = 0; k < v.size(); ++k) fr.push_back(static_cast<double>(k + 1) / static_cast<double>(v.size()));
      ecols.push_back(v);
      ecols.push_back(fr);
      e.columns.push_back(stem(names[i]) + "_x");
      e.columns.push_back(stem(names[i]) + "_F");
    }
    wide(e, ecols);
    e.setup = std::string("set yrange [0:1.02]\nset key inside bottom right\n") + (log_y ? "set logscale x\n" : "");
    e.plot = pair_plot(names, "with steps lw 1.5");
    page.figure(e);
  }

  // Paired ratios against the first controller.
  if (cs.size() >= 2) {
    page.heading("Paired ratios (against " + cs.front() + ")");
    for (const auto& m : metrics) {
      if (!t.values.count(cs.front()) || !t.values.at(cs.front()).count(m)) continue;
      const auto& ref = t.values.at(cs.front()).at(m);
      std::vector<std::vector<double>> cols;
      std::vector<std::string> names;
      std::vector<std::vector<std::string>> table;
      for (std::size_t j = 1; j < cs.size(); ++j) {
        std::vector<double> r;
        if (t.values.count(cs[j]) && t.values.at(cs[j]).count(m))
          for (const auto& [i, v] : t.values.at(cs[j]).at(m))
            if (ref.count(i) && ref.at(i) != 0.0) r.push_back(v / ref.at(i));
        if (r.empty()) continue;
        names.push_back(cs[j]);
        table.push_back({cs[j], std::to_string(r.size()), g4(stats::quantile(r, 0.05)), g4(stats::quantile(r, 0.5)),
                         g4(stats::quantile(r, 0.95))});
        cols.push_back(std::move(r));
      }
      if (cols.empty()) continue;
      const bool log_y = all_positive(cols);
      Figure f;
      f.name = "ratio_" + stem(m);
      f.title = m + " of each controller / " + cs.front() + ", paired by sample";
      f.ylabel = "ratio [1]";
      f.caption = "Distribution of the paired ratio " + m + "(controller) / " + m + "(" + cs.front() +
                  ") over the samples both ran ok (the line: 1, equal); " + what + ".";
      f.columns = names;
      wide(f, cols);
      f.setup = "set style fill solid 0.4 border -1\nset style boxplot outliers pointtype 7\nset pointsize 0.4\nset key off\n" +
                xtics_of(names) + (log_y ? "set logscale y\n" : "");
      f.plot = "plot for [i=1:" + std::to_string(names.size()) + "] @DATA@ using (i):(column(i)) with boxplot lc i, 1 with lines dt 2 lc rgb \"black\"";
      page.figure(f);
      page.table({"controller", "pairs", "p5", "median", "p95"}, table, m + " / " + cs.front() + " (paired)");
    }
  }

  // Theorem checks: tightness (observed / bound) histograms.
  if (!t.checks.empty()) {
    // What each stored check states and whether a seeded fault has been seen to make it fail
    // (the last mutation table kept in the repository, tests/mutation/kills.json).
    {
      const MutationTable mt = load_mutation_table();
      std::vector<std::vector<std::string>> rows;
      for (const auto& ci : checks::check_catalogue()) {
        bool stored = false;
        for (const auto& c : cs) stored = stored || (t.checks.count(c) && t.checks.at(c).count(ci.name));
        if (!stored) continue;
        std::string shown = "no mutation table found (" + mt.path + ")";
        if (mt.found) {
          const auto* k = mt.killed_by(ci.name);
          shown = k ? "yes: " + std::to_string(k->size()) + " of the seeded faults (" + k->front() + (k->size() > 1 ? ", ..." : "") + ")"
                    : "not yet: no seeded fault made it fail";
        }
        rows.push_back({ci.name, ci.source, ci.statement, shown});
      }
      page.heading("Theorem checks: what each states, and whether it was shown able to fail");
      page.table({"check", "paper", "statement", "shown able to fail"}, rows,
                 mt.found ? "mutation table " + mt.table + " of " + mt.generated + ", score " + g4(100 * mt.score) + " %"
                          : std::string("no mutation table"));
    }
    page.heading("Theorem checks: violation rates");
    // verdict codes: 0 holds, 1 violated (applies), 2 n/a and the bound holds, 3 n/a and it fails.
    for (const bool outside : {false, true}) {
      Figure f;
      f.name = outside ? "check_fails_outside" : "check_violations";
      f.title = outside ? "Bound fails where the check does not apply" : "Violations where the check applies";
      f.ylabel = "rate [fraction of runs]";
      f.caption = std::string(outside ? "Per check the fraction of runs outside its assumptions (sampled data, an assumption "
                                        "broken) in which the bound fails anyway"
                                      : "Per check the fraction of runs inside its assumptions in which it is violated") +
                  ", per controller, with Clopper-Pearson " + g4(100 * o.level) + "% intervals (no bar: no such run); " +
                  what + ".";
      f.columns = {"check"};
      for (const auto& c : cs) f.columns.insert(f.columns.end(), {stem(c), "lo", "hi"});
      for (const auto& ci : checks::check_catalogue()) {
        std::vector<std::string> row{text_cell(ci.name)};
        bool any = false;
        for (const auto& c : cs) {
          std::size_t k = 0, n = 0;
          if (t.checks.count(c) && t.checks.at(c).count(ci.name))
            for (const auto& x : t.checks.at(c).at(ci.name)) {
              const bool in = outside ? (x.verdict == 2 || x.verdict == 3) : (x.verdict == 0 || x.verdict == 1);
              if (!in) continue;
              ++n;
              k += outside ? x.verdict == 3 : x.verdict == 1;
            }
          if (n == 0) {
            row.insert(row.end(), {"NaN", "NaN", "NaN"});
            continue;
          }
          any = true;
          const auto iv = stats::clopper_pearson(k, n, o.level);
          row.insert(row.end(), {cell(static_cast<double>(k) / static_cast<double>(n)), cell(iv.lo), cell(iv.hi)});
        }
        if (any) f.rows.push_back(row);
      }
      if (f.rows.empty()) continue;
      horizontal_bars(f, cs, true, 0.0, 1.05);
      page.figure(f);
    }
    page.heading("Theorem checks: tightness (observed / bound)");
    for (const auto& ci : checks::check_catalogue()) {
      std::vector<std::vector<double>> per;
      std::vector<std::string> names;
      double hi = 0.0;
      for (const auto& c : cs) {
        std::vector<double> v;
        if (t.checks.count(c) && t.checks.at(c).count(ci.name))
          for (const auto& x : t.checks.at(c).at(ci.name))
            if (std::isfinite(x.tightness)) {
              v.push_back(x.tightness);
              hi = std::max(hi, x.tightness);
            }
        if (v.empty()) continue;
        names.push_back(c);
        per.push_back(std::move(v));
      }
      if (per.empty()) continue;
      const int bins = 20;
      const double top = std::max(hi, 1.0) * 1.0000001;
      Figure f;
      f.name = std::string("tightness_") + stem(ci.name);
      f.title = std::string("Tightness of ") + ci.name;
      f.xlabel = "observed / bound [1]";
      f.ylabel = "runs [count]";
      f.caption = std::string("Histogram of the tightness observed/bound of check ") + ci.name + " (" + ci.source +
                  ") per controller; above 1 the bound is exceeded; " + what + ".";
      f.columns = {"bin_centre"};
      for (const auto& n : names) f.columns.push_back(stem(n));
      for (int b = 0; b < bins; ++b) {
        std::vector<std::string> row{cell((b + 0.5) * top / bins)};
        for (const auto& v : per) {
          long k = 0;
          for (double x : v) k += static_cast<int>(std::min<double>(bins - 1, std::floor(x / top * bins))) == b;
          row.push_back(std::to_string(k));
        }
        f.rows.push_back(row);
      }
      f.setup = "set style fill solid 0.5 border -1\nset boxwidth " + cell(top / bins / static_cast<double>(names.size())) +
                " absolute\nset xrange [0:" + cell(top) + "]\nset yrange [0:*]\n";
      f.plot = "plot ";
      for (std::size_t i = 0; i < names.size(); ++i)
        f.plot += (i ? ", " : "") + std::string("@DATA@ using ($1 + ") + cell((static_cast<double>(i) - 0.5 * static_cast<double>(names.size() - 1)) * top / bins /
                                                            static_cast<double>(names.size())) +
                  "):" + std::to_string(i + 2) + " with boxes title " + gp_title(names[i]);
      f.setup += "set arrow from 1, graph 0 to 1, graph 1 nohead dt 2 lc rgb \"black\"\n";
      page.figure(f);
    }
  }

  // Sensitivity: Spearman ρ of each metric with each varied parameter; scatter against the most influential.
  if (!t.info.parameters.empty()) {
    page.heading("Sensitivity");
    const auto& ps = t.info.parameters;
    for (const auto& m : metrics) {
      Figure f;
      f.name = "sensitivity_" + stem(m);
      f.title = "Rank correlation of " + m + " with each parameter";
      f.ylabel = "Spearman rho [1]";
      f.caption = "Spearman rank correlation between " + m + " and each varied parameter, per controller (NaN when "
                  "constant or fewer than 10 runs); " + what + ".";
      f.columns = {"parameter"};
      for (const auto& c : cs) f.columns.push_back(stem(c));
      double best = -1.0;
      std::size_t best_p = 0;
      for (std::size_t p = 0; p < ps.size(); ++p) {
        std::vector<std::string> row{text_cell(ps[p])};
        for (const auto& c : cs) {
          double rho = std::nan("");
          if (t.values.count(c) && t.values.at(c).count(m)) {
            const auto& col = t.values.at(c).at(m);
            std::vector<double> x, y;
            for (std::size_t k = 0; k < t.samples.size(); ++k)
              if (const double v = col.value_of(t.samples.index[k]); !std::isnan(v)) {
                x.push_back(t.samples.param[p][k]);
                y.push_back(v);
              }
            if (x.size() >= 10) rho = stats::spearman(x, y);
          }
          if (std::isfinite(rho) && std::abs(rho) > best) {
            best = std::abs(rho);
            best_p = p;
          }
          row.push_back(cell(rho));
        }
        f.rows.push_back(row);
      }
      if (best < 0.0) {
        page.paragraph("Sensitivity of " + html_escape(m) + ": not computable (fewer than 10 ok runs per controller, or "
                       "constant values).");
        continue;
      }
      horizontal_bars(f, cs, false, -1.0, 1.0);
      page.figure(f);
      // Scatter of the metric against the most influential parameter.
      Figure s;
      s.name = "scatter_" + stem(m);
      s.title = m + " against " + ps[best_p];
      s.xlabel = ps[best_p] + " [" + parameter_unit(ps[best_p]) + "]";
      s.ylabel = m + " [" + metric_unit(m) + "]";
      s.caption = m + " of every ok run against " + ps[best_p] + ", the parameter with the largest |Spearman rho| " +
                  (best >= 0 ? "(" + g4(best) + ")" : "(none computable; the first)") + "; " + what + ".";
      std::vector<std::vector<double>> sc;
      for (const auto& c : cs) {
        std::vector<double> x, y;
        if (t.values.count(c) && t.values.at(c).count(m)) {
          const auto& col = t.values.at(c).at(m);
          for (std::size_t k = 0; k < t.samples.size(); ++k)
            if (const double v = col.value_of(t.samples.index[k]); !std::isnan(v)) {
              x.push_back(t.samples.param[best_p][k]);
              y.push_back(v);
            }
        }
        sc.push_back(x);
        sc.push_back(y);
        s.columns.push_back(stem(c) + "_x");
        s.columns.push_back(stem(c) + "_y");
      }
      wide(s, sc);
      std::vector<std::vector<double>> ys;
      for (std::size_t i = 1; i < sc.size(); i += 2) ys.push_back(sc[i]);
      s.setup = all_positive(ys) ? "set logscale y\n" : "";
      s.plot = pair_plot(cs, "with points pt 7 ps 0.6");
      page.figure(s);
    }
  }

  // Nightly trend: the median and its interval per store, oldest first.
  if (tables.size() >= 2) {
    page.heading("Trend across runs");
    std::vector<std::vector<std::string>> runs_table;
    for (std::size_t k = tables.size(); k-- > 0;)
      runs_table.push_back({std::to_string(tables.size() - k), stores[k], tables[k].info.sweep_hash, tables[k].info.started_at,
                            std::to_string(tables[k].samples.size())});
    page.table({"run", "store", "sweep", "started", "samples"}, runs_table, "The runs of the trend, oldest first");
    for (const auto& m : metrics) {
      Figure f;
      f.name = "trend_" + stem(m);
      f.title = "Median of " + m + " across runs";
      f.xlabel = "run (oldest first) [index]";
      f.ylabel = "median " + m + " [" + metric_unit(m) + "]";
      f.caption = "Per controller the median of " + m + " in each run, with its exact order-statistic " + g4(100 * o.level) +
                  "% interval, oldest run first (the table above names them); newest: " + what + ".";
      f.columns = {"run"};
      for (const auto& c : cs) {
        f.columns.push_back(stem(c) + "_median");
        f.columns.push_back(stem(c) + "_lo");
        f.columns.push_back(stem(c) + "_hi");
      }
      for (std::size_t k = tables.size(); k-- > 0;) {
        std::vector<std::string> row{std::to_string(tables.size() - k)};
        for (const auto& c : cs) {
          const auto& tk = tables[k];
          if (tk.values.count(c) && tk.values.at(c).count(m) && !tk.values.at(c).at(m).empty()) {
            const auto sm = stats::summarize(column(tk.values.at(c).at(m)), o.level);
            row.insert(row.end(), {cell(sm.p50), cell(sm.median_ci.lo), cell(sm.median_ci.hi)});
          } else {
            row.insert(row.end(), {"NaN", "NaN", "NaN"});
          }
        }
        f.rows.push_back(row);
      }
      f.setup = "set xtics 1\nset xrange [0.5:" + std::to_string(tables.size()) + ".5]\n";
      f.plot = "plot ";
      for (std::size_t i = 0; i < cs.size(); ++i)
        f.plot += (i ? ", " : "") + std::string("@DATA@ using 1:") + std::to_string(3 * i + 2) + ":" + std::to_string(3 * i + 3) +
                  ":" + std::to_string(3 * i + 4) + " with yerrorlines lw 1.5 title " + gp_title(cs[i]);
      page.figure(f);
    }
  }

  // Sensitivity along a parameter (--by).
  if (!o.by.empty()) {
    const ParameterGroups gr = group_by(t, o.by, o.bins);
    const auto per_group = runs_per_group(t, gr);
    page.heading("Along " + o.by);
    page.paragraph("Each metric's median per " + std::string(gr.binned ? "bin (of equal counts)" : "value") + " of " +
                   html_escape(o.by) + ", with its exact order-statistic " + g4(100 * o.level) +
                   "% interval, per controller; and the share of runs that diverged.");
    auto along = [&](const std::string& name, const std::string& title, const std::string& ylabel,
                     const std::function<std::array<double, 3>(const std::string&, std::size_t)>& at) {
      Figure f;
      f.name = name;
      f.title = title;
      f.xlabel = o.by + " [" + parameter_unit(o.by) + "]";
      f.ylabel = ylabel;
      f.caption = title + " (" + what + ").";
      f.columns = {"x"};
      for (const auto& c : cs)
        for (const char* k : {"_mid", "_lo", "_hi"}) f.columns.push_back(stem(c) + k);
      for (std::size_t k = 0; k < gr.labels.size(); ++k) {
        std::vector<std::string> row{cell(gr.centers[k])};
        for (const auto& c : cs) {
          const auto v = at(c, k);
          row.insert(row.end(), {cell(v[0]), cell(v[1]), cell(v[2])});
        }
        f.rows.push_back(row);
      }
      f.plot = "plot ";
      for (std::size_t i = 0; i < cs.size(); ++i)
        f.plot += (i ? ", " : "") + std::string("@DATA@ using 1:") + std::to_string(3 * i + 2) + ":" + std::to_string(3 * i + 3) +
                  ":" + std::to_string(3 * i + 4) + " with yerrorlines lw 1.5 title " + gp_title(cs[i]);
      page.figure(f);
    };
    const double nan = std::nan("");
    for (const auto& m : metrics)
      along("by_" + stem(o.by) + "_" + stem(m), m + " against " + o.by, "median " + m + " [" + metric_unit(m) + "]",
            [&](const std::string& c, std::size_t k) -> std::array<double, 3> {
              const std::vector<double> v = group_values(t, gr, c, m, k);
              if (v.empty()) return {nan, nan, nan};
              const auto sm = stats::summarize(v, o.level);
              return {sm.p50, sm.median_ci.lo, sm.median_ci.hi};
            });
    along("by_" + stem(o.by) + "_diverged", "Diverged runs against " + o.by, "share diverged [-]",
          [&](const std::string& c, std::size_t k) -> std::array<double, 3> {
            const GroupRuns gn = per_group.count(c) ? per_group.at(c)[k] : GroupRuns{};
            const std::size_t n = gn.runs, d = gn.diverged;
            if (n == 0) return {nan, nan, nan};
            const auto iv = stats::clopper_pearson(d, n, o.level);
            return {static_cast<double>(d) / static_cast<double>(n), iv.lo, iv.hi};
          });
  }

  // The worst samples as files `sasmc run` reproduces (sasmc sample).
  if (o.worst_samples > 0 && !t.info.base_text.empty()) {
    std::vector<std::vector<Cell>> rows;
    std::set<long> written;
    std::filesystem::create_directories(std::filesystem::path(dir) / "samples");
    for (const auto& c : cs) {
      if (!t.values.count(c) || !t.values.at(c).count("L2_e")) continue;
      std::vector<std::pair<double, long>> by_value;
      for (const auto& [i, v] : t.values.at(c).at("L2_e")) by_value.emplace_back(v, i);
      std::sort(by_value.rbegin(), by_value.rend());
      for (std::size_t k = 0; k < by_value.size() && k < static_cast<std::size_t>(o.worst_samples); ++k) {
        const long i = by_value[k].second;
        const std::string file = "samples/sample_" + std::to_string(i) + ".toml";
        if (!written.count(i)) {
          SampleCommandOptions so;
          so.db = stores.front();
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
        rows.push_back({c, std::to_string(i), g4(by_value[k].first), Cell::link(file, file)});
      }
    }
    if (!rows.empty()) {
      page.heading("The worst samples, to run alone");
      page.table({"controller", "sample", "L2_e [rad]", "scenario file (sasmc run FILE)"}, rows,
                 "Per controller the samples of largest L2_e, each written by sasmc sample: sasmc run of the file gives the "
                 "sample's rows.");
    }
  }

  // The nominal run (the base scenario, unchanged) of every controller, as time series.
  if (!t.info.base_text.empty()) {
    try {
      const Scenario base = parse_scenario(t.info.base_text, t.info.base_path);
      if (base.model != "scara2")
        throw InputError("robot.model", "\"" + base.model + "\"",
                         "\"scara2\": the nominal run's figures are drawn for the SCARA only; `sasmc run " + t.info.base_path +
                             "` prints this base's indices");
      const RunSetup setup = make_setup(base);
      SimOptions opt = setup.options;
      opt.record = true;
      std::vector<NamedRun> runs;
      for (const auto& rc : setup.cases)
        if (std::find(cs.begin(), cs.end(), rc.name) != cs.end()) runs.emplace_back(rc.name, run_case(setup, rc, opt));
      page.heading("The nominal run of every controller");
      time_series_figures(page, runs, "the nominal run (the base scenario " + t.info.base_path + " unchanged)", "nominal_");
    } catch (const std::exception& e) {
      page.paragraph("No nominal run figures: " + html_escape(e.what()) + ".");
    }
  }

  // The numbers of `sasmc summary DB` (its default options, the report's --chatter-threshold and
  // level): the same function, and its --json beside the page (summary.json).
  SummaryOptions so;
  so.chatter_threshold = o.chatter_threshold;
  so.chatter_given = o.chatter_given;
  so.level = o.level;
  so.json_path = (std::filesystem::path(dir) / "summary.json").string();
  const std::string command = "sasmc summary " + stores.front() + (o.chatter_given ? " --chatter-threshold " + g4(o.chatter_threshold) : "") +
                              " --json summary.json";
  page.heading("Summary (the numbers of " + command + ")");
  std::ostringstream sum;
  std::filesystem::create_directories(dir);
  summary_command(stores.front(), so, sum);
  page.paragraph("The text of " + html_escape(command) + "; its figures at full precision are in summary.json. Chatter: max_i L[du_i] > " +
                 html_escape(chatter.how) + ".");
  page.preformatted(sum.str());
  return page.write();
}

}  // namespace sasmc::report
