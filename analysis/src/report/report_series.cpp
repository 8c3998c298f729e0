// Time-series figures of the reports (report.hpp): every sample kept as its per-pixel-column
// envelope, one panel per controller family, the paper's symbols as UTF-8 text.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "sasmc/analysis/report/report.hpp"

namespace sasmc::report {

Envelope envelope(const std::vector<double>& t, const std::vector<double>& v, double t0, double t1, int bins, bool log_time) {
  if (t.size() != v.size()) throw std::logic_error("envelope: t and v differ in length");
  if (bins < 1 || !(t1 > t0) || (log_time && !(t0 > 0))) throw std::logic_error("envelope: bad bins or time range");
  Envelope e;
  // Few enough samples to draw each one: the samples themselves (min = max = the value).
  std::size_t inside = 0;
  for (double tk : t) inside += tk >= t0 && tk <= t1;
  if (inside <= static_cast<std::size_t>(bins)) {
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t0 && t[k] <= t1) {
        e.t.push_back(t[k]);
        e.lo.push_back(v[k]);
        e.hi.push_back(v[k]);
      }
    return e;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto b = static_cast<std::size_t>(bins);
  e.t.resize(b);
  e.lo.assign(b, nan);
  e.hi.assign(b, nan);
  const double span = log_time ? std::log(t1 / t0) : t1 - t0;
  for (std::size_t k = 0; k < b; ++k) {
    const double mid = (static_cast<double>(k) + 0.5) / static_cast<double>(b) * span;
    e.t[k] = log_time ? t0 * std::exp(mid) : t0 + mid;
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(t[k] >= t0 && t[k] <= t1) || std::isnan(v[k])) continue;
    const double x = (log_time ? std::log(t[k] / t0) : t[k] - t0) / span * static_cast<double>(b);
    const std::size_t i = std::min(b - 1, static_cast<std::size_t>(std::max(0.0, x)));
    if (std::isnan(e.lo[i]) || v[k] < e.lo[i]) e.lo[i] = v[k];
    if (std::isnan(e.hi[i]) || v[k] > e.hi[i]) e.hi[i] = v[k];
  }
  return e;
}

std::string superscript(long n) {
  static const char* digit[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string s = n < 0 ? "⁻" : "";
  const std::string d = std::to_string(n < 0 ? -n : n);
  for (char c : d) s += digit[c - '0'];
  return s;
}

std::string log_tics(char axis, double lo, double hi, bool labels) {
  if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi)) return "";
  const long a = static_cast<long>(std::floor(std::log10(lo))), b = static_cast<long>(std::ceil(std::log10(hi)));
  const long step = std::max(1L, (b - a + 5) / 6);  // at most about 6 labelled decades
  std::string s = std::string("set ") + axis + "tics (";
  for (long k = a; k <= b; k += step) {
    char v[32];
    std::snprintf(v, sizeof v, "1e%ld", k);
    s += (k == a ? "" : ", ") + gp_quote(labels ? "10" + superscript(k) : std::string()) + " " + v;
  }
  return s + ")\nset m" + axis + "tics 10\n";
}

double nice_step(double range, int target) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / target, p = std::pow(10.0, std::floor(std::log10(raw))), m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

std::vector<std::vector<std::size_t>> panel_groups(const std::vector<std::string>& names) {
  std::vector<std::string> keys;
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string key = names[i].substr(0, names[i].find_first_of(" ("));
    const auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      groups.push_back({i});
    } else {
      groups[static_cast<std::size_t>(it - keys.begin())].push_back(i);
    }
  }
  bool fits = groups.size() <= 4;
  for (const auto& g : groups) fits = fits && g.size() <= 4;
  if (fits) return groups;
  groups.clear();  // names without families (or too many): panels of three in the given order
  for (std::size_t i = 0; i < names.size(); i += 3) {
    groups.emplace_back();
    for (std::size_t j = i; j < std::min(names.size(), i + 3); ++j) groups.back().push_back(j);
  }
  return groups;
}

Figure envelope_figure(const std::string& name, const std::string& title, const std::string& ylabel,
                       const std::vector<EnvelopeLine>& lines, const EnvelopeAxis& axis) {
  if (lines.empty()) throw std::logic_error("envelope_figure: no line");
  Figure f;
  f.name = name;
  f.title = title;
  f.xlabel = axis.log_time ? "t [s] (logarithmic)" : "t [s]";
  f.ylabel = ylabel;
  std::vector<Envelope> env;
  for (const auto& l : lines) env.push_back(envelope(*l.t, l.v, axis.t0, axis.t1, axis.bins, axis.log_time));
  // One data file: the union of the lines' time points (the envelopes of one axis share them when
  // they are binned; sample times otherwise), NaN where a line has none.
  std::map<double, std::vector<std::string>> at;
  const std::string nan = "NaN";
  for (std::size_t j = 0; j < env.size(); ++j)
    for (std::size_t k = 0; k < env[j].t.size(); ++k) {
      auto& row = at[env[j].t[k]];
      if (row.empty()) row.assign(2 * env.size(), nan);
      row[2 * j] = cell(env[j].lo[k]);
      row[2 * j + 1] = cell(env[j].hi[k]);
    }
  f.columns = {"t"};
  for (const auto& l : lines) {
    f.columns.push_back(file_stem(l.label) + "_min");
    f.columns.push_back(file_stem(l.label) + "_max");
  }
  for (const auto& [t, row] : at) {
    std::vector<std::string> r{cell(t)};
    r.insert(r.end(), row.begin(), row.end());
    f.rows.push_back(std::move(r));
  }
  std::vector<std::string> labels;
  for (const auto& l : lines) labels.push_back(l.label);
  const auto groups = axis.panels ? panel_groups(labels) : std::vector<std::vector<std::size_t>>{[&] {
    std::vector<std::size_t> all(lines.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }()};
  f.height_in = groups.size() == 1 ? 3.0 : 0.4 + 1.45 * static_cast<double>(groups.size());
  std::string p = "unset title\n";
  if (axis.log_time) p += "set logscale x\nset xrange [" + cell(axis.t0) + ":" + cell(axis.t1) + "]\n";
  else p += "set xrange [" + cell(axis.t0) + ":" + cell(axis.t1) + "]\n";
  // The panels share the left and right edges, so their time axes line up; the key sits to the right.
  p += "set key outside right top vertical samplen 1.5 spacing 1.1\nset lmargin at screen 0.10\nset rmargin at screen 0.80\n";
  p += "set multiplot layout " + std::to_string(groups.size()) + ",1 title " + gp_quote(title) + "\n";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const bool last = g + 1 == groups.size();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t j : groups[g])
      for (std::size_t k = 0; k < env[j].t.size(); ++k) {
        if (std::isfinite(env[j].lo[k])) lo = std::min(lo, env[j].lo[k]);
        if (std::isfinite(env[j].hi[k])) hi = std::max(hi, env[j].hi[k]);
      }
    p += last ? "set xlabel " + gp_quote(f.xlabel) + "\nset format x " + (axis.log_time ? std::string("''") : "'%g'") + "\n"
              : std::string("unset xlabel\nset format x ''\n");
    if (axis.log_time) p += log_tics('x', axis.t0, axis.t1, last);
    if (std::isfinite(lo) && std::isfinite(hi)) p += "set ytics " + cell(nice_step(hi - lo, 4)) + "\n";
    p += "plot ";
    for (std::size_t n = 0; n < groups[g].size(); ++n) {
      const std::size_t j = groups[g][n];
      const std::string lt = std::to_string(n + 1), lo_c = std::to_string(2 * j + 2), hi_c = std::to_string(2 * j + 3);
      p += std::string(n ? ", " : "") + "@DATA@ using 1:" + lo_c + ":" + hi_c +
           " with filledcurves lt " + lt + " fs transparent solid 0.35 noborder notitle, '' using 1:" + hi_c +
           " with lines lt " + lt + " lw 0.8 title " + gp_title(lines[j].label) + ", '' using 1:" + lo_c +
           " with lines lt " + lt + " lw 0.8 notitle";
    }
    p += "\n";
  }
  f.plot = p + "unset multiplot";
  return f;
}

void time_series_figures(Page& page, const std::vector<NamedRun>& runs, const std::string& what, const std::string& prefix) {
  std::vector<const NamedRun*> with;
  for (const auto& nr : runs)
    if (!nr.second.series.empty()) with.push_back(&nr);
  if (with.empty()) return;
  struct Quantity {
    const char* name;
    const char* symbol;
    const char* label;
    const char* unit;
    int joint;
    bool error;
  };
  std::vector<std::vector<double>> times;
  double t_end = 0;
  for (const auto* nr : with) {
    times.emplace_back();
    for (const auto& s : nr->second.series) times.back().push_back(s.t);
    t_end = std::max(t_end, times.back().back());
  }
  for (const Quantity q : {Quantity{"e1", "e₁", "tracking error", "rad", 0, true}, Quantity{"e2", "e₂", "tracking error", "rad", 1, true},
                           Quantity{"u1", "u₁", "applied torque", "N·m", 0, false}, Quantity{"u2", "u₂", "applied torque", "N·m", 1, false}}) {
    std::vector<EnvelopeLine> lines;
    std::size_t samples = 0;
    for (std::size_t i = 0; i < with.size(); ++i) {
      EnvelopeLine l{with[i]->first, &times[i], {}};
      for (const auto& s : with[i]->second.series) l.v.push_back(q.error ? s.e[q.joint] : s.u[q.joint]);
      samples = std::max(samples, l.v.size());
      lines.push_back(std::move(l));
    }
    EnvelopeAxis axis;
    axis.t1 = t_end;
    Figure f = envelope_figure(prefix + "series_" + q.name, std::string("The ") + q.label + " " + q.symbol + " of every controller",
                               std::string(q.symbol) + " [" + q.unit + "]", lines, axis);
    f.caption = std::string("The ") + q.label + " " + q.symbol + " against time, every controller (" + std::to_string(with.size()) +
                "), " + what + "; every one of the " + std::to_string(samples) + " samples is drawn: each of the " +
                std::to_string(axis.bins) + " columns shows the smallest and largest value of the samples in it (a band where the "
                "signal chatters), one panel per controller family. A run that diverged ends where it stopped.";
    page.figure(f);
  }
}

}  // namespace sasmc::report
