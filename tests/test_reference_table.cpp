// The shared reference table (core/reference_table.hpp): it holds the
// paper trajectory's own bits at every time the RK4 loop asks for, and a run with it equals a run
// without it bit for bit, on every path (sampled and continuous, a worst-case term, substeps, an
// adaptive stepper that misses the table, a table of another grid).
#include <bit>
#include <cstdint>

#include <gtest/gtest.h>

#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/integrator.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {
namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_bits(const Desired<2>& a, const Desired<2>& b) {
  for (int i = 0; i < 2; ++i)
    if (!same_bits(a.q_d[i], b.q_d[i]) || !same_bits(a.q_d_dot[i], b.q_d_dot[i]) || !same_bits(a.q_d_ddot[i], b.q_d_ddot[i]))
      return false;
  return true;
}

// Every time the sampled loop and Boost.Odeint's RK4 ask for is in the table, with exact()'s bits.
TEST(ReferenceTable, HoldsEveryTimeTheRk4LoopAsksWithTheTrajectorysBits) {
  for (const int substeps : {1, 3}) {
    SimOptions o;
    o.T_f = 2.0;
    o.integrator.substeps = substeps;
    const auto table = paper_reference(o, true);
    ASSERT_TRUE(table);
    long asked = 0, missing = 0, wrong = 0;
    auto probe = [&](double t) {
      ++asked;
      const Desired<2>* d = table->find(t);
      if (!d) ++missing;
      else if (!same_bits(*d, PaperTrajectory::exact(t))) ++wrong;
    };
    Integrator<Vec<1>> integ(o.integrator, o.dt);
    auto sys = [&](const Vec<1>& x, Vec<1>& dx, double t) { probe(t); dx = -x; };
    Vec<1> x = Vec<1>::Ones();
    long steps = 0;
    for (long k = 0; k <= o.samples(); ++k) {
      const double t = static_cast<double>(k) * o.dt;  // as run_sampled computes it
      probe(t);
      if (k == o.samples()) break;
      ASSERT_TRUE(integ.step_interval(sys, x, t, t + o.dt, steps));
    }
    EXPECT_EQ(asked, o.samples() + 1 + 4 * substeps * o.samples()) << "substeps " << substeps;
    EXPECT_EQ(missing, 0) << "substeps " << substeps << ": times the table does not hold";
    EXPECT_EQ(wrong, 0) << "substeps " << substeps;
  }
  // Without stages only the sample times; a time off the grid is not found.
  SimOptions o;
  o.T_f = 1.0;
  const auto samples_only = paper_reference(o, false);
  EXPECT_TRUE(samples_only->find(0.5));
  EXPECT_FALSE(samples_only->find(0.0005));
  EXPECT_FALSE(samples_only->find(0.25 + 1e-9));
  EXPECT_FALSE(samples_only->find(-1.0));
  EXPECT_FALSE(samples_only->find(5.0));
  EXPECT_EQ(samples_only->entries(), static_cast<std::size_t>(o.samples() + 1));
}

void expect_same_run(const ScaraRun& a, const ScaraRun& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.integrator_steps, b.integrator_steps) << what;
  const auto fa = flatten(a.indices), fb = flatten(b.indices);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i)
    EXPECT_TRUE(same_bits(fa[i].second, fb[i].second)) << what << ": " << fa[i].first << " " << fa[i].second << " vs " << fb[i].second;
}

// A run with the table and one without give the same bits.
TEST(ReferenceTable, RunWithTheTableEqualsTheRunWithoutItBitForBit) {
  const RunSetup base = paper_sim();
  // For the sample times alone one set-up's few runs compute q_d (cheaper than a 2.4 MB table);
  // the variants below give themselves the table the sweep would share.
  EXPECT_FALSE(base.trajectory.table) << "paper_sim() needs no stage times";
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.8;
  struct Variant {
    const char* what;
    LoopMode mode;
    StepperKind stepper;
    int substeps;
    bool worst;
  };
  const Variant variants[] = {{"sampled rk4", LoopMode::sampled, StepperKind::rk4, 1, false},
                              {"sampled rk4 worst case", LoopMode::sampled, StepperKind::rk4, 1, true},
                              {"sampled rk4 x3 worst case", LoopMode::sampled, StepperKind::rk4, 3, true},
                              {"continuous rk4", LoopMode::continuous, StepperKind::rk4, 2, false},
                              {"sampled dopri5 worst case", LoopMode::sampled, StepperKind::dopri5, 1, true}};
  for (const auto& v : variants) {
    RunSetup s = base;
    s.options.T_f = 1.0;
    s.options.mode = v.mode;
    s.options.integrator.stepper = v.stepper;
    s.options.integrator.substeps = v.substeps;
    s.options.integrator.abs_tol = s.options.integrator.rel_tol = 1e-8;
    if (v.worst) s.plant.effects.disturbances = {w};
    RunSetup plain = s;
    plain.trajectory.table.reset();
    s.trajectory.table = paper_reference(s.options, reference_needs_stages(s.plant.effects, s.options));
    ASSERT_TRUE(s.trajectory.table);
    for (const auto& c : s.cases) {
      if (c.name != "SASMC II" && c.name != "SSMC I(ii)") continue;
      expect_same_run(run_case_generic(s, c, s.options), run_case_generic(plain, c, plain.options), std::string(v.what) + ", " + c.name);
    }
  }
}

// make_setup takes a sweep's shared table only when it fits the scenario's grid.
TEST(ReferenceTable, MakeSetupSharesATableOnlyOfItsGrid) {
  Scenario sc;
  sc.sim.T_f = 1.0;
  const auto fits = paper_reference(sc.sim, true);
  EXPECT_EQ(make_setup(sc, fits).trajectory.table, fits);
  SimOptions other = sc.sim;
  other.dt = 2e-3;
  const auto coarse = paper_reference(other, true);
  // Not fitting: a table of its own when its runs ask for the stage times, none for sample times.
  EXPECT_FALSE(make_setup(sc, coarse).trajectory.table);
  Scenario worst = sc;
  Disturbance<2> w;
  w.kind = DisturbanceKind::worst_case;
  w.rho = 0.5;
  worst.effects.disturbances = {w};
  const RunSetup s = make_setup(worst, coarse);
  ASSERT_TRUE(s.trajectory.table);
  EXPECT_NE(s.trajectory.table, coarse);
  EXPECT_EQ(s.trajectory.table->dt(), 1e-3);
  EXPECT_TRUE(s.trajectory.table->stages());
  // A grid too large to keep gets no table (the exact trajectory is used).
  SimOptions huge = sc.sim;
  huge.T_f = 1000.0;
  EXPECT_FALSE(paper_reference(huge, true));
}

}  // namespace
}  // namespace sasmc
