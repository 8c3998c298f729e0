// Cross-entropy importance sampling (Rubinstein; Kurtz & Song 2013 for Gaussian mixtures) with a
// defensive mixture (Hesterberg 1995) and Owen's weight diagnostics (estimate.hpp).
//
// The density in the standard normal space of the design axes: q = α φ + (1 − α) Σ_k π_k N(μ_k, diag σ_k²).
// Each iteration draws N points from q, takes the elite (performance at or above the (1 − ρ)
// quantile, at most the failure threshold 1) and refits the Gaussians to the elite weighted by φ/q
// (one Gaussian: weighted moments; several: weighted EM). An axis on which a component's elite does
// not differ from the nominal N(0, 1) by more than 3 standard errors (mean and variance) keeps
// N(0, 1): the fit does not chase noise on the axes the failure ignores, which is what made one
// Gaussian's weights degenerate with many varied parameters. The weights φ/q are at most 1/α.
//
// With one Gaussian a failure of several regions is followed to one of them and the others are
// missed (the estimate is low with a small CoV, which no weight diagnostic can see): every
// iteration's elite is therefore checked for two separate regions (separate_regions), which refuse
// the estimate, naming --ce-components 2.
#include "estimate_internal.hpp"

#include <algorithm>

#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>

#include "short_number.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc::est {
namespace {

using Component = EstimateResult::Component;
// The fitted spread is at least the nominal's: with σ >= 1 the weight φ/N(μ, σ²) falls (or stays
// bounded) into a tail beyond μ, so the rare points far out carry small weights. Narrower fits
// are closer to the optimal density but their weights grow without bound beyond μ + a few σ,
// points the final batch rarely draws: the estimate is then low in most runs with a CoV that
// looks small (measured: 11 of 20 intervals held p on a 50-parameter case at 1e-6 with a floor of
// 0.2; see bench/RESULTS.md).
constexpr double kSdFloor = 1.0;

double log_normal_diag(const std::vector<double>& z, const Component& c) {
  double l = 0;
  for (std::size_t j = 0; j < z.size(); ++j) l += log_phi((z[j] - c.mean[j]) / c.sd[j]) - std::log(c.sd[j]);
  return l;
}
double log_nominal(const std::vector<double>& z) {
  double l = 0;
  for (double x : z) l += log_phi(x);
  return l;
}
double log_sum_exp(const std::vector<double>& a) {
  const double mx = *std::max_element(a.begin(), a.end());
  if (!std::isfinite(mx)) return mx;
  double s = 0;
  for (double v : a) s += std::exp(v - mx);
  return mx + std::log(s);
}

// Weighted fit of K diagonal Gaussians to points z with weights w (EM for K > 1; deterministic
// farthest-point start from the heaviest point). Axes screened against N(0, 1) as described above.
std::vector<Component> fit(const std::vector<std::vector<double>>& z, const std::vector<double>& w, int K, std::size_t m) {
  const std::size_t n = z.size();
  std::vector<std::vector<double>> resp(n, std::vector<double>(static_cast<std::size_t>(K), 0.0));
  auto mstep = [&](std::vector<Component>& comps) {
    for (std::size_t k = 0; k < comps.size(); ++k) {
      double sw = 0, sw2 = 0;
      std::vector<double> m1(m, 0.0), m2(m, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        const double wi = w[i] * resp[i][k];
        sw += wi;
        sw2 += wi * wi;
        for (std::size_t j = 0; j < m; ++j) m1[j] += wi * z[i][j];
      }
      auto& c = comps[k];
      c.weight = sw;
      c.mean.assign(m, 0.0);
      c.sd.assign(m, 1.0);
      if (!(sw > 0)) continue;
      for (std::size_t j = 0; j < m; ++j) m1[j] /= sw;
      for (std::size_t i = 0; i < n; ++i) {
        const double wi = w[i] * resp[i][k];
        for (std::size_t j = 0; j < m; ++j) m2[j] += wi * (z[i][j] - m1[j]) * (z[i][j] - m1[j]);
      }
      const double ne = sw * sw / sw2;  // the effective number of points behind this component
      for (std::size_t j = 0; j < m; ++j) {
        const double v = m2[j] / sw;
        const bool nominal = std::abs(m1[j]) < 3.0 / std::sqrt(ne) && std::abs(v - 1.0) < 3.0 * std::sqrt(2.0 / ne);
        c.mean[j] = nominal ? 0.0 : m1[j];
        c.sd[j] = nominal ? 1.0 : std::max(kSdFloor, std::sqrt(v));
      }
    }
    double tot = 0;
    for (const auto& c : comps) tot += c.weight;
    for (auto& c : comps) c.weight = tot > 0 ? c.weight / tot : 1.0 / static_cast<double>(comps.size());
  };
  std::vector<Component> comps(static_cast<std::size_t>(K));
  if (K == 1) {
    for (auto& row : resp) row[0] = 1.0;
    mstep(comps);
    return comps;
  }
  // Start: centres by farthest points, hard assignment, then EM.
  std::vector<std::size_t> centre{static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin())};
  auto d2 = [&](std::size_t a, std::size_t b) {
    double s = 0;
    for (std::size_t j = 0; j < m; ++j) s += (z[a][j] - z[b][j]) * (z[a][j] - z[b][j]);
    return s;
  };
  while (centre.size() < static_cast<std::size_t>(K)) {
    std::size_t best = 0;
    double bd = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(w[i] > 0)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t c : centre) d = std::min(d, d2(i, c));
      if (d > bd) { bd = d; best = i; }
    }
    centre.push_back(best);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t bk = 0;
    for (std::size_t k = 1; k < centre.size(); ++k)
      if (d2(i, centre[k]) < d2(i, centre[bk])) bk = k;
    resp[i][bk] = 1.0;
  }
  mstep(comps);
  for (int iter = 0; iter < 50; ++iter) {
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> l(comps.size());
      for (std::size_t k = 0; k < comps.size(); ++k)
        l[k] = comps[k].weight > 0 ? std::log(comps[k].weight) + log_normal_diag(z[i], comps[k]) : -std::numeric_limits<double>::infinity();
      const double ls = log_sum_exp(l);
      for (std::size_t k = 0; k < comps.size(); ++k) resp[i][k] = std::isfinite(ls) ? std::exp(l[k] - ls) : (k == 0 ? 1.0 : 0.0);
    }
    mstep(comps);
  }
  return comps;
}

// Two separate regions in an elite: the points' directions z/|z| on the axes the one-Gaussian fit
// found relevant (not screened to N(0, 1)), split in two by weighted spherical 2-means; separate when
// the two mean directions are more than 60 degrees apart and each holds at least a tenth of the
// weight (a single tail or corner keeps its directions within a narrow cone). The angle and the
// shares, or an empty text.
std::string separate_regions(const std::vector<std::vector<double>>& z, const std::vector<double>& w, const Component& one) {
  std::vector<std::size_t> axes;
  for (std::size_t j = 0; j < one.mean.size(); ++j)
    if (one.mean[j] != 0.0 || one.sd[j] != 1.0) axes.push_back(j);
  if (axes.size() < 2) return "";
  const std::size_t n = z.size(), d = axes.size();
  std::vector<std::vector<double>> x(n, std::vector<double>(d));
  for (std::size_t i = 0; i < n; ++i) {
    double nn = 0;
    for (std::size_t a = 0; a < d; ++a) nn += z[i][axes[a]] * z[i][axes[a]];
    nn = std::sqrt(std::max(nn, 1e-300));
    for (std::size_t a = 0; a < d; ++a) x[i][a] = z[i][axes[a]] / nn;
  }
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t k = 0; k < d; ++k) s += a[k] * b[k];
    return s;
  };
  const std::size_t first = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
  std::size_t second = first;
  for (std::size_t i = 0; i < n; ++i)
    if (dot(x[i], x[first]) < dot(x[second], x[first])) second = i;
  std::vector<std::vector<double>> c{x[first], x[second]};
  std::vector<double> share(2, 0.0);
  for (int iter = 0; iter < 30; ++iter) {
    std::vector<std::vector<double>> sum(2, std::vector<double>(d, 0.0));
    share.assign(2, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = dot(x[i], c[1]) > dot(x[i], c[0]) ? 1 : 0;
      share[k] += w[i];
      for (std::size_t a = 0; a < d; ++a) sum[k][a] += w[i] * x[i][a];
    }
    for (std::size_t k = 0; k < 2; ++k) {
      const double nn = std::sqrt(dot(sum[k], sum[k]));
      if (nn > 0)
        for (std::size_t a = 0; a < d; ++a) c[k][a] = sum[k][a] / nn;
    }
  }
  const double tot = share[0] + share[1];
  if (!(tot > 0) || share[0] < 0.1 * tot || share[1] < 0.1 * tot) return "";
  const double angle = std::acos(std::clamp(dot(c[0], c[1]), -1.0, 1.0)) * 180.0 / 3.141592653589793;
  if (angle <= 60.0) return "";
  return "mean directions " + short_value(angle) + " degrees apart on the axes that matter, weights " + short_value(share[0] / tot) +
         " and " + short_value(share[1] / tot);
}

}  // namespace

EstimateResult cross_entropy(const RareEventProblem& pr, const EstimateOptions& o, std::ostream& progress) {
  EstimateResult r;
  r.method = "cross_entropy";
  const long N = o.resolved_level_size();
  const auto uN = static_cast<std::size_t>(N);
  const std::size_t m = pr.dim;
  const double alpha = o.resolved_defensive();
  r.defensive = alpha;
  if (pr.union_conditions > static_cast<std::size_t>(o.resolved_components())) {
    r.status = "refused";
    r.stop = "refused: the failure is a union of " + std::to_string(pr.union_conditions) +
             " conditions (failure = \"any\"), each a region of its own, and " + std::to_string(o.resolved_components()) +
             " Gaussian(s) follow the region the elite sees first and miss the others (the estimate comes out low with a small "
             "CoV, which no weight diagnostic sees); use --ce-components " + std::to_string(pr.union_conditions) + " or --method subset";
    return r;
  }
  std::vector<Component> comps;  // empty: q = φ
  long drawn = 0;
  auto draw = [&](int stage, std::vector<std::vector<double>>& z, std::vector<double>& w) {
    z.assign(uN, std::vector<double>(m));
    w.assign(uN, 0.0);
    std::vector<std::vector<double>> u(uN);
    for (std::size_t i = 0; i < uN; ++i) {
      const RandomStream rs(pr.seed, static_cast<std::uint64_t>(drawn++), "cross_entropy/draw");
      const double pick = rs.uniform(0);
      const Component* c = nullptr;
      if (!comps.empty() && pick >= alpha) {
        double acc = alpha;
        c = &comps.back();
        for (const auto& k : comps)
          if (pick < (acc += (1.0 - alpha) * k.weight)) { c = &k; break; }
      }
      for (std::size_t j = 0; j < m; ++j) {
        const double n = rs.normal(1 + j);
        z[i][j] = c ? c->mean[j] + c->sd[j] * n : n;
      }
      const double ln = log_nominal(z[i]);
      if (comps.empty()) {
        w[i] = 1.0;
      } else {
        std::vector<double> l{std::log(alpha) + ln};
        for (const auto& k : comps) l.push_back(std::log((1.0 - alpha) * k.weight) + log_normal_diag(z[i], k));
        w[i] = std::exp(ln - log_sum_exp(l));
      }
      u[i] = to_unit(z[i]);
    }
    return pr.eval(u, stage, w);
  };
  std::vector<std::vector<double>> z;
  std::vector<double> w;
  double g_prev = -std::numeric_limits<double>::infinity();
  std::string regions;
  int it = 0;
  bool reached = false;
  r.highest = -std::numeric_limits<double>::infinity();
  for (; it < o.max_levels; ++it) {
    const auto y = draw(it, z, w);
    for (double v : y) r.highest = std::max(r.highest, v);
    std::vector<double> ys = y;
    std::sort(ys.begin(), ys.end());
    const double g = std::min(1.0, ys[static_cast<std::size_t>(std::floor((1.0 - o.p_level) * static_cast<double>(N - 1)))]);
    r.thresholds.push_back(g);
    if (!o.quiet) progress << "estimate: iteration " << it << ", elite threshold " << g << "\n";
    if (!(g > g_prev)) {
      r.status = "flat";
      const auto tied = std::count(y.begin(), y.end(), g);
      if (g >= r.highest)
        // A plateau at the top: the elite piles on the largest value seen. That is a piecewise constant
        // index, or the performance's largest value over the parameters' range (a bound of a
        // parameter, a saturating index) and the failure out of reach: the elite cannot tell which.
        r.stop = "flat: the elite threshold stopped rising at iteration " + std::to_string(it) + " at " + short_value(g) +
                 ", the highest value seen (the threshold is 1), which " + std::to_string(tied) + " of " + std::to_string(N) +
                 " points share: the performance has a plateau there, either its largest value over the parameters' range "
                 "(a bound of a parameter's range or a saturating index: the failure may be out of reach) or a piecewise "
                 "constant index (a status, a discrete parameter); --method subset tells the two apart (\"not reached\" for "
                 "the first), or use --method monte_carlo";
      else
        r.stop = "flat: the elite threshold stopped rising at iteration " + std::to_string(it) + " (" + short_value(g) +
                 ", below the highest value seen, " + short_value(r.highest) + "): " + std::to_string(tied) +
                 " points share it (a failure on a status, a discrete parameter or another piecewise constant index); use "
                 "--method monte_carlo or --method subset";
      break;
    }
    g_prev = g;
    std::vector<std::vector<double>> ez;
    std::vector<double> ew;
    for (std::size_t i = 0; i < uN; ++i)
      if (y[i] >= g && w[i] > 0) {
        ez.push_back(z[i]);
        ew.push_back(w[i]);
      }
    if (ez.empty()) break;
    comps = fit(ez, ew, o.resolved_components(), m);
    if (o.resolved_components() == 1 && regions.empty() && ez.size() >= 20) {
      const std::string sep = separate_regions(ez, ew, comps[0]);
      if (!sep.empty()) regions = "iteration " + std::to_string(it) + ": " + sep;
    }
    if (g >= 1.0) {
      reached = true;
      break;
    }
  }
  if (r.status == "flat") return r;
  if (!reached) {
    r.status = "not_reached";
    r.stop = "not reached: the highest value seen is " + short_value(r.highest) + " at iteration " + std::to_string(it - 1) +
             " (the threshold is 1; --max-levels " + std::to_string(o.max_levels) +
             "): p is below what these iterations reach, or the failure cannot happen; raise --max-levels";
    return r;
  }
  // The final batch from the fitted mixture.
  const auto y = draw(o.max_levels, z, w);
  double s1 = 0, s2 = 0, wmax = 0;
  long nf = 0;
  for (std::size_t i = 0; i < uN; ++i)
    if (y[i] >= 1.0) {
      ++nf;
      s1 += w[i];
      s2 += w[i] * w[i];
      wmax = std::max(wmax, w[i]);
    }
  const double dn = static_cast<double>(N);
  r.density = comps;
  r.failures = nf;
  r.p = s1 / dn;
  r.ess = s2 > 0 ? s1 * s1 / s2 : 0.0;
  r.max_weight_share = s1 > 0 ? wmax / s1 : 1.0;
  const double var = std::max(0.0, (s2 / dn - r.p * r.p) / (dn - 1.0));
  r.cov = r.p > 0 ? std::sqrt(var) / r.p : std::numeric_limits<double>::infinity();
  r.stop = "the failure threshold was reached at iteration " + std::to_string(it);
  std::ostringstream why;
  if (!regions.empty())
    why << "the elite has two separate regions (" << regions << ") and one Gaussian follows one of them: the estimate would miss "
        << "the others; use --ce-components 2 (or more), or --method subset";
  else if (nf == 0 || r.ess < o.ce_min_ess || r.max_weight_share > o.ce_max_share)
    why << "the weights are degenerate: effective sample size " << short_value(r.ess) << " of " << nf
        << " weighted failures (at least " << short_value(o.ce_min_ess) << " needed), the largest weight's share "
        << short_value(r.max_weight_share) << " (at most " << short_value(o.ce_max_share)
        << "); use --method subset, a larger --level-size, or --ce-components 2 when the failure has several regions";
  if (!why.str().empty()) {
    r.status = "degenerate_weights";
    r.stop = "refused: " + why.str();
    r.lo = r.hi = 0;
    return r;
  }
  const double zc = zq(o.confidence);
  r.lo = std::max(0.0, r.p * (1.0 - zc * r.cov));
  r.hi = std::min(1.0, r.p * (1.0 + zc * r.cov));
  return r;
}

}  // namespace sasmc::est
