// A sweep's design (sweep.hpp): the points of random, Latin hypercube, Sobol and grid designs in the
// unit cube, mapped to parameter values through each parameter's distribution, and the ties.
#include <algorithm>
#include <cmath>

#include <boost/math/distributions/normal.hpp>
#include <boost/random/sobol.hpp>

#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc {

namespace {

// Inverse CDF of a parameter's distribution at u ∈ [0, 1).
double map_unit(const SweepParameter& p, double u) {
  switch (p.distribution) {
    case Distribution::fixed: return p.value;
    case Distribution::uniform: return p.low + u * (p.high - p.low);
    case Distribution::log_uniform: return std::exp(std::log(p.low) + u * (std::log(p.high) - std::log(p.low)));
    case Distribution::normal: {
      const boost::math::normal_distribution<double> nd(p.mean, p.sd);
      return boost::math::quantile(nd, std::clamp(u, 1e-16, 1.0 - 1e-16));
    }
    case Distribution::truncated_normal: {
      const boost::math::normal_distribution<double> nd(p.mean, p.sd);
      const double a = boost::math::cdf(nd, p.low), b = boost::math::cdf(nd, p.high);
      return std::clamp(boost::math::quantile(nd, std::clamp(a + u * (b - a), 1e-16, 1.0 - 1e-16)), p.low, p.high);
    }
    case Distribution::integer_uniform: {
      const double n = p.high - p.low + 1.0;
      return p.low + std::min(n - 1.0, std::floor(u * n));
    }
    case Distribution::choice:
    case Distribution::grid: {
      const auto k = std::min(p.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(p.values.size())));
      return p.values[k];
    }
  }
  return p.value;
}

}  // namespace

namespace {
void tie(const Sweep& s, std::vector<double>& out) {
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to >= 0) out[j] = out[static_cast<std::size_t>(s.parameters[j].tied_to)];
}
}  // namespace

std::vector<double> sample_point(const Sweep& s, long i) {
  std::vector<double> out(s.parameters.size());
  if (s.design == Design::grid) {
    long r = i;  // mixed-radix index, the first parameter varying fastest
    for (std::size_t j = 0; j < s.parameters.size(); ++j) {
      const auto& p = s.parameters[j];
      if (p.tied_to >= 0) continue;
      if (p.distribution == Distribution::fixed) { out[j] = p.value; continue; }
      const long m = static_cast<long>(p.values.size());
      out[j] = p.values[static_cast<std::size_t>(r % m)];
      r /= m;
    }
    tie(s, out);
    return out;
  }
  // The design's axes: the parameters with a distribution of their own (ties copy theirs).
  std::size_t axes = 0;
  for (const auto& p : s.parameters) axes += p.tied_to < 0;
  const auto d = static_cast<unsigned>(std::max<std::size_t>(1, axes));
  std::vector<double> u(s.parameters.size());
  if (s.design == Design::sobol) {
    // Point i of Sobol's sequence (skipping the origin), randomly shifted by the seed
    // (Cranley–Patterson rotation), so that different seeds give different designs.
    boost::random::sobol q(d);
    q.seed(static_cast<boost::uintmax_t>(i + 1));
    for (std::size_t j = 0; j < u.size(); ++j) {
      if (s.parameters[j].tied_to >= 0) continue;
      const double x = static_cast<double>(q()) / 18446744073709551616.0;  // 2^64
      const double shift = RandomStream(s.seed, 0, "sobol/" + s.parameters[j].name).uniform(0);
      u[j] = std::fmod(x + shift, 1.0);
    }
  } else if (s.design == Design::lhs) {
    // Latin hypercube: stratum π_j(i) of n for parameter j, π_j a seeded permutation computed
    // from sorting per-stratum keys (independent of thread and order), jittered in the stratum.
    for (std::size_t j = 0; j < u.size(); ++j) {
      if (s.parameters[j].tied_to >= 0) continue;
      const RandomStream perm(s.seed, 0, "lhs/" + s.parameters[j].name);
      // rank of key(i) among keys(0..n-1): O(n) per call
      const std::uint64_t ki = perm.bits(static_cast<std::uint64_t>(i));
      long rank = 0;
      for (long m = 0; m < s.samples; ++m) {
        const std::uint64_t km = perm.bits(static_cast<std::uint64_t>(m));
        rank += (km < ki) || (km == ki && m < i);
      }
      const double jitter = RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0);
      u[j] = (static_cast<double>(rank) + jitter) / static_cast<double>(s.samples);
    }
  } else {
    for (std::size_t j = 0; j < u.size(); ++j)
      if (s.parameters[j].tied_to < 0)
        u[j] = RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0);
  }
  for (std::size_t j = 0; j < u.size(); ++j)
    if (s.parameters[j].tied_to < 0) out[j] = map_unit(s.parameters[j], u[j]);
  tie(s, out);
  return out;
}

std::vector<std::size_t> design_axes(const Sweep& s) {
  std::vector<std::size_t> a;
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to < 0 && s.parameters[j].distribution != Distribution::fixed) a.push_back(j);
  return a;
}

std::vector<double> values_at(const Sweep& s, const std::vector<double>& u_axes) {
  const auto axes = design_axes(s);
  std::vector<double> out(s.parameters.size());
  for (std::size_t j = 0; j < s.parameters.size(); ++j)
    if (s.parameters[j].tied_to < 0) out[j] = s.parameters[j].value;  // fixed (the axes are set below)
  for (std::size_t a = 0; a < axes.size(); ++a) out[axes[a]] = map_unit(s.parameters[axes[a]], u_axes[a]);
  tie(s, out);
  return out;
}

std::vector<double> random_unit_point(const Sweep& s, long i) {
  std::vector<double> u;
  for (std::size_t j : design_axes(s))
    u.push_back(RandomStream(s.seed, static_cast<std::uint64_t>(i), "design/" + s.parameters[j].name).uniform(0));
  return u;
}

}  // namespace sasmc
