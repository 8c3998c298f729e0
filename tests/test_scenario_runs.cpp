// Scenario files run through the same code as the built-in reproduction; the friction
// regularisation's effect on the indices; claim 5 on the shipped experiment scenario.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "source_dir.hpp"
#include "sasmc/analysis/run/claims.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"

using namespace sasmc;

namespace {
const std::string src = sasmc::test::source_dir();
CaseResults results(const std::vector<NamedRun>& runs) {
  CaseResults r;
  for (const auto& [name, run] : runs) r[name] = run.indices;
  return r;
}
}  // namespace

// `sasmc run scenarios/paper-sim.toml` prints the same numbers as `sasmc reproduce paper-sim`:
// the same bits, case by case.
TEST(ScenarioRuns, PaperSimFileEqualsBuiltIn) {
  const RunSetup file = make_setup(load_scenario(src + "/scenarios/paper-sim.toml"));
  const RunSetup builtin = paper_sim();
  const auto a = run_all(file, file.options), b = run_all(builtin, builtin.options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    const auto fa = flatten(a[i].second.indices), fb = flatten(b[i].second.indices);
    for (std::size_t j = 0; j < fa.size(); ++j)
      EXPECT_EQ(std::memcmp(&fa[j].second, &fb[j].second, sizeof(double)), 0) << a[i].first << " " << fa[j].first;
  }
}

// The regularised Coulomb sign (effects.hpp, band v_b = 0.01 rad/s) against a tenfold narrower
// band, on the paper-sim case with the experiment scenario's friction. Stated amounts: the
// tracking and effort indices (L2[e], e^M, e^F, L[e_f], L[u], m̂_p) move by less than 1%; L[Δu]
// and max‖ξ‖, which see each stick-slip transition, by less than 20%.
TEST(ScenarioRuns, FrictionBandMovesIndicesLessThanStated) {
  RunSetup s = paper_sim();
  s.plant.effects.friction.F_v = Vec<2>(0.5, 0.1);
  s.plant.effects.friction.F_c = Vec<2>(3.0, 0.8);
  s.options.integrator.stepper = StepperKind::dopri5;
  s.options.integrator.abs_tol = s.options.integrator.rel_tol = 1e-10;
  s.cases = {{"SASMC II", scara_preset("SASMC II", GainSet::simulation)},
             {"SSMC I(i)", scara_preset("SSMC I(i)", GainSet::simulation)}};
  RunSetup narrow = s;
  s.plant.effects.friction.velocity_band = 0.01;
  narrow.plant.effects.friction.velocity_band = 0.001;
  const auto a = run_all(s, s.options), b = run_all(narrow, narrow.options);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].second.status, RunStatus::ok);
    ASSERT_EQ(b[i].second.status, RunStatus::ok);
    const auto fa = flatten(a[i].second.indices), fb = flatten(b[i].second.indices);
    for (std::size_t j = 0; j < fa.size(); ++j) {
      const std::string& key = fa[j].first;
      const bool transition_sensitive = key.rfind("Ldu", 0) == 0 || key == "xi_max";
      EXPECT_LT(relative_difference(fa[j].second, fb[j].second), transition_sensitive ? 0.20 : 0.01)
          << a[i].first << " " << key << ": " << fa[j].second << " vs " << fb[j].second;
    }
  }
}

// Claim 5 on scenarios/paper-experiment.toml: it holds on the experiment plant.
TEST(ScenarioRuns, PaperExperimentClaim5) {
  std::ostringstream out;
  const int rc = reproduce_paper_experiment(src + "/scenarios/paper-experiment.toml", OutputOptions{}, out);
  EXPECT_EQ(rc, 0) << out.str();
  EXPECT_NE(out.str().find("PASS  claim 5"), std::string::npos) << out.str();
}

// The claim-5 checker can fail: SASMC and SSMC swapped, AC converging, no chatter.
TEST(ScenarioRuns, Claim5CheckerDetectsViolations) {
  const RunSetup exp = make_setup(load_scenario(src + "/scenarios/paper-experiment.toml"));
  auto r = results(run_all(exp, exp.options));
  std::swap(r["SASMC I"], r["SSMC I"]);
  r["AC(i)"].beta_hat_E_final[0] = 0.01;
  CaseResults same = r;
  const auto c = check_claim5(r, 0.0, same, same);
  EXPECT_FALSE(c.pass);
  int fails = 0;
  for (const auto& d : c.details) fails += d.find("FAIL") != std::string::npos;
  EXPECT_GE(fails, 2 + 1 + 6);  // two joints of SASMC I, the AC(i) drift, and every "chatter" line
}
