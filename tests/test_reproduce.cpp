// The reproduction of 6-4: JSON shape, the claims as the paper's inequalities, and the finding
// that claim 1 does not hold for SASMC I under the paper's sampled-data conventions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/claims.hpp"
#include "sasmc/analysis/run/output.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"
#include "source_dir.hpp"

using namespace sasmc;

namespace {
CaseResults run_all(const SimOptions& opt) {
  const PaperSim sim = paper_sim();
  CaseResults r;
  for (const auto& c : sim.cases) {
    const auto run = run_case(sim, c, opt);
    EXPECT_EQ(run.status, RunStatus::ok) << c.name;
    r[c.name] = run.indices;
  }
  return r;
}
const ClaimResult& claim(const std::vector<ClaimResult>& v, int id) { return v.at(static_cast<std::size_t>(id - 1)); }
std::vector<std::string> failures(const ClaimResult& c) {
  std::vector<std::string> f;
  for (const auto& d : c.details)
    if (d.find("FAIL") != std::string::npos) f.push_back(d);
  return f;
}
}  // namespace

TEST(Reproduce, JsonHasEveryCaseAndIndex) {
  const std::filesystem::path dir = sasmc::test::scratch_dir("reproduce");
  ReproduceOptions o;
  o.json_path = (dir / "paper.json").string();
  o.csv_dir = (dir / "csv").string();
  std::ostringstream out;
  reproduce_paper_sim(o, out);
  std::ifstream f(o.json_path);
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j.size(), 7u);
  for (const auto& name : {"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II", "SSMC II", "AC(i)", "AC(ii)"}) {
    ASSERT_TRUE(j.contains(name)) << name;
    const auto& c = j[name];
    for (const auto* key : {"L2_e", "mp_hat_final", "xi_max"}) EXPECT_TRUE(c[key].is_number()) << name << " " << key;
    for (const auto* key : {"eM", "eF", "Lef", "Lu", "Ldu"}) {
      ASSERT_TRUE(c[key].is_array()) << key;
      EXPECT_EQ(c[key].size(), 2u);
    }
  }
  // CSV: header plus N + 1 samples per case.
  std::ifstream csv(dir / "csv" / "SSMC_I_ii.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,q1,q2,q_d1,q_d2,e1,e2,xi1,xi2,tau1,tau2,tau_cmd1,tau_cmd2,mp_hat");
  long rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 10001);
  std::filesystem::remove_all(dir);
}

// Claims 2-4 hold under the paper's conventions (sampled data, ΔT = 1 ms, one sample delay).
// Claim 1 does not: SASMC I's joint-2 final error is not "almost zero" (a chattering burst near
// t = 8.2 s; README.md, "Finding"). This test records that finding; if it starts to pass, the
// finding must be revisited, not the threshold.
TEST(Claims, PaperConventions) {
  const auto r = run_all(SimOptions{});
  const auto c = check_paper_claims(r, 0.0);
  EXPECT_TRUE(claim(c, 2).pass);
  EXPECT_TRUE(claim(c, 3).pass);
  EXPECT_TRUE(claim(c, 4).pass);
  EXPECT_FALSE(claim(c, 1).pass);
  const auto f = failures(claim(c, 1));
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].find("e2^F SASMC I"), std::string::npos) << f[0];
  // The numbers behind it: SASMC I chatters on joint 2, far more than SASMC II or AC(i).
  EXPECT_GT(r.at("SASMC I").Ldu[1], 10.0 * r.at("SASMC II").Ldu[1]);
  EXPECT_GT(r.at("SASMC I").eF[1], 0.1 * r.at("SSMC II").eF[1]);
}

// In continuous time (the theorems' setting) the adaptive laws reach (numerically) zero final error.
TEST(Claims, ContinuousTimeClaim1Holds) {
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.integrator.stepper = StepperKind::dopri5;
  opt.integrator.abs_tol = opt.integrator.rel_tol = 1e-9;
  const auto c = check_paper_claims(run_all(opt), 0.0);
  EXPECT_TRUE(claim(c, 1).pass);
  EXPECT_TRUE(claim(c, 2).pass);
}

// The checker can fail: swap two cases and the inequalities must break.
TEST(Claims, CheckerDetectsViolations) {
  auto r = run_all(SimOptions{});
  std::swap(r["SASMC II"], r["SSMC II"]);
  const auto c = check_paper_claims(r, 0.0);
  EXPECT_FALSE(claim(c, 2).pass);
  EXPECT_FALSE(claim(c, 3).pass);
  r.erase("AC(i)");
  EXPECT_THROW(check_paper_claims(r, 0.0), InputError);
}

TEST(Reproduce, RelativeDifference) {
  EXPECT_EQ(relative_difference(0.0, 0.0), 0.0);
  EXPECT_NEAR(relative_difference(1.0, 1.1), 0.1 / 1.1, 1e-15);
  EXPECT_TRUE(std::isinf(relative_difference(std::nan(""), 1.0)));
  EXPECT_EQ(file_stem("SSMC I(ii)"), "SSMC_I_ii");
  EXPECT_EQ(file_stem("AC(i)"), "AC_i");
}
