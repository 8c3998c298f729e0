#include "sasmc/analysis/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/by_parameter.hpp"
#include "sasmc/analysis/json_file.hpp"
#include "sasmc/analysis/reproduce.hpp"
#include "sasmc/analysis/stats.hpp"
#include "sasmc/analysis/store.hpp"
#include "sasmc/analysis/sweep_table.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc {
namespace {

void check_metrics(const SweepTable& t, const std::vector<std::string>& metrics, const std::string& db) {
  std::set<std::string> known;
  for (const auto& [c, mm] : t.values)
    for (const auto& [k, v] : mm) known.insert(k);
  for (const auto& m : metrics)
    if (!known.empty() && !known.count(m)) {
      std::string all;
      for (const auto& k : known) all += (all.empty() ? "" : ", ") + k;
      throw InputError("--metrics", "\"" + m + "\"", "a metric of " + db + ": " + all);
    }
}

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

struct ChatterThresholds {
  std::map<std::string, double> per_controller;
  std::string how;
};

// --chatter-threshold when given; else 5 x max_i L[du_i] of each controller's nominal run (the base
// scenario kept in the store, run unchanged); else (a store without its base) 1 N*m, said so.
ChatterThresholds chatter_thresholds(const SweepTable& t, const SummaryOptions& o) {
  ChatterThresholds r;
  if (o.chatter_given) {
    r.how = g(o.chatter_threshold) + " N*m (--chatter-threshold)";
    for (const auto& c : t.info.controllers) r.per_controller[c] = o.chatter_threshold;
    return r;
  }
  try {
    if (t.info.base_text.empty()) throw InputError("base scenario", "(not in the store)", "a store written by this sasmc");
    for (const FlatRun& run : run_flat(parse_scenario(t.info.base_text, t.info.base_path), t.info.controllers)) {
      double ldu = -1.0;
      for (const auto& [k, v] : run.indices)
        if (k.rfind("Ldu[", 0) == 0) ldu = std::max(ldu, v);
      if (run.status == RunStatus::ok && std::isfinite(ldu) && ldu > 0.0) r.per_controller[run.name] = 5.0 * ldu;
    }
    r.how = "5 x the nominal run's (the base scenario, per controller)";
  } catch (const std::exception& e) {
    r.per_controller.clear();
    r.how = g(o.chatter_threshold > 0 ? o.chatter_threshold : 1.0) + " N*m (no nominal run: " + e.what() + ")";
  }
  for (const auto& c : t.info.controllers)
    if (!r.per_controller.count(c)) r.per_controller[c] = o.chatter_threshold > 0 ? o.chatter_threshold : 1.0;
  return r;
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
    throw InputError("--chatter-threshold", format_value(given.chatter_threshold), "a threshold > 0 [N*m] (default: 5 x the nominal run's)");
  const SweepTable t = load_sweep_table(db);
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
                  {"bootstrap", o.bootstrap}};

  if (!o.by.empty()) {
    const ParameterGroups gr = group_by(t, o.by, o.bins);
    out << "\nBy " << o.by << " (" << gr.labels.size() << (gr.binned ? " bins of equal counts" : " values")
        << "; runs that ran to the end; median with its " << g(100 * o.level) << "% bootstrap interval; diverged: "
        << "Clopper-Pearson):\n";
    std::snprintf(line, sizeof line, "%-12s %-20s %-22s %6s %11s %25s %22s\n", "controller", "metric [unit]", o.by.c_str(), "n",
                  "median", "interval", "diverged");
    out << line;
    const auto per_group = runs_per_group(db, gr);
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
            const auto s = stats::summarize(v, o.level, o.bootstrap, t.info.seed);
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
    std::snprintf(line, sizeof line, "%-12s %-14s %6s %10s %10s %10s %10s %10s %10s %10s  %s\n", "controller", "metric", "n",
                  "mean", "sd", "p5", "p50", "p95", "p99", "max", "median CI");
  } else {
    out << "\nPer controller and metric (runs that ran to the end: ok and failed_limit; median with its "
        << g(100 * o.level) << "% bootstrap interval):\n";
    std::snprintf(line, sizeof line, "%-12s %-20s %6s %11s %25s %11s %11s\n", "controller", "metric [unit]", "n", "median",
                  "interval", "p95", "max");
  }
  out << line;
  nlohmann::json& metrics = res["metrics"] = nlohmann::json::object();
  for (const auto& c : t.info.controllers) {
    auto it = t.values.find(c);
    if (it == t.values.end()) {
      out << c << ": no run ran to the end\n";
      continue;
    }
    for (const auto& m : o.metrics) {
      auto jt = it->second.find(m);
      if (jt == it->second.end() || jt->second.empty()) continue;
      const auto s = stats::summarize(column(jt->second), o.level, o.bootstrap, t.info.seed);
      const std::string label = m + " [" + metric_unit(m) + "]";
      metrics[c][m] = {{"unit", metric_unit(m)}, {"n", s.n},     {"mean", s.mean}, {"sd", s.sd},
                       {"p5", s.p5},             {"p50", s.p50}, {"p95", s.p95},   {"p99", s.p99},
                       {"max", s.max},           {"median_ci", interval(s.median_ci)}};
      if (o.full)
        std::snprintf(line, sizeof line, "%-12s %-14s %6zu %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g %10.4g  [%.4g, %.4g]\n",
                      c.c_str(), label.c_str(), s.n, s.mean, s.sd, s.p5, s.p50, s.p95, s.p99, s.max, s.median_ci.lo,
                      s.median_ci.hi);
      else {
        char ci[64];
        std::snprintf(ci, sizeof ci, "[%.4g, %.4g]", s.median_ci.lo, s.median_ci.hi);
        std::snprintf(line, sizeof line, "%-12s %-20s %6zu %11.4g %25s %11.4g %11.4g\n", c.c_str(), label.c_str(), s.n,
                      s.p50, ci, s.p95, s.max);
      }
      out << line;
    }
  }

  // Chatter: max_i L[du_i] above a threshold; by default 5 x the nominal run's (the base scenario,
  // per controller), since a fixed 1 N*m calls every run of a realistic plant chattering.
  const auto thresholds = chatter_thresholds(t, o);
  out << "\nRates (Clopper-Pearson " << g(100 * o.level) << "% intervals; chatter: max_i L[du_i] > " << thresholds.how
      << "):\n";
  nlohmann::json& rates = res["rates"] = nlohmann::json::object();
  res["chatter_threshold"] = thresholds.how;
  for (const auto& c : t.info.controllers) {
    const long n = t.runs.count(c) ? t.runs.at(c) : 0;
    if (n == 0) continue;
    auto count = [&](const char* st) { return status_count(t, c, st); };
    const double thr = thresholds.per_controller.count(c) ? thresholds.per_controller.at(c) : o.chatter_threshold;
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
  for (const auto& [a, b] : pairs)
      for (const auto& m : o.metrics) {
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
      for (const auto& c : cs) {
        if (!t.values.count(c)) continue;
        for (const auto& m : o.metrics) {
          if (!t.values.at(c).count(m)) continue;
          const auto& col = t.values.at(c).at(m);
          for (std::size_t p = 0; p < t.info.parameters.size(); ++p) {
            std::vector<double> x, y;
            for (const auto& s : t.samples)
              if (col.count(s.index)) { x.push_back(s.params[p]); y.push_back(col.at(s.index)); }
            if (x.size() < n_min) continue;
            const double rho = stats::spearman(x, y);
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
            const double s1 = stats::sobol_first_order(x, y);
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

// What makes two stores the same sweep (issue 15, item 2): the hash of the sweep file and its base
// scenario, the seed, the sample count and the varied parameters. One line per difference.
std::vector<std::string> sweep_differences(const RunInfo& a, const RunInfo& b) {
  std::vector<std::string> d;
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return "[" + s + "]";
  };
  if (a.sweep_hash != b.sweep_hash) d.push_back("sweep hash (sweep file and base scenario): " + a.sweep_hash + " vs " + b.sweep_hash);
  if (a.base_hash != b.base_hash)
    d.push_back("base scenario " + (a.base_path.empty() ? std::string("(not recorded)") : a.base_path) + " hash " +
                (a.base_hash.empty() ? std::string("(not recorded)") : a.base_hash) + " vs " +
                (b.base_path.empty() ? std::string("(not recorded)") : b.base_path) + " hash " +
                (b.base_hash.empty() ? std::string("(not recorded)") : b.base_hash));
  if (a.seed != b.seed) d.push_back("seed: " + std::to_string(a.seed) + " vs " + std::to_string(b.seed));
  if (a.n_samples != b.n_samples) d.push_back("samples: " + std::to_string(a.n_samples) + " vs " + std::to_string(b.n_samples));
  if (a.parameters != b.parameters) d.push_back("parameters: " + join(a.parameters) + " vs " + join(b.parameters));
  return d;
}

namespace {

std::string join_names(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// The indices of a run, in the store's order (flatten, reproduce.hpp).
const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : flatten(ScaraIndices::nan())) n.push_back(k);
    return n;
  }();
  return names;
}

// compare --paired: every index sample by sample (CompareOptions::paired). Returns the number of
// indices that moved.
int compare_paired(const SweepTable& a, const SweepTable& b, const std::vector<std::string>& controllers,
                   const CompareOptions& o, const std::string& old_db, const std::string& new_db, std::ostream& out) {
  const std::string field = "compare --paired " + old_db + " " + new_db;
  require_positive("--paired-max", o.paired_max);
  // The same design points: pairing needs sample i to be the same plant in both stores.
  if (a.info.parameters != b.info.parameters)
    throw InputError(field, "parameters [" + join_names(a.info.parameters) + "] and [" + join_names(b.info.parameters) + "]",
                     "stores of the same design: the same parameters, seed and samples");
  std::map<long, const SampleRow*> old_samples;
  for (const auto& r : a.samples) old_samples[r.index] = &r;
  long common = 0;
  for (const auto& r : b.samples) {
    const auto it = old_samples.find(r.index);
    if (it == old_samples.end()) continue;
    ++common;
    for (std::size_t j = 0; j < r.params.size(); ++j)
      if (std::memcmp(&r.params[j], &it->second->params[j], sizeof(double)) != 0)
        throw InputError(field, "sample " + std::to_string(r.index) + ": " + b.info.parameters[j] + " = " + format_value(r.params[j]) +
                                    " in " + new_db + ", " + format_value(it->second->params[j]) + " in " + old_db,
                         "the same design points in both stores (one sweep file's design, another base scenario)");
  }
  if (common == 0) throw InputError(field, "no sample in both stores", "stores that share samples");
  for (const auto& m : o.by_distribution)
    if (std::find(metric_names().begin(), metric_names().end(), m) == metric_names().end())
      throw InputError("--by-distribution", "\"" + m + "\"", "index names of the store (" + join_names(metric_names()) + ")");
  char line[256];
  out << "paired by sample (--paired, " << common << " samples in both; the median over the samples ok in both of "
         "|new - old| / max(|new|, |old|), limit " << g(o.paired_max) << ")\n";
  if (!o.by_distribution.empty())
    out << "compared by distribution instead (--by-distribution: a count of the quantised sensor or DAC that flips moves "
           "them per sample; Mann-Whitney two-sided, alpha " << g(o.alpha) << "): " << join_names(o.by_distribution) << "\n";
  std::snprintf(line, sizeof line, "%-12s %-13s %7s %11s %11s  %s\n", "controller", "metric", "pairs", "median_rel", "p90_rel", "verdict");
  out << line;
  int moved = 0;
  double worst = 0.0;
  std::string worst_at;
  for (const auto& c : controllers) {
    if (!a.values.count(c) || !b.values.count(c)) continue;
    for (const auto& m : metric_names()) {
      if (!a.values.at(c).count(m) || !b.values.at(c).count(m)) continue;
      const auto& x = a.values.at(c).at(m);
      const auto& y = b.values.at(c).at(m);
      std::vector<double> rel;
      for (const auto& [i, v] : y) {
        const auto it = x.find(i);
        if (it == x.end()) continue;
        const double den = std::max(std::abs(v), std::abs(it->second));
        rel.push_back(den == 0.0 ? 0.0 : std::abs(v - it->second) / den);
      }
      if (rel.empty()) continue;
      const double med = stats::quantile(rel, 0.5), p90 = stats::quantile(rel, 0.9);
      const bool by_dist = std::find(o.by_distribution.begin(), o.by_distribution.end(), m) != o.by_distribution.end();
      std::string verdict;
      if (by_dist) {
        const auto r = stats::mann_whitney(column(x), column(y));
        const bool different = r.p_value < o.alpha;
        moved += different;
        char v[96];
        std::snprintf(v, sizeof v, "by distribution: p = %.3g, %s", r.p_value, different ? "DIFFERENT" : "same");
        verdict = v;
      } else {
        const bool above = !(med <= o.paired_max);
        moved += above;
        verdict = above ? "MOVED" : "ok";
        if (med > worst) { worst = med; worst_at = c + " " + m; }
      }
      std::snprintf(line, sizeof line, "%-12s %-13s %7zu %11.3g %11.3g  %s\n", c.c_str(), m.c_str(), rel.size(), med, p90,
                    verdict.c_str());
      out << line;
    }
  }
  out << "paired: worst median " << g(worst) << (worst_at.empty() ? std::string() : " (" + worst_at + ")") << " of the per-sample indices; "
      << moved << " moved\n";
  return moved;
}

}  // namespace

int compare_command(const std::string& old_db, const std::string& new_db, const CompareOptions& o, std::ostream& out) {
  if (!(o.alpha > 0.0 && o.alpha <= 0.5)) throw InputError("--alpha", format_value(o.alpha), "a significance level in (0, 0.5]");
  require_nonnegative("--threshold", o.threshold);
  const SweepTable a = load_sweep_table(old_db), b = load_sweep_table(new_db);
  check_metrics(a, o.metrics, old_db);
  check_metrics(b, o.metrics, new_db);
  char line[512];
  out << "sasmc compare " << old_db << " -> " << new_db << "\n";

  // The same sweep, or said so first.
  const auto diffs = sweep_differences(a.info, b.info);
  if (!diffs.empty()) {
    std::string all;
    for (const auto& d : diffs) all += "\n  " + d;
    if (!o.allow_different_sweeps)
      throw InputError("compare " + old_db + " " + new_db, "stores of different sweeps:" + all,
                       "two runs of one sweep (or --allow-different-sweeps to compare them anyway)");
    out << "different sweeps (--allow-different-sweeps):" << all << "\n";
  }
  // Another math path (issue 16): the same sweep may differ in the last bits; said, not refused.
  if (a.info.math_path != b.info.math_path)
    out << "note: the stores differ in the math path, so their rows may differ in the last bits:\n  " << old_db << ": "
        << (a.info.math_path.empty() ? "(not recorded)" : a.info.math_path) << "\n  " << new_db << ": "
        << (b.info.math_path.empty() ? "(not recorded)" : b.info.math_path) << "\n";
  // Every controller in both stores.
  std::vector<std::string> controllers, missing;
  for (const auto& c : b.info.controllers) {
    if (std::find(a.info.controllers.begin(), a.info.controllers.end(), c) != a.info.controllers.end())
      controllers.push_back(c);
    else
      missing.push_back(c + " (not in " + old_db + ")");
  }
  for (const auto& c : a.info.controllers)
    if (std::find(b.info.controllers.begin(), b.info.controllers.end(), c) == b.info.controllers.end())
      missing.push_back(c + " (not in " + new_db + ")");
  if (!missing.empty()) {
    std::string all;
    for (const auto& m : missing) all += (all.empty() ? "" : ", ") + m;
    if (!o.allow_missing)
      throw InputError("compare " + old_db + " " + new_db, "controllers not in both stores: " + all,
                       "the same controllers in both (or --allow-missing to compare the common ones)");
    out << "not compared (--allow-missing): " << all << "\n";
  }
  if (controllers.empty()) throw InputError("compare " + old_db + " " + new_db, "no controller in both stores", "a common controller");

  int regressions = 0;
  // 1. Status rates: every status other than ok (diverged, step_budget, failed, inadmissible,
  // failed_limit), one-sided Fisher exact test that the new rate is higher; no ok run left in the
  // new store is a regression by itself.
  // The table only when a status other than ok occurs (its rows are collected first).
  std::ostringstream rates;
  auto count_of = [](const SweepTable& t, const std::string& c) {
    auto it = t.runs.find(c);
    return it == t.runs.end() ? 0L : it->second;
  };
  for (const auto& c : controllers) {
    const long n_old = count_of(a, c), n_new = count_of(b, c);
    if (n_old == 0 || n_new == 0) {
      rates << c << ": no runs in " << (n_old == 0 ? old_db : new_db) << "\n";
      continue;
    }
    std::set<std::string> statuses;
    for (const auto* t : {&a, &b})
      if (t->status.count(c))
        for (const auto& [st, k] : t->status.at(c))
          if (st != "ok") statuses.insert(st);
    for (const auto& st : statuses) {
      const long k_old = status_count(a, c, st), k_new = status_count(b, c, st);
      const double p = stats::fisher_exact_greater(static_cast<std::size_t>(k_old), static_cast<std::size_t>(n_old),
                                                   static_cast<std::size_t>(k_new), static_cast<std::size_t>(n_new));
      const bool regression = p < o.alpha;
      regressions += regression;
      char ko[32], kn[32];
      std::snprintf(ko, sizeof ko, "%ld/%ld", k_old, n_old);
      std::snprintf(kn, sizeof kn, "%ld/%ld", k_new, n_new);
      std::snprintf(line, sizeof line, "%-12s %-14s %11s %11s %10.3g  %s\n", c.c_str(), st.c_str(), ko, kn, p,
                    regression ? "REGRESSION" : "same");
      rates << line;
    }
    if (status_count(b, c, "ok") == 0) {
      ++regressions;
      rates << c << ": REGRESSION: no run with status ok in " << new_db << " (0/" << n_new << "; " << old_db << ": "
          << status_count(a, c, "ok") << "/" << n_old << ")\n";
    }
  }
  if (rates.tellp() > 0) {
    out << "status rates (one-sided Fisher exact test, alpha " << g(o.alpha) << "; regression: a rate that rises significantly)\n";
    std::snprintf(line, sizeof line, "%-12s %-14s %11s %11s %10s  %s\n", "controller", "status", "old", "new", "p", "verdict");
    out << line << rates.str();
  } else {
    out << "status rates: every run ok in both stores\n";
  }
  // 2. The metrics of the runs that ran to the end (ok, failed_limit).
  out << "metrics of the runs that ran to the end (ok, failed_limit; Mann-Whitney two-sided, alpha " << g(o.alpha) << "; regression: median up by > "
      << g(100 * o.threshold) << "% and significant)\n";
  std::snprintf(line, sizeof line, "%-12s %-8s %7s %7s %11s %11s %9s %8s %10s  %s\n", "controller", "metric", "n_old",
                "n_new", "med_old", "med_new", "shift", "delta", "p", "verdict");
  out << line;
  for (const auto& c : controllers) {
    if (!a.values.count(c) || !b.values.count(c)) {
      out << c << ": fewer than 2 ok runs in " << (!a.values.count(c) ? old_db : new_db) << ", metrics not compared\n";
      continue;
    }
    for (const auto& m : o.metrics) {
      if (!a.values.at(c).count(m) || !b.values.at(c).count(m)) continue;
      const auto x = column(a.values.at(c).at(m)), y = column(b.values.at(c).at(m));
      if (x.size() < 2 || y.size() < 2) {
        out << c << " " << m << ": fewer than 2 ok runs (" << x.size() << " old, " << y.size() << " new), not compared\n";
        continue;
      }
      const auto r = stats::mann_whitney(x, y);
      const bool regression = r.p_value < o.alpha && r.relative_shift > o.threshold;
      const bool improvement = r.p_value < o.alpha && r.relative_shift < -o.threshold;
      regressions += regression;
      std::snprintf(line, sizeof line, "%-12s %-8s %7zu %7zu %11.4g %11.4g %+8.1f%% %+8.3f %10.3g  %s\n", c.c_str(),
                    m.c_str(), x.size(), y.size(), stats::quantile(x, 0.5), stats::quantile(y, 0.5),
                    100 * r.relative_shift, r.cliffs_delta, r.p_value,
                    regression ? "REGRESSION" : improvement ? "improved" : "same");
      out << line;
    }
  }
  if (o.paired) regressions += compare_paired(a, b, controllers, o, old_db, new_db, out);
  out << (regressions ? std::to_string(regressions) + " regression(s)\n" : std::string("no regression\n"));
  return regressions ? 1 : 0;
}

}  // namespace sasmc
