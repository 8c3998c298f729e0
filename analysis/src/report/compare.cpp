// `sasmc compare OLD.db NEW.db` (summary.hpp): status and chatter rates, the metrics'
// distributions, and --paired sample by sample; and what makes two stores the same sweep.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include "sasmc/analysis/report/chatter.hpp"
#include "sasmc/analysis/report/metric_traits.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/analysis/report/sweep_table.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

namespace {

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

// What makes two stores the same sweep: the hash of the sweep file and its base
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
  long common = 0;
  for (std::size_t kb = 0, ka = 0; kb < b.samples.size(); ++kb) {
    const long i = b.samples.index[kb];
    while (ka < a.samples.size() && a.samples.index[ka] < i) ++ka;
    if (ka == a.samples.size() || a.samples.index[ka] != i) continue;
    ++common;
    for (std::size_t j = 0; j < b.samples.param.size(); ++j) {
      const double vb = b.samples.param[j][kb], va = a.samples.param[j][ka];
      if (std::memcmp(&vb, &va, sizeof(double)) != 0)
        throw InputError(field, "sample " + std::to_string(i) + ": " + b.info.parameters[j] + " = " + format_value(vb) + " in " +
                                    new_db + ", " + format_value(va) + " in " + old_db,
                         "the same design points in both stores (one sweep file's design, another base scenario)");
    }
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
        const double old_v = x.value_of(i);
        if (std::isnan(old_v)) continue;
        const double den = std::max(std::abs(v), std::abs(old_v));
        rel.push_back(den == 0.0 ? 0.0 : std::abs(v - old_v) / den);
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
  // Another math path (RunInfo::math_path): the same sweep may differ in the last bits; said, not refused.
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
  // The table only when a status other than ok or a chatter count occurs (its rows are collected first).
  const ChatterThreshold chatter = chatter_threshold(a, std::nullopt);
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
    // One row: k of n runs in each store, one-sided Fisher exact test that the new rate is higher.
    auto rate_row = [&](const std::string& what, long k_old, long k_new) {
      const double p = stats::fisher_exact_greater(static_cast<std::size_t>(k_old), static_cast<std::size_t>(n_old),
                                                   static_cast<std::size_t>(k_new), static_cast<std::size_t>(n_new));
      const bool regression = p < o.alpha;
      regressions += regression;
      char ko[32], kn[32];
      std::snprintf(ko, sizeof ko, "%ld/%ld", k_old, n_old);
      std::snprintf(kn, sizeof kn, "%ld/%ld", k_new, n_new);
      std::snprintf(line, sizeof line, "%-12s %-14s %11s %11s %10.3g  %s\n", c.c_str(), what.c_str(), ko, kn, p,
                    regression ? "REGRESSION" : "same");
      rates << line;
    };
    for (const auto& st : statuses) rate_row(st, status_count(a, c, st), status_count(b, c, st));
    // Chatter (chatter.hpp), both stores at the old store's threshold: the same rule on both sides.
    {
      const double thr = chatter.per_controller.at(c);
      const long k_old = chatter_count(a, c, thr), k_new = chatter_count(b, c, thr);
      if (k_old > 0 || k_new > 0) rate_row("chatter > " + g(thr), k_old, k_new);
    }
    if (status_count(b, c, "ok") == 0) {
      ++regressions;
      rates << c << ": REGRESSION: no run with status ok in " << new_db << " (0/" << n_new << "; " << old_db << ": "
          << status_count(a, c, "ok") << "/" << n_old << ")\n";
    }
  }
  if (rates.tellp() > 0) {
    out << "status rates (one-sided Fisher exact test, alpha " << g(o.alpha) << "; regression: a rate that rises significantly)\n";
    out << "chatter: max_i L[du_i] > " << chatter.how << " of " << old_db << ", for both stores\n";
    std::snprintf(line, sizeof line, "%-12s %-14s %11s %11s %10s  %s\n", "controller", "status", "old", "new", "p", "verdict");
    out << line << rates.str();
  } else {
    out << "status rates: every run ok in both stores, none above the chatter threshold (" << chatter.how << " of " << old_db << ")\n";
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
      // A regression or an improvement only for a cost (metric_traits); an estimate just differs.
      const bool cost = metric_traits(m).smaller_is_better;
      const bool moved = r.p_value < o.alpha && std::abs(r.relative_shift) > o.threshold;
      const bool regression = cost && moved && r.relative_shift > 0.0;
      const bool improvement = cost && moved && r.relative_shift < 0.0;
      regressions += regression;
      std::snprintf(line, sizeof line, "%-12s %-8s %7zu %7zu %11.4g %11.4g %+8.1f%% %+8.3f %10.3g  %s\n", c.c_str(),
                    m.c_str(), x.size(), y.size(), stats::quantile(x, 0.5), stats::quantile(y, 0.5),
                    100 * r.relative_shift, r.cliffs_delta, r.p_value,
                    regression ? "REGRESSION" : improvement ? "improved" : moved ? "differs (not a cost)" : "same");
      out << line;
    }
  }
  if (o.paired) regressions += compare_paired(a, b, controllers, o, old_db, new_db, out);
  out << (regressions ? std::to_string(regressions) + " regression(s)\n" : std::string("no regression\n"));
  return regressions ? 1 : 0;
}

}  // namespace sasmc
