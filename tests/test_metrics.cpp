// Indices of section 6-2 (PAPER_NOTES conventions) on signals with closed-form values.
#include <gtest/gtest.h>

#include "sasmc/core/metrics.hpp"

using namespace sasmc;

namespace {
constexpr long N = 10000;
constexpr double dt = 1e-3, Tf = 10.0;
}

TEST(Indices, ClosedFormSignals) {
  const double a = 0.3, b = 0.02, c = -4.0, d = 1.5;
  IndexAccumulator<2, 1> acc(N, dt);
  for (long k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Vec<2> e(a * t, -b);
    const Vec<2> u = k == 0 ? Vec<2>(0.0, 0.0) : Vec<2>(c, (k % 2 ? -d : d));
    acc.add(k, e, Vec<2>(3.0 * t, 4.0 * t), u);
  }
  const auto x = acc.finish(Vec<1>(0.25));
  const double Nd = static_cast<double>(N);
  const double sum_e2 = a * a * dt * dt * dt * Nd * (Nd + 1) * (2 * Nd + 1) / 6.0 + b * b * Tf;
  EXPECT_NEAR(x.L2_e, std::sqrt(sum_e2 / Tf), 1e-12);
  EXPECT_NEAR(x.eM[0], a * Tf, 1e-12);
  EXPECT_NEAR(x.eM[1], b, 1e-15);
  EXPECT_NEAR(x.eF[0], a * Tf, 1e-12);
  EXPECT_NEAR(x.eF[1], b, 1e-15);
  // (1/3) Σ_{k=7001}^{10000} a k dt · dt
  EXPECT_NEAR(x.Lef[0], a * dt * dt / 3.0 * (3000.0 * (7001.0 + 10000.0) / 2.0), 1e-12);
  EXPECT_NEAR(x.Lef[1], b, 1e-12);
  EXPECT_NEAR(x.Lu[0], std::abs(c), 1e-12);
  EXPECT_NEAR(x.Lu[1], d, 1e-12);
  // u_0 = 0: one jump of |c| in N steps; joint 2 alternates ±d after the first jump of d.
  EXPECT_NEAR(x.Ldu[0], std::abs(c) / Nd, 1e-15);
  EXPECT_NEAR(x.Ldu[1], (d + 2.0 * d * (Nd - 1)) / Nd, 1e-12);
  EXPECT_NEAR(x.xi_max, 5.0 * Tf, 1e-12);
  EXPECT_DOUBLE_EQ(x.beta_hat_E_final[0], 0.25);
}

// The final window of e^F includes t = 7 s (k = N − 3000); L[e_f] starts one sample later.
TEST(Indices, FinalWindowBoundaries) {
  auto run_spike = [](long at) {
    IndexAccumulator<2, 1> acc(N, dt);
    for (long k = 0; k <= N; ++k) acc.add(k, Vec<2>(k == at ? 1.0 : 0.0, 0.0), Vec<2>::Zero(), Vec<2>::Zero());
    return acc.finish(Vec<1>::Zero());
  };
  auto x = run_spike(7000);
  EXPECT_EQ(x.eF[0], 1.0);
  EXPECT_EQ(x.Lef[0], 0.0);
  x = run_spike(6999);
  EXPECT_EQ(x.eF[0], 0.0);
  EXPECT_EQ(x.eM[0], 1.0);
  x = run_spike(7001);
  EXPECT_NEAR(x.Lef[0], dt / 3.0, 1e-15);
  x = run_spike(0);  // k = 0 counts for e^M but not in the right-endpoint sums
  EXPECT_EQ(x.eM[0], 1.0);
  EXPECT_EQ(x.L2_e, 0.0);
}

TEST(Indices, InvalidSetupIsRejected) {
  EXPECT_THROW((IndexAccumulator<2, 1>(0, dt)), InputError);
  EXPECT_THROW((IndexAccumulator<2, 1>(N, -dt)), InputError);
  EXPECT_THROW((IndexAccumulator<2, 1>(100, dt)), InputError);  // window 3 s longer than T_f = 0.1 s
}
