// The estimators' validation suite: failures of exactly known probability on the parameters alone
// (a sweep's own distributions and [[failure]] parameter conditions, through values_at and
// failure_performance; nothing simulated), each estimator run over many seeds. Per case and
// estimator: the share of 95 % intervals that contain the true p (a refused run counts as not
// covering), how often it refused and why, the median points used, the median relative error,
// the CoV over the seeds and the median CoV the estimator reported.
//
// Properties checked (exit 1 when one fails; the table is printed either way):
//   wrong intervals are rare   reported intervals that miss the true p: at most 10 % of the runs
//                              (at submission depth, 10 seeds: at most 2 of them)
//   coverage                   intervals containing p, refusals counted as misses: >= 90 % (at
//                              submission depth: >= 7 of 10) for every pair not listed as refused by
//                              design (one Gaussian on a union of two regions)
// Targets, printed as "TARGET MISSED" lines (exit 1 for them only with --targets, which the nightly
// depth passes: they are the estimators' goals, not yet all met, while the two properties above are
// what makes an interval trustworthy and must hold in every run):
//   budget                     median points <= 5,000 for p >= 1e-4, <= 12,000 below
//   CoV at 1e-4                the CoV over the seeds <= 0.3 (nightly depth only: 10 seeds do not measure it)
//
// Usage: sasmc_estimate_coverage [--seeds N] [--table FILE] [--case NAME] [--targets]; N defaults to 100 with
// SASMC_CI_DEPTH=nightly, else 10.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <boost/math/distributions/normal.hpp>
#include <tbb/parallel_for.h>

#include "sasmc/analysis/sweep/estimate.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"

namespace {

using sasmc::Distribution;
using sasmc::EstimateMethod;

struct Axis {
  Distribution d;
  double a, b;  // uniform, log_uniform: low, high; normal: mean, sd; truncated_normal: mean, sd (low, high below)
  double low = 0, high = 0;
};

double norm_sf(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }
double norm_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double z_of(double p) {  // the upper-tail quantile
  static const boost::math::normal_distribution<double> n01;
  return boost::math::quantile(boost::math::complement(n01, p));
}
// P(X > v) and the v with P(X > v) = p, for an axis.
double tail(const Axis& x, double v) {
  switch (x.d) {
    case Distribution::uniform: return (x.b - v) / (x.b - x.a);
    case Distribution::log_uniform: return (std::log(x.b) - std::log(v)) / (std::log(x.b) - std::log(x.a));
    case Distribution::normal: return norm_sf((v - x.a) / x.b);
    case Distribution::truncated_normal: {
      const double lo = norm_cdf((x.low - x.a) / x.b), hi = norm_cdf((x.high - x.a) / x.b);
      return (hi - norm_cdf((v - x.a) / x.b)) / (hi - lo);
    }
    default: return NAN;
  }
}
double above_for(const Axis& x, double p) {
  switch (x.d) {
    case Distribution::uniform: return x.b - p * (x.b - x.a);
    case Distribution::log_uniform: return std::exp(std::log(x.b) - p * (std::log(x.b) - std::log(x.a)));
    case Distribution::normal: return x.a + x.b * z_of(p);
    case Distribution::truncated_normal: {
      const double lo = norm_cdf((x.low - x.a) / x.b), hi = norm_cdf((x.high - x.a) / x.b);
      const double u = hi - p * (hi - lo);  // CDF value
      static const boost::math::normal_distribution<double> n01;
      return x.a + x.b * boost::math::quantile(n01, u);
    }
    default: return NAN;
  }
}

struct Case {
  std::string name, what;
  sasmc::Sweep sweep;
  double p = 0;
  bool union_of_regions = false;
};

Case make_case(const std::string& name, const std::string& what, const std::vector<Axis>& axes,
               const std::vector<std::pair<std::size_t, double>>& conds, bool all) {
  Case c;
  c.name = name;
  c.what = what;
  c.union_of_regions = !all && conds.size() > 1;
  auto& s = c.sweep;
  s.path = "case " + name;
  s.failure_all = all;
  for (std::size_t j = 0; j < axes.size(); ++j) {
    sasmc::SweepParameter p;
    p.name = "x" + std::to_string(j);
    p.distribution = axes[j].d;
    if (axes[j].d == Distribution::uniform || axes[j].d == Distribution::log_uniform) {
      p.low = axes[j].a;
      p.high = axes[j].b;
    } else {
      p.mean = axes[j].a;
      p.sd = axes[j].b;
      p.low = axes[j].low;
      p.high = axes[j].high;
    }
    s.parameters.push_back(p);
  }
  double q_all = 1.0, q_none = 1.0;
  for (const auto& [j, pj] : conds) {
    sasmc::Sweep::Failure f;
    f.kind = sasmc::Sweep::Failure::Kind::parameter;
    f.parameter = static_cast<int>(j);
    f.above = above_for(axes[j], pj);
    f.text = "x" + std::to_string(j) + " above " + std::to_string(f.above);
    s.failures.push_back(f);
    const double exact = tail(axes[j], f.above);  // of the threshold as stored
    q_all *= exact;
    q_none *= 1.0 - exact;
  }
  c.p = all ? q_all : 1.0 - q_none;
  return c;
}

std::vector<Axis> filler(std::size_t n) {  // axes the failure ignores, of every kind
  std::vector<Axis> v;
  for (std::size_t k = 0; k < n; ++k) switch (k % 4) {
      case 0: v.push_back({Distribution::normal, 1.0, 0.3}); break;
      case 1: v.push_back({Distribution::uniform, -2.0, 3.0}); break;
      case 2: v.push_back({Distribution::log_uniform, 0.01, 1.0}); break;
      default: v.push_back({Distribution::truncated_normal, 0.0, 1.0, -1.0, 2.0}); break;
    }
  return v;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const Axis N21{Distribution::normal, 2.0, 0.5}, U06{Distribution::uniform, 0.0, 6.0}, L{Distribution::log_uniform, 0.1, 10.0},
      T{Distribution::truncated_normal, 0.0, 2.0, -5.0, 10.0}, L3{Distribution::log_uniform, 1.0, 1000.0};
  out.push_back(make_case("tail_normal_1e-4", "one normal parameter's upper tail", {N21}, {{0, 1e-4}}, true));
  out.push_back(make_case("tail_uniform_1e-6", "one uniform parameter's upper tail", {U06}, {{0, 1e-6}}, true));
  out.push_back(make_case("tail_log_uniform_1e-3", "one log-uniform parameter's upper tail", {L}, {{0, 1e-3}}, true));
  out.push_back(make_case("union_1e-4", "either of two tails (normal, truncated normal), 5e-5 each: two regions",
                          {N21, T}, {{0, 5e-5}, {1, 5e-5}}, false));
  out.push_back(make_case("intersection_1e-5", "both of two tails (uniform 1e-2, log-uniform 1e-3)", {U06, L3}, {{0, 1e-2}, {1, 1e-3}}, true));
  {
    auto ax = filler(10);
    ax[3] = N21;
    ax[7] = U06;
    out.push_back(make_case("dim10_intersection_1e-4", "10 parameters, both of two tails (1e-2 each)", ax, {{3, 1e-2}, {7, 1e-2}}, true));
  }
  {
    auto ax = filler(10);
    ax[2] = N21;
    ax[5] = L;
    out.push_back(make_case("dim10_union_1e-4", "10 parameters, either of two tails (5e-5 each)", ax, {{2, 5e-5}, {5, 5e-5}}, false));
  }
  {
    auto ax = filler(50);
    ax[10] = N21;
    ax[40] = L3;
    out.push_back(make_case("dim50_intersection_1e-6", "50 parameters, both of two tails (1e-3 each)", ax, {{10, 1e-3}, {40, 1e-3}}, true));
  }
  return out;
}

struct Config {
  std::string name;
  sasmc::EstimateOptions o;
  bool checked = true;  // a rare-event estimator under the targets (Monte Carlo is the reference)
};

struct Run {
  std::string status;
  double p = 0, lo = 0, hi = 0, cov = 0;
  long points = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const char* depth = std::getenv("SASMC_CI_DEPTH");
  const bool nightly = depth && std::string(depth) == "nightly";
  bool strict_targets = nightly;
  int seeds = nightly ? 100 : 10;
  std::string table_file, only;
  long ss_n = 0, ce_n = 0;
  double ss_p = 0.1, ce_p = 0.1;
  int ss_r = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--table" && i + 1 < argc) table_file = argv[++i];
    else if (a == "--case" && i + 1 < argc) only = argv[++i];
    else if (a == "--targets") strict_targets = true;
    else if (a == "--subset" && i + 3 < argc) {  // exploring: N p_level replicates
      ss_n = std::atol(argv[i + 1]);
      ss_p = std::atof(argv[i + 2]);
      ss_r = std::atoi(argv[i + 3]);
      i += 3;
    } else if (a == "--ce" && i + 2 < argc) {  // exploring: N p_level
      ce_n = std::atol(argv[i + 1]);
      ce_p = std::atof(argv[i + 2]);
      i += 2;
    }
    else {
      std::cerr << "usage: sasmc_estimate_coverage [--seeds N] [--table FILE] [--case NAME]\n";
      return 2;
    }
  }
  std::vector<Config> configs;
  {
    Config c{"subset", {}, true};
    c.o.method = EstimateMethod::subset;
    c.o.level_size = ss_n;
    c.o.p_level = ss_p;
    c.o.replicates = ss_r;
    configs.push_back(c);
    c = Config{"cross_entropy", {}, true};
    c.o.method = EstimateMethod::cross_entropy;
    c.o.level_size = ce_n;
    c.o.p_level = ce_p;
    configs.push_back(c);
    c.name = "cross_entropy K=2";
    c.o.ce_components = 2;
    configs.push_back(c);
    c = Config{"monte_carlo 5000", {}, false};
    c.o.method = EstimateMethod::monte_carlo;
    c.o.budget = 5000;
    c.o.batch = 5000;
    configs.push_back(c);
  }
  for (auto& c : configs) c.o.quiet = true;
  std::ostringstream table;
  table << "| case | true p | estimator | coverage | refused | median points | median rel. error | CoV over seeds | median reported CoV |\n"
        << "|---|---:|---|---:|---|---:|---:|---:|---:|\n";
  std::vector<std::string> failures, missed_targets;
  for (const auto& cs : cases()) {
    if (!only.empty() && cs.name != only) continue;
    for (const auto& cf : configs) {
      if (cf.name == "cross_entropy K=2" && !cs.union_of_regions) continue;
      std::vector<Run> runs(static_cast<std::size_t>(seeds));
      tbb::parallel_for(0, seeds, [&](int k) {
        sasmc::Sweep s = cs.sweep;
        s.seed = 1000 + static_cast<std::uint64_t>(k);
        sasmc::RareEventProblem pr;
        pr.dim = sasmc::design_axes(s).size();
        pr.seed = s.seed;
        pr.union_conditions = s.failure_all ? 1 : s.failures.size();
        pr.eval = [&s](const std::vector<std::vector<double>>& u, int, const std::vector<double>&) {
          std::vector<double> y;
          for (const auto& x : u) y.push_back(sasmc::failure_performance(s, sasmc::values_at(s, x), {}));
          return y;
        };
        long points = 0;
        auto counted = pr.eval;
        pr.eval = [&points, counted](const std::vector<std::vector<double>>& u, int st, const std::vector<double>& w) {
          points += static_cast<long>(u.size());
          return counted(u, st, w);
        };
        std::ostringstream devnull;
        const auto r = sasmc::estimate_rare_event(pr, cf.o, devnull);
        runs[static_cast<std::size_t>(k)] = Run{r.status, r.p, r.lo, r.hi, r.cov, points};
      });
      int covered = 0, wrong = 0;
      std::map<std::string, int> refused;
      std::vector<double> pts, rel, est, covs;
      for (const auto& r : runs) {
        pts.push_back(static_cast<double>(r.points));
        if (r.status != "estimate") {
          ++refused[r.status];
          continue;
        }
        const bool in = r.lo <= cs.p && cs.p <= r.hi;
        covered += in;
        wrong += !in;
        rel.push_back(std::abs(r.p - cs.p) / cs.p);
        est.push_back(r.p);
        covs.push_back(r.cov);
      }
      double mean = 0, var = 0;
      for (double v : est) mean += v;
      mean /= static_cast<double>(std::max<std::size_t>(1, est.size()));
      for (double v : est) var += (v - cs.p) * (v - cs.p);
      const double cov_seeds = est.size() > 1 ? std::sqrt(var / static_cast<double>(est.size())) / cs.p : NAN;
      std::string ref;
      for (const auto& [st, n] : refused) ref += (ref.empty() ? "" : ", ") + std::to_string(n) + " " + st;
      if (ref.empty()) ref = "0";
      char line[512];
      std::snprintf(line, sizeof line, "| %s | %.3g | %s | %d/%d | %s | %.0f | %.2f | %.2f | %.2f |\n", cs.name.c_str(), cs.p,
                    cf.name.c_str(), covered, seeds, ref.c_str(), median(pts), median(rel), cov_seeds, median(covs));
      table << line;
      std::cout << line << std::flush;
      if (!cf.checked) continue;
      const std::string who = cs.name + " / " + cf.name + ": ";
      const bool by_design = cs.union_of_regions && cf.name == "cross_entropy";  // refused before any point
      const int max_wrong = nightly || seeds >= 50 ? seeds / 10 : 2;
      if (wrong > max_wrong) failures.push_back(who + std::to_string(wrong) + " reported intervals miss p (at most " + std::to_string(max_wrong) + ")");
      const int min_cov = seeds >= 50 ? (9 * seeds + 9) / 10 : (7 * seeds + 9) / 10;
      if (!by_design && covered < min_cov)
        failures.push_back(who + "coverage " + std::to_string(covered) + "/" + std::to_string(seeds) + " (at least " + std::to_string(min_cov) + ")");
      const double budget = cs.p >= 1e-4 * 0.99 ? 5000 : 12000;
      if (!by_design && median(pts) > budget)
        missed_targets.push_back(who + "median points " + std::to_string(median(pts)) + " (at most " + std::to_string(budget) + ")");
      if (seeds >= 50 && std::abs(cs.p / 1e-4 - 1.0) < 0.01 && !by_design && cov_seeds > 0.3)
        missed_targets.push_back(who + "CoV over seeds " + std::to_string(cov_seeds) + " at 1e-4 (at most 0.3)");
    }
  }
  if (!table_file.empty()) std::ofstream(table_file) << table.str();
  for (const auto& f : failures) std::cout << "FAILED: " << f << "\n";
  for (const auto& f : missed_targets) std::cout << "TARGET MISSED: " << f << "\n";
  std::cout << (failures.empty() ? "estimate coverage: the intervals hold" : "estimate coverage: PROPERTIES FAILED")
            << (missed_targets.empty() ? ", every target met\n" : ", targets missed (see above)\n");
  return !failures.empty() || (strict_targets && !missed_targets.empty()) ? 1 : 0;
}
