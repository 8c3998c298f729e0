// Properties 1-3 of Yao & Tomizuka (1996) for the SCARA of eq. (45), checked against independent
// computations (DESIGN.md house style 5).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <numbers>

#include "generators.hpp"
#include "sasmc/core/inertia_bounds.hpp"
#include "sasmc/core/scara.hpp"

using namespace sasmc;
using sasmc::testing::real_in;
using sasmc::testing::vec_in;

namespace {
constexpr double pi = std::numbers::pi;
}

// Property 3, eq. (2): Y β = M q̈_r + C q̇_r + G for any reference vectors, to 1e-12.
RC_GTEST_PROP(Property3, RegressorMatchesDynamics, ()) {
  const double m_p = *real_in(0.0, 6.0, 0.0);
  const Vec<2> q = *vec_in<2>(-pi, pi), q_dot = *vec_in<2>(-10, 10), v = *vec_in<2>(-10, 10), a = *vec_in<2>(-50, 50);
  const Scara2 m = Scara2::with_payload(m_p);
  const Vec<2> lhs = Scara2::Y(q, q_dot, v, a) * m.beta();
  const Vec<2> rhs = m.M(q) * a + m.C(q, q_dot) * v + m.G(q);
  RC_ASSERT((lhs - rhs).norm() <= 1e-12 * (1.0 + rhs.norm()));
}

// Property 1: M(q) symmetric with k' I <= M(q) <= k'' I, k', k'' from inertia_bounds over the
// payload range, at random q and payloads inside the range.
TEST(Property1, BoundsEncloseRandomConfigurations) {
  const auto b = inertia_bounds_over_payload<Scara2>([](double m) { return Scara2::with_payload(m); }, 0.0, 6.0);
  ASSERT_GT(b.k_prime, 0.0);
  ASSERT_GT(b.k_double_prime, b.k_prime);
  rc::check("k' <= λ(M(q)) <= k''", [&] {
    const Scara2 m = Scara2::with_payload(*real_in(0.0, 6.0, 0.0));
    const Vec<2> q = *vec_in<2>(-4 * pi, 4 * pi);
    const Mat<2, 2> M = m.M(q);
    RC_ASSERT(M(0, 1) == M(1, 0));
    Eigen::SelfAdjointEigenSolver<Mat<2, 2>> es(M);
    RC_ASSERT(es.eigenvalues()[0] >= b.k_prime - 1e-12);
    RC_ASSERT(es.eigenvalues()[1] <= b.k_double_prime + 1e-12);
  });
}

// Independent computation of k', k'' for the SCARA: M is affine in cos q2 and in m_p separately,
// λmin concave / λmax convex in each, so the extremes sit at the corners cos q2 = ±1, m_p ∈ {0, 6}.
TEST(Property1, BoundsMatchCornerAnalysis) {
  double kmin = 1e300, kmax = -1e300;
  for (double q2 : {0.0, pi})
    for (double mp : {0.0, 6.0}) {
      Eigen::SelfAdjointEigenSolver<Mat<2, 2>> es(Scara2::with_payload(mp).M(Vec<2>(0.0, q2)));
      kmin = std::min(kmin, es.eigenvalues()[0]);
      kmax = std::max(kmax, es.eigenvalues()[1]);
    }
  const auto b = inertia_bounds_over_payload<Scara2>([](double m) { return Scara2::with_payload(m); }, 0.0, 6.0);
  EXPECT_NEAR(b.k_prime, kmin, 1e-12);
  EXPECT_NEAR(b.k_double_prime, kmax, 1e-12);
}

// Property 2: Ṁ − 2C is skew-symmetric; Ṁ from a central difference of M along q̇ (independent of C).
RC_GTEST_PROP(Property2, MdotMinus2CIsSkew, ()) {
  const Scara2 m = Scara2::with_payload(*real_in(0.0, 6.0, 0.0));
  const Vec<2> q = *vec_in<2>(-pi, pi), q_dot = *vec_in<2>(-10, 10), x = *vec_in<2>(-1, 1);
  const double h = 1e-6;
  const Mat<2, 2> M_dot = (m.M(q + h * q_dot) - m.M(q - h * q_dot)) / (2 * h);
  const Mat<2, 2> N = M_dot - 2.0 * m.C(q, q_dot);
  RC_ASSERT(std::abs(x.dot(N * x)) <= 1e-7 * (1.0 + q_dot.norm()));
  RC_ASSERT((N + N.transpose()).cwiseAbs().maxCoeff() <= 1e-7 * (1.0 + q_dot.norm()));
}

TEST(Scara2, PaperParametersAndPayloadCoefficients) {
  const Scara2 m = Scara2::with_payload(6.0);
  EXPECT_DOUBLE_EQ(m.p1(), 3.1623 + 0.194 * 6.0);
  EXPECT_DOUBLE_EQ(m.p2(), 0.1062 + 0.0644 * 6.0);
  EXPECT_DOUBLE_EQ(m.p3(), 0.17285 + 0.0864 * 6.0);
  EXPECT_THROW(Scara2::with_payload(std::nan("")), InputError);
}
