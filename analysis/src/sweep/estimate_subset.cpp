// Subset simulation (Au & Beck 2001) with adaptive conditional sampling (Papaioannou, Betz,
// Zwirglmaier & Straub 2015), in independent replicates run in lockstep (estimate.hpp).
//
// Why replicates for the interval, not the Bayesian post-processor (Zuev et al. 2012): the
// post-processor models each level's conditional probability with an effective sample size from
// the chains' correlation, and treats the levels as independent; but a level's seeds are the last
// level's chain states and its threshold is a statistic of them, so the levels are correlated and
// that correlation is what made Au & Beck's CoV optimistic. The spread of independent replicates
// holds every source of variance (within chains, between levels, the random thresholds) without a
// model of it. The price: a t quantile with replicates − 1 degrees of freedom, and each replicate
// at a fraction of the points (its bias is O(1/N) per level). Replicates run in lockstep so the
// chains' candidates of one step, of every replicate, are evaluated together (lanes and threads).
//
// Ties: modified Metropolis and conditional sampling repeat a state at every rejected move, so
// equal values of copies of one state are normal in a level; only distinct points sharing a value
// across the split make the performance flat there.
#include "estimate_internal.hpp"

#include <cstring>
#include <limits>
#include <numeric>
#include <ostream>

#include "short_number.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc::est {
namespace {

struct Replicate {
  std::vector<std::vector<double>> z;  // the level's points (chain c's states at c·Ns ... c·Ns + Ns − 1)
  std::vector<double> y;
  double p_acc = 1.0, lambda = 0.6, highest = -std::numeric_limits<double>::infinity();
  bool active = true;
  std::string status = "running", text;
  double p = 0;
  int level = 0;
  long failures = 0;
  // the level being grown
  double b = 0;
  std::vector<std::vector<double>> cz;  // chains' current states
  std::vector<double> cy, sigma_hat;
  std::vector<std::vector<double>> nz;
  std::vector<double> ny;
  double acc_sum = 0;
  int acc_n = 0;
};

bool same_point(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

EstimateResult subset_simulation(const RareEventProblem& pr, const EstimateOptions& o, std::ostream& progress) {
  EstimateResult r;
  r.method = "subset";
  const long N = o.resolved_level_size();
  const long Nc = std::lround(o.p_level * static_cast<double>(N));
  const long Ns = N / Nc;
  const std::size_t m = pr.dim;
  const int R = o.resolved_replicates();
  const auto uN = static_cast<std::size_t>(N), uNc = static_cast<std::size_t>(Nc), uNs = static_cast<std::size_t>(Ns);
  std::vector<Replicate> reps(static_cast<std::size_t>(R));
  {  // Level 0: independent random points; replicate k takes points k·N ... k·N + N − 1.
    std::vector<std::vector<double>> u;
    for (long i = 0; i < R * N; ++i) u.push_back(pr.random_point(i));
    const auto y = pr.eval(u, 0, std::vector<double>(u.size(), 1.0));
    for (int k = 0; k < R; ++k) {
      auto& rp = reps[static_cast<std::size_t>(k)];
      for (long i = 0; i < N; ++i) {
        const auto g = static_cast<std::size_t>(k * N + i);
        std::vector<double> z;
        for (double x : u[g]) z.push_back(Phi_inv(x));
        rp.z.push_back(std::move(z));
        rp.y.push_back(y[g]);
      }
    }
  }
  std::vector<double> acc_level, lam_level;
  std::vector<int> acc_count;
  for (int level = 0;; ++level) {
    // Each active replicate: done (enough failures), not reached, flat, or a threshold and seeds.
    std::vector<std::size_t> growing;
    for (std::size_t k = 0; k < reps.size(); ++k) {
      auto& rp = reps[k];
      if (!rp.active) continue;
      rp.level = level;
      for (double v : rp.y) rp.highest = std::max(rp.highest, v);
      const long nf = std::count_if(rp.y.begin(), rp.y.end(), [](double v) { return v >= 1.0; });
      if (nf >= Nc) {
        rp.p = rp.p_acc * static_cast<double>(nf) / static_cast<double>(N);
        rp.status = "estimate";
        rp.failures = nf;
        rp.active = false;
        if (!o.quiet)
          progress << "estimate: replicate " << k << ", level " << level << ", " << nf << " of " << N << " points fail; p = " << rp.p << "\n";
        continue;
      }
      if (level + 1 >= o.max_levels) {
        rp.status = "not_reached";
        rp.active = false;
        continue;
      }
      std::vector<std::size_t> order(uN);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rp.y[a] > rp.y[b]; });
      const double y_in = rp.y[order[uNc - 1]], y_out = rp.y[order[uNc]];
      double P = o.p_level;
      if (y_in > y_out) {
        rp.b = 0.5 * (y_in + y_out);
      } else {
        // A tie across the split: flat only when distinct points share the value.
        std::vector<std::size_t> tied;
        for (std::size_t i = 0; i < uN; ++i)
          if (rp.y[i] == y_in) tied.push_back(i);
        std::size_t distinct = 1;
        for (std::size_t i : tied)
          if (!same_point(rp.z[i], rp.z[tied[0]])) {
            ++distinct;
            break;
          }
        if (distinct > 1 || !(y_in > -std::numeric_limits<double>::infinity())) {
          rp.status = "flat";
          rp.text = "at level " + std::to_string(level) + " distinct points share the performance " + short_value(y_in) +
                    " across the split (" + std::to_string(tied.size()) + " points at that value)";
          rp.active = false;
          continue;
        }
        rp.b = y_in;  // every copy of that state is above it: the level's probability is their share
        P = static_cast<double>(std::count_if(rp.y.begin(), rp.y.end(), [&](double v) { return v >= rp.b; })) / static_cast<double>(N);
      }
      rp.p_acc *= P;
      if (k == 0) r.thresholds.push_back(rp.b);
      if (!o.quiet)
        progress << "estimate: replicate " << k << ", level " << level << ", threshold b = " << rp.b << ", p so far " << rp.p_acc << "\n";
      // Seeds: the Nc highest; the seeds' spread per axis scales the proposal.
      rp.cz.assign(uNc, {});
      rp.cy.assign(uNc, 0.0);
      rp.nz.assign(uN, {});
      rp.ny.assign(uN, 0.0);
      rp.sigma_hat.assign(m, 1.0);
      for (std::size_t c = 0; c < uNc; ++c) {
        rp.cz[c] = rp.z[order[c]];
        rp.cy[c] = rp.y[order[c]];
        rp.nz[c * uNs] = rp.cz[c];
        rp.ny[c * uNs] = rp.cy[c];
      }
      if (Nc > 1)
        for (std::size_t j = 0; j < m; ++j) {
          double s1 = 0, s2 = 0;
          for (const auto& zc : rp.cz) s1 += zc[j];
          s1 /= static_cast<double>(Nc);
          for (const auto& zc : rp.cz) s2 += (zc[j] - s1) * (zc[j] - s1);
          rp.sigma_hat[j] = std::sqrt(s2 / static_cast<double>(Nc - 1));
        }
      rp.acc_sum = 0;
      rp.acc_n = 0;
      growing.push_back(k);
    }
    if (growing.empty()) break;
    // Conditional sampling: candidate v = ρ z + σ ξ per axis (σ = min(1, λ σ̂), ρ = √(1 − σ²)), which
    // leaves the standard normal density invariant; accepted when it stays at or above b. λ moves
    // toward the target acceptance after every step of all chains (log λ += (â − a*)/√i).
    for (long t = 1; t < Ns; ++t) {
      std::vector<std::vector<double>> cand_u, cand_z;
      for (std::size_t k : growing) {
        auto& rp = reps[k];
        std::vector<double> sigma(m), rho(m);
        for (std::size_t j = 0; j < m; ++j) {
          sigma[j] = std::min(1.0, rp.lambda * rp.sigma_hat[j]);
          rho[j] = std::sqrt(1.0 - sigma[j] * sigma[j]);
        }
        for (std::size_t c = 0; c < uNc; ++c) {
          const auto id = ((static_cast<std::uint64_t>(k) * 128 + static_cast<std::uint64_t>(level)) * static_cast<std::uint64_t>(Nc) + c) *
                              static_cast<std::uint64_t>(Ns) + static_cast<std::uint64_t>(t);
          const RandomStream rs(pr.seed, id, "subset/conditional");
          std::vector<double> v(m);
          for (std::size_t j = 0; j < m; ++j) v[j] = rho[j] * rp.cz[c][j] + sigma[j] * rs.normal(j);
          cand_u.push_back(to_unit(v));
          cand_z.push_back(std::move(v));
        }
      }
      const auto yc = pr.eval(cand_u, level + 1, std::vector<double>(cand_u.size(), 1.0));
      std::size_t q = 0;
      for (std::size_t k : growing) {
        auto& rp = reps[k];
        long accepted = 0;
        for (std::size_t c = 0; c < uNc; ++c, ++q) {
          if (yc[q] >= rp.b) {
            rp.cz[c] = std::move(cand_z[q]);
            rp.cy[c] = yc[q];
            ++accepted;
          }
          rp.nz[c * uNs + static_cast<std::size_t>(t)] = rp.cz[c];
          rp.ny[c * uNs + static_cast<std::size_t>(t)] = rp.cy[c];
        }
        const double a = static_cast<double>(accepted) / static_cast<double>(Nc);
        rp.acc_sum += a;
        ++rp.acc_n;
        rp.lambda = std::clamp(std::exp(std::log(rp.lambda) + (a - o.target_acceptance) / std::sqrt(static_cast<double>(t))), 1e-3, 1e3);
      }
    }
    if (acc_level.size() <= static_cast<std::size_t>(level)) {
      acc_level.resize(static_cast<std::size_t>(level) + 1, 0.0);
      lam_level.resize(static_cast<std::size_t>(level) + 1, 0.0);
      acc_count.resize(static_cast<std::size_t>(level) + 1, 0);
    }
    for (std::size_t k : growing) {
      auto& rp = reps[k];
      rp.z = std::move(rp.nz);
      rp.y = std::move(rp.ny);
      acc_level[static_cast<std::size_t>(level)] += rp.acc_n ? rp.acc_sum / rp.acc_n : 0.0;
      lam_level[static_cast<std::size_t>(level)] += rp.lambda;
      ++acc_count[static_cast<std::size_t>(level)];
    }
  }
  for (std::size_t l = 0; l < acc_level.size(); ++l) {
    r.acceptance.push_back(acc_count[l] ? acc_level[l] / acc_count[l] : 0.0);
    r.spread.push_back(acc_count[l] ? lam_level[l] / acc_count[l] : 0.0);
  }
  r.highest = -std::numeric_limits<double>::infinity();
  for (const auto& rp : reps) r.highest = std::max(r.highest, rp.highest);
  // Any replicate without an estimate: none for the whole (flat before not reached).
  for (const char* st : {"flat", "not_reached"})
    for (std::size_t k = 0; k < reps.size(); ++k)
      if (reps[k].status == st && r.status == "estimate") {
        r.status = st;
        if (r.status == "flat")
          r.stop = "flat: " + reps[k].text + " (replicate " + std::to_string(k) +
                   "): subset simulation cannot rank points there (a failure on a status, a discrete parameter or another "
                   "piecewise constant index); use --method monte_carlo";
        else
          r.stop = "not reached: the highest value seen is " + short_value(reps[k].highest) + " at level " +
                   std::to_string(reps[k].level) + " (replicate " + std::to_string(k) + ", the threshold is 1; --max-levels " +
                   std::to_string(o.max_levels) + "): p is below what these levels reach, or the failure cannot happen; "
                   "raise --max-levels or --p-level";
      }
  if (r.status != "estimate") {
    r.p = r.lo = r.hi = 0;
    r.cov = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // The replicates' mean; the interval for a lognormal mean (Cox): ln p_k's mean ℓ and variance s²,
  // exp(ℓ + s²/2 ± t √(s²/R + s⁴/(2(R − 1)))).
  double mean = 0, lmean = 0;
  for (const auto& rp : reps) {
    r.replicate_p.push_back(rp.p);
    mean += rp.p;
    lmean += std::log(rp.p);
  }
  const double dR = static_cast<double>(R);
  mean /= dR;
  lmean /= dR;
  double var = 0, lvar = 0;
  for (const auto& rp : reps) {
    var += (rp.p - mean) * (rp.p - mean);
    lvar += (std::log(rp.p) - lmean) * (std::log(rp.p) - lmean);
  }
  var /= dR - 1.0;
  lvar /= dR - 1.0;
  r.p = mean;
  r.cov = std::sqrt(var / dR) / mean;
  const double half = tq(o.confidence, dR - 1.0) * std::sqrt(lvar / dR + lvar * lvar / (2.0 * (dR - 1.0)));
  r.lo = std::exp(lmean + 0.5 * lvar - half);
  r.hi = std::min(1.0, std::exp(lmean + 0.5 * lvar + half));
  r.stop = "the failure threshold was reached by " + std::to_string(R) + " replicates at levels";
  for (const auto& rp : reps) {
    r.stop += " " + std::to_string(rp.level);
    r.failures += rp.failures;
  }
  return r;
}

}  // namespace sasmc::est
