#include "sasmc/analysis/report/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <map>
#include <optional>
#include <ostream>
#include <set>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/report/by_parameter.hpp"
#include "sasmc/analysis/report/chatter.hpp"
#include "sasmc/analysis/report/metric_traits.hpp"
#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/report/sweep_table.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc {
namespace {

bool has_metric(const SweepTable& t, const std::string& m) {
  for (const auto& [c, mm] : t.values)
    if (mm.count(m)) return true;
  return false;
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// b is a's SSMC counterpart: the same law without adaptation (6-4: SSMC I(i) of SASMC I, SSMC II of SASMC II).
bool is_counterpart(const std::string& a, const std::string& b) {
  if (a.rfind("SASMC ", 0) != 0) return false;
  const std::string rest = a.substr(6);
  return b == "SSMC " + rest || b == "SSMC " + rest + "(i)";
}

nlohmann::json interval(const stats::Interval& i) { return {{"lo", i.lo}, {"hi", i.hi}}; }

int summary_report(const std::string& db, const SummaryOptions& given, std::ostream& out, nlohmann::json& res);

}  // namespace

int summary_command(const std::string& db, const SummaryOptions& o, std::ostream& out, nlohmann::json* results) {
  nlohmann::json res = nlohmann::json::object();
  const int rc = summary_report(db, o, out, res);
  if (!o.json_path.empty()) write_json_file(o.json_path, res, "--json");
  if (results) *results = std::move(res);
  return rc;
}

namespace {

int summary_report(const std::string& db, const SummaryOptions& given, std::ostream& out, nlohmann::json& res) {
  if (given.chatter_threshold < 0.0 || !std::isfinite(given.chatter_threshold) || (given.chatter_threshold == 0.0 && given.chatter_given))
    throw InputError("--chatter-threshold", format_value(given.chatter_threshold), "a threshold > 0 [N*m] (default: 5 x the sweep's median plant's)");
  const SweepTable t = load_sweep_table(db, given.metrics);
  SummaryOptions o = given;
  // The default list names the SCARA's estimate; a DFKI store has six of its own (flatten, reproduce.hpp).
  if (o.metrics == SummaryOptions{}.metrics && !has_metric(t, "mp_hat_final") && has_metric(t, "a_hat_final")) {
    o.metrics.pop_back();
    for (const auto& k : index_names("dfki"))
      if (k.find("_hat_final") != std::string::npos) o.metrics.push_back(k);
  }
  check_metrics(t, o.metrics, db);
  char line[512];
  out << "sasmc summary " << db << ": sweep " << t.info.sweep_hash << ", seed " << t.info.seed << ", "
      << t.samples.size() << "/" << t.info.n_samples << " samples, status " << t.info.status << "\n";
  if (!t.info.base_path.empty()) out << "base scenario " << t.info.base_path << " (hash " << t.info.base_hash << ")\n";
  res["store"] = {{"db", db},
                  {"sweep_hash", t.info.sweep_hash},
                  {"seed", t.info.seed},
                  {"samples", t.samples.size()},
                  {"n_samples", t.info.n_samples},
                  {"status", t.info.status},
                  {"base_scenario", t.info.base_path},
                  {"base_hash", t.info.base_hash},
                  {"controllers", t.info.controllers},
                  {"parameters", t.info.parameters},
                  {"level", o.level},
                  {"median_interval", "exact: order statistics with binomial ranks (no resampling)"},
                  {"bootstrap", o.full ? nlohmann::json{{"statistic", "mean"}, {"resamples", o.bootstrap}} : nlohmann::json()}};

  if (!o.by.empty()) {
    const ParameterGroups gr = group_by(t, o.by, o.bins);
    out << "\nBy " << o.by << " (" << gr.labels.size() << (gr.binned ? " bins of equal counts" : " values")
        << "; runs that ran to the end; median with its exact " << g(100 * o.level)
        << "% order-statistic interval; diverged: "
        << "Clopper-Pearson):\n";
    std::snprintf(line, sizeof line, "%-12s %-20s %-22s %6s %11s %25s %22s\n", "controller", "metric [unit]", o.by.c_str(), "n",
                  "median", "interval", "diverged");
    out << line;
    const auto per_group = runs_per_group(t, gr);
    nlohmann::json& by = res["by"] = {{"parameter", o.by}, {"binned", gr.binned}, {"labels", gr.labels}};
    by["rows"] = nlohmann::json::array();
    for (const auto& c : t.info.controllers) {
      for (const auto& m : o.metrics) {
        for (std::size_t k = 0; k < gr.labels.size(); ++k) {
          const std::vector<double> v = group_values(t, gr, c, m, k);
          const GroupRuns gn = per_group.count(c) ? per_group.at(c)[k] : GroupRuns{};
          const std::size_t n = gn.runs, div = gn.diverged;
          const auto ci = stats::clopper_pearson(div, n, o.level);
          char dv[48], iv[64], med[24];
          std::snprintf(dv, sizeof dv, "%zu/%zu [%.3f, %.3f]", div, n, ci.lo, ci.hi);
          nlohmann::json row = {{"controller", c}, {"metric", m},       {"unit", metric_unit(m)}, {"group", gr.labels[k]},
                                {"n", v.size()},   {"runs", n},         {"diverged", div},        {"diverged_ci", interval(ci)},
                                {"median", nullptr}, {"median_ci", nullptr}};
          if (v.empty()) {
            std::snprintf(med, sizeof med, "—");
            std::snprintf(iv, sizeof iv, "—");
          } else {
            const auto s = stats::summarize(v, o.level);
            std::snprintf(med, sizeof med, "%.4g", s.p50);
            std::snprintf(iv, sizeof iv, "[%.4g, %.4g]", s.median_ci.lo, s.median_ci.hi);
            row["median"] = s.p50;
            row["median_ci"] = interval(s.median_ci);
          }
          by["rows"].push_back(std::move(row));
          const std::string label = m + " [" + metric_unit(m) + "]";
          std::snprintf(line, sizeof line, "%-12s %-20s %-22s %6zu %11s %25s %22s\n", c.c_str(), label.c_str(),
                        gr.labels[k].c_str(), v.size(), med, iv, dv);
          out << line;
        }
      }
    }
    return 0;
  }

  if (o.full) {
    out << "\nPer controller and metric (runs that ran to the end: ok and failed_limit):\n";
    out << "(median CI: exact order-statistic interval at " << g(100 * o.level) << "%; mean CI: percentile bootstrap, "
        << o.bootstrap << " resamples, the one statistic without an exact distribution-free interval)\n";
    std::snprintf(line, sizeof line, "%-12s %-14s %6s %10s %10s %10s %10s %10s %10s %10s  %-22s  %s\n", "controller", "metric", "n",
                  "mean", "sd", "p5", "p50", "p95", "p99", "max", "median CI", "mean CI");
  } else {
    out << "\nPer controller and metric (runs that ran to the end: ok and failed_limit; median with its "
        << g(100 * o.level) << "% order-statistic interval, exact binomial ranks):\n";
    std::snprintf(line, sizeof line, "%-12s %-20s %6s %11s %25s %11s %11s\n", "controller", "metric [unit]", "n", "median",
                  "interval", "p95", "max");
  }
  out << line;
  nlohmann::json& metrics = res["metrics"] = nlohmann::json::object();
  const std::map<std::string, bool> adapts = controllers_adapt(t.info);
  for (const auto& c : t.info.controllers) {
    auto it = t.values.find(c);
    if (it == t.values.end()) {
      out << c << ": no run ran to the end\n";
      continue;
    }
    for (const auto& m : o.metrics) {
      auto jt = it->second.find(m);
      if (jt == it->second.end() || jt->second.empty()) continue;
      std::vector<double> col = column(jt->second);
      const stats::Interval mean_ci =
          o.full ? stats::bootstrap_mean_interval(col, o.level, o.bootstrap, t.info.seed, "mean/" + c + "/" + m) : stats::Interval{};
      const auto s = stats::summarize(std::move(col), o.level);
      const std::string label = m + " [" + metric_unit(m) + "]";
      metrics[c][m] = {{"unit", metric_unit(m)},
                       {"n", s.n},
                       {"mean", s.mean},
                       {"sd", s.sd},
                       {"p5", s.p5},
                       {"p50", s.p50},
                       {"p95", s.p95},
                       {"p99", s.p99},
                       {"max", s.max},
                       {"median_ci", interval(s.median_ci)},
                       {"median_ci_coverage", s.median_ci_coverage},
                       {"p95_ci", interval(s.p95_ci)},
                       {"p95_ci_coverage", s.p95_ci_coverage}};
      if (o.full) metrics[c][m]["mean_ci"] = interval(mean_ci);
      // An estimate of a law that does not adapt is its initial value: said, not hidden.
      const bool constant_estimate = metric_traits(m).estimate && adapts.count(c) && !adapts.at(c);
      if (metric_traits(m).estimate && adapts.count(c)) metrics[c][m]["adapted"] = adapts.at(c);
      if (o.full) {
        char mci[64], mnci[64];
        std::snprintf(mci, sizeof mci, "[%.4g, %.4g]", s.median_ci.lo, s.median_ci.hi);
        std::snprintf(mnci, sizeof mnci, "[%.4g, %.4g]", mean_ci.lo, mean_ci.hi);
        std::snprintf(line, sizeof line, "%-12s %-14s %6zu %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g  %-22s  %s\n",
                      c.c_str(), label.c_str(), s.n, s.mean, s.sd, s.p5, s.p50, s.p95, s.p99, s.max, mci, mnci);
      } else {
        char ci[64];
        std::snprintf(ci, sizeof ci, "[%.4g, %.4g]", s.median_ci.lo, s.median_ci.hi);
        std::snprintf(line, sizeof line, "%-12s %-20s %6zu %11.4g %25s %11.4g %11.4g%s\n", c.c_str(), label.c_str(), s.n,
                      s.p50, ci, s.p95, s.max, constant_estimate ? "  (not adapted: the initial estimate)" : "");
      }
      out << line;
    }
  }

  // Chatter: max_i L[du_i] above the threshold of chatter.hpp (the one definition).
  const ChatterThreshold thresholds =
      chatter_threshold(t, o.chatter_given ? std::optional<double>(o.chatter_threshold) : std::nullopt);
  out << "\nRates (Clopper-Pearson " << g(100 * o.level) << "% intervals; chatter: max_i L[du_i] > " << thresholds.how
      << "):\n";
  nlohmann::json& rates = res["rates"] = nlohmann::json::object();
  res["chatter_threshold"] = chatter_json(thresholds);
  for (const auto& c : t.info.controllers) {
    const long n = t.runs.count(c) ? t.runs.at(c) : 0;
    if (n == 0) continue;
    auto count = [&](const char* st) { return status_count(t, c, st); };
    const double thr = thresholds.per_controller.at(c);
    const long chatter = chatter_count(t, c, thr);
    const auto un = static_cast<std::size_t>(n);
    std::vector<std::pair<std::string, long>> rows = {{"diverged", count("diverged")}, {"failed", count("failed")}};
    if (count("failed_limit") > 0 || o.full) rows.emplace_back("above limit", count("failed_limit"));
    rows.emplace_back("chatter > " + g(thr), chatter);
    nlohmann::json& rc = rates[c] = {{"runs", n}, {"chatter_threshold", thr}};
    const std::pair<const char*, long> counts[] = {
        {"diverged", count("diverged")}, {"failed", count("failed")}, {"above_limit", count("failed_limit")}, {"chatter", chatter}};
    for (const auto& [key, k] : counts)
      rc[key] = {{"k", k},
                 {"rate", static_cast<double>(k) / static_cast<double>(n)},
                 {"ci", interval(stats::clopper_pearson(static_cast<std::size_t>(k), un, o.level))}};
    for (const auto& [label, k] : rows) {
      const auto ci = stats::clopper_pearson(static_cast<std::size_t>(k), un, o.level);
      std::snprintf(line, sizeof line, "%-12s %-16s %6ld/%-6ld = %7.4f  [%.4f, %.4f]\n", c.c_str(), label.c_str(), k, n,
                    static_cast<double>(k) / static_cast<double>(n), ci.lo, ci.hi);
      out << line;
    }
  }

  nlohmann::json& checks_json = res["checks"] = nlohmann::json::object();
  if (!t.checks.empty()) {
    out << "\nTheorem checks (every run; Clopper-Pearson " << g(100 * o.level)
        << "% intervals). violated: the check applies and fails; fails outside: not applicable (sampled data,\n"
           "an assumption broken) and the bound fails anyway; tightness = observed / bound:\n";
    std::snprintf(line, sizeof line, "%-12s %-20s %6s %6s %-24s %-24s %9s %9s %9s\n", "controller", "check", "n",
                  "apply", "violated", "fails outside", "tight p50", "p95", "max");
    out << line;
    for (const auto& c : t.info.controllers) {
      if (!t.checks.count(c)) continue;
      for (const auto& ci : checks::check_catalogue()) {
        auto it = t.checks.at(c).find(ci.name);
        if (it == t.checks.at(c).end()) continue;
        const auto& v = it->second;
        std::size_t applies = 0, viol = 0, outside_fail = 0, outside = 0;
        std::vector<double> tight;
        for (const auto& x : v) {
          if (x.verdict == 0 || x.verdict == 1) ++applies;
          if (x.verdict == 1) ++viol;
          if (x.verdict == 2 || x.verdict == 3) ++outside;
          if (x.verdict == 3) ++outside_fail;
          if (std::isfinite(x.tightness)) tight.push_back(x.tightness);
        }
        auto rate = [&](std::size_t k, std::size_t n) {
          if (n == 0) return std::string("—");
          const auto ci2 = stats::clopper_pearson(k, n, o.level);
          char b[64];
          std::snprintf(b, sizeof b, "%zu/%zu [%.3f, %.3f]", k, n, ci2.lo, ci2.hi);
          return std::string(b);
        };
        std::string q50 = "—", q95 = "—", qmax = "—";
        nlohmann::json& cj = checks_json[c][ci.name] = {
            {"n", v.size()}, {"applies", applies}, {"violated", viol}, {"outside", outside}, {"fails_outside", outside_fail},
            {"violated_ci", applies ? interval(stats::clopper_pearson(viol, applies, o.level)) : nlohmann::json()},
            {"fails_outside_ci", outside ? interval(stats::clopper_pearson(outside_fail, outside, o.level)) : nlohmann::json()},
            {"tightness", nullptr}};
        if (!tight.empty())
          cj["tightness"] = {{"p50", stats::quantile(tight, 0.5)}, {"p95", stats::quantile(tight, 0.95)},
                             {"max", *std::max_element(tight.begin(), tight.end())}};
        if (!tight.empty()) {
          q50 = g(stats::quantile(tight, 0.5));
          q95 = g(stats::quantile(tight, 0.95));
          qmax = g(*std::max_element(tight.begin(), tight.end()));
        }
        std::snprintf(line, sizeof line, "%-12s %-20s %6zu %6zu %-24s %-24s %9s %9s %9s\n", c.c_str(), ci.name, v.size(),
                      applies, rate(viol, applies).c_str(), rate(outside_fail, outside).c_str(), q50.c_str(), q95.c_str(),
                      qmax.c_str());
        out << line;
      }
    }
  }

  const auto& cs = t.info.controllers;
  // Compact: each SASMC against its SSMC counterpart (SASMC I vs SSMC I(i), SASMC II vs SSMC II: the
  // same law without adaptation); --full: every pair.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < cs.size(); ++a)
    for (std::size_t b = 0; b < cs.size(); ++b) {
      if (o.full ? b > a : is_counterpart(cs[a], cs[b])) pairs.emplace_back(a, b);
    }
  out << "\nPaired comparisons on common samples (" << (o.full ? "every pair" : "each SASMC against its SSMC counterpart")
      << "; win: smaller; Wilcoxon signed-rank, two-sided):\n";
  nlohmann::json& pairs_json = res["pairs"] = nlohmann::json::array();
  if (pairs.empty()) out << "(no pair" << (o.full ? "" : ": no SASMC with its SSMC counterpart in the store; --full for every pair") << ")\n";
  // Only costs are paired (metric_traits): an estimate of an adapted parameter is not better when
  // smaller, and a law without adaptation has none of its own.
  std::vector<std::string> not_paired;
  for (const auto& m : o.metrics)
    if (!metric_traits(m).smaller_is_better) not_paired.push_back(m);
  res["pairs_skipped"] = nlohmann::json::array();
  for (const auto& m : not_paired)
    res["pairs_skipped"].push_back({{"metric", m}, {"reason", "an estimate of an adapted parameter, not a cost (smaller is not better)"}});
  if (!pairs.empty() && !not_paired.empty()) {
    std::string names;
    for (const auto& m : not_paired) names += (names.empty() ? "" : ", ") + m;
    out << "(not paired: " << names << ": an estimate of an adapted parameter, not a cost; smaller is not better)\n";
  }
  for (const auto& [a, b] : pairs)
      for (const auto& m : o.metrics) {
        if (!metric_traits(m).smaller_is_better) continue;
        if (!t.values.count(cs[a]) || !t.values.count(cs[b])) continue;
        const auto& A = t.values.at(cs[a]);
        const auto& B = t.values.at(cs[b]);
        if (!A.count(m) || !B.count(m)) continue;
        std::vector<double> x, y;
        for (const auto& [i, v] : A.at(m))
          if (B.at(m).count(i)) { x.push_back(v); y.push_back(B.at(m).at(i)); }
        if (x.size() < 2) continue;
        const auto w = stats::win_rate(x, y, o.level);
        const auto wt = stats::wilcoxon_signed_rank(x, y);
        pairs_json.push_back({{"a", cs[a]},        {"b", cs[b]},          {"metric", m},
                              {"n", x.size()},     {"ties", w.ties},      {"win_rate", w.rate},
                              {"win_ci", interval(w.ci)}, {"median_ratio", stats::median_paired_ratio(x, y)},
                              {"p_value", wt.p_value}});
        std::snprintf(line, sizeof line,
                      "%-12s vs %-12s %-8s n=%-6zu ties %-5zu win %.3f [%.3f, %.3f]  median ratio %.4g  p=%.3g\n",
                      cs[a].c_str(), cs[b].c_str(), m.c_str(), x.size(), w.ties, w.rate, w.ci.lo, w.ci.hi,
                      stats::median_paired_ratio(x, y), wt.p_value);
        out << line;
      }

  nlohmann::json& sens = res["sensitivity"] = nlohmann::json::array();
  if (!t.info.parameters.empty()) {
    const std::size_t n_min = o.full ? 10 : 100;
    if (t.samples.size() < n_min) {
      out << "\nSensitivity: omitted below " << n_min << " samples (" << t.samples.size()
          << " here): a rank correlation of so few samples has an interval too wide to rank the parameters"
          << (o.full ? "" : "; --full prints it from 10 samples") << "\n";
    } else {
      out << "\nSensitivity (Spearman rank correlation with its " << g(100 * o.level)
          << "% interval, Fisher z with Fieller's variance 1.06/(n-3); first-order Sobol index by binning):\n";
      // Ranks computed once: each metric's per (controller, metric), each parameter's per subset of
      // samples (the same for every metric of a controller whose runs all ran to the end).
      for (const auto& c : cs) {
        if (!t.values.count(c)) continue;
        std::vector<std::uint32_t> cached_pos;
        std::vector<stats::Ranks> cached_rx(t.info.parameters.size());
        for (const auto& m : o.metrics) {
          if (!t.values.at(c).count(m)) continue;
          const auto& col = t.values.at(c).at(m);
          // The samples (positions in t.samples) of the column's values, and the values: a merge.
          std::vector<std::uint32_t> pos;  // < kMaxSweepSamples
          std::vector<double> y;
          pos.reserve(col.size());
          y.reserve(col.size());
          {
            std::size_t k = 0;
            const auto& idx = t.samples.index;
            for (std::size_t r = 0; r < col.runs().size(); ++r) {
              if (std::isnan(col.aligned()[r])) continue;
              while (k < idx.size() && idx[k] < col.runs()[r]) ++k;
              if (k < idx.size() && idx[k] == col.runs()[r]) {
                pos.push_back(static_cast<std::uint32_t>(k));
                y.push_back(col.aligned()[r]);
              }
            }
          }
          if (pos.size() < n_min) continue;
          const stats::Ranks ry = stats::rank(y, false);
          if (pos != cached_pos) {
            cached_pos = pos;
            for (auto& r : cached_rx) r = stats::Ranks{};
          }
          for (std::size_t p = 0; p < t.info.parameters.size(); ++p) {
            std::vector<double> x(pos.size());
            for (std::size_t k = 0; k < pos.size(); ++k) x[k] = t.samples.param[p][pos[k]];
            if (cached_rx[p].rank.empty()) cached_rx[p] = stats::rank(x);
            const stats::Ranks& rx = cached_rx[p];
            const double rho = stats::spearman_ranked(rx, ry);
            nlohmann::json sj = {{"controller", c}, {"metric", m}, {"parameter", t.info.parameters[p]}, {"n", x.size()},
                                 {"spearman", nullptr}, {"spearman_ci", nullptr}, {"S1", nullptr}};
            if (!std::isfinite(rho)) {  // a constant column (e.g. an estimate at its bound in every run)
              sens.push_back(std::move(sj));
              std::snprintf(line, sizeof line, "%-12s %-8s %-20s spearman n/a (a constant column)\n", c.c_str(), m.c_str(),
                            t.info.parameters[p].c_str());
              out << line;
              continue;
            }
            const auto ci = stats::spearman_interval(rho, x.size(), o.level);
            const double s1 = stats::sobol_first_order_ranked(x, rx, y);
            sj["spearman"] = rho;
            sj["spearman_ci"] = interval(ci);
            sj["S1"] = s1;
            sens.push_back(std::move(sj));
            std::snprintf(line, sizeof line, "%-12s %-8s %-20s spearman %+.3f [%+.3f, %+.3f]  S1 %.3f\n", c.c_str(), m.c_str(),
                          t.info.parameters[p].c_str(), rho, ci.lo, ci.hi, s1);
            out << line;
          }
        }
      }
    }
  }
  return 0;
}

}  // namespace

}  // namespace sasmc
