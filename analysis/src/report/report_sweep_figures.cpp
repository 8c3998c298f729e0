// The figures of the sweep report: from the structs of report_sweep_stats.cpp, each figure's data
// rows and its gnuplot settings and plot command (report.hpp's Figure; Page::figure draws it), and
// horizontal_bars, the layout of the check-rate and sensitivity figures.
#include <algorithm>
#include <string>
#include <vector>

#include "report_sweep_internal.hpp"

namespace sasmc::report::report_sweep_detail {

namespace {

std::string xtics_of(const std::vector<std::string>& names) {
  std::string s = "set xtics (";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + gp_quote(names[i]) + " " + std::to_string(i + 1);
  return s + ")\nset xrange [0.3:" + std::to_string(names.size()) + ".7]\n";
}

// The set-up of a box plot per column, one tic per name, on a log axis when asked.
std::string boxplot_setup(const std::vector<std::string>& tics, bool log_y) {
  return "set style fill solid 0.4 border -1\nset style boxplot outliers pointtype 7\nset pointsize 0.4\nset key off\n" +
         xtics_of(tics) + (log_y ? "set logscale y\n" : "");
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

// "plot @DATA@ using 1:2:3:4 with yerrorlines ..., ...": per controller its (mid, lo, hi) columns
// against column 1.
std::string band_plot(const std::vector<std::string>& cs) {
  std::string p = "plot ";
  for (std::size_t i = 0; i < cs.size(); ++i)
    p += (i ? ", " : "") + std::string("@DATA@ using 1:") + std::to_string(3 * i + 2) + ":" + std::to_string(3 * i + 3) +
         ":" + std::to_string(3 * i + 4) + " with yerrorlines lw 1.5 title " + gp_title(cs[i]);
  return p;
}

// The values of each controller, as the columns of a figure.
std::vector<std::vector<double>> value_columns(const std::vector<ControllerValues>& d) {
  std::vector<std::vector<double>> cols;
  for (const auto& v : d) cols.push_back(v.values);
  return cols;
}

}  // namespace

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

Figure rates_figure(const std::vector<ControllerRates>& rates, const std::string& chatter_how, double level,
                    const std::string& what) {
  Figure f;
  f.name = "rates";
  f.title = "Divergence, failure and chattering rates";
  f.ylabel = "rate [fraction of runs]";
  f.caption = "Per controller the fraction of runs that diverged, failed, or chatter (max_i L[du_i] > " + chatter_how +
              "), with Clopper-Pearson " + g4(100 * level) + "% intervals; " + what + ".";
  f.columns = {"controller", "diverged", "lo", "hi", "failed", "lo", "hi", "chatter", "lo", "hi", "runs"};
  for (const auto& r : rates) {
    std::vector<std::string> row{text_cell(r.controller)};
    for (const auto& x : r.rates) row.insert(row.end(), {cell(x.rate), cell(x.ci.lo), cell(x.ci.hi)});
    row.push_back(std::to_string(r.runs));
    f.rows.push_back(row);
  }
  f.setup = "set style data histograms\nset style histogram errorbars gap 2 lw 1\nset style fill solid 0.8 border -1\n"
            "set yrange [0:1.05]\nset xtics noenhanced scale 0\n";
  f.plot = "plot @DATA@ using 2:3:4:xtic(1) title \"diverged\", '' using 5:6:7 title \"failed\", '' using 8:9:10 title \"chatter\"";
  return f;
}

// Box plots per controller; an empty box says why: the runs that did not run to the end.
Figure box_figure(const std::string& m, const std::vector<ControllerValues>& d, const std::string& what) {
  const std::vector<std::vector<double>> cols = value_columns(d);
  std::vector<std::string> names, tick;
  for (const auto& v : d) {
    names.push_back(v.controller);
    tick.push_back(v.values.empty() ? v.controller + " (none: diverged " + std::to_string(v.diverged) + "/" +
                                          std::to_string(v.runs) + ", failed " + std::to_string(v.failed) + "/" +
                                          std::to_string(v.runs) + ")"
                                    : v.controller);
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
  b.setup = boxplot_setup(tick, log_y);
  b.plot = "plot for [i=1:" + std::to_string(names.size()) + "] @DATA@ using (i):(column(i)) with boxplot lc i";
  return b;
}

Figure ecdf_figure(const std::string& m, const std::vector<ControllerValues>& d, const std::string& what) {
  const bool log_y = all_positive(value_columns(d));
  Figure e;
  e.name = "ecdf_" + stem(m);
  e.title = "ECDF of " + m;
  e.xlabel = m + " [" + metric_unit(m) + "]";
  e.ylabel = "fraction of runs <= x [1]";
  e.caption = "Empirical distribution functions of " + m + " per controller; " + what + "." + (log_y ? " Logarithmic axis." : "");
  std::vector<std::vector<double>> ecols;
  std::vector<std::string> names;
  for (const auto& v : d) {
    Ecdf f = ecdf(v.values);
    ecols.push_back(std::move(f.x));
    ecols.push_back(std::move(f.fraction));
    e.columns.push_back(stem(v.controller) + "_x");
    e.columns.push_back(stem(v.controller) + "_F");
    names.push_back(v.controller);
  }
  wide(e, ecols);
  e.setup = std::string("set yrange [0:1.02]\nset key inside bottom right\n") + (log_y ? "set logscale x\n" : "");
  e.plot = pair_plot(names, "with steps lw 1.5");
  return e;
}

Figure ratio_figure(const std::string& m, const std::string& reference, const std::vector<PairedRatio>& r,
                    const std::string& what) {
  std::vector<std::vector<double>> cols;
  std::vector<std::string> names;
  for (const auto& x : r) {
    names.push_back(x.controller);
    cols.push_back(x.ratio);
  }
  const bool log_y = all_positive(cols);
  Figure f;
  f.name = "ratio_" + stem(m);
  f.title = m + " of each controller / " + reference + ", paired by sample";
  f.ylabel = "ratio [1]";
  f.caption = "Distribution of the paired ratio " + m + "(controller) / " + m + "(" + reference +
              ") over the samples both ran ok (the line: 1, equal); " + what + ".";
  f.columns = names;
  wide(f, cols);
  f.setup = boxplot_setup(names, log_y);
  f.plot = "plot for [i=1:" + std::to_string(names.size()) + "] @DATA@ using (i):(column(i)) with boxplot lc i, 1 with lines dt 2 lc rgb \"black\"";
  return f;
}

Figure check_rates_figure(bool outside, const std::vector<CheckRates>& rates, const std::vector<std::string>& cs,
                          double level, const std::string& what) {
  Figure f;
  f.name = outside ? "check_fails_outside" : "check_violations";
  f.title = outside ? "Bound fails where the check does not apply" : "Violations where the check applies";
  f.ylabel = "rate [fraction of runs]";
  f.caption = std::string(outside ? "Per check the fraction of runs outside its assumptions (sampled data, an assumption "
                                    "broken) in which the bound fails anyway"
                                  : "Per check the fraction of runs inside its assumptions in which it is violated") +
              ", per controller, with Clopper-Pearson " + g4(100 * level) + "% intervals (no bar: no such run); " +
              what + ".";
  f.columns = {"check"};
  for (const auto& c : cs) f.columns.insert(f.columns.end(), {stem(c), "lo", "hi"});
  for (const auto& r : rates) {
    std::vector<std::string> row{text_cell(r.check)};
    for (const auto& x : r.per_controller) {
      if (!x) {
        row.insert(row.end(), {"NaN", "NaN", "NaN"});
        continue;
      }
      row.insert(row.end(), {cell(x->rate), cell(x->ci.lo), cell(x->ci.hi)});
    }
    f.rows.push_back(row);
  }
  horizontal_bars(f, cs, true, 0.0, 1.05);
  return f;
}

Figure tightness_figure(const TightnessHistogram& h, const std::string& what) {
  const int bins = h.bins;
  const double top = h.top;
  const auto& names = h.controllers;
  Figure f;
  f.name = std::string("tightness_") + stem(h.check);
  f.title = std::string("Tightness of ") + h.check;
  f.xlabel = "observed / bound [1]";
  f.ylabel = "runs [count]";
  f.caption = std::string("Histogram of the tightness observed/bound of check ") + h.check + " (" + h.source +
              ") per controller; above 1 the bound is exceeded; " + what + ".";
  f.columns = {"bin_centre"};
  for (const auto& n : names) f.columns.push_back(stem(n));
  for (int b = 0; b < bins; ++b) {
    std::vector<std::string> row{cell((b + 0.5) * top / bins)};
    for (const long k : h.count[static_cast<std::size_t>(b)]) row.push_back(std::to_string(k));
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
  return f;
}

// Spearman rho of the metric with each varied parameter, as horizontal bars.
Figure sensitivity_figure(const std::string& m, const std::vector<std::string>& ps, const std::vector<std::string>& cs,
                          const Sensitivity& s, const std::string& what) {
  Figure f;
  f.name = "sensitivity_" + stem(m);
  f.title = "Rank correlation of " + m + " with each parameter";
  f.ylabel = "Spearman rho [1]";
  f.caption = "Spearman rank correlation between " + m + " and each varied parameter, per controller (NaN when "
              "constant or fewer than 10 runs); " + what + ".";
  f.columns = {"parameter"};
  for (const auto& c : cs) f.columns.push_back(stem(c));
  for (std::size_t p = 0; p < ps.size(); ++p) {
    std::vector<std::string> row{text_cell(ps[p])};
    for (const double rho : s.rho[p]) row.push_back(cell(rho));
    f.rows.push_back(row);
  }
  horizontal_bars(f, cs, false, -1.0, 1.0);
  return f;
}

// Scatter of the metric against the most influential parameter.
Figure scatter_figure(const std::string& m, const std::vector<std::string>& ps, const std::vector<std::string>& cs,
                      const Sensitivity& s, const std::string& what) {
  const double best = s.best;
  const std::size_t best_p = s.best_p;
  Figure f;
  f.name = "scatter_" + stem(m);
  f.title = m + " against " + ps[best_p];
  f.xlabel = ps[best_p] + " [" + parameter_unit(ps[best_p]) + "]";
  f.ylabel = m + " [" + metric_unit(m) + "]";
  f.caption = m + " of every ok run against " + ps[best_p] + ", the parameter with the largest |Spearman rho| " +
              (best >= 0 ? "(" + g4(best) + ")" : "(none computable; the first)") + "; " + what + ".";
  std::vector<std::vector<double>> sc, ys;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    sc.push_back(s.scatter[i].x);
    sc.push_back(s.scatter[i].y);
    ys.push_back(s.scatter[i].y);
    f.columns.push_back(stem(cs[i]) + "_x");
    f.columns.push_back(stem(cs[i]) + "_y");
  }
  wide(f, sc);
  f.setup = all_positive(ys) ? "set logscale y\n" : "";
  f.plot = pair_plot(cs, "with points pt 7 ps 0.6");
  return f;
}

// The median and its interval per run of the trend, oldest first.
Figure trend_figure(const std::string& m, const std::vector<std::string>& cs, const std::vector<std::vector<Band>>& medians,
                    double level, const std::string& what) {
  Figure f;
  f.name = "trend_" + stem(m);
  f.title = "Median of " + m + " across runs";
  f.xlabel = "run (oldest first) [index]";
  f.ylabel = "median " + m + " [" + metric_unit(m) + "]";
  f.caption = "Per controller the median of " + m + " in each run, with its exact order-statistic " + g4(100 * level) +
              "% interval, oldest run first (the table above names them); newest: " + what + ".";
  f.columns = {"run"};
  for (const auto& c : cs) {
    f.columns.push_back(stem(c) + "_median");
    f.columns.push_back(stem(c) + "_lo");
    f.columns.push_back(stem(c) + "_hi");
  }
  for (std::size_t j = 0; j < medians.size(); ++j) {
    std::vector<std::string> row{std::to_string(j + 1)};
    for (const auto& v : medians[j]) row.insert(row.end(), {cell(v[0]), cell(v[1]), cell(v[2])});
    f.rows.push_back(row);
  }
  f.setup = "set xtics 1\nset xrange [0.5:" + std::to_string(medians.size()) + ".5]\n";
  f.plot = band_plot(cs);
  return f;
}

Figure along_figure(const std::string& name, const std::string& title, const std::string& ylabel, const std::string& by,
                    const ParameterGroups& gr, const std::vector<std::string>& cs, const std::vector<std::vector<Band>>& bands,
                    const std::string& what) {
  Figure f;
  f.name = name;
  f.title = title;
  f.xlabel = by + " [" + parameter_unit(by) + "]";
  f.ylabel = ylabel;
  f.caption = title + " (" + what + ").";
  f.columns = {"x"};
  for (const auto& c : cs)
    for (const char* k : {"_mid", "_lo", "_hi"}) f.columns.push_back(stem(c) + k);
  for (std::size_t k = 0; k < gr.labels.size(); ++k) {
    std::vector<std::string> row{cell(gr.centers[k])};
    for (const auto& v : bands[k]) row.insert(row.end(), {cell(v[0]), cell(v[1]), cell(v[2])});
    f.rows.push_back(row);
  }
  f.plot = band_plot(cs);
  return f;
}

}  // namespace sasmc::report::report_sweep_detail
