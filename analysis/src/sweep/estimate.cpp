// sasmc estimate (estimate.hpp): the options' checks, plain Monte Carlo with sequential stopping,
// the sweep's points through a results store, the estimate's record and the command. Subset
// simulation is in estimate_subset.cpp, cross-entropy in estimate_ce.cpp.
#include "short_number.hpp"
#include "estimate_internal.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <ostream>
#include <sstream>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc {
namespace est {

double Phi(double z) { return std::clamp(0.5 * std::erfc(-z / std::sqrt(2.0)), kUMin, kUMax); }
double Phi_inv(double u) {
  static const boost::math::normal_distribution<double> n01(0.0, 1.0);
  return boost::math::quantile(n01, std::clamp(u, kUMin, kUMax));
}
double zq(double confidence) {
  static const boost::math::normal_distribution<double> n01(0.0, 1.0);
  return boost::math::quantile(n01, 0.5 + 0.5 * confidence);
}
double tq(double confidence, double df) {
  const boost::math::students_t_distribution<double> t(df);
  return boost::math::quantile(t, 0.5 + 0.5 * confidence);
}
std::vector<double> to_unit(const std::vector<double>& z) {
  std::vector<double> u;
  u.reserve(z.size());
  for (double x : z) u.push_back(Phi(x));
  return u;
}

}  // namespace est
namespace {

const char* method_name(EstimateMethod m) {
  switch (m) {
    case EstimateMethod::monte_carlo: return "monte_carlo";
    case EstimateMethod::subset: return "subset";
    case EstimateMethod::cross_entropy: return "cross_entropy";
  }
  return "?";
}

// The points of one estimate, as samples 0, 1, 2, ... of the store, in the order the estimator asks
// for them. On --resume a point already in the store is read (its parameters must have the same
// bits: the same estimator on the same sweep asks for the same points); the others are run.
class Points {
 public:
  Points(const Sweep& s, const EstimateOptions& o, ResultStore& store) : s_(s), o_(o), store_(store) {
    params_only_ = failure_on_parameters_only(s);
    if (!o.resume) return;
    const auto rows = store.results();
    for (const auto& sr : store.samples()) stored_[sr.index].values = sr.params;
    for (const auto& r : rows) stored_[r.sample].rows.push_back(r);
  }

  // y of the points given in the unit cube of the design axes; stage and weight are recorded.
  std::vector<double> eval(const std::vector<std::vector<double>>& u, int stage, const std::vector<double>& weights) {
    std::vector<double> y(u.size());
    std::vector<long> ids(u.size());
    std::vector<std::vector<double>> values(u.size());
    std::vector<std::size_t> todo;
    for (std::size_t k = 0; k < u.size(); ++k) {
      ids[k] = next_++;
      values[k] = values_at(s_, u[k]);
      if (const auto it = stored_.find(ids[k]); it != stored_.end()) {
        const auto& v = it->second.values;
        bool same = v.size() == values[k].size();
        for (std::size_t j = 0; same && j < v.size(); ++j) same = std::memcmp(&v[j], &values[k][j], sizeof(double)) == 0;
        if (!same)
          throw InputError("--resume " + o_.db_path, "point " + std::to_string(ids[k]) + " with other parameter values",
                           "the store of this estimate (same sweep file, method and options)");
        y[k] = failure_performance(s_, values[k], it->second.rows);
      } else {
        todo.push_back(k);
      }
    }
    std::vector<SampleRow> samples;
    std::vector<ResultRow> results;
    std::vector<ResultStore::EstimatePoint> points;
    if (!todo.empty()) {
      std::vector<long> run_ids;
      std::vector<std::vector<double>> run_values;
      for (std::size_t k : todo) {
        run_ids.push_back(ids[k]);
        run_values.push_back(values[k]);
      }
      std::vector<std::vector<ResultRow>> rows(todo.size());
      if (!params_only_) rows = run_points(s_, run_ids, run_values, o_.lanes);
      for (std::size_t m = 0; m < todo.size(); ++m) {
        const std::size_t k = todo[m];
        y[k] = failure_performance(s_, values[k], rows[m]);
        samples.push_back(SampleRow{ids[k], values[k]});
        for (auto& r : rows[m]) results.push_back(std::move(r));
        points.push_back({ids[k], stage, weights[k], y[k]});
      }
      store_.write_batch(samples, results, points);
      simulations_ += params_only_ ? 0 : static_cast<long>(todo.size());
    }
    if (params_only_ == false) resumed_simulations_ += static_cast<long>(u.size() - todo.size());
    return y;
  }
  long points() const { return next_; }
  long simulations() const { return simulations_ + resumed_simulations_; }
  bool params_only() const { return params_only_; }

 private:
  struct Stored {
    std::vector<double> values;
    std::vector<ResultRow> rows;
  };
  const Sweep& s_;
  const EstimateOptions& o_;
  ResultStore& store_;
  std::map<long, Stored> stored_;
  long next_ = 0, simulations_ = 0, resumed_simulations_ = 0;
  bool params_only_ = false;
};

EstimateResult monte_carlo(const RareEventProblem& pr, const EstimateOptions& o, long n_max, std::ostream& progress) {
  EstimateResult r;
  r.method = "monte_carlo";
  long n = 0, k = 0;
  const double A = o.sprt ? std::log((1.0 - o.beta) / o.alpha) : 0.0, B = o.sprt ? std::log(o.beta / (1.0 - o.alpha)) : 0.0;
  r.stop = "the budget of " + std::to_string(n_max) + " points ended";
  if (o.sprt) r.decision = "undecided";
  while (n < n_max) {
    const long b = std::min(o.batch, n_max - n);
    std::vector<std::vector<double>> u;
    for (long i = n; i < n + b; ++i) u.push_back(pr.random_point(i));
    const auto y = pr.eval(u, 0, std::vector<double>(u.size(), 1.0));
    n += b;
    k += std::count_if(y.begin(), y.end(), [](double v) { return v >= 1.0; });
    const auto ci = stats::clopper_pearson(static_cast<std::size_t>(k), static_cast<std::size_t>(n), o.confidence);
    const double ph = static_cast<double>(k) / static_cast<double>(n);
    if (!o.quiet)
      progress << "estimate: " << n << " points, " << k << " failed, p = " << ph << " [" << ci.lo << ", " << ci.hi << "]\n";
    if (o.rel_precision > 0 && k > 0 && 0.5 * (ci.hi - ci.lo) <= o.rel_precision * ph) {
      r.stop = "the interval's half-width is below " + short_value(o.rel_precision) + " of the estimate";
      break;
    }
    if (o.sprt) {
      const double llr = static_cast<double>(k) * std::log(o.p1 / o.p0) +
                         static_cast<double>(n - k) * std::log((1.0 - o.p1) / (1.0 - o.p0));
      if (llr >= A || llr <= B) {
        r.decision = llr >= A ? "p >= p1" : "p <= p0";
        r.stop = "the sequential probability ratio test decided " + r.decision;
        break;
      }
    }
  }
  const auto ci = stats::clopper_pearson(static_cast<std::size_t>(k), static_cast<std::size_t>(n), o.confidence);
  r.p = n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
  r.lo = ci.lo;
  r.hi = ci.hi;
  r.cov = k > 0 ? std::sqrt((1.0 - r.p) / (static_cast<double>(n) * r.p)) : std::numeric_limits<double>::infinity();
  r.failures = k;
  return r;
}

std::string options_text(const Sweep& s, const EstimateOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << method_name(o.method) << " budget " << (o.budget > 0 ? o.budget : s.samples) << " rel " << o.rel_precision << " sprt "
     << o.sprt << " " << o.p0 << " " << o.p1 << " " << o.alpha << " " << o.beta << " batch " << o.batch << " N "
     << o.resolved_level_size() << " p_level " << o.p_level << " max_levels " << o.max_levels;
  if (o.method == EstimateMethod::subset) os << " replicates " << o.resolved_replicates() << " acceptance " << o.target_acceptance;
  if (o.method == EstimateMethod::cross_entropy)
    os << " components " << o.resolved_components() << " defensive " << o.resolved_defensive() << " min_ess " << o.ce_min_ess
       << " max_share " << o.ce_max_share;
  return os.str();
}

// A failure condition no varied parameter can move: on a parameter the sweep does not vary.
void refuse_flat_by_construction(const Sweep& s) {
  for (std::size_t k = 0; k < s.failures.size(); ++k) {
    const auto& f = s.failures[k];
    if (f.kind != Sweep::Failure::Kind::parameter) continue;
    const auto& p = s.parameters[static_cast<std::size_t>(f.parameter)];
    if (p.distribution == Distribution::fixed && p.tied_to < 0)
      throw InputError(s.path + ":" + std::to_string(f.line) + ": failure[" + std::to_string(k) + "].parameter",
                       "\"" + p.name + "\" (fixed at " + short_value(p.value) + ")",
                       "a parameter the sweep varies: no sample can move this condition (" + f.text +
                           "), so the failure is flat by construction");
  }
}

}  // namespace

EstimateMethod parse_estimate_method(const std::string& field, const std::string& text) {
  if (text == "monte_carlo" || text == "mc") return EstimateMethod::monte_carlo;
  if (text == "subset") return EstimateMethod::subset;
  if (text == "cross_entropy" || text == "ce") return EstimateMethod::cross_entropy;
  throw InputError(field, "\"" + text + "\"", "monte_carlo (mc), subset or cross_entropy (ce)");
}

void parse_sprt(const std::string& text, EstimateOptions& o) {
  const std::string expected = "p0,p1,alpha,beta with 0 < p0 < p1 < 1 and 0 < alpha, beta < 0.5";
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      v.push_back(std::stod(item, &pos));
      if (pos != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--sprt", "\"" + text + "\"", expected);
    }
  }
  if (v.size() != 4 || !(v[0] > 0 && v[0] < v[1] && v[1] < 1 && v[2] > 0 && v[2] < 0.5 && v[3] > 0 && v[3] < 0.5))
    throw InputError("--sprt", "\"" + text + "\"", expected);
  o.sprt = true;
  o.p0 = v[0];
  o.p1 = v[1];
  o.alpha = v[2];
  o.beta = v[3];
}

void check_estimate_options(const EstimateOptions& o) {
  if (o.threads < 0) throw InputError("--threads", std::to_string(o.threads), "an integer >= 0 (0: all cores)");
  if (o.budget < 0) throw InputError("--budget", std::to_string(o.budget), "an integer >= 0 (0: the sweep's samples)");
  if (o.batch < 1) throw InputError("--batch", std::to_string(o.batch), "an integer >= 1");
  if (o.level_size != 0 && o.level_size < 10) throw InputError("--level-size", std::to_string(o.level_size), "an integer >= 10");
  if (!(o.p_level > 0 && o.p_level < 0.5)) throw InputError("--p-level", format_value(o.p_level), "a probability in (0, 0.5)");
  if (o.max_levels < 1 || o.max_levels > 100) throw InputError("--max-levels", std::to_string(o.max_levels), "an integer in [1, 100]");
  if (!(o.rel_precision >= 0 && o.rel_precision < 1)) throw InputError("--rel-precision", format_value(o.rel_precision), "a number in [0, 1)");
  if (o.method == EstimateMethod::subset) {
    const long N = o.resolved_level_size(), Nc = std::lround(o.p_level * static_cast<double>(N));
    if (Nc < 2 || N % Nc != 0 || std::abs(static_cast<double>(Nc) - o.p_level * static_cast<double>(N)) > 1e-9)
      throw InputError("--level-size", std::to_string(N), "a number of points per level that p_level = " + short_value(o.p_level) +
                                                              " divides into whole chains, at least 2 (e.g. 300 at 0.1)");
  }
  if (o.replicates != 0 && (o.method != EstimateMethod::subset || o.replicates < 2 || o.replicates > 1000))
    throw InputError("--replicates", std::to_string(o.replicates),
                     o.method != EstimateMethod::subset ? "only with --method subset" : "an integer in [2, 1000] (their spread is the interval)");
  if (!(o.target_acceptance > 0.05 && o.target_acceptance < 0.95))
    throw InputError("target_acceptance", format_value(o.target_acceptance), "a rate in (0.05, 0.95)");
  if (o.ce_components != 0 && (o.method != EstimateMethod::cross_entropy || o.ce_components < 1 || o.ce_components > 20))
    throw InputError("--ce-components", std::to_string(o.ce_components),
                     o.method != EstimateMethod::cross_entropy ? "only with --method cross_entropy" : "an integer in [1, 20]");
  if (o.ce_defensive != 0 && (o.method != EstimateMethod::cross_entropy || !(o.ce_defensive > 0 && o.ce_defensive < 1)))
    throw InputError("--ce-defensive", format_value(o.ce_defensive),
                     o.method != EstimateMethod::cross_entropy ? "only with --method cross_entropy" : "a share in (0, 1)");
  if (o.method != EstimateMethod::monte_carlo && o.budget > 0)
    throw InputError("--budget", std::to_string(o.budget),
                     "only with --method monte_carlo (subset and cross_entropy use --level-size x --max-levels at most)");
  if (o.method != EstimateMethod::monte_carlo && (o.sprt || o.rel_precision > 0))
    throw InputError(o.sprt ? "--sprt" : "--rel-precision", "(given)", "only with --method monte_carlo");
}

EstimateResult estimate_rare_event(const RareEventProblem& p, const EstimateOptions& o, std::ostream& progress) {
  check_estimate_options(o);
  if (p.dim == 0 && o.method != EstimateMethod::monte_carlo)
    throw InputError("estimate", "(no axis)", "at least one varied parameter for --method " + std::string(method_name(o.method)));
  RareEventProblem q = p;
  if (!q.random_point) {
    const std::size_t m = p.dim;
    const std::uint64_t seed = p.seed;
    q.random_point = [m, seed](long i) {
      const RandomStream rs(seed, static_cast<std::uint64_t>(i), "estimate/point");
      std::vector<double> u(m);
      for (std::size_t j = 0; j < m; ++j) u[j] = rs.uniform(j);
      return u;
    };
  }
  switch (o.method) {
    case EstimateMethod::monte_carlo: return monte_carlo(q, o, o.budget > 0 ? o.budget : 10000, progress);
    case EstimateMethod::subset: return est::subset_simulation(q, o, progress);
    case EstimateMethod::cross_entropy: return est::cross_entropy(q, o, progress);
  }
  return {};
}

EstimateResult estimate(const Sweep& s, const EstimateOptions& o, std::ostream& progress) {
  if (s.failures.empty())
    throw InputError(s.path, "(no failure defined)", "[[failure]] tables or [limits] saying what a failed sample is");
  check_estimate_options(o);
  if (design_axes(s).empty() && o.method != EstimateMethod::monte_carlo)
    throw InputError(s.path, "(no parameter with a distribution)", "at least one varied parameter for --method " +
                                                                       std::string(method_name(o.method)));
  if (o.method == EstimateMethod::monte_carlo && s.design != Design::random)
    throw InputError(s.path + ": sweep.design", "(not random)", "design = \"random\" for --method monte_carlo (its samples are the sweep's)");
  refuse_flat_by_construction(s);
  std::unique_ptr<tbb::global_control> gc;
  if (o.threads > 0)
    gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
  RunInfo info = sweep_run_info(s);
  // The most points the estimator can ask for: the budget, or for the rare-event methods their levels.
  const long N = o.resolved_level_size();
  info.n_samples = o.method == EstimateMethod::subset          ? static_cast<long>(o.resolved_replicates()) * N * o.max_levels
                   : o.method == EstimateMethod::cross_entropy ? (static_cast<long>(o.max_levels) + 1) * N
                   : o.budget > 0                              ? o.budget
                                                               : s.samples;
  const std::string opts = options_text(s, o);
  if (std::error_code ec; !o.resume && std::filesystem::exists(o.db_path, ec))
    throw InputError("--db " + o.db_path, "a file that already exists",
                     "a path where no file exists yet; to continue the estimate in it: --resume");
  ResultStore store = o.resume ? ResultStore::open_for_writing(o.db_path) : ResultStore::create(o.db_path, info);
  if (o.resume) {
    const RunInfo old = store.run_info();
    if (old.sweep_hash != info.sweep_hash || store.meta("estimate_options") != opts)
      throw InputError("--resume " + o.db_path,
                       "a store of sweep " + old.sweep_hash + " with estimate options \"" + store.meta("estimate_options") + "\"",
                       "the store of this estimate (sweep " + info.sweep_hash + ", options \"" + opts + "\")");
    store.set_status("running");
  } else {
    store.set_meta("estimate_options", opts);
  }
  Points pts(s, o, store);
  RareEventProblem prob;
  prob.dim = design_axes(s).size();
  prob.seed = s.seed;
  prob.eval = [&pts](const std::vector<std::vector<double>>& u, int stage, const std::vector<double>& w) { return pts.eval(u, stage, w); };
  prob.random_point = [&s](long i) { return random_unit_point(s, i); };
  prob.union_conditions = s.failure_all ? 1 : s.failures.size();
  EstimateResult r = o.method == EstimateMethod::monte_carlo ? monte_carlo(prob, o, o.budget > 0 ? o.budget : s.samples, progress)
                                                             : estimate_rare_event(prob, o, progress);
  r.points = pts.points();
  r.simulations = pts.simulations();
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json density = nlohmann::json::array();
  for (const auto& c : r.density) density.push_back({{"weight", c.weight}, {"mean", c.mean}, {"sd", c.sd}});
  nlohmann::json j = {{"method", r.method}, {"status", r.status}, {"p", r.reported() ? num(r.p) : nlohmann::json(nullptr)},
                      {"lo", r.reported() ? num(r.lo) : nlohmann::json(nullptr)}, {"hi", r.reported() ? num(r.hi) : nlohmann::json(nullptr)},
                      {"cov", r.reported() ? num(r.cov) : nlohmann::json(nullptr)},
                      {"points", r.points}, {"simulations", r.simulations}, {"failures", r.failures}, {"stop", r.stop},
                      {"decision", r.decision}, {"thresholds", r.thresholds}, {"options", opts},
                      {"confidence", o.confidence}, {"highest", num(r.highest)}};
  if (r.method == "subset") {
    j["replicates"] = r.replicate_p;
    j["acceptance"] = r.acceptance;
    j["spread"] = r.spread;
  }
  if (r.method == "cross_entropy") {
    j["ess"] = r.ess;
    j["max_weight_share"] = r.max_weight_share;
    j["defensive"] = r.defensive;
    j["density"] = density;
    if (!r.reported()) j["p_refused"] = num(r.p);
  }
  store.set_meta("estimate", j.dump());
  store.set_status("complete");
  return r;
}

}  // namespace sasmc
