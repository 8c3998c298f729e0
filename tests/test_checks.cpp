// Theorem checks (proofs_checks/): each holds inside its assumptions and fails (or is reported as
// failing outside them) when an assumption or the implementation is broken. Every test names the
// paper's result it is about.
#include <gtest/gtest.h>

#include "check_helpers.hpp"
#include "sasmc/proofs_checks/monitors/all.hpp"  // BrokenCoriolis: a model of the test's own
#include "sasmc/core/presets.hpp"
#include "sasmc/proofs_checks/run_checks.hpp"

namespace sasmc {
namespace {

using checks::CheckResult;
using checks::Verdict;
using testing::get;
using testing::run_and_check;

struct Base {
  Plant<Scara2> plant;
  PaperTrajectory traj;
  Vec<2> q0, q0_dot;
  SimOptions opt;
  InertiaBounds kb;
  Base() {
    plant.model = Scara2::with_payload(0.0);
    const auto d0 = traj(0.0);
    q0 = d0.q_d;
    q0_dot = d0.q_d_dot;
    opt.mode = LoopMode::continuous;
    kb = inertia_bounds(plant.model);
  }
  std::vector<CheckResult> run(const ControllerParams<Scara2>& p,
                               const std::function<void(checks::TheoremConstants&)>& edit = {},
                               const ControllerParams<Scara2>* check_params = nullptr) const {
    return run_and_check(plant, p, traj, q0, q0_dot, opt, kb, edit, check_params);
  }
};

ControllerParams<Scara2> preset(const char* name) { return scara_preset(name, GainSet::simulation); }

void expect_holds(const CheckResult& r) {
  EXPECT_EQ(r.verdict, Verdict::holds) << r.name << ": " << r.reason << " min margin " << r.min_margin << " at t = "
                                       << r.t_min << " (tolerance " << r.tolerance << ")";
}
// Within the bound, whatever the assumptions say: the margin is at least `m`.
void expect_holds_or_na_with_margin(const CheckResult& r, double m) {
  EXPECT_FALSE(r.bound_failed()) << r.name << ": min margin " << r.min_margin;
  EXPECT_GT(r.min_margin, m) << r.name;
}
void expect_violated(const CheckResult& r) {
  EXPECT_EQ(r.verdict, Verdict::violated) << r.name << ": " << r.reason << " min margin " << r.min_margin;
}
// Outside its assumptions: not applicable, the failed assumption named, and the bound failing.
void expect_fails_outside(const CheckResult& r, const std::string& assumption) {
  EXPECT_EQ(r.verdict, Verdict::not_applicable) << r.name;
  EXPECT_NE(r.reason.find(assumption), std::string::npos) << r.name << ": reason '" << r.reason << "'";
  EXPECT_TRUE(r.bound_failed()) << r.name << ": min margin " << r.min_margin << " tolerance " << r.tolerance;
}

Disturbance<2> worst_case(double rho) {
  Disturbance<2> d;
  d.kind = DisturbanceKind::worst_case;
  d.rho = rho;
  return d;
}
Disturbance<2> constant(double a, double b) {
  Disturbance<2> d;
  d.kind = DisturbanceKind::constant;
  d.value << a, b;
  return d;
}

// Paper-sim in continuous time (the theorems as stated): no check that applies is violated.
TEST(Checks, PaperSimContinuousNothingViolated) {
  const RunSetup s = paper_sim();
  checks::CheckRunOptions o;
  o.sampled = false;
  const auto all = checks::run_checks(s, o);
  ASSERT_EQ(all.size(), 7u);
  for (const auto& cc : all)
    for (const auto& r : cc.checks)
      EXPECT_NE(r.verdict, Verdict::violated) << cc.case_name << " " << r.name << " margin " << r.min_margin;
  // The law-specific bounds apply and hold.
  auto find = [&](const std::string& c) { return *std::find_if(all.begin(), all.end(), [&](auto& x) { return x.case_name == c; }); };
  expect_holds(get(find("SASMC I").checks, "theorem5_43"));
  expect_holds(get(find("SSMC I(i)").checks, "theorem2_19"));
  expect_holds(get(find("SSMC II").checks, "theorem3_23"));
  expect_holds(get(find("SASMC II").checks, "remark9_consistent"));
  expect_holds(get(find("AC(i)").checks, "theorem4_31"));
  expect_holds(get(find("SASMC I").checks, "omega_beta_36"));
}

// Finding (assumption (9)): the paper's box for m̂_p reaches 6.00001 kg while h_β uses β_max = 6, so in
// the sampled loop, where m̂_p first rises above 6, ‖Yβ̃‖ exceeds h_β by a relative 1e-5/6.
TEST(Checks, Assumption9PaperBoxExceedsBetaMax) {
  RunSetup s = paper_sim();
  checks::CheckRunOptions o;
  o.continuous = false;
  o.cases = {"SASMC I"};
  auto r = get(checks::run_checks(s, o).at(0).checks, "assumption_9");
  expect_violated(r);
  EXPECT_GT(r.max_tightness, 1.0 + 1e-9);
  EXPECT_LE(r.max_tightness, 6.00001 / 6.0 + 1e-12);
  ScaraDesign d;
  d.beta_max = 6.00001;
  s = paper_sim(d);
  r = get(checks::run_checks(s, o).at(0).checks, "assumption_9");
  expect_holds(r);
}

// Property 1: a stated k' above the true λmin(M), or k'' below λmax(M), is caught.
TEST(Checks, Property1CatchesWrongInertiaBounds) {
  Base b;
  expect_holds(get(b.run(preset("SSMC I(i)")), "property1"));
  b.kb.k_prime *= 1.5;  // overstated k' (an understated bound (19))
  expect_violated(get(b.run(preset("SSMC I(i)")), "property1"));
  Base c;
  c.kb.k_double_prime *= 0.9;
  expect_violated(get(c.run(preset("SSMC I(i)")), "property1"));
}

// Properties 2 and 3 on a model whose Coriolis matrix is wrong.
struct BrokenCoriolis : Scara2 {
  Mat<2, 2> C(const Vec<2>& q, const Vec<2>& q_dot) const noexcept { return 2.0 * Scara2::C(q, q_dot); }
  BrokenCoriolis with_payload_mass(double m) const {
    BrokenCoriolis b;
    static_cast<Scara2&>(b) = Scara2::with_payload_mass(m);
    return b;
  }
};

TEST(Checks, Properties2And3CatchABrokenModel) {
  Base b;
  const auto good = b.run(preset("SSMC I(i)"));
  expect_holds(get(good, "property2"));
  expect_holds(get(good, "property3"));
  Plant<BrokenCoriolis> bad;
  ControllerParams<BrokenCoriolis> p;
  const auto sp = preset("SSMC I(i)");
  p.compensator = sp.compensator;
  p.K_xi = sp.K_xi;
  p.robust = sp.robust;
  p.beta_nominal = sp.beta_nominal;
  const auto r = run_and_check(bad, p, b.traj, b.q0, b.q0_dot, b.opt, b.kb);
  expect_violated(get(r, "property2"));
  expect_violated(get(r, "property3"));
}

// Corollary 1: (17) gives ξ(0) = 0; an explicit z(0) does not.
TEST(Checks, Corollary1) {
  Base b;
  expect_holds(get(b.run(preset("SASMC I")), "corollary1_17"));
  auto p = preset("SASMC I");
  p.z0 = Vec<2>(0.5, -0.3);
  expect_fails_outside(get(b.run(p), "corollary1_17"), "z(0) is given explicitly");
}

// The ideal law (11) from ξ(0) = ė(0) + z(0) = (3, −2), continuous loop at RK4 x 20 over 2 s.
struct Theorem1Case {
  Base b;
  ControllerParams<Scara2> p = preset("SMC");
  Theorem1Case() {
    b.opt.integrator.substeps = 20;
    b.opt.T_f = 2.0;
    const auto d0 = b.traj(0.0);
    p.z0 = Vec<2>(-d0.q_d_dot[0] + 3.0, -d0.q_d_dot[1] - 2.0);
  }
};

// Theorem 1 (13), (15): the ideal law from ξ(0) ≠ 0 reaches the sliding band in time and stays under
// the envelope; a worst-case disturbance of 2 h_f breaks (3) and pushes ξ out of the band.
TEST(Checks, Theorem1ReachingAndEnvelope) {
  Theorem1Case c;
  Base& b = c.b;
  const auto& p = c.p;
  const auto r = b.run(p);
  expect_holds(get(r, "theorem1_13"));
  expect_holds(get(r, "theorem1_15"));
  EXPECT_GT(get(r, "theorem1_13").max_tightness, 0.0);
  b.plant.effects.disturbances = {worst_case(2.0)};
  const auto w = b.run(p);
  expect_violated(get(w, "assumption_3"));
  expect_fails_outside(get(w, "theorem1_15"), "‖f̃‖ > h_f");
}

// With the local sliding band, (13) and (15) fail outside their assumptions when
// ‖f̃‖ = 2 h_f (worst case) keeps ξ out of the band. Not shown to fail (recorded, so that a sharper
// check shows here): (b) the law running K_ξ / 10 while the bound is stated with (14)'s c1 ten times
// too large still holds (margins 0.056 s and 0.0043 rad/s: from ξ(0) = (3, −2) the reaching is driven
// by the switching term (h + ε), not by K_ξ); (c) one sample of delay in the sampled loop at
// ΔT = 20 ms (the held torque makes ξ̇, and so the band 2 h max‖ξ̇‖, large: margin 423 rad/s).
TEST(Checks, Theorem1FailsOutsideItsAssumptions) {
  Theorem1Case t1;
  const Base& b = t1.b;
  const auto& p = t1.p;
  Base f = b;
  f.plant.effects.disturbances = {worst_case(2.0)};
  const auto w = f.run(p);
  expect_fails_outside(get(w, "theorem1_13"), "‖f̃‖ > h_f");
  expect_fails_outside(get(w, "theorem1_15"), "‖f̃‖ > h_f");
  // The law's K_ξ 100x smaller than the one the bound is stated for (check_params). The difference of
  // the two laws is a torque the stated plant does not have, so it counts as f̃ and (3) fails. From
  // ξ(0) = (3, −2) the ε term alone reaches before (13)'s bound (0.70 s against 0.72 s, at any K_ξ):
  // (13) cannot fail there, (15) does. From ξ(0) = (30, −20) both fail (reaching at 1.47 s against 1.12 s).
  auto weak = p;
  weak.K_xi /= 100.0;
  const auto k = b.run(weak, {}, &p);
  expect_holds_or_na_with_margin(get(k, "theorem1_13"), 0.05);
  expect_fails_outside(get(k, "theorem1_15"), "‖f̃‖ > h_f");
  Theorem1Case far;
  const auto d0 = far.b.traj(0.0);
  far.p.z0 = Vec<2>(-d0.q_d_dot[0] + 30.0, -d0.q_d_dot[1] - 20.0);
  far.b.opt.T_f = 4.0;
  auto far_weak = far.p;
  far_weak.K_xi /= 100.0;
  const auto kf = far.b.run(far_weak, {}, &far.p);
  expect_fails_outside(get(kf, "theorem1_13"), "‖f̃‖ > h_f");
  expect_fails_outside(get(kf, "theorem1_15"), "‖f̃‖ > h_f");
  // One sample of delay at 3x the gain: the sampled loop without delay stays bounded, with one sample
  // it diverges at 0.08 s and (15) fails. (13) still holds there: ξ enters the band (0.41 s) before
  // the loop blows up; (13) states when ξ reaches the band, (15) that it stays.
  Theorem1Case fast;
  fast.b.opt.mode = LoopMode::sampled;
  fast.b.opt.delay = 0;
  auto stiff = fast.p;
  stiff.K_xi *= 3.0;
  const auto d_0 = fast.b.run(stiff);
  EXPECT_EQ(get(d_0, "theorem1_13").note.find("diverged"), std::string::npos) << get(d_0, "theorem1_13").note;
  fast.b.opt.delay = 1;
  const auto d_1 = fast.b.run(stiff);
  EXPECT_NE(get(d_1, "theorem1_13").note.find("run ended diverged"), std::string::npos) << get(d_1, "theorem1_13").note;
  expect_fails_outside(get(d_1, "theorem1_15"), "sampled data (ΔT = 1 ms, delay 1 samples)");
  EXPECT_FALSE(get(d_1, "theorem1_13").bound_failed());
}

// Theorem 2 (19) with V_s0 > 0, and the pointwise (20); delay 2 in the sampled loop breaks both.
TEST(Checks, Theorem2XiBall) {
  Base b;
  auto p = preset("SSMC I(i)");
  const auto d0 = b.traj(0.0);
  p.z0 = Vec<2>(-d0.q_d_dot[0] + 0.5, -d0.q_d_dot[1] + 0.5);
  const auto r = b.run(p);
  expect_holds(get(r, "theorem2_19"));
  expect_holds(get(r, "lyapunov_20"));
  Base s;
  s.opt.mode = LoopMode::sampled;
  s.opt.delay = 2;
  expect_fails_outside(get(s.run(preset("SSMC I(i)")), "theorem2_19"), "sampled data");
}

// (20) pointwise fails when the bound is stated with an α1 larger than the law's (φ/(4α1) too small).
TEST(Checks, Lyapunov20CatchesAWrongAlpha1) {
  Base b;
  const auto r = b.run(preset("SSMC I(i)"), [](checks::TheoremConstants& c) { c.alpha1 *= 100.0; });
  expect_violated(get(r, "lyapunov_20"));
}

// Theorem 3 (23), (24): hold; (24) with a smaller ε2 than the law's is violated.
TEST(Checks, Theorem3AndPointwise24) {
  Base b;
  const auto r = b.run(preset("SSMC II"));
  expect_holds(get(r, "theorem3_23"));
  expect_holds(get(r, "pointwise_24"));
  expect_holds(get(r, "lyapunov_23"));
  // Observed h‖ξ‖ + ξᵀτ_s'' reaches about 0.63 φ here: stating the bound as φ/2 (ε2 = −0.5) must fail.
  const auto w = b.run(preset("SSMC II"), [](checks::TheoremConstants& c) { c.epsilon2 = -0.5; });
  expect_violated(get(w, "pointwise_24"));
}

// Remark 2 (25): φ(t) = φ0 e^{−λ_φ t}; outside (delay 2, sampled) the bound fails.
TEST(Checks, Remark2DecayingBoundaryLayer) {
  Base b;
  auto p = preset("SSMC I(i)");
  p.robust.phi.lambda_phi = 0.1;  // φ(10 s) = 0.37: the law stays resolvable at the 1 ms step
  const auto r = b.run(p);
  expect_holds(get(r, "remark2_25"));
  // With λ_φ = 2, φ(8 s) ≈ 1e-7: the law approaches (11) and rk4 at 1 ms cannot resolve it. The
  // integration guard says so instead of reporting the bound violated.
  auto fast = p;
  fast.robust.phi.lambda_phi = 2.0;
  const auto rfast = b.run(fast);
  const auto& rf = get(rfast, "remark2_25");
  EXPECT_EQ(rf.verdict, Verdict::not_applicable);
  EXPECT_NE(rf.reason.find("integration not resolved"), std::string::npos) << rf.reason;
  EXPECT_EQ(get(b.run(preset("SSMC I(i)")), "remark2_25").verdict, Verdict::not_applicable);
  Base s;
  s.opt.mode = LoopMode::sampled;
  s.opt.delay = 2;
  expect_fails_outside(get(s.run(p), "remark2_25"), "sampled data");
}

// Remark 3: constant q_d and constant f̃, G_ξ^{-1}(s) = s/(s² + k_p s + k_i): e(T_f) = 0. Without the
// integrator (B_z = 0) e(T_f) = ξ/k_p ≠ 0.
TEST(Checks, Remark3ConstantDisturbance) {
  Base b;
  const testing::ConstantTrajectory traj{Vec<2>(0.5, 1.0)};
  b.plant.effects.disturbances = {constant(3.0, -1.0)};
  auto p = preset("SSMC I(i)");
  const auto r = run_and_check(b.plant, p, traj, traj.q, Vec<2>::Zero(), b.opt, b.kb);
  expect_holds(get(r, "remark3"));
  p.compensator.B_z.setZero();
  const auto w = run_and_check(b.plant, p, traj, traj.q, Vec<2>::Zero(), b.opt, b.kb);
  expect_fails_outside(get(w, "remark3"), "no integrator");
}

// Theorem 4 (31): V̇_a = −ξᵀK_ξξ and V_a non-increasing for AC with f̃ = 0; a constant disturbance
// breaks both. PE (28) holds on the paper's trajectory and fails on a constant one.
TEST(Checks, Theorem4AdaptiveControl) {
  Base b;
  const auto r = b.run(preset("AC(i)"));
  expect_holds(get(r, "theorem4_31"));
  expect_holds(get(r, "theorem4_Va"));
  expect_holds(get(r, "pe_28"));
  expect_holds(get(r, "theorem4_convergence"));
  b.plant.effects.disturbances = {constant(5.0, 2.0)};
  const auto w = b.run(preset("AC(i)"));
  expect_fails_outside(get(w, "theorem4_31"), "f̃ ≠ 0");
  expect_fails_outside(get(w, "theorem4_Va"), "f̃ ≠ 0");
  const testing::ConstantTrajectory traj{Vec<2>(0.5, 1.0)};
  const auto c = run_and_check(Base().plant, preset("AC(i)"), traj, traj.q, Vec<2>::Zero(), b.opt, b.kb);
  expect_violated(get(c, "pe_28"));
}

// Ω_β invariance (36): a deliberately broken projection (the run adapts by (27) without projection
// while the controller claims (36)) lets β̂ leave the box; the check names it.
TEST(Checks, OmegaBetaCatchesBrokenProjection) {
  Base b;
  const auto good = b.run(preset("SASMC I"));
  expect_holds(get(good, "omega_beta_36"));
  expect_holds(get(good, "condition_i"));
  auto claimed = preset("SASMC I");
  claimed.adaptation.beta_min[0] = 2.0;  // Ω = (2, 6.00001): m̂_p, falling from 6 toward 0, must stop at 2
  auto broken = claimed;
  broken.adaptation.kind = AdaptationKind::gradient;
  const auto r = b.run(broken, {}, &claimed);
  expect_violated(get(r, "omega_beta_36"));
  EXPECT_LT(get(r, "omega_beta_36").min_margin, -1e-3);
}

// (42): conditions i, ii, iv (37) and bound (41) hold with the true β_E in Ω_βE; with a payload
// of 12 kg (outside Ω_βE = (−0.00001, 6.00001)) iv and ii fail and the verdict names it.
TEST(Checks, ContinuousModificationConditions) {
  Base b;
  auto p = preset("SASMC I");
  use_continuous_modification(p, ScaraDesign{}, 10.0);
  const auto r = b.run(p);
  expect_holds(get(r, "condition_i"));
  expect_holds(get(r, "condition_ii"));
  expect_holds(get(r, "condition_iv_37"));
  expect_holds(get(r, "bound_41"));
  expect_holds(get(r, "theorem5_43"));
  b.plant.model = Scara2::with_payload(12.0);
  b.kb = inertia_bounds(b.plant.model);
  const auto w = b.run(p);
  expect_fails_outside(get(w, "condition_iv_37"), "outside Ω_βE");
  expect_fails_outside(get(w, "condition_ii"), "outside Ω_βE");
  // (41) outside its assumptions (a finding rather than a failure): ξ(0) ≠ 0 puts
  // V_s(0) = ½ ξ(0)ᵀ M ξ(0) into V_a, which the bound's V_a0 = ½ β̃(0)ᵀ Γ⁻¹ β̃(0) leaves out, yet the
  // bound cannot fail on these runs: V_amax = max{V_a0, α5/λ_Va} is set by α5/λ_Va, and with
  // ξ(0) = (3, −3) the margin is still 122 kg (75 kg at ξ(0) = (20, −20), where the run diverges;
  // with α5 stated as 0 it still holds, as m̂_p only falls towards the true 0). Recorded so that a
  // sharper (41) shows here.
  auto q = p;
  const auto d0 = b.traj(0.0);
  q.z0 = Vec<2>(-d0.q_d_dot[0] + 3.0, -d0.q_d_dot[1] - 3.0);  // ξ(0) = (3, −3)
  const auto loose = Base().run(q);
  EXPECT_EQ(get(loose, "bound_41").verdict, Verdict::not_applicable);
  EXPECT_NE(get(loose, "bound_41").reason.find("ξ(0) ≠ 0"), std::string::npos);
  EXPECT_GT(get(loose, "bound_41").min_margin, 100.0);
}

// (41) failing outside its assumptions. The bound is sqrt(2 V_amax λmax(Γ)) with V_amax set by α5/λ_Va,
// and λ_Va falls as the true plant's k'' grows, so the bound grows like sqrt(payload) while ‖β̃‖
// grows like the payload. With a narrow Ω_βE = (2.9, 3.1) and γ_β = 10 it holds at the true 3 kg
// (margin about 68 kg); at a true 500 kg, far outside Ω_βE, ‖β̃‖ ≈ 497 kg passes it by about 167 kg
// with the integration resolved. (At 200 kg it still holds, margin 80 kg.)
TEST(Checks, Bound41FailsOutsideOmegaBeta) {
  auto p = preset("SASMC I");
  ScaraDesign d;
  d.m_p_min = 2.9;
  d.m_p_max_box = 3.1;
  use_continuous_modification(p, d, 10.0);
  p.adaptation.beta_min[0] = 2.9;
  p.adaptation.beta_max[0] = 3.1;
  p.beta_nominal[Scara2::estimated[0]] = 3.0;
  auto at = [&](double payload) {
    Base b;
    b.plant.model = Scara2::with_payload(payload);
    b.kb = inertia_bounds(b.plant.model);
    b.opt.integrator.substeps = 10;  // the ramp of (42) at δ_β = 0.1 is stiff for RK4 at 1 ms
    return b.run(p);
  };
  const auto in = at(3.0);
  expect_holds(get(in, "bound_41"));
  EXPECT_GT(get(in, "bound_41").min_margin, 10.0);
  const auto out = at(500.0);
  expect_fails_outside(get(out, "bound_41"), "the true β_E is outside Ω_βE");
  EXPECT_EQ(get(out, "bound_41").reason.find("integration not resolved"), std::string::npos) << get(out, "bound_41").reason;
  EXPECT_LT(get(out, "bound_41").min_margin, -100.0);
}

// (37)'s constants are Appendix 2's, (50)-(52): k'_β = (γ_β − α6) λmin²(Γ_w) and
// k''_β = max{γ_β² δ_β² / (4 α6), (γ_β − α6)(2 δ_β + ε3)²} for any 0 < α6 < γ_β; the checks use the
// member α6 = 3 γ_β / 4 (tests/test_adaptation.cpp, ConditionIvAppendix2, checks (37) for all of them).
TEST(Checks, ConditionIvConstantsAreAppendix2sFamily) {
  for (const double gamma_beta : {0.5, 10.0, 300.0}) {
    auto p = preset("SASMC I");
    use_continuous_modification(p, ScaraDesign{}, gamma_beta);
    const auto& a = p.adaptation;
    const auto K = checks::theorem_constants(p, inertia_bounds(Scara2::with_payload(0.0)));
    const double alpha6 = 0.75 * gamma_beta;
    Eigen::SelfAdjointEigenSolver<Mat<1, 1>> es(a.Gamma_w);
    const double lmin = es.eigenvalues()[0];
    const double k1 = (gamma_beta - alpha6) * lmin * lmin;  // (52)
    const double k2 = std::max(gamma_beta * gamma_beta * a.delta_beta * a.delta_beta / (4.0 * alpha6),
                               (gamma_beta - alpha6) * std::pow(2.0 * a.delta_beta + a.epsilon3, 2));  // (50), (52)
    EXPECT_NEAR(K.k_beta_p, k1, 1e-12 * k1) << "gamma_beta " << gamma_beta;
    EXPECT_NEAR(K.k_beta_pp, k2, 1e-12 * k2) << "gamma_beta " << gamma_beta;
  }
}

// Remark 8: a payload step changes β and M at t_step. The bounds that integrate from t = 0 with a
// constant β are "not applicable" across it, naming the step; the pointwise inequalities, which use
// the plant of each instant, still apply and hold.
TEST(Checks, PayloadStepMakesConstantBetaBoundsNotApplicable) {
  Base b;
  b.plant.effects.payload_step = PayloadStep{1.0, 3.0};
  const auto r = b.run(preset("SSMC I(i)"));
  for (const char* name : {"theorem2_19"}) {
    EXPECT_EQ(get(r, name).verdict, Verdict::not_applicable) << name;
    EXPECT_NE(get(r, name).reason.find("β changes at t = 1 s (payload step, Remark 8)"), std::string::npos)
        << name << ": " << get(r, name).reason;
  }
  expect_holds(get(r, "lyapunov_20"));
  // What Remark 8 does promise: the ball restarted from the state after the step holds ...
  expect_holds(get(r, "remark8_restart"));
  EXPECT_NE(get(r, "remark8_restart").note.find("t = 1 s"), std::string::npos) << get(r, "remark8_restart").note;
  // Not yet shown to fail: the restart absorbs whatever state the step finds (with a worst-case
  // disturbance of 2 h_f its margin is 0.30 rad/s, with two samples of delay in the sampled loop 0.43),
  // so this is recorded as a check without a failing case (the mutation table is where one would show).
  auto p = preset("SASMC I");
  use_continuous_modification(p, ScaraDesign{}, 10.0);
  const auto c = b.run(p);
  for (const char* name : {"theorem5_43", "bound_41"}) {
    EXPECT_EQ(get(c, name).verdict, Verdict::not_applicable) << name;
    EXPECT_NE(get(c, name).reason.find("Remark 8"), std::string::npos) << name << ": " << get(c, name).reason;
  }
  expect_holds(get(c, "theorem5_44"));
  expect_holds(get(c, "remark8_restart"));
  // Without the step the same runs apply their bounds, and Remark 8's restart has nothing to say.
  Base none;
  const auto n0 = none.run(preset("SSMC I(i)"));
  expect_holds(get(n0, "theorem2_19"));
  EXPECT_TRUE(get(n0, "remark8_restart").structural);
}

// Theorem 5 (43) needs ξ(0) = 0; (44) needs f̃ = 0.
TEST(Checks, Theorem5) {
  Base b;
  const auto r = b.run(preset("SASMC I"));
  expect_holds(get(r, "theorem5_43"));
  expect_holds(get(r, "theorem5_44"));
  auto p = preset("SASMC I");
  const auto d0 = b.traj(0.0);
  p.z0 = Vec<2>(-d0.q_d_dot[0] + 0.3, -d0.q_d_dot[1] + 0.3);
  expect_fails_outside(get(b.run(p), "theorem5_43"), "ξ(0) ≠ 0");
  b.plant.effects.disturbances = {worst_case(1.0)};
  expect_fails_outside(get(b.run(preset("SASMC I")), "theorem5_44"), "f̃ ≠ 0");
}

// Outside their assumptions the remaining checks fail too (the bound, not only the verdict).
TEST(Checks, RemainingChecksFailOutsideTheirAssumptions) {
  // (13) has no failing case here: a worst-case 2 h_f in continuous time, and one or two samples of
  // delay, still reach the band in time (margins 0.67 s, 0.66 s, 0.72 s; h_β leaves slack, and in the
  // sampled loop the band 2 h_step max‖ξ̇‖ widens with the chattering).
  // (23) and Remark 9 (consistent): two samples of delay make SSMC II and SASMC II diverge.
  {
    Base s;
    s.opt.mode = LoopMode::sampled;
    s.opt.delay = 2;
    expect_fails_outside(get(s.run(preset("SSMC II")), "theorem3_23"), "sampled data");
    expect_fails_outside(get(s.run(preset("SASMC II")), "remark9_consistent"), "sampled data");
  }
  // The pointwise inequality of (22)'s proof, stated with a coefficient below what the law gives.
  {
    Base b;
    const auto r = b.run(preset("SSMC II"), [](checks::TheoremConstants& c) { c.epsilon2 = -0.999; });
    expect_violated(get(r, "lyapunov_23"));
  }
  // Theorem 4's convergence needs f̃ = 0: a 1 Hz disturbance keeps e from converging.
  {
    Base b;
    Disturbance<2> d;
    d.kind = DisturbanceKind::sinusoids;
    Sinusoid<2> w;
    w.amplitude << 5.0, 2.0;
    w.frequency_hz = 1.0;
    d.sinusoids = {w};
    b.plant.effects.disturbances = {d};
    expect_fails_outside(get(b.run(preset("AC(i)")), "theorem4_convergence"), "f̃ ≠ 0");
  }
  // Condition i on a modification that is not zero inside Ω_βE (σ-modification l = β̂): caught.
  {
    const auto a = preset("SASMC I").adaptation;
    const Vec<1> beta_hat(3.0);
    EXPECT_LT(checks::condition_i_margin(a, beta_hat, Vec<1>(beta_hat)), -1.0);
    EXPECT_EQ(checks::condition_i_margin(a, beta_hat, Vec<1>(0.0)), 0.0);
  }
}

// The catalogue covers the theorem map and every result carries its catalogue entry.
TEST(Checks, CatalogueCoversTheoremMap) {
  for (const char* name : {"property1", "property2", "property3", "theorem1_13", "theorem1_15", "corollary1_17",
                           "theorem2_19", "theorem3_23", "pointwise_24", "remark2_25", "remark3", "theorem4_31",
                           "pe_28", "omega_beta_36", "condition_i", "condition_ii", "condition_iv_37", "bound_41",
                           "theorem5_43", "theorem5_44", "remark8_restart", "remark9_consistent", "remark9_literal"})
    EXPECT_NE(checks::find_check(name), nullptr) << name;
  Base b;
  const auto r = b.run(preset("SASMC II"));
  EXPECT_EQ(r.size(), checks::check_catalogue().size());
}

// The ∫φ of the bounds: closed form (25) against quadrature, across λ_V ≷ λ_φ.
TEST(Checks, PhiIntegralClosedForm) {
  for (double lv : {0.5, 11.3, 300.0})
    for (double lp : {0.0, 0.5, 11.3, 40.0}) {
      const BoundaryLayer phi{2.0, lp};
      const double t = 3.0;
      double q = 0.0;
      const int N = 200000;
      for (int i = 0; i < N; ++i) {
        const double v = (i + 0.5) * t / N;
        q += std::exp(-lv * (t - v)) * phi(v) * t / N;
      }
      EXPECT_NEAR(checks::phi_integral(lv, phi, t), q, 1e-6 * (1.0 + q)) << lv << " " << lp;
    }
}

}  // namespace
}  // namespace sasmc
