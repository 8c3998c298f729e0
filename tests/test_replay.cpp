// Controller replay (hw_replay/replay.hpp): sim → log → replay is bit-exact; the DFKI recordings
// replay through the unchanged controller on the DFKI model, finite, deterministic, with the
// projected estimate inside its box.
#include <gtest/gtest.h>

#include "source_dir.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/hw_replay/log_indices.hpp"
#include "sasmc/hw_replay/log_trajectory.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/hw_replay/run_log.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {
namespace {

const std::string dfki = sasmc::test::source_dir() + "/../shared/data/dfki_double_pendulum_sysid/";

TEST(Replay, SimLogReplayIsBitExact) {
  const RunSetup s = paper_sim();
  for (const char* name : {"SASMC I", "SASMC II", "AC(i)"}) {
    const auto p = scara_preset(name, GainSet::simulation);
    const Controller<Scara2> ctrl(p);
    SimOptions opt = s.options;
    opt.record = true;
    const auto run = simulate(s.plant, ctrl, s.trajectory, s.q0, s.q0_dot, opt);
    const std::string f = ::testing::TempDir() + "replay.csv";
    write_run_log(f, run, opt.dt);
    const auto r = replay_controller(f, run_log_map<2, 2, 1>(), ctrl, s.trajectory, false);
    EXPECT_EQ(r.rows, 10001) << name;
    ASSERT_TRUE(r.has_logged_tau);
    EXPECT_EQ(r.max_tau_diff, 0.0) << name << " at t = " << r.max_tau_diff_time;
    EXPECT_EQ(r.beta_hat_E_final[0], run.indices.beta_hat_E_final[0]) << name;
    if (p.adaptation.kind == AdaptationKind::projection) {
      EXPECT_GE(r.omega_margin, 0.0);
    }
    EXPECT_EQ(r.jitter.long_steps, 0);
  }
}

TEST(Replay, DfkiLogsThroughTheUnchangedController) {
  const DfkiArm truth = load_dfki_arm(dfki + "design_C.0_model_3.0_parameters.yml");
  const Controller<DfkiArm> ctrl(dfki_sasmc1(truth));
  for (const char* file : {"design_C.0_sysid_trajectory_00.csv", "design_C.0_sysid_trajectory_02.csv"}) {
    const ReplayReport a = replay_controller(dfki + file, ColumnMap::dfki(), ctrl, DfkiHanging{}, false, nullptr);
    const ReplayReport b = replay_controller(dfki + file, ColumnMap::dfki(), ctrl, DfkiHanging{}, false, nullptr);
    EXPECT_TRUE(a.finite) << file;
    EXPECT_GE(a.omega_margin, 0.0) << file;       // (36): β̂_E stays in its box
    EXPECT_EQ(a.beta_hat_E_final, b.beta_hat_E_final);  // deterministic
    EXPECT_EQ(a.max_tau, b.max_tau);
    EXPECT_TRUE(a.has_logged_tau);                 // tau_con: a feed-forward, not this controller
    EXPECT_GT(a.max_tau_diff, 0.0);
    EXPECT_GT(a.jitter.long_steps, 0);             // the long steps are flagged
  }
}

}  // namespace
}  // namespace sasmc

namespace sasmc {
namespace {

// Mode b: the indices from a log sasmc wrote are the simulation's, to the rounding of Δt.
TEST(Replay, IndicesFromALogAreTheSimulations) {
  const RunSetup s = paper_sim();
  const auto p = scara_preset("SASMC II", GainSet::simulation);
  const Controller<Scara2> ctrl(p);
  SimOptions opt = s.options;
  opt.record = true;
  const auto run = simulate(s.plant, ctrl, s.trajectory, s.q0, s.q0_dot, opt);
  const std::string f = ::testing::TempDir() + "indices.csv";
  write_run_log(f, run, opt.dt);
  // The log's measured q equal the true q here (exact sensors); u is the applied torque.
  ColumnMap m;
  for (const auto& c : run_log_columns<2, 2, 1>())
    if (c != "q1" && c != "q2" && c != "u1" && c != "u2") m.ignored.push_back(c);
  const auto r = log_indices<2>(f, m, s.trajectory);
  EXPECT_EQ(r.rows, 10001);
  const auto& a = r.indices;
  const auto& b = run.indices;
  auto rel = [](double x, double y) { return std::abs(x - y) / std::max(std::abs(y), 1e-300); };
  EXPECT_LT(rel(a.L2_e, b.L2_e), 1e-9);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.eM[i], b.eM[i]);
    EXPECT_EQ(a.eF[i], b.eF[i]);
    EXPECT_LT(rel(a.Lef[i], b.Lef[i]), 1e-9);
    EXPECT_LT(rel(a.Lu[i], b.Lu[i]), 1e-9);
    EXPECT_LT(rel(a.Ldu[i], b.Ldu[i]), 1e-12);
  }
}


// The controller replays a DFKI run along the log's own q_d. A swing simulated on the DFKI model
// (dfki_swing_options: delay 0, so the logged tau_cmd is the torque computed from the same row) is
// written with q_d, q_d_dot and q_d_ddot; replayed with all three from the log it gives the logged
// torques bit for bit; with q_d alone (derivatives by Savitzky-Golay at the log's timestamps) it
// stays close; with q_d = 0 (what the replay used before it read q_d from the log) it is far off.
TEST(Replay, DfkiSwingAlongTheLogsDesiredTrajectory) {
  const DfkiArm truth = load_dfki_arm(dfki + "design_C.0_model_3.0_parameters.yml");
  const Controller<DfkiArm> ctrl(dfki_sasmc1(truth));
  const Plant<DfkiArm> plant{truth, {}};
  const DfkiSwing traj;
  SimOptions opt = dfki_swing_options();
  opt.T_f = 4.0;
  opt.record = true;
  const auto d0 = traj(0.0);
  const auto run = simulate(plant, ctrl, traj, d0.q_d, d0.q_d_dot, opt);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  std::vector<std::string> cols = {"q1", "q2", "q_dot1", "q_dot2", "tau1", "tau2", "q_d1", "q_d2",
                                   "q_d_dot1", "q_d_dot2", "q_d_ddot1", "q_d_ddot2", "dt_ctrl"};
  const std::string f = ::testing::TempDir() + "dfki_swing.csv";
  {
    LogWriter w(f, cols);
    for (const auto& r : run.series) {
      const auto d = traj(r.t);
      w.row(r.t, {r.q_meas[0], r.q_meas[1], r.q_dot_meas[0], r.q_dot_meas[1], r.tau_cmd[0], r.tau_cmd[1], d.q_d[0], d.q_d[1],
                  d.q_d_dot[0], d.q_d_dot[1], d.q_d_ddot[0], d.q_d_ddot[1], opt.dt});
    }
    w.close();
  }
  ColumnMap all;
  for (const auto& c : cols) all.source[c] = c;
  auto has = [&](const std::string& c) { return all.source.count(c) > 0; };
  const auto full = LogTrajectory<2>::load(f, all, has, false, SgOptions{});
  ASSERT_TRUE(full.derivatives_from_log());
  const ReplayReport exact = replay_controller(f, all, ctrl, full, false);
  EXPECT_EQ(exact.max_tau_diff, 0.0) << "at t = " << exact.max_tau_diff_time;

  // q_d only: the derivatives from the Savitzky-Golay fit (half-width 25, degree 3 at 1 ms).
  auto only_q_d = [&](const std::string& c) { return has(c) && c.rfind("q_d_", 0) != 0; };
  const auto fitted = LogTrajectory<2>::load(f, all, only_q_d, false, SgOptions{});
  ASSERT_FALSE(fitted.velocity_from_log());
  const auto d = fitted(1.0), e = traj(1.0);
  EXPECT_EQ(d.q_d, e.q_d);
  EXPECT_LT((d.q_d_dot - e.q_d_dot).norm(), 1e-6 * e.q_d_dot.norm());
  EXPECT_LT((d.q_d_ddot - e.q_d_ddot).norm(), 1e-3 * e.q_d_ddot.norm());
  const ReplayReport close = replay_controller(f, all, ctrl, fitted, false);
  const ReplayReport hanging = replay_controller(f, all, ctrl, DfkiHanging{}, false);
  // The largest difference is at the log's ends, where the first and last half-width rows take
  // the derivatives of the nearest centred fit (log_trajectory.hpp): there q̈_d is off by about
  // q⃛_d x 25 ms. It is still far closer than the q_d = 0 replay.
  EXPECT_GT(close.max_tau_diff, 0.0);
  EXPECT_GT(hanging.max_tau_diff, 5.0 * close.max_tau_diff)
      << "SG " << close.max_tau_diff << " at t = " << close.max_tau_diff_time << ", q_d = 0 " << hanging.max_tau_diff;
  // A log without q_d columns is refused for a log reference.
  auto none = [&](const std::string& c) { return has(c) && c.rfind("q_d", 0) != 0; };
  EXPECT_THROW(LogTrajectory<2>::load(f, all, none, false, SgOptions{}), InputError);
}

}  // namespace
}  // namespace sasmc
