// The numbers of the sweep report, computed from the stores into the plain structs of
// report_sweep_internal.hpp: the sweep's definition, rates with intervals, distributions, paired
// ratios, the theorem checks' rates and tightness, sensitivity, the trend, --by and the worst samples.
#include <algorithm>
#include <cmath>
#include <exception>
#include <set>

#include <toml++/toml.h>

#include "report_sweep_internal.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc::report::report_sweep_detail {

namespace {

// A trend is over runs of one sweep (sweep_differences says what makes two stores one sweep).
void check_one_sweep(const std::vector<SweepTable>& tables, const std::vector<std::string>& stores, bool allow_different) {
  for (std::size_t k = 1; k < tables.size(); ++k) {
    const auto diffs = sweep_differences(tables[0].info, tables[k].info);
    if (diffs.empty() || allow_different) continue;
    std::string all;
    for (const auto& d : diffs) all += "\n  " + d;
    throw InputError("report --db " + stores[k], "a store of another sweep than " + stores[0] + ":" + all,
                     "runs of one sweep for a trend (or --allow-different-sweeps)");
  }
}

// The metrics asked for that the store has; one it has not is an error naming those it has (none
// are shown from a store without metrics).
std::vector<std::string> shown_metrics(const SweepTable& t, const std::vector<std::string>& asked, const std::string& store) {
  std::set<std::string> known;
  for (const auto& [c, mm] : t.values)
    for (const auto& [k, v] : mm) known.insert(k);
  std::vector<std::string> metrics;
  for (const auto& m : asked) {
    if (!known.count(m)) {
      if (known.empty()) continue;
      std::string all;
      for (const auto& k : known)
        if (k.rfind("check.", 0) != 0) all += (all.empty() ? "" : ", ") + k;
      throw InputError("--metrics", "\"" + m + "\"", "a metric of " + store + ": " + all);
    }
    metrics.push_back(m);
  }
  return metrics;
}

// One [[parameter]] of the sweep file as the header's row: name, distribution, range.
std::vector<std::string> parameter_row(const toml::table& p) {
  auto num = [&](const char* k) {
    const auto v = p[k].value<double>();
    return v ? g4(*v) : std::string();
  };
  const std::string dist = p["distribution"].value<std::string>().value_or("fixed");
  std::string range;
  if (const auto* vs = p["values"].as_array()) {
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
  return {p["name"].value<std::string>().value_or("?"), dist, range};
}

// The values of m of controller c against parameter p, over the samples where c has a value.
XY against_parameter(const SweepTable& t, const std::string& c, const std::string& m, std::size_t p) {
  XY xy;
  if (t.values.count(c) && t.values.at(c).count(m)) {
    const auto& col = t.values.at(c).at(m);
    for (std::size_t k = 0; k < t.samples.size(); ++k)
      if (const double v = col.value_of(t.samples.index[k]); !std::isnan(v)) {
        xy.x.push_back(t.samples.param[p][k]);
        xy.y.push_back(v);
      }
  }
  return xy;
}

}  // namespace

SweepInput load_sweep_input(const std::vector<std::string>& stores, const SweepReportOptions& o) {
  if (stores.empty()) throw InputError("--db", "(none)", "at least one results store");
  SweepInput in;
  for (const auto& s : stores) in.tables.push_back(load_sweep_table(s));
  check_one_sweep(in.tables, stores, o.allow_different_sweeps);
  const SweepTable& t = in.tables.front();
  in.metrics = shown_metrics(t, o.metrics, stores.front());
  in.what = "sweep " + t.info.sweep_hash + " (" + stores.front() + "), " + std::to_string(t.samples.size()) + "/" +
            std::to_string(t.info.n_samples) + " samples, seed " + std::to_string(t.info.seed);
  return in;
}

SweepDefinition sweep_definition(const SweepTable& t, const std::string& store) {
  SweepDefinition d;
  try {
    const toml::table root = toml::parse(t.info.sweep_text, store);
    if (const auto v = root["sweep"]["name"].value<std::string>()) d.name = *v;
    if (const auto v = root["sweep"]["design"].value<std::string>()) d.design = *v;
    if (const auto* ps = root["parameter"].as_array())
      for (const auto& e : *ps)
        if (const auto* p = e.as_table()) d.parameters.push_back(parameter_row(*p));
  } catch (const std::exception&) {
    // The store's sweep text was valid when the sweep ran; a header we cannot parse stays short.
  }
  return d;
}

Rate rate_of(std::size_t k, std::size_t n, double level) {
  Rate r;
  r.k = k;
  r.n = n;
  r.ci = stats::clopper_pearson(k, n, level);
  r.rate = n ? static_cast<double>(k) / static_cast<double>(n) : std::nan("");
  return r;
}

// Chatter by the one definition (chatter.hpp), as summary.
std::vector<ControllerRates> controller_rates(const SweepTable& t, const ChatterThreshold& chatter, double level) {
  std::vector<ControllerRates> out;
  for (const auto& c : t.info.controllers) {
    ControllerRates r;
    r.controller = c;
    r.runs = t.runs.count(c) ? t.runs.at(c) : 0;
    std::size_t i = 0;
    for (const long k : {status_count(t, c, "diverged"), status_count(t, c, "failed"), chatter_count(t, c, chatter.per_controller.at(c))})
      r.rates[i++] = rate_of(static_cast<std::size_t>(k), static_cast<std::size_t>(r.runs), level);
    out.push_back(r);
  }
  return out;
}

std::vector<ControllerValues> metric_distribution(const SweepTable& t, const std::string& m) {
  std::vector<ControllerValues> out;
  for (const auto& c : t.info.controllers) {
    ControllerValues v;
    v.controller = c;
    if (t.values.count(c) && t.values.at(c).count(m)) v.values = column(t.values.at(c).at(m));
    v.runs = t.runs.count(c) ? t.runs.at(c) : 0;
    v.diverged = status_count(t, c, "diverged");
    v.failed = status_count(t, c, "failed");
    out.push_back(std::move(v));
  }
  return out;
}

Ecdf ecdf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Ecdf e;
  for (std::size_t k = 0; k < v.size(); ++k) e.fraction.push_back(static_cast<double>(k + 1) / static_cast<double>(v.size()));
  e.x = std::move(v);
  return e;
}

std::vector<PairedRatio> paired_ratios(const SweepTable& t, const std::string& m) {
  const auto& cs = t.info.controllers;
  std::vector<PairedRatio> out;
  if (!t.values.count(cs.front()) || !t.values.at(cs.front()).count(m)) return out;
  const auto& ref = t.values.at(cs.front()).at(m);
  for (std::size_t j = 1; j < cs.size(); ++j) {
    PairedRatio r;
    if (t.values.count(cs[j]) && t.values.at(cs[j]).count(m))
      for (const auto& [i, v] : t.values.at(cs[j]).at(m))
        if (ref.count(i) && ref.at(i) != 0.0) r.ratio.push_back(v / ref.at(i));
    if (r.ratio.empty()) continue;
    r.controller = cs[j];
    r.p5 = stats::quantile(r.ratio, 0.05);
    r.p50 = stats::quantile(r.ratio, 0.5);
    r.p95 = stats::quantile(r.ratio, 0.95);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<const checks::CheckInfo*> stored_checks(const SweepTable& t) {
  std::vector<const checks::CheckInfo*> out;
  for (const auto& ci : checks::check_catalogue()) {
    bool stored = false;
    for (const auto& c : t.info.controllers) stored = stored || (t.checks.count(c) && t.checks.at(c).count(ci.name));
    if (stored) out.push_back(&ci);
  }
  return out;
}

// Verdict codes: 0 holds, 1 violated (applies), 2 n/a and the bound holds, 3 n/a and it fails.
std::vector<CheckRates> check_rates(const SweepTable& t, bool outside, double level) {
  std::vector<CheckRates> out;
  for (const auto& ci : checks::check_catalogue()) {
    CheckRates r;
    r.check = ci.name;
    bool any = false;
    for (const auto& c : t.info.controllers) {
      std::size_t k = 0, n = 0;
      if (t.checks.count(c) && t.checks.at(c).count(ci.name))
        for (const auto& x : t.checks.at(c).at(ci.name)) {
          const bool in = outside ? (x.verdict == 2 || x.verdict == 3) : (x.verdict == 0 || x.verdict == 1);
          if (!in) continue;
          ++n;
          k += outside ? x.verdict == 3 : x.verdict == 1;
        }
      if (n == 0) {
        r.per_controller.push_back(std::nullopt);
        continue;
      }
      any = true;
      r.per_controller.push_back(rate_of(k, n, level));
    }
    if (any) out.push_back(std::move(r));
  }
  return out;
}

std::optional<TightnessHistogram> tightness_histogram(const SweepTable& t, const checks::CheckInfo& ci) {
  std::vector<std::vector<double>> per;
  TightnessHistogram h;
  double hi = 0.0;
  for (const auto& c : t.info.controllers) {
    std::vector<double> v;
    if (t.checks.count(c) && t.checks.at(c).count(ci.name))
      for (const auto& x : t.checks.at(c).at(ci.name))
        if (std::isfinite(x.tightness)) {
          v.push_back(x.tightness);
          hi = std::max(hi, x.tightness);
        }
    if (v.empty()) continue;
    h.controllers.push_back(c);
    per.push_back(std::move(v));
  }
  if (per.empty()) return std::nullopt;
  h.check = ci.name;
  h.source = ci.source;
  const int bins = h.bins;
  const double top = h.top = std::max(hi, 1.0) * 1.0000001;
  for (int b = 0; b < bins; ++b) {
    std::vector<long> row;
    for (const auto& v : per) {
      long k = 0;
      for (double x : v) k += static_cast<int>(std::min<double>(bins - 1, std::floor(x / top * bins))) == b;
      row.push_back(k);
    }
    h.count.push_back(std::move(row));
  }
  return h;
}

Sensitivity sensitivity(const SweepTable& t, const std::string& m) {
  Sensitivity s;
  for (std::size_t p = 0; p < t.info.parameters.size(); ++p) {
    std::vector<double> row;
    for (const auto& c : t.info.controllers) {
      double rho = std::nan("");
      if (const XY xy = against_parameter(t, c, m, p); xy.x.size() >= 10) rho = stats::spearman(xy.x, xy.y);
      if (std::isfinite(rho) && std::abs(rho) > s.best) {
        s.best = std::abs(rho);
        s.best_p = p;
      }
      row.push_back(rho);
    }
    s.rho.push_back(std::move(row));
  }
  if (s.best >= 0.0)
    for (const auto& c : t.info.controllers) s.scatter.push_back(against_parameter(t, c, m, s.best_p));
  return s;
}

std::vector<std::vector<Band>> trend_medians(const std::vector<SweepTable>& tables, const std::vector<std::string>& cs,
                                             const std::string& m, double level) {
  std::vector<std::vector<Band>> out;
  for (std::size_t k = tables.size(); k-- > 0;) {
    std::vector<Band> row;
    for (const auto& c : cs) {
      const auto& tk = tables[k];
      if (tk.values.count(c) && tk.values.at(c).count(m) && !tk.values.at(c).at(m).empty()) {
        const auto sm = stats::summarize(column(tk.values.at(c).at(m)), level);
        row.push_back({sm.p50, sm.median_ci.lo, sm.median_ci.hi});
      } else {
        row.push_back({std::nan(""), std::nan(""), std::nan("")});
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<std::vector<Band>> median_along(const SweepTable& t, const ParameterGroups& gr, const std::string& m,
                                            double level) {
  const double nan = std::nan("");
  std::vector<std::vector<Band>> out;
  for (std::size_t k = 0; k < gr.labels.size(); ++k) {
    std::vector<Band> row;
    for (const auto& c : t.info.controllers) {
      const std::vector<double> v = group_values(t, gr, c, m, k);
      if (v.empty()) {
        row.push_back({nan, nan, nan});
        continue;
      }
      const auto sm = stats::summarize(v, level);
      row.push_back({sm.p50, sm.median_ci.lo, sm.median_ci.hi});
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<std::vector<Band>> diverged_along(const SweepTable& t, const ParameterGroups& gr,
                                              const std::map<std::string, std::vector<GroupRuns>>& per_group, double level) {
  const double nan = std::nan("");
  std::vector<std::vector<Band>> out;
  for (std::size_t k = 0; k < gr.labels.size(); ++k) {
    std::vector<Band> row;
    for (const auto& c : t.info.controllers) {
      const GroupRuns gn = per_group.count(c) ? per_group.at(c)[k] : GroupRuns{};
      const std::size_t n = gn.runs, d = gn.diverged;
      if (n == 0) {
        row.push_back({nan, nan, nan});
        continue;
      }
      const auto iv = stats::clopper_pearson(d, n, level);
      row.push_back({static_cast<double>(d) / static_cast<double>(n), iv.lo, iv.hi});
    }
    out.push_back(std::move(row));
  }
  return out;
}

std::vector<WorstSample> worst_samples(const SweepTable& t, int per_controller) {
  std::vector<WorstSample> out;
  for (const auto& c : t.info.controllers) {
    if (!t.values.count(c) || !t.values.at(c).count("L2_e")) continue;
    std::vector<std::pair<double, long>> by_value;
    for (const auto& [i, v] : t.values.at(c).at("L2_e")) by_value.emplace_back(v, i);
    std::sort(by_value.rbegin(), by_value.rend());
    for (std::size_t k = 0; k < by_value.size() && k < static_cast<std::size_t>(per_controller); ++k)
      out.push_back({c, by_value[k].second, by_value[k].first});
  }
  return out;
}

std::vector<NamedRun> nominal_runs(const SweepTable& t) {
  const auto& cs = t.info.controllers;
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
  return runs;
}

}  // namespace sasmc::report::report_sweep_detail
