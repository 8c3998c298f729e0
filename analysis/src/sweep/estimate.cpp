// sasmc estimate (estimate.hpp): plain Monte Carlo with sequential stopping, subset simulation
// (Au & Beck 2001, modified Metropolis) and cross-entropy importance sampling, over the points of a
// sweep's parameter space, each point stored in a results store.
#include "short_number.hpp"
#include "sasmc/analysis/estimate.hpp"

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
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "sasmc/analysis/stats.hpp"
#include "sasmc/analysis/store.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc {
namespace {

constexpr double kUMin = 1e-16, kUMax = 1.0 - 1e-16;

double Phi(double z) { return std::clamp(0.5 * std::erfc(-z / std::sqrt(2.0)), kUMin, kUMax); }
double Phi_inv(double u) {
  static const boost::math::normal_distribution<double> n01(0.0, 1.0);
  return boost::math::quantile(n01, std::clamp(u, kUMin, kUMax));
}
double log_phi(double z) { return -0.5 * z * z - 0.9189385332046727; }  // ln N(z; 0, 1)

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

double zq(double confidence) {
  static const boost::math::normal_distribution<double> n01(0.0, 1.0);
  return boost::math::quantile(n01, 0.5 + 0.5 * confidence);
}

void interval_from_cov(EstimateResult& r, double confidence) {
  const double z = zq(confidence);
  r.lo = std::max(0.0, r.p * (1.0 - z * r.cov));
  r.hi = std::min(1.0, r.p * (1.0 + z * r.cov));
}

EstimateResult monte_carlo(const Sweep& s, const EstimateOptions& o, Points& pts, std::ostream& progress) {
  if (s.design != Design::random)
    throw InputError(s.path + ": sweep.design", "(not random)", "design = \"random\" for --method monte_carlo (its samples are the sweep's)");
  EstimateResult r;
  r.method = "monte_carlo";
  const long n_max = o.budget > 0 ? o.budget : s.samples;
  long n = 0, k = 0;
  const double A = o.sprt ? std::log((1.0 - o.beta) / o.alpha) : 0.0, B = o.sprt ? std::log(o.beta / (1.0 - o.alpha)) : 0.0;
  r.stop = "the budget of " + std::to_string(n_max) + " points ended";
  if (o.sprt) r.decision = "undecided";
  while (n < n_max) {
    const long b = std::min(o.batch, n_max - n);
    std::vector<std::vector<double>> u;
    for (long i = n; i < n + b; ++i) u.push_back(random_unit_point(s, i));
    const auto y = pts.eval(u, 0, std::vector<double>(u.size(), 1.0));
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

// Au & Beck's correlation factor γ of a level's indicator over its Nc chains of Ns states.
double chain_gamma(const std::vector<std::vector<char>>& I, double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  const std::size_t Nc = I.size(), Ns = I.empty() ? 0 : I[0].size(), N = Nc * Ns;
  const double R0 = p * (1.0 - p);
  double gamma = 0.0;
  for (std::size_t tau = 1; tau < Ns; ++tau) {
    double sum = 0.0;
    for (const auto& chain : I)
      for (std::size_t t = 0; t + tau < Ns; ++t) sum += static_cast<double>(chain[t] && chain[t + tau]);
    const double R = sum / static_cast<double>(N - tau * Nc) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(tau * Nc) / static_cast<double>(N)) * R / R0;
  }
  return gamma;
}

EstimateResult subset_simulation(const Sweep& s, const EstimateOptions& o, Points& pts, std::ostream& progress) {
  EstimateResult r;
  r.method = "subset";
  const long N = o.level_size;
  const long Nc = std::lround(o.p_level * static_cast<double>(N));
  const long Ns = N / Nc;
  const std::size_t m = design_axes(s).size();
  if (m == 0) throw InputError(s.path, "(no parameter with a distribution)", "at least one varied parameter for subset simulation");
  // Level 0: the sweep's random samples.
  std::vector<std::vector<double>> z(static_cast<std::size_t>(N)), u(static_cast<std::size_t>(N));
  for (long i = 0; i < N; ++i) {
    u[static_cast<std::size_t>(i)] = random_unit_point(s, i);
    for (double x : u[static_cast<std::size_t>(i)]) z[static_cast<std::size_t>(i)].push_back(Phi_inv(x));
  }
  std::vector<double> y = pts.eval(u, 0, std::vector<double>(u.size(), 1.0));
  std::vector<std::vector<char>> chains_prev;  // the level's chain structure (empty at level 0: independent)
  double p_acc = 1.0, delta2 = 0.0, b_prev = -std::numeric_limits<double>::infinity();
  r.stop = "";
  for (int level = 0;; ++level) {
    std::vector<std::size_t> order(y.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a] > y[b]; });
    const double b = 0.5 * (y[order[static_cast<std::size_t>(Nc - 1)]] + y[order[static_cast<std::size_t>(Nc)]]);
    auto level_delta2 = [&](double threshold, double p_cond) {
      if (chains_prev.empty()) return (1.0 - p_cond) / (p_cond * static_cast<double>(N));
      std::vector<std::vector<char>> I(chains_prev.size());
      for (std::size_t c = 0; c < chains_prev.size(); ++c)
        for (long t = 0; t < Ns; ++t) I[c].push_back(y[c * static_cast<std::size_t>(Ns) + static_cast<std::size_t>(t)] >= threshold);
      return (1.0 - p_cond) / (p_cond * static_cast<double>(N)) * (1.0 + chain_gamma(I, p_cond));
    };
    // A tie across the split (the Nc-th and the next value equal) leaves no threshold with p_level above
    // it: the performance is flat there.
    const bool flat = !(b > b_prev) || y[order[static_cast<std::size_t>(Nc - 1)]] == y[order[static_cast<std::size_t>(Nc)]];
    const bool last = b >= 1.0 || level + 1 >= o.max_levels || flat;
    if (last) {
      const long nf = std::count_if(y.begin(), y.end(), [](double v) { return v >= 1.0; });
      const double P = static_cast<double>(nf) / static_cast<double>(N);
      r.p = p_acc * P;
      r.failures = nf;
      if (P > 0) delta2 += level_delta2(1.0, P);
      r.cov = P > 0 ? std::sqrt(delta2) : std::numeric_limits<double>::infinity();
      r.stop = b >= 1.0 ? "the failure threshold was reached at level " + std::to_string(level)
               : flat
                   ? "the threshold stopped rising at level " + std::to_string(level) +
                         " (b = " + short_value(b) + "): the performance is flat there (a failure on a status or another "
                         "discontinuous index), where subset simulation cannot rank points; use --method monte_carlo"
                   : "the last level (--max-levels " + std::to_string(o.max_levels) + ") was reached below the threshold";
      if (!o.quiet) progress << "estimate: level " << level << ", " << nf << " of " << N << " points fail; p = " << r.p << "\n";
      break;
    }
    r.thresholds.push_back(b);
    delta2 += level_delta2(b, o.p_level);
    p_acc *= o.p_level;
    b_prev = b;
    if (!o.quiet) progress << "estimate: level " << level << ", threshold b = " << b << ", p so far " << p_acc << "\n";
    // Seeds: the Nc highest; each grows a chain of Ns states by modified Metropolis (component-wise
    // proposals N(z_j, 1), accepted by the ratio of standard normal densities; the candidate then
    // accepted when it stays at or above b).
    std::vector<std::vector<double>> cz(static_cast<std::size_t>(Nc)), nz(static_cast<std::size_t>(N));
    std::vector<double> cy(static_cast<std::size_t>(Nc)), ny(static_cast<std::size_t>(N));
    for (long c = 0; c < Nc; ++c) {
      cz[static_cast<std::size_t>(c)] = z[order[static_cast<std::size_t>(c)]];
      cy[static_cast<std::size_t>(c)] = y[order[static_cast<std::size_t>(c)]];
      nz[static_cast<std::size_t>(c * Ns)] = cz[static_cast<std::size_t>(c)];
      ny[static_cast<std::size_t>(c * Ns)] = cy[static_cast<std::size_t>(c)];
    }
    for (long t = 1; t < Ns; ++t) {
      std::vector<std::vector<double>> cand_u;
      std::vector<std::vector<double>> cand_z;
      std::vector<long> which;
      for (long c = 0; c < Nc; ++c) {
        const RandomStream rs(s.seed, static_cast<std::uint64_t>(((level + 1) * 1000003L + c) * 1009L + t), "subset/proposal");
        std::vector<double> zc = cz[static_cast<std::size_t>(c)];
        bool moved = false;
        for (std::size_t j = 0; j < m; ++j) {
          const double xi = zc[j] + rs.normal(j);
          if (rs.uniform(2 * m + j) < std::exp(log_phi(xi) - log_phi(zc[j]))) {
            zc[j] = xi;
            moved = true;
          }
        }
        if (!moved) continue;
        std::vector<double> uc;
        for (double x : zc) uc.push_back(Phi(x));
        cand_z.push_back(std::move(zc));
        cand_u.push_back(std::move(uc));
        which.push_back(c);
      }
      const auto yc = pts.eval(cand_u, level + 1, std::vector<double>(cand_u.size(), 1.0));
      for (std::size_t k = 0; k < which.size(); ++k)
        if (yc[k] >= b) {
          cz[static_cast<std::size_t>(which[k])] = cand_z[k];
          cy[static_cast<std::size_t>(which[k])] = yc[k];
        }
      for (long c = 0; c < Nc; ++c) {
        nz[static_cast<std::size_t>(c * Ns + t)] = cz[static_cast<std::size_t>(c)];
        ny[static_cast<std::size_t>(c * Ns + t)] = cy[static_cast<std::size_t>(c)];
      }
    }
    z = std::move(nz);
    y = std::move(ny);
    chains_prev.assign(static_cast<std::size_t>(Nc), std::vector<char>(static_cast<std::size_t>(Ns), 0));
  }
  interval_from_cov(r, o.confidence);
  return r;
}

EstimateResult cross_entropy(const Sweep& s, const EstimateOptions& o, Points& pts, std::ostream& progress) {
  EstimateResult r;
  r.method = "cross_entropy";
  const long N = o.level_size;
  const std::size_t m = design_axes(s).size();
  if (m == 0) throw InputError(s.path, "(no parameter with a distribution)", "at least one varied parameter for cross-entropy");
  std::vector<double> mu(m, 0.0), sd(m, 1.0);
  long drawn = 0;
  auto draw = [&](int stage, std::vector<std::vector<double>>& z, std::vector<double>& w) {
    z.assign(static_cast<std::size_t>(N), std::vector<double>(m));
    w.assign(static_cast<std::size_t>(N), 0.0);
    std::vector<std::vector<double>> u(static_cast<std::size_t>(N));
    for (long i = 0; i < N; ++i) {
      const RandomStream rs(s.seed, static_cast<std::uint64_t>(drawn++), "cross_entropy/draw");
      double lw = 0.0;
      for (std::size_t j = 0; j < m; ++j) {
        const double n = rs.normal(j);
        const double x = mu[j] + sd[j] * n;
        z[static_cast<std::size_t>(i)][j] = x;
        lw += log_phi(x) - (log_phi(n) - std::log(sd[j]));  // ln φ(z) − ln q(z)
        u[static_cast<std::size_t>(i)].push_back(Phi(x));
      }
      w[static_cast<std::size_t>(i)] = std::exp(lw);
    }
    return pts.eval(u, stage, w);
  };
  std::vector<std::vector<double>> z;
  std::vector<double> w;
  double g_prev = -std::numeric_limits<double>::infinity();
  r.stop = "the last iteration (--max-levels " + std::to_string(o.max_levels) + ") was reached below the threshold";
  for (int it = 0; it < o.max_levels; ++it) {
    const auto y = draw(it, z, w);
    std::vector<double> ys = y;
    std::sort(ys.begin(), ys.end());
    const double g = std::min(1.0, ys[static_cast<std::size_t>(std::floor((1.0 - o.p_level) * static_cast<double>(N - 1)))]);
    r.thresholds.push_back(g);
    if (!o.quiet) progress << "estimate: iteration " << it << ", elite threshold " << g << "\n";
    double sw = 0.0;
    std::vector<double> m1(m, 0.0), m2(m, 0.0);
    for (long i = 0; i < N; ++i)
      if (y[static_cast<std::size_t>(i)] >= g) {
        const double wi = w[static_cast<std::size_t>(i)];
        sw += wi;
        for (std::size_t j = 0; j < m; ++j) m1[j] += wi * z[static_cast<std::size_t>(i)][j];
      }
    if (!(sw > 0.0)) break;
    for (std::size_t j = 0; j < m; ++j) m1[j] /= sw;
    for (long i = 0; i < N; ++i)
      if (y[static_cast<std::size_t>(i)] >= g)
        for (std::size_t j = 0; j < m; ++j)
          m2[j] += w[static_cast<std::size_t>(i)] * std::pow(z[static_cast<std::size_t>(i)][j] - m1[j], 2);
    for (std::size_t j = 0; j < m; ++j) {
      mu[j] = m1[j];
      sd[j] = std::max(0.05, std::sqrt(m2[j] / sw));  // a floor keeps the density from collapsing onto the elite
    }
    if (g >= 1.0) {
      r.stop = "the failure threshold was reached at iteration " + std::to_string(it);
      break;
    }
    if (!(g > g_prev)) {
      r.stop = "the elite threshold stopped rising at iteration " + std::to_string(it) + " (" + short_value(g) +
               "): the performance is flat there (a failure on a status or another discontinuous index); use --method monte_carlo";
      break;
    }
    g_prev = g;
  }
  // The final batch from the fitted density, weighted.
  const auto y = draw(o.max_levels, z, w);
  double s1 = 0.0, s2 = 0.0;
  long nf = 0;
  for (long i = 0; i < N; ++i)
    if (y[static_cast<std::size_t>(i)] >= 1.0) {
      ++nf;
      s1 += w[static_cast<std::size_t>(i)];
      s2 += w[static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(i)];
    }
  const double dn = static_cast<double>(N);
  r.p = s1 / dn;
  r.failures = nf;
  r.ess = s2 > 0 ? s1 * s1 / s2 : 0.0;
  const double var = std::max(0.0, s2 / dn - r.p * r.p) / dn;
  r.cov = r.p > 0 ? std::sqrt(var) / r.p : std::numeric_limits<double>::infinity();
  interval_from_cov(r, o.confidence);
  return r;
}

std::string options_text(const Sweep& s, const EstimateOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << method_name(o.method) << " budget " << (o.budget > 0 ? o.budget : s.samples) << " rel " << o.rel_precision << " sprt "
     << o.sprt << " " << o.p0 << " " << o.p1 << " " << o.alpha << " " << o.beta << " batch " << o.batch << " N " << o.level_size
     << " p_level " << o.p_level << " max_levels " << o.max_levels;
  return os.str();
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

EstimateResult estimate(const Sweep& s, const EstimateOptions& o, std::ostream& progress) {
  if (s.failures.empty())
    throw InputError(s.path, "(no failure defined)", "[[failure]] tables or [limits] saying what a failed sample is");
  if (o.threads < 0) throw InputError("--threads", std::to_string(o.threads), "an integer >= 0 (0: all cores)");
  if (o.budget < 0) throw InputError("--budget", std::to_string(o.budget), "an integer >= 0 (0: the sweep's samples)");
  if (o.batch < 1) throw InputError("--batch", std::to_string(o.batch), "an integer >= 1");
  if (o.level_size < 10) throw InputError("--level-size", std::to_string(o.level_size), "an integer >= 10");
  if (!(o.p_level > 0 && o.p_level < 0.5)) throw InputError("--p-level", format_value(o.p_level), "a probability in (0, 0.5)");
  if (o.max_levels < 1 || o.max_levels > 100) throw InputError("--max-levels", std::to_string(o.max_levels), "an integer in [1, 100]");
  if (!(o.rel_precision >= 0 && o.rel_precision < 1)) throw InputError("--rel-precision", format_value(o.rel_precision), "a number in [0, 1)");
  if (o.method == EstimateMethod::subset) {
    const long N = o.level_size, Nc = std::lround(o.p_level * static_cast<double>(N));
    if (Nc < 1 || N % Nc != 0 || std::abs(static_cast<double>(Nc) - o.p_level * static_cast<double>(N)) > 1e-9)
      throw InputError("--level-size", std::to_string(N), "a number of points per level that p_level = " + short_value(o.p_level) +
                                                              " divides into whole chains (e.g. 1000 at 0.1)");
  }
  if (design_axes(s).empty() && o.method != EstimateMethod::monte_carlo)
    throw InputError(s.path, "(no parameter with a distribution)", "at least one varied parameter for --method " +
                                                                       std::string(method_name(o.method)));
  if (o.method == EstimateMethod::monte_carlo && s.design != Design::random)
    throw InputError(s.path + ": sweep.design", "(not random)", "design = \"random\" for --method monte_carlo (its samples are the sweep's)");
  if (o.method != EstimateMethod::monte_carlo && o.budget > 0)
    throw InputError("--budget", std::to_string(o.budget),
                     "only with --method monte_carlo (subset and cross_entropy use --level-size x --max-levels at most)");
  if (o.method != EstimateMethod::monte_carlo && (o.sprt || o.rel_precision > 0))
    throw InputError(o.sprt ? "--sprt" : "--rel-precision", "(given)", "only with --method monte_carlo");
  std::unique_ptr<tbb::global_control> gc;
  if (o.threads > 0)
    gc = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
  RunInfo info = sweep_run_info(s);
  // The most points the estimator can ask for: the budget, or for the rare-event methods their levels.
  info.n_samples = o.method != EstimateMethod::monte_carlo ? (static_cast<long>(o.max_levels) + 1) * o.level_size
                   : o.budget > 0                           ? o.budget
                                                            : s.samples;
  const std::string opts = options_text(s, o);
  if (!o.resume && std::filesystem::exists(o.db_path))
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
  EstimateResult r;
  switch (o.method) {
    case EstimateMethod::monte_carlo: r = monte_carlo(s, o, pts, progress); break;
    case EstimateMethod::subset: r = subset_simulation(s, o, pts, progress); break;
    case EstimateMethod::cross_entropy: r = cross_entropy(s, o, pts, progress); break;
  }
  r.points = pts.points();
  r.simulations = pts.simulations();
  nlohmann::json j = {{"method", r.method}, {"p", r.p}, {"lo", r.lo}, {"hi", r.hi}, {"cov", std::isfinite(r.cov) ? r.cov : -1.0},
                      {"points", r.points}, {"simulations", r.simulations}, {"failures", r.failures}, {"stop", r.stop},
                      {"decision", r.decision}, {"thresholds", r.thresholds}, {"ess", r.ess}, {"options", opts},
                      {"confidence", o.confidence}};
  store.set_meta("estimate", j.dump());
  store.set_status("complete");
  return r;
}

int estimate_command(const std::string& sweep_file, const EstimateOptions& o, std::ostream& out, std::ostream& progress) {
  const Sweep s = load_sweep(sweep_file);
  const EstimateResult r = estimate(s, o, progress);
  out.precision(4);
  out << "estimate " << sweep_file << " -> " << o.db_path << " (" << r.method << ")\n  failure: "
      << (s.failure_all ? "all" : "any") << " of";
  for (std::size_t k = 0; k < s.failures.size(); ++k) out << (k ? "; " : " ") << s.failures[k].text;
  out << "\n  p = " << r.p << ", " << static_cast<int>(std::lround(100 * o.confidence)) << " % interval [" << r.lo << ", "
      << r.hi << "], CoV " << (std::isfinite(r.cov) ? r.cov : std::numeric_limits<double>::infinity());
  if (r.method == "cross_entropy") out << ", effective sample size " << r.ess;
  out << "\n  points " << r.points << ", simulations " << r.simulations
      << (failure_on_parameters_only(s) ? " (the failure is on parameters alone: nothing to simulate)" : "")
      << ", failed points " << r.failures << "\n";
  if (!r.thresholds.empty()) {
    out << "  " << (r.method == "subset" ? "level thresholds b" : "elite thresholds") << ":";
    for (double b : r.thresholds) out << " " << b;
    out << "\n";
  }
  if (!r.decision.empty()) out << "  SPRT (p0 " << o.p0 << ", p1 " << o.p1 << "): " << r.decision << "\n";
  out << "  stopped: " << r.stop << "\n";
  return 0;
}

}  // namespace sasmc
