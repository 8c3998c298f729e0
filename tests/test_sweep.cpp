// The sweep engine: located errors for bad sweep files, the designs, and bit-identical stores for
// any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "source_dir.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/sample_cmd.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/core/lanes.hpp"

using namespace sasmc;
namespace fs = std::filesystem;

namespace {
const std::string src = sasmc::test::source_dir();

fs::path temp_dir(const std::string& name) {
  return sasmc::test::scratch_dir("sweep_" + name);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }
}  // namespace

TEST(SweepFile, BadFilesRejectedWithLocatedMessages) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(src + "/tests/sweeps_bad")) {
    std::ifstream f(e.path());
    std::string first;
    std::getline(f, first);
    const std::string prefix = "# expect: ";
    ASSERT_EQ(first.rfind(prefix, 0), 0u) << e.path();
    const std::string expected = first.substr(prefix.size());
    try {
      load_sweep(e.path().string());
      ADD_FAILURE() << e.path() << " accepted";
    } catch (const InputError& x) {
      EXPECT_NE(std::string(x.what()).find(expected), std::string::npos)
          << e.path().filename() << "\n  got:      " << x.what() << "\n  expected: " << expected;
    }
    ++n;
  }
  EXPECT_GE(n, 10);
  EXPECT_THROW(load_sweep(src + "/tests/sweeps_bad/does_not_exist.toml"), InputError);
}

// Latin hypercube: for n samples, each of the n equal strata of every parameter holds one sample.
TEST(SweepDesign, LatinHypercubeStratifies) {
  Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  s.design = Design::lhs;
  s.samples = 50;
  s.parameters.resize(1);  // payload U[0, 6]
  std::set<long> strata;
  for (long i = 0; i < s.samples; ++i) {
    const double v = sample_point(s, i)[0];
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 6.0);
    strata.insert(static_cast<long>(v / 6.0 * 50));
  }
  EXPECT_EQ(strata.size(), 50u);
}

TEST(SweepDesign, SobolAndRandomStayInRangeAndDependOnTheSeed) {
  for (Design d : {Design::sobol, Design::random}) {
    Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
    s.design = d;
    std::set<double> seen;
    for (long i = 0; i < 64; ++i) {
      const auto p = sample_point(s, i);
      ASSERT_GE(p[0], 0.0);
      ASSERT_LT(p[0], 6.0);
      seen.insert(p[0]);
      const std::set<double> choices = {0.0, 0.5, 1.0, 2.0};
      ASSERT_TRUE(choices.count(p[1])) << p[1];
    }
    EXPECT_EQ(seen.size(), 64u);
    Sweep t = s;
    t.seed += 1;
    EXPECT_NE(sample_point(s, 3)[0], sample_point(t, 3)[0]);
    EXPECT_EQ(sample_point(s, 3)[0], sample_point(s, 3)[0]);
  }
}

TEST(SweepDesign, GridIsTheCartesianProduct) {
  const Sweep s = load_sweep(src + "/tests/sweeps/grid.toml");
  ASSERT_EQ(s.samples, 6);
  std::set<std::pair<double, double>> pts;
  for (long i = 0; i < s.samples; ++i) {
    const auto p = sample_point(s, i);
    pts.insert({p[0], p[1]});
  }
  EXPECT_EQ(pts.size(), 6u);
  EXPECT_TRUE(pts.count({6.0, 0.0}));
}

// Bit-identical stores for 1, 2 and 4 threads (and another batch size).
// The same rows for any thread count, transaction size and SIMD lane count: small.toml
// runs in the lanes, mixed_paths.toml partly through the generic loop (an overdamped mode) and with runs
// that diverge next to healthy ones in one batch.
TEST(SweepEngine, BitIdenticalForAnyThreadCountAndLaneCount) {
  const int widest = lanes::widest_supported();
  for (const char* file : {"small.toml", "mixed_paths.toml"}) {
    const Sweep s = load_sweep(src + "/tests/sweeps/" + file);
    const fs::path d = temp_dir("threads");
    std::vector<std::vector<ResultRow>> results;
    std::vector<std::vector<SampleRow>> samples;
    struct Run {
      int threads;
      long batch;
      int lanes;
    };
    std::vector<Run> runs = {{1, 0, 1}, {2, 0, 0}, {4, 5, 1}};
    if (widest >= 4) runs.push_back({1, 3, 4});
    if (widest >= 8) runs.push_back({2, 0, 8});
    if (widest >= 16) runs.push_back({1, 0, 16});
    long generic = -1;
    for (const auto& r : runs) {
      SweepOptions o;
      o.db_path = (d / ("t" + std::to_string(results.size()) + ".db")).string();
      o.threads = r.threads;
      o.batch = r.batch;
      o.lanes = r.lanes;
      o.quiet = true;
      std::ostringstream progress;
      const auto rep = run_sweep(s, o, progress);
      EXPECT_EQ(rep.samples_run, s.samples);
      EXPECT_EQ(rep.lanes, r.lanes == 0 ? widest : r.lanes);
      EXPECT_EQ(rep.lane_runs + rep.generic_runs, static_cast<long>(s.samples * s.controllers.size())) << file;
      if (generic < 0) generic = rep.generic_runs;
      EXPECT_EQ(rep.generic_runs, generic) << file << ": which path a run takes depends on the run alone";
      if (std::string(file) == "mixed_paths.toml") {
        EXPECT_GT(rep.generic_runs, 0);
        EXPECT_GT(rep.lane_runs, 0);
        EXPECT_EQ(rep.generic_reason, "an overdamped torque-path mode");
      } else {
        EXPECT_EQ(rep.generic_runs, 0);
      }
      const auto st = ResultStore::open(o.db_path);
      EXPECT_NE(st.run_info().math_path.find("SLEEF"), std::string::npos) << st.run_info().math_path;
      results.push_back(st.results());
      samples.push_back(st.samples());
    }
    long diverged = 0;
    for (const auto& r : results[0]) diverged += r.status == "diverged";
    if (std::string(file) == "mixed_paths.toml") {
      EXPECT_GT(diverged, 0) << "rho = 40 should make some runs diverge";
    }
    for (std::size_t k = 1; k < results.size(); ++k) {
      ASSERT_EQ(results[k].size(), results[0].size());
      ASSERT_EQ(samples[k].size(), samples[0].size());
      for (std::size_t i = 0; i < samples[0].size(); ++i)
        for (std::size_t j = 0; j < samples[0][i].params.size(); ++j)
          EXPECT_TRUE(same_bits(samples[k][i].params[j], samples[0][i].params[j]));
      for (std::size_t i = 0; i < results[0].size(); ++i) {
        const auto &a = results[0][i], &b = results[k][i];
        EXPECT_EQ(a.sample, b.sample);
        EXPECT_EQ(a.controller, b.controller);
        EXPECT_EQ(a.status, b.status);
        EXPECT_EQ(a.reason, b.reason);
        EXPECT_TRUE(same_bits(a.t_end, b.t_end));
        ASSERT_EQ(a.metrics.size(), b.metrics.size());
        for (std::size_t m = 0; m < a.metrics.size(); ++m) {
          EXPECT_EQ(a.metrics[m].first, b.metrics[m].first);
          EXPECT_TRUE(same_bits(a.metrics[m].second, b.metrics[m].second) ||
                      (std::isnan(a.metrics[m].second) && std::isnan(b.metrics[m].second)))
              << file << " run " << k << " sample " << a.sample << " " << a.controller << " " << a.metrics[m].first;
        }
      }
    }
    // ρ = 2 leaves assumption (3): some samples are recorded, whatever happens to them.
    EXPECT_EQ(results[0].size(), static_cast<std::size_t>(s.controllers.size() * s.samples));
    fs::remove_all(d);
  }
}

// --lanes beyond what the CPU runs is an error naming the option, the value and what it has.
TEST(SweepEngine, LanesTheCpuLacksAreAnError) {
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const fs::path d = temp_dir("lanes_bad");
  SweepOptions o;
  o.db_path = (d / "x.db").string();
  o.quiet = true;
  o.lanes = 3;
  std::ostringstream progress;
  try {
    run_sweep(s, o, progress);
    ADD_FAILURE() << "--lanes 3 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--lanes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1, 4, 8 or 16"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.db_path)) << "no store is created for a bad option";
  fs::remove_all(d);
}

TEST(SweepEngine, ResumeRefusesAnotherSweepAndCreateRefusesAnExistingStore) {
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const fs::path d = temp_dir("resume_guard");
  SweepOptions o;
  o.db_path = (d / "a.db").string();
  o.quiet = true;
  std::ostringstream progress;
  run_sweep(s, o, progress);
  EXPECT_THROW(run_sweep(s, o, progress), InputError);  // exists, no --resume
  Sweep other = s;
  other.seed += 1;
  o.resume = true;
  EXPECT_THROW(run_sweep(other, o, progress), InputError);  // another seed
  const auto rep = run_sweep(s, o, progress);                // the same: nothing left to do
  EXPECT_EQ(rep.samples_run, 0);
  EXPECT_EQ(rep.samples_skipped, s.samples);
  fs::remove_all(d);
}

// The synchronisation of our own: one oneTBB worker hands finished samples to the writer thread.
// This is the test CI runs under ThreadSanitizer (.ci/run): Debian's libtbb is not built with TSan,
// so hand-offs between TBB workers are invisible to it and would be reported as races; with one
// worker only our own atomics, mutex and condition variable order the accesses.
TEST(SweepEngine, OneWorkerAndTheWriterThread) {
  const Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  const fs::path d = temp_dir("writer");
  std::vector<std::vector<ResultRow>> rows;
  for (long batch : {3L, 7L}) {
    SweepOptions o;
    o.db_path = (d / ("b" + std::to_string(batch) + ".db")).string();
    o.threads = 1;
    o.batch = batch;
    o.quiet = true;
    std::ostringstream progress;
    EXPECT_EQ(run_sweep(s, o, progress).samples_run, s.samples);
    rows.push_back(ResultStore::open(o.db_path).results());
  }
  ASSERT_EQ(rows[0].size(), rows[1].size());
  for (std::size_t i = 0; i < rows[0].size(); ++i) {
    EXPECT_EQ(rows[0][i].sample, rows[1][i].sample);
    EXPECT_EQ(rows[0][i].controller, rows[1][i].controller);
    for (std::size_t m = 0; m < rows[0][i].metrics.size(); ++m)
      EXPECT_TRUE(same_bits(rows[0][i].metrics[m].second, rows[1][i].metrics[m].second) ||
                  (std::isnan(rows[0][i].metrics[m].second) && std::isnan(rows[1][i].metrics[m].second)));
  }
  fs::remove_all(d);
}

// An exception a worker throws outside a sample's own try (here from the design: a normal
// distribution with sd < 0, which the parser never lets through, makes Boost throw) comes out of
// run_sweep as that exception, with the writer thread stopped and joined; it never reaches
// std::terminate through the joinable writer. Run in a child process, which terminate would abort.
TEST(SweepEngine, ExceptionOutsideASamplesTryIsAnErrorNotTerminate) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Sweep s = load_sweep(src + "/tests/sweeps/small.toml");
  s.parameters[0].distribution = Distribution::normal;
  s.parameters[0].mean = 1.0;
  s.parameters[0].sd = -1.0;
  const fs::path d = temp_dir("throwing_worker");
  SweepOptions o;
  o.db_path = (d / "s.db").string();
  o.threads = 2;
  o.batch = 2;
  o.quiet = true;
  EXPECT_EXIT(
      {
        std::ostringstream progress;
        try {
          run_sweep(s, o, progress);
        } catch (const std::domain_error&) {
          std::_Exit(7);
        }
        std::_Exit(1);
      },
      ::testing::ExitedWithCode(7), "");
  fs::remove_all(d);
}

// Key paths: a sample set at key paths is the scenario file with those values
// written in by hand, bit for bit: the simulation's ΔT, the integer delay, one element of an array the
// base does not give (friction.F_c[1], from the parser's default), one controller's φ and one
// element of every controller's K_ξ (from each preset's value).
TEST(KeyPaths, SampleEqualsTheScenarioFileEditedByHand) {
  const fs::path d = temp_dir("key_paths");
  const std::string base = src + "/scenarios/paper-sim.toml";
  std::ofstream(d / "s.toml") << "[sweep]\nname = \"kp\"\nbase = \"" << base << "\"\nsamples = 2\nseed = 3\n"
                              << "[[parameter]]\nname = \"simulation.dt\"\ndistribution = \"fixed\"\nvalue = 0.0005\n"
                              << "[[parameter]]\nname = \"actuator.delay\"\ndistribution = \"choice\"\nvalues = [3]\n"
                              << "[[parameter]]\nname = \"friction.F_c[1]\"\ndistribution = \"fixed\"\nvalue = 0.3\n"
                              << "[[parameter]]\nname = 'controller.\"SSMC II\".phi'\ndistribution = \"fixed\"\nvalue = 10.0\n"
                              << "[[parameter]]\nname = \"controller.*.K_xi[1]\"\ndistribution = \"fixed\"\nvalue = 25.0\n";
  const Sweep s = load_sweep((d / "s.toml").string());
  const RunSetup a = sample_setup(s, 1, sample_point(s, 1));
  std::ifstream in(base);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("dt = 0.001 ", "dt = 0.0005 ");
  replace("delay = 1 ", "delay = 3 ");
  for (const char* c : {"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II", "SSMC II", "AC(i)", "AC(ii)"}) {
    const std::string k0 = std::string(c) == "AC(ii)" ? "650.0" : "300.0";
    const std::string name = std::string("name = \"") + c + "\"";
    replace(name, name + "\nK_xi = [" + k0 + ", 25.0]" + (std::string(c) == "SSMC II" ? "\nphi = 10.0" : ""));
  }
  text += "\n[friction]\nF_c = [0.0, 0.3]\n";
  Scenario edited = parse_scenario(text, "edited");
  edited.effects.seed = s.seed;
  edited.effects.sample = 1;
  const RunSetup b = make_setup(edited);
  EXPECT_EQ(a.options.dt, 0.0005);
  EXPECT_EQ(a.options.delay, 3);
  EXPECT_EQ(a.plant.effects.friction.F_c[1], 0.3);
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t c = 0; c < a.cases.size(); ++c) {
    EXPECT_EQ(a.cases[c].controller.K_xi(1, 1), 25.0) << a.cases[c].name;
    const auto ra = run_case(a, a.cases[c], a.options), rb = run_case(b, b.cases[c], b.options);
    EXPECT_EQ(ra.status, rb.status) << a.cases[c].name;
    const auto fa = flatten(ra.indices), fb = flatten(rb.indices);
    for (std::size_t k = 0; k < fa.size(); ++k)
      EXPECT_TRUE(same_bits(fa[k].second, fb[k].second)) << a.cases[c].name << " " << fa[k].first;
  }
}

// integer_uniform draws integers in [low, high], each of them; same_as copies another parameter's value
// and takes no design axis (the untied parameters' values do not change when a tie is added).
TEST(KeyPaths, IntegerUniformAndTies) {
  const fs::path d = temp_dir("key_paths_ties");
  const std::string base = src + "/scenarios/paper-sim.toml";
  const std::string head = "[sweep]\nname = \"kp\"\nbase = \"" + base + "\"\nsamples = 200\nseed = 5\n";
  const std::string p1 = "[[parameter]]\nname = \"actuator.delay\"\ndistribution = \"integer_uniform\"\nlow = 0\nhigh = 3\n";
  const std::string p2 = "[[parameter]]\nname = \"robot.payload\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 6.0\n";
  const std::string p3 = "[[parameter]]\nname = \"design.m_p_hat0\"\nsame_as = \"robot.payload\"\n";
  for (const char* design : {"random", "lhs", "sobol"}) {
    const std::string dl = std::string("design = \"") + design + "\"\n";
    std::ofstream(d / "a.toml") << head << dl << p1 << p2;
    std::ofstream(d / "b.toml") << head << dl << p1 << p2 << p3;
    const Sweep a = load_sweep((d / "a.toml").string()), b = load_sweep((d / "b.toml").string());
    std::set<double> delays;
    for (long i = 0; i < a.samples; ++i) {
      const auto pa = sample_point(a, i), pb = sample_point(b, i);
      EXPECT_EQ(pa[0], std::floor(pa[0]));
      EXPECT_TRUE(pa[0] >= 0 && pa[0] <= 3);
      delays.insert(pa[0]);
      EXPECT_TRUE(same_bits(pa[0], pb[0]) && same_bits(pa[1], pb[1])) << design << " sample " << i;
      EXPECT_TRUE(same_bits(pb[2], pb[1]));
    }
    EXPECT_EQ(delays.size(), 4u) << design;
    const RunSetup st = sample_setup(b, 7, sample_point(b, 7));
    EXPECT_EQ(st.options.delay, static_cast<int>(sample_point(b, 7)[0]));
    EXPECT_EQ(st.true_payload, sample_point(b, 7)[1]);
    EXPECT_EQ(st.design.m_p_hat0, sample_point(b, 7)[1]);
  }
}

// sasmc sample: the file written for a sample, run on its own, gives that sample's
// stored rows bit for bit, with every alias and key paths, random effects (sensor noise: the sample
// stream simulation.sample) and the lanes' path; an index not in the store names its range.
TEST(KeyPaths, SampleFilesReproduceTheRows) {
  const fs::path d = temp_dir("sample_files");
  const Sweep s = load_sweep(src + "/tests/sweeps/sample_files.toml");
  SweepOptions o;
  o.db_path = (d / "s.db").string();
  o.quiet = true;
  std::ostringstream progress;
  run_sweep(s, o, progress);
  const auto store = ResultStore::open(o.db_path);
  const auto rows = store.results();
  const auto samples = store.samples();
  for (const auto& sr : samples) {
    SampleCommandOptions so;
    so.db = o.db_path;
    so.index = sr.index;
    so.out = (d / ("sample" + std::to_string(sr.index) + ".toml")).string();
    ASSERT_NO_THROW(write_sample(so));
    const RunSetup setup = make_setup(load_scenario(so.out));
    ASSERT_EQ(setup.cases.size(), s.controllers.size());
    for (const auto& c : setup.cases) {
      const auto r = run_case(setup, c, setup.options);
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const ResultRow& x) { return x.sample == sr.index && x.controller == c.name; });
      ASSERT_NE(it, rows.end());
      EXPECT_EQ(to_string(r.status), it->status) << c.name;
      const auto f = flatten(r.indices);
      for (const auto& metric : it->metrics) {
        const std::string& k = metric.first;
        const double v = metric.second;
        const auto m = std::find_if(f.begin(), f.end(), [&](const auto& p) { return p.first == k; });
        ASSERT_NE(m, f.end()) << k;
        EXPECT_TRUE(same_bits(m->second, v) || (std::isnan(m->second) && std::isnan(v)))
            << "sample " << sr.index << " " << c.name << " " << k << ": " << m->second << " vs stored " << v;
      }
    }
  }
  SampleCommandOptions bad;
  bad.db = o.db_path;
  bad.index = 6;
  bad.out = (d / "x.toml").string();
  try {
    write_sample(bad);
    ADD_FAILURE() << "sample 6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("it holds 6 of the sweep's 6 samples, indices 0 to 5"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bad.out));
  bad.index = 0;
  bad.out = (d / "sample0.toml").string();  // exists
  EXPECT_THROW(write_sample(bad), InputError);
}

// ---- The DFKI arm in scenarios and sweeps ------------------------------------------------------

// robot.payload on the DFKI arm is a point mass m_p at the tip of link 2: with the tip at
// p(q) = (l1 s1 + l2 s12, −l1 c1 − l2 c12) (angles from hanging, q2 relative), it adds m_p Jᵀ J to M
// and m_p g ∂p_y/∂q to G. Checked against DfkiArm's own M and G of the loaded parameters.
TEST(DfkiScenario, TipPayloadIsAPointMassAtTheTip) {
  const Scenario sc = load_scenario(src + "/scenarios/dfki-swing.toml");
  const DfkiPhysical p = sc.dfki;
  const double m_p = 0.37;
  const DfkiArm a = DfkiArm::from_physical(p), b = DfkiArm::from_physical(p.with_tip_payload(m_p));
  for (const auto& q : {Vec<2>(0.0, 0.0), Vec<2>(0.4, -1.1), Vec<2>(2.5, 0.7), Vec<2>(-1.3, 3.0)}) {
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
    Mat<2, 2> J;
    J << p.l1 * c1 + p.l2 * c12, p.l2 * c12, p.l1 * s1 + p.l2 * s12, p.l2 * s12;
    const Mat<2, 2> dM = b.M(q) - a.M(q), want = m_p * J.transpose() * J;
    const Vec<2> dG = b.G(q) - a.G(q), want_G = m_p * p.g * Vec<2>(p.l1 * s1 + p.l2 * s12, p.l2 * s12);
    EXPECT_LT((dM - want).cwiseAbs().maxCoeff(), 1e-14) << q.transpose();
    EXPECT_LT((dG - want_G).cwiseAbs().maxCoeff(), 1e-13) << q.transpose();
  }
  const DfkiArm z = DfkiArm::from_physical(p.with_tip_payload(0.0));
  EXPECT_EQ(z.beta(), a.beta());
}

// The DFKI presets: SASMC I is dfki_sasmc1; the others change the law and scale its gains by 6-4's
// ratios (dfki_presets.hpp).
TEST(DfkiScenario, PresetsAreDfkiSasmc1WithThePresetsLaw) {
  const DfkiArm arm = DfkiArm::from_physical(load_scenario(src + "/scenarios/dfki-swing.toml").dfki);
  const auto ref = dfki_sasmc1(arm);
  const auto p = dfki_preset("SASMC I", arm);
  EXPECT_EQ(p.K_xi, ref.K_xi);
  EXPECT_EQ(p.robust.phi.phi0, ref.robust.phi.phi0);
  EXPECT_EQ(p.robust.beta_max, ref.robust.beta_max);
  EXPECT_EQ(p.beta_nominal, ref.beta_nominal);
  EXPECT_EQ(p.adaptation.Gamma, ref.adaptation.Gamma);
  EXPECT_EQ(p.adaptation.beta_min, ref.adaptation.beta_min);
  EXPECT_EQ(p.adaptation.beta_max, ref.adaptation.beta_max);
  EXPECT_EQ(p.robust.kind, RobustKind::smoothing1);
  const auto ac2 = dfki_preset("AC(ii)", arm);  // K_ξ of 6-4: (650, 60) against (300, 20)
  EXPECT_EQ(ac2.robust.kind, RobustKind::none);
  EXPECT_EQ(ac2.adaptation.kind, AdaptationKind::gradient);
  EXPECT_DOUBLE_EQ(ac2.K_xi(0, 0), ref.K_xi(0, 0) * 650.0 / 300.0);
  EXPECT_DOUBLE_EQ(ac2.K_xi(1, 1), ref.K_xi(1, 1) * 3.0);
  const auto s2 = dfki_preset("SASMC II", arm);  // φ 20 against 1, K_τs (350, 40) against K_ξ (300, 20)
  EXPECT_EQ(s2.robust.kind, RobustKind::smoothing2);
  EXPECT_DOUBLE_EQ(s2.robust.phi.phi0, 20.0 * ref.robust.phi.phi0);
  EXPECT_DOUBLE_EQ(s2.robust.K_tau_s(0, 0), ref.K_xi(0, 0) * 350.0 / 300.0);
  EXPECT_THROW(dfki_preset("nope", arm), InputError);
  DfkiDesign bad;
  bad.nominal_error = 0.6;  // β̂_E(0) outside the box [0.5, 1.5] β_E
  EXPECT_THROW(dfki_preset("SASMC I", arm, bad), InputError);
}

// The plant carries the payload, the controllers know the unloaded arm; the runs' indices carry the
// DFKI arm's own names.
TEST(DfkiScenario, PlantCarriesThePayloadControllersKnowTheUnloadedArm) {
  const Scenario sc = load_scenario(src + "/scenarios/dfki-swing.toml");
  Scenario loaded = sc;
  loaded.payload = 0.3;
  const DfkiRunSetup st = make_dfki_setup(loaded);
  EXPECT_EQ(st.plant.model.beta(), DfkiArm::from_physical(sc.dfki.with_tip_payload(0.3)).beta());
  const DfkiArm nominal = DfkiArm::from_physical(sc.dfki);
  ASSERT_EQ(st.cases.size(), sc.controllers.size());
  for (const auto& c : st.cases)
    for (int j = 0; j < DfkiArm::kE; ++j)
      EXPECT_DOUBLE_EQ(c.controller.beta_nominal[j], 1.3 * nominal.beta()[j]) << c.name << " " << j;
  EXPECT_THROW(make_setup(sc), InputError);  // the SCARA's set-up refuses it, naming robot.model
  const auto runs = run_flat(loaded, {"SASMC I"});
  ASSERT_EQ(runs.size(), 1u);
  std::vector<std::string> names;
  for (const auto& [k, v] : runs[0].indices) names.push_back(k);
  EXPECT_EQ(names, index_names("dfki"));
  EXPECT_EQ(runs[0].status, RunStatus::ok);
}

// A DFKI sweep: the rows do not depend on the thread count, carry the arm's index names, and a
// sample's file (sasmc sample) runs to the same bits.
TEST(DfkiSweep, RowsIndependentOfThreadsAndSampleFilesReproduceThem) {
  const fs::path d = temp_dir("dfki_sweep");
  const Sweep s = load_sweep(src + "/tests/sweeps/dfki_small.toml");
  std::vector<std::vector<ResultRow>> stores;
  for (int threads : {1, 2}) {
    SweepOptions o;
    o.db_path = (d / ("t" + std::to_string(threads) + ".db")).string();
    o.threads = threads;
    o.batch = 3;
    o.quiet = true;
    std::ostringstream progress;
    const SweepReport rep = run_sweep(s, o, progress);
    EXPECT_EQ(rep.lane_runs, 0);
    EXPECT_EQ(rep.generic_runs, 8 * 3);
    stores.push_back(ResultStore::open(o.db_path).results());
  }
  ASSERT_EQ(stores[0].size(), 8u * 3u);
  ASSERT_EQ(stores[0].size(), stores[1].size());
  long limited = 0;
  for (std::size_t r = 0; r < stores[0].size(); ++r) {
    const auto &a = stores[0][r], &b = stores[1][r];
    ASSERT_EQ(a.sample, b.sample);
    ASSERT_EQ(a.controller, b.controller);
    EXPECT_EQ(a.status, b.status);
    limited += a.status == "failed_limit";
    ASSERT_EQ(a.metrics.size(), b.metrics.size());
    std::vector<std::string> names;
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      names.push_back(a.metrics[m].first);
      EXPECT_TRUE(same_bits(a.metrics[m].second, b.metrics[m].second)) << a.sample << " " << a.controller << " " << a.metrics[m].first;
    }
    EXPECT_EQ(names, index_names("dfki"));
  }
  EXPECT_GT(limited, 0) << "the limit on g1_hat_final marks no run: the test does not exercise it";
  const auto& rows = stores[0];
  for (long i : {0L, 3L, 7L}) {
    SampleCommandOptions so;
    so.db = (d / "t1.db").string();
    so.index = i;
    so.out = (d / "elsewhere" / ("sample" + std::to_string(i) + ".toml")).string();
    fs::create_directories(d / "elsewhere");
    ASSERT_NO_THROW(write_sample(so));
    for (const FlatRun& run : run_flat(load_scenario(so.out))) {
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const ResultRow& x) { return x.sample == i && x.controller == run.name; });
      ASSERT_NE(it, rows.end()) << run.name;
      ASSERT_EQ(it->metrics.size(), run.indices.size());
      for (std::size_t m = 0; m < run.indices.size(); ++m)
        EXPECT_TRUE(same_bits(run.indices[m].second, it->metrics[m].second))
            << "sample " << i << " " << run.name << " " << run.indices[m].first << ": " << run.indices[m].second << " vs stored "
            << it->metrics[m].second;
    }
  }
}
