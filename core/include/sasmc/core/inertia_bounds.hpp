// Property 1 of Yao & Tomizuka (1996): k' I <= M(q) <= k'' I over all q, for every payload in a
// range. The theorem bounds (13), (15), (19), (23), (43) need k' and k'' of the true plant.
//
// How they are computed. M depends on the joint angles q_2..q_n only (q_1 rotates the whole arm),
// and M is affine in the payload (Property 3: M is linear in β). λmin(M) is concave and λmax(M)
// convex on an affine family, so over a payload interval the extremes are at its end points.
// Over q, each revolute angle in [-π, π] is scanned on a grid and every grid minimum/maximum is
// refined by golden-section search in each coordinate, to about 1e-12 in q.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/model.hpp"

namespace sasmc {

struct InertiaBounds {
  double k_prime;         // k'  = min over q, payload of λmin(M)
  double k_double_prime;  // k'' = max over q, payload of λmax(M)
};

namespace detail {
// Minimise f on [a, b] by golden-section search (f unimodal near the bracket).
inline double golden_min(const std::function<double(double)>& f, double a, double b, double& fx) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 200 && (b - a) > 1e-13; ++it) {
    if (fc < fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c); }
    else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d); }
  }
  const double x = 0.5 * (a + b);
  fx = f(x);
  return x;
}
}  // namespace detail

// Extreme eigenvalues of M(q) for one model instance over all q (grid + refinement).
template <RobotModel Model>
InertiaBounds inertia_bounds(const Model& model, int grid = 720) {
  constexpr int n = Model::n;
  static_assert(n <= 4, "grid scan over q_2..q_n is exponential in n; add a model-specific bound");
  const double lo_q = -std::numbers::pi, hi_q = std::numbers::pi;
  const double h = (hi_q - lo_q) / grid;
  auto lam = [&](const Vec<n>& q, bool want_min) {
    Eigen::SelfAdjointEigenSolver<Mat<n, n>> es(model.M(q), Eigen::EigenvaluesOnly);
    return want_min ? es.eigenvalues()[0] : es.eigenvalues()[n - 1];
  };
  InertiaBounds out{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (int pass = 0; pass < 2; ++pass) {
    const bool want_min = (pass == 0);
    const double sgn = want_min ? 1.0 : -1.0;  // minimise sgn·λ
    // Scan the grid over q_2..q_n (q_1 fixed at 0).
    int total = 1;
    for (int j = 1; j < n; ++j) total *= grid;
    Vec<n> best_q = Vec<n>::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (int idx = 0; idx < total; ++idx) {
      Vec<n> q = Vec<n>::Zero();
      int r = idx;
      for (int j = 1; j < n; ++j) { q[j] = lo_q + h * (r % grid); r /= grid; }
      const double v = sgn * lam(q, want_min);
      if (v < best) { best = v; best_q = q; }
    }
    // Coordinate-wise golden refinement around the best grid point.
    for (int sweep = 0; sweep < 3; ++sweep) {
      for (int j = 1; j < n; ++j) {
        auto f = [&](double x) { Vec<n> q = best_q; q[j] = x; return sgn * lam(q, want_min); };
        double fx = 0.0;
        const double x = detail::golden_min(f, best_q[j] - h, best_q[j] + h, fx);
        if (fx < best) { best = fx; best_q[j] = x; }
      }
    }
    if (want_min) out.k_prime = best; else out.k_double_prime = -best;
  }
  if (!(out.k_prime > 0.0))
    throw InputError("M(q)", "λmin = " + format_value(out.k_prime), "a positive definite inertia (Property 1)");
  return out;
}

// Over a payload interval [m_lo, m_hi]: end points suffice (see the header comment).
template <RobotModel Model, typename MakeModel>
InertiaBounds inertia_bounds_over_payload(MakeModel&& make_model, double m_lo, double m_hi, int grid = 720) {
  require_finite("payload lower bound", m_lo);
  require_finite("payload upper bound", m_hi);
  if (m_hi < m_lo) throw InputError("payload range", "[" + format_value(m_lo) + ", " + format_value(m_hi) + "]",
                                    "lower bound <= upper bound");
  const InertiaBounds a = inertia_bounds<Model>(make_model(m_lo), grid);
  const InertiaBounds b = inertia_bounds<Model>(make_model(m_hi), grid);
  return {std::min(a.k_prime, b.k_prime), std::max(a.k_double_prime, b.k_double_prime)};
}

}  // namespace sasmc
