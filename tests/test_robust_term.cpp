// Robust terms (11), (18), (22): the inequalities their theorems rest on, checked pointwise.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "generators.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/robust_term.hpp"

using namespace sasmc;
using sasmc::testing::real_in;
using sasmc::testing::vec_in;

namespace {
RobustParams<2> smoothing2(double phi, double eps1, double eps2, Vec<2> K) {
  RobustParams<2> p;
  p.kind = RobustKind::smoothing2;
  p.phi = {phi, 0.0};
  p.epsilon1 = eps1;
  p.epsilon2 = eps2;
  p.K_tau_s = K.asDiagonal();
  return p;
}
// ξ of random magnitude over many decades (the regions of (22) are ‖ξ‖ ~ φ_h).
rc::Gen<Vec<2>> xi_gen() {
  return rc::gen::map(rc::gen::tuple(vec_in<2>(-1, 1), real_in(-8, 2, -3)), [](const std::tuple<Vec<2>, double>& t) {
    return Vec<2>(std::get<0>(t) * std::pow(10.0, std::get<1>(t)));
  });
}
}  // namespace

// (24): h‖ξ‖ + ξᵀ τ_s'' <= (1 + ε2) φ for every ξ (Theorem 3).
RC_GTEST_PROP(Theorem3, PointwiseInequality24, ()) {
  const double phi = *real_in(1e-3, 200, 20), eps1 = *real_in(1e-3, 10, 1), eps2 = *real_in(1e-3, 5, 0.5);
  const double h = *real_in(0, 500, 7);
  const Vec<2> K = *vec_in<2>(1e-2, 1e3, 100);
  const Vec<2> xi = *xi_gen();
  const auto p = smoothing2(phi, eps1, eps2, K);
  const Vec<2> tau = robust_term(p, xi, h, 0.0);
  RC_ASSERT(h * xi.norm() + xi.dot(tau) <= (1.0 + eps2) * phi * (1.0 + 1e-12) + 1e-12);
}

// (20): h‖ξ‖ + ξᵀ τ_s' <= φ/(4 α1) for smoothing 1 (the step of Theorem 2 behind (19)).
RC_GTEST_PROP(Theorem2, PointwiseInequality20, ()) {
  RobustParams<2> p;
  p.kind = RobustKind::smoothing1;
  p.alpha1 = *real_in(1e-4, 1, 0.01);
  p.phi = {*real_in(1e-3, 20, 1), 0.0};
  const double h = *real_in(0, 500, 7);
  const Vec<2> xi = *xi_gen();
  const Vec<2> tau = robust_term(p, xi, h, 0.0);
  RC_ASSERT(h * xi.norm() + xi.dot(tau) <= p.phi.phi0 / (4 * p.alpha1) * (1.0 + 1e-12) + 1e-12);
}

// (16): the ideal law (11) gives ξᵀ τ_v = −(h + ε) ‖ξ‖.
RC_GTEST_PROP(Theorem1, IdealLawOpposesXi, ()) {
  RobustParams<2> p;
  p.kind = RobustKind::ideal;
  p.epsilon = *real_in(1e-3, 10, 1);
  const double h = *real_in(0, 500, 7);
  const Vec<2> xi = *xi_gen();
  const Vec<2> tau = robust_term(p, xi, h, 0.0);
  RC_ASSERT(std::abs(xi.dot(tau) + (h + p.epsilon) * xi.norm()) <= 1e-12 * (1 + (h + p.epsilon) * xi.norm()));
}

// (22) is continuous across both region boundaries ‖ξ‖ = φ_h and ‖ξ‖ = (1 + ε2) φ_h.
TEST(SmoothingMethod2, ContinuousAtRegionBoundaries) {
  const auto p = smoothing2(20, 1, 0.5, Vec<2>(350, 40));
  const double h = 13.0, phi_h = 20.0 / (h + 1.0);
  const Vec<2> dir = Vec<2>(0.6, 0.8);
  for (double r : {phi_h, 1.5 * phi_h}) {
    const Vec<2> a = robust_term(p, Vec<2>(dir * r * (1 - 1e-12)), h, 0.0);
    const Vec<2> b = robust_term(p, Vec<2>(dir * r * (1 + 1e-12)), h, 0.0);
    EXPECT_LT((a - b).norm(), 1e-8 * (1 + a.norm())) << "at |xi| = " << r;
  }
  // Inside: exactly −K_τs ξ; outside: exactly −h ξ/‖ξ‖.
  const Vec<2> xi_in = dir * 0.5 * phi_h, xi_out = dir * 3 * phi_h;
  EXPECT_LT((robust_term(p, xi_in, h, 0.0) + p.K_tau_s * xi_in).norm(), 1e-12);
  EXPECT_LT((robust_term(p, xi_out, h, 0.0) + h * dir).norm(), 1e-12);
}

// Remark 2: φ(t) = φ0 e^{−λ_φ t}.
TEST(BoundaryLayer, ExponentialDecay) {
  const BoundaryLayer phi{2.0, 3.0};
  EXPECT_DOUBLE_EQ(phi(0.0), 2.0);
  EXPECT_NEAR(phi(1.0), 2.0 * std::exp(-3.0), 1e-15);
  EXPECT_DOUBLE_EQ((BoundaryLayer{5.0, 0.0})(7.0), 5.0);
}

TEST(RobustParams, InvalidGainsNameTheParameter) {
  auto expect_field = [](RobustParams<2> p, const std::string& field) {
    try {
      p.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  auto s1 = scara_preset("SASMC I", GainSet::simulation).robust;
  auto s2 = scara_preset("SASMC II", GainSet::simulation).robust;
  auto b = s1; b.phi.phi0 = 0.0; expect_field(b, "phi");
  b = s1; b.phi.phi0 = -1.0; expect_field(b, "phi");
  b = s1; b.alpha1 = -0.01; expect_field(b, "alpha1");
  b = s2; b.epsilon2 = 0.0; expect_field(b, "epsilon2");
  b = s2; b.epsilon1 = -1.0; expect_field(b, "epsilon1");
  b = s2; b.K_tau_s(0, 1) = 5.0; expect_field(b, "K_tau_s");       // not symmetric
  b = s2; b.K_tau_s(1, 1) = -40.0; expect_field(b, "K_tau_s");     // not positive definite
  b = s1; b.h_f = -7.0; expect_field(b, "h_f");
  b = s1; b.phi.lambda_phi = -1.0; expect_field(b, "lambda_phi");
  auto smc = scara_preset("SMC", GainSet::simulation).robust;
  smc.epsilon = 0.0; expect_field(smc, "epsilon");
}
