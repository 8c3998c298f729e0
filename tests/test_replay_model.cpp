// Replay modes c (model residual) and d (open-loop re-simulation), hw_replay/residual.hpp and
// resim.hpp, and their parts: the Savitzky–Golay differentiator on jittered timestamps, the
// streaming quantiles, the column-map file. Independent checks on sasmc's own logs (where the true
// f̃, payload and plant are known), golden values on the DFKI recordings.
#include <gtest/gtest.h>

#include <fstream>
#include <random>


#include "source_dir.hpp"
#include "sasmc/core/dfki_arm.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/hw_replay/column_map_toml.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/hw_replay/quantiles.hpp"
#include "sasmc/hw_replay/resim.hpp"
#include "sasmc/hw_replay/residual.hpp"
#include "sasmc/hw_replay/run_log.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {
namespace {

const std::string dfki = sasmc::test::source_dir() + "/../shared/data/dfki_double_pendulum_sysid/";

// A degree-p polynomial is reproduced exactly (value, first and second derivative) by the
// degree-p fit, on timestamps with ±40% jitter: the fit uses the true times.
TEST(SavitzkyGolay, ExactOnPolynomialsWithJitteredTimestamps) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  for (int degree : {2, 3, 4}) {
    SgOptions o;
    o.half_width = 6;
    o.degree = degree;
    SgDifferentiator<2, int> sg(o);
    auto poly = [&](double t, int d) {  // q1 = Σ c_e t^e up to the degree, q2 = its negative / 2
      const double c[] = {0.3, -1.2, 0.7, 0.25, -0.1};
      double v = 0.0;
      for (int e = d; e <= degree; ++e) {
        double f = c[e];
        for (int j = 0; j < d; ++j) f *= (e - j);
        v += f * std::pow(t, e - d);
      }
      return v;
    };
    double t = 0.0;
    int outputs = 0;
    for (int k = 0; k < 60; ++k) {
      t += 0.002 * (1.0 + jitter(rng));
      const Vec<2> q(poly(t, 0), -0.5 * poly(t, 0));
      if (const auto out = sg.push(t, q, k)) {
        ++outputs;
        EXPECT_EQ(out->payload, k - o.half_width);
        EXPECT_NEAR(out->q[0], poly(out->t, 0), 1e-10);
        EXPECT_NEAR(out->q_dot[0], poly(out->t, 1), 1e-7) << "degree " << degree;
        EXPECT_NEAR(out->q_ddot[0], poly(out->t, 2), 1e-4) << "degree " << degree;
        EXPECT_NEAR(out->q_ddot[1], -0.5 * poly(out->t, 2), 1e-4);
      }
    }
    EXPECT_EQ(outputs, 60 - 2 * o.half_width);
  }
  // A quartic is not reproduced by the quadratic fit (the tolerances above can tell fits apart).
  SgOptions o2;
  o2.half_width = 6;
  o2.degree = 2;
  SgDifferentiator<1, int> sg2(o2);
  double worst = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double tk = 0.1 * k;
    if (const auto out = sg2.push(tk, Vec<1>(tk * tk * tk * tk), k))
      worst = std::max(worst, std::abs(out->q_ddot[0] - 12.0 * out->t * out->t));
  }
  EXPECT_GT(worst, 1e-2);
  SgOptions bad;
  bad.half_width = 0;
  EXPECT_THROW(bad.validate(), InputError);
  bad.half_width = 2;
  bad.degree = 7;
  EXPECT_THROW(bad.validate(), InputError);
}

TEST(LogQuantiles, NearestRankWithinTheResolution) {
  LogQuantiles q(1e-9, 1e6);
  for (int i = 1; i <= 10000; ++i) q.add(static_cast<double>(i));
  q.add(0.0);
  EXPECT_EQ(q.count(), 10001);
  EXPECT_NEAR(q.quantile(0.5), 5000.0, 5.0);   // rank 5001 of [0, 1, …, 10000]
  EXPECT_NEAR(q.quantile(0.99), 9900.0, 10.0);
  EXPECT_EQ(q.quantile(0.0), 0.0);             // the under-range zero: the exact min
  EXPECT_EQ(q.quantile(1.0), 10000.0);
  EXPECT_EQ(q.max(), 10000.0);
  EXPECT_NEAR(static_cast<double>(q.count_above(7500.0)), 2500.0, 10.0);
}

// A run of the paper's SCARA in the continuous-time loop (q̈ smooth, so the differentiator's
// error is small), payload 1.5 kg, a constant and a sinusoidal disturbance: the log's residual
// recovers the true f̃ per row, and least squares recovers the payload.
struct ContinuousRun {
  RunSetup s;
  RunResult<2, 2, 1> run;
  std::string log;
};

ContinuousRun continuous_run(const std::string& name, bool disturb) {
  ContinuousRun c;
  c.s = paper_sim({}, 1.5);
  if (disturb) {
    Disturbance<2> d;
    d.kind = DisturbanceKind::constant;
    d.value = Vec<2>(0.8, -0.4);
    c.s.plant.effects.disturbances.push_back(d);
    Disturbance<2> w;
    w.kind = DisturbanceKind::sinusoids;
    Sinusoid<2> sn;
    sn.amplitude = Vec<2>(0.5, 0.2);
    sn.frequency_hz = 0.5;
    w.sinusoids.push_back(sn);
    c.s.plant.effects.disturbances.push_back(w);
  }
  const Controller<Scara2> ctrl(scara_preset(name, GainSet::simulation));
  SimOptions opt = c.s.options;
  opt.mode = LoopMode::continuous;
  opt.record = true;
  c.run = simulate(c.s.plant, ctrl, c.s.trajectory, c.s.q0, c.s.q0_dot, opt);
  c.log = ::testing::TempDir() + "continuous_" + std::to_string(disturb) + ".csv";
  write_run_log(c.log, c.run, opt.dt);
  return c;
}

TEST(ModelResidual, RecoversTheTrueDisturbanceAndPayloadOnASasmcLog) {
  const ContinuousRun c = continuous_run("SASMC II", true);
  ResidualOptions o;
  o.stream.torque = "u";
  o.stream.velocity = VelocityFrom::log;
  o.stream.sg.half_width = 10;
  o.window = 2.0;
  const std::string out = ::testing::TempDir() + "residual_rows.csv";
  LogWriter w(out, residual_columns(2));
  const ResidualReport r = model_residual(c.log, run_log_map<2, 2, 1>(), c.s.plant.model, o, &w);
  w.close();
  EXPECT_EQ(r.stream.rows, 10001);
  EXPECT_EQ(r.stream.fitted, 10001 - 20);
  // Row by row against the plant's f̃ (SampleRecord::f_tilde), at the same timestamps.
  LogReader rd(out, residual_columns(2));
  double t = 0.0, worst = 0.0, scale = 0.0;
  std::vector<double> v;
  std::size_t k = 10;
  // The differentiator's error is O(h⁴ q⁽⁵⁾) of the torque's terms M q̈ + C q̇: in the first 0.5 s,
  // where the e^{−5t} of q_d and ξ(0) ≠ 0 decay, it reaches 0.12 N·m (1.7e-3 of max |u|) at
  // t = 0.01 s; from 0.5 s on it is below 1e-4 of max |u| (0.005 N·m at t = 8.18 s).
  double u_max = 0.0, worst_start = 0.0;
  for (const auto& rec : c.run.series) u_max = std::max(u_max, rec.u.cwiseAbs().maxCoeff());
  while (rd.next(t, v)) {
    const auto& rec = c.run.series[k++];
    ASSERT_EQ(rec.t, t);
    for (int i = 0; i < 2; ++i) {
      const double e = std::abs(v[static_cast<std::size_t>(4 + i)] - rec.f_tilde[i]);
      (t >= 0.5 ? worst : worst_start) = std::max(t >= 0.5 ? worst : worst_start, e);
      scale = std::max(scale, std::abs(rec.f_tilde[i]));
    }
  }
  EXPECT_GT(scale, 0.8);
  EXPECT_LT(worst, 1e-4 * u_max) << "max |f̃_log − f̃_true| from 0.5 s " << worst << ", max |u| " << u_max;
  EXPECT_LT(worst_start, 3e-3 * u_max) << "max |f̃_log − f̃_true| before 0.5 s " << worst_start;
  // ‖f̃‖ ≤ ‖d‖ + ‖a‖ = ‖(0.8, −0.4)‖ + ‖(0.5, 0.2)‖ ≈ 1.433; the max is close to it.
  EXPECT_LT(r.max, 1.4331);
  EXPECT_GT(r.max, 1.2);
  // Least squares of β_E = m_p over the whole log: the constant part of f̃ is absorbed in the fit
  // error, not the estimate; without the disturbance the estimate is exact to the differentiator.
  const ContinuousRun clean = continuous_run("SASMC II", false);
  const ResidualReport rc = model_residual(clean.log, run_log_map<2, 2, 1>(), clean.s.plant.model, o);
  ASSERT_EQ(rc.whole.beta_E.size(), 1u);
  EXPECT_NEAR(rc.whole.beta_E[0], 1.5, 1e-3);
  EXPECT_LT(rc.p50, 1e-4 * u_max);
  EXPECT_LT(rc.max, 3e-3 * u_max);
  for (const auto& win : rc.windows) EXPECT_NEAR(win.beta_E[0], 1.5, 5e-3) << "window from " << win.t0;
  EXPECT_EQ(rc.beta_E_model[0], 1.5);
}

// Mode d on a sampled-loop log: the logged u is exactly the held torque on [t_k, t_k+1), the
// model is the plant, so from the logged state the re-simulation follows the log to the
// integration error.
TEST(OpenLoopResim, FollowsASasmcLogToIntegrationError) {
  RunSetup s = paper_sim({}, 0.5);
  const Controller<Scara2> ctrl(scara_preset("AC(i)", GainSet::simulation));
  SimOptions opt = s.options;
  opt.record = true;
  const auto run = simulate(s.plant, ctrl, s.trajectory, s.q0, s.q0_dot, opt);
  const std::string f = ::testing::TempDir() + "resim.csv";
  write_run_log(f, run, opt.dt);
  ResimOptions o;
  o.stream.torque = "u";
  o.stream.velocity = VelocityFrom::log;
  o.length = 1.0;
  const ResimReport r = open_loop_resim(f, run_log_map<2, 2, 1>(), s.plant.model, o);
  EXPECT_EQ(r.diverged, 0);
  ASSERT_EQ(r.horizons.size(), 7u);
  EXPECT_EQ(r.horizons.back().h, 1.0);
  EXPECT_GE(r.horizons.back().windows, 9);
  for (const auto& h : r.horizons) EXPECT_LT(h.max, 1e-7) << "horizon " << h.h;
  // The wrong model (payload 2.5 kg instead of 0.5) drifts: the check can fail.
  const ResimReport wrong = open_loop_resim(f, run_log_map<2, 2, 1>(), Scara2::with_payload(2.5), o);
  EXPECT_GT(wrong.horizons.back().median, 1e-3);
}

// Golden values on the DFKI recordings (model 3.0, commanded torque, the default differentiator:
// ±25 samples, degree 3, q̇ from it). Regression values of this code, cross-checked by the
// independent tests above; SOURCE.md explains why the residual is large (unmodelled damping, an
// ill-conditioned single-file fit).
struct DfkiGolden {
  const char* file;
  long rows, fitted;
  double p50, p99, max;
  double resim_first_01, resim_first_1;
};

TEST(ModelResidual, DfkiGoldenValues) {
  const DfkiArm arm = load_dfki_arm(dfki + "design_C.0_model_3.0_parameters.yml");
  const DfkiGolden golden[] = {
      {"design_C.0_sysid_trajectory_00.csv", 4993, 4943, 0.3294738649, 0.6725842548, 0.8801485561, 0.04984742101, 0.1931742926},
      {"design_C.0_sysid_trajectory_02.csv", 4979, 4929, 0.1814184253, 0.809997447, 1.119272571, 0.04364687704, 0.5549774236},
  };
  for (const auto& g : golden) {
    ResidualOptions o;
    const ResidualReport r = model_residual(dfki + g.file, ColumnMap::dfki(), arm, o);
    EXPECT_EQ(r.stream.rows, g.rows) << g.file;
    EXPECT_EQ(r.stream.fitted, g.fitted) << g.file;
    EXPECT_GT(r.stream.jitter.long_steps, 0) << g.file;
    EXPECT_NEAR(r.p50, g.p50, 2e-3 * g.p50) << g.file;
    EXPECT_NEAR(r.p99, g.p99, 2e-3 * g.p99) << g.file;
    EXPECT_NEAR(r.max, g.max, 1e-8 * g.max) << g.file;
    EXPECT_EQ(r.windows.size(), 10u) << g.file;
    for (const auto& w : r.windows) {
      EXPECT_GT(w.cond, 1.0);
      EXPECT_TRUE(std::isfinite(w.cond));
    }
    ResimOptions ro;
    const ResimReport s = open_loop_resim(dfki + g.file, ColumnMap::dfki(), arm, ro);
    EXPECT_EQ(s.diverged, 0) << g.file;
    ASSERT_EQ(s.horizons[3].h, 0.1);
    EXPECT_NEAR(s.horizons[3].first, g.resim_first_01, 1e-7 * g.resim_first_01 + 1e-11) << g.file;
    EXPECT_NEAR(s.horizons.back().first, g.resim_first_1, 1e-7 * g.resim_first_1 + 1e-11) << g.file;
    std::printf("%s: ||f|| p50 %.10g p99 %.10g max %.10g; resim first window 0.1 s %.10g, 1 s %.10g\n", g.file, r.p50,
                r.p99, r.max, s.horizons[3].first, s.horizons.back().first);
  }
}

TEST(ColumnMapFile, LoadsAndRejectsWithFileLineAndKey) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + name) << text;
    return dir + name;
  };
  const ColumnMap m = load_column_map(write("good_map.toml",
                                           "[columns]\nq1 = \"pos_meas1\"\nq2 = \"pos_meas2\"\nq_dot1 = \"vel_meas1\"\n"
                                           "q_dot2 = \"vel_meas2\"\ntau1 = \"tau_con1\"\ntau2 = \"tau_con2\"\n"
                                           "ignored = [\"pos_filt1\", \"pos_filt2\", \"vel_filt1\", \"vel_filt2\", "
                                           "\"tau_fric1\", \"tau_fric2\", \"tau_meas1\", \"tau_meas2\"]\n"));
  EXPECT_EQ(m.source.at("q_dot2"), "vel_meas2");
  LogReader r(dfki + "design_C.0_sysid_trajectory_00.csv", {"q1", "q2", "q_dot1", "q_dot2", "tau1", "tau2"}, m);
  double t = 0.0;
  std::vector<double> v;
  long rows = 0;
  while (r.next(t, v)) ++rows;
  EXPECT_EQ(rows, 4993);
  const std::pair<std::string, std::string> bad[] = {
      {"[columns]\nq1 = \"a\"\nqq1 = \"b\"\n", "bad1.toml:3: columns.qq1"},
      {"[columns]\nq1 = 3\n", "bad2.toml:2: columns.q1"},
      {"[columns]\nq1 = \"a\"\nq2 = \"a\"\n", "bad3.toml:3: columns.q2"},
      {"[colums]\nq1 = \"a\"\n", "bad4.toml:1: colums"},
      {"[columns]\nq1 = \"a\nq2 = \"b\"\n", "bad5.toml:2"},
      {"[columns]\nq0 = \"a\"\n", "bad6.toml:2: columns.q0"},
  };
  int i = 0;
  for (const auto& [text, expect] : bad) {
    const std::string f = write("bad" + std::to_string(++i) + ".toml", text);
    try {
      load_column_map(f);
      ADD_FAILURE() << f << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sasmc
