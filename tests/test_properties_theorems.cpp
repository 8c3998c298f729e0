// Property tests of the theorem bounds in the continuous-time loop (the theorems as stated), through
// the monitors of proofs_checks/: random payloads in Ω, random gains within the theorems' conditions
// (any s.p.d. K_ξ, K_τs, any α1, φ, ε2 > 0), random initial errors and ξ(0), and random admissible
// disturbances of every family (‖f̃‖ <= h_f by construction; where a family can exceed it, e.g. the
// proportional one, the assumption monitor says so and the bound is not applicable).
//   Theorem1.Bounds13And15       (13), (15) for the ideal law (11)
//   SmoothedLaws.XiBallAndLyapunov (19), (20), (23), (24), (43), Remark 9 (consistent reading)
// Every check that applies must hold. Generators shrink toward the paper's nominal values; a failure
// prints the RC_PARAMS that reproduce it. Nightly depth: RC_PARAMS="max_success=2000".
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <ostream>

#include "check_helpers.hpp"
#include "generators.hpp"
#include "sasmc/core/presets.hpp"

namespace sasmc {
namespace {

using sasmc::testing::real_in;
using sasmc::testing::vec_in;

struct LoopCase {
  std::string preset;
  double payload = 0.0, m_p_hat0 = 6.0;
  Vec<2> K_xi{300, 20}, K_tau_s{350, 40};
  double phi = 1.0, alpha1 = 0.01, epsilon2 = 0.5;
  Vec<2> e0 = Vec<2>::Zero(), e0_dot = Vec<2>::Zero(), xi0 = Vec<2>::Zero();
  DisturbanceKind dist = DisturbanceKind::constant;
  bool disturbed = false;
  double scale = 0.0, angle = 0.0, freq = 1.0, phase = 0.0;
  double gamma_beta = 0.0;  // > 0: the continuous modification (42) instead of (36)
};

std::ostream& operator<<(std::ostream& os, const LoopCase& c) {
  os << c.preset << " payload " << c.payload << " m_p_hat0 " << c.m_p_hat0 << " K_xi " << c.K_xi.transpose()
     << " K_tau_s " << c.K_tau_s.transpose() << " phi " << c.phi << " alpha1 " << c.alpha1 << " eps2 " << c.epsilon2
     << " e0 " << c.e0.transpose() << " e0_dot " << c.e0_dot.transpose() << " xi0 " << c.xi0.transpose();
  if (c.disturbed) os << " disturbance " << static_cast<int>(c.dist) << " scale " << c.scale << " angle " << c.angle
                      << " freq " << c.freq << " phase " << c.phase;
  return os;
}

rc::Gen<LoopCase> loop_case(std::vector<std::string> presets) {
  return rc::gen::exec([presets] {
    LoopCase c;
    c.preset = *rc::gen::elementOf(presets);
    const bool sm2 = c.preset == "SASMC II" || c.preset == "SSMC II";
    c.payload = *real_in(0.0, 6.0, 0.0);
    c.m_p_hat0 = *real_in(0.0, 6.0, 6.0);
    c.K_xi = Vec<2>(*real_in(5, 600, 300), *real_in(2, 60, 20));
    c.K_tau_s = Vec<2>(*real_in(10, 600, 350), *real_in(2, 60, 40));
    c.phi = *real_in(0.3, 30, sm2 ? 20.0 : 1.0);
    c.alpha1 = *real_in(0.002, 0.5, 0.01);
    c.epsilon2 = *real_in(0.1, 2.0, 0.5);
    c.e0 = *vec_in<2>(-0.05, 0.05, 0.0);
    c.e0_dot = *vec_in<2>(-0.3, 0.3, 0.0);
    // ξ(0) = 0 by (17) for the adaptive laws (Theorem 5 and Remark 9 assume it) and in half the other
    // cases; drawn otherwise.
    const bool adaptive = c.preset == "SASMC I" || c.preset == "SASMC II";
    if (c.preset == "SMC" || (!adaptive && *rc::gen::arbitrary<bool>())) c.xi0 = *vec_in<2>(-0.3, 0.3, c.preset == "SMC" ? 0.2 : 0.0);
    c.disturbed = *rc::gen::arbitrary<bool>();
    c.dist = *rc::gen::element(DisturbanceKind::constant, DisturbanceKind::sinusoids, DisturbanceKind::random,
                               DisturbanceKind::proportional, DisturbanceKind::worst_case);
    c.scale = *real_in(0.0, 1.0, 0.0);
    c.angle = *real_in(0.0, 6.283185307179586, 0.0);
    c.freq = *real_in(0.1, 20.0, 1.0);
    c.phase = *real_in(0.0, 6.283185307179586, 0.0);
    return c;
  });
}

// An admissible disturbance: ‖f̃‖ <= scale · h_f for every family but the proportional one (bounded
// only as far as q̇ is; the monitor reports when it is not).
Disturbance<2> disturbance_of(const LoopCase& c, double h_f) {
  Disturbance<2> d;
  d.kind = c.dist;
  const double a = c.scale * h_f;
  const Vec<2> dir(std::cos(c.angle), std::sin(c.angle));
  switch (c.dist) {
    case DisturbanceKind::constant: d.value = a * dir; break;
    case DisturbanceKind::sinusoids: {
      Sinusoid<2> s;
      s.amplitude = a * dir;
      s.frequency_hz = c.freq;
      s.phase = c.phase;
      d.sinusoids = {s};
      break;
    }
    case DisturbanceKind::random:
      // J components of amplitude rms·sqrt(2/J) per joint: ‖f̃‖ <= 2 rms sqrt(J).
      d.components = 16;
      d.rms = Vec<2>::Constant(a / (2.0 * std::sqrt(16.0)));
      d.band_hi_hz = c.freq;
      d.band_lo_hz = std::min(0.1, c.freq);
      break;
    case DisturbanceKind::proportional: d.coefficient = (a / 10.0) * dir.cwiseAbs(); break;  // |q̇| <~ 7 rad/s
    case DisturbanceKind::worst_case: d.rho = c.scale; break;
  }
  return d;
}

std::vector<checks::CheckResult> run_case(const LoopCase& c, double T_f = 2.0, double dt = 1e-3, int substeps = 0) {
  Plant<Scara2> plant;
  plant.model = Scara2::with_payload(c.payload);
  ScaraDesign design;
  design.m_p_hat0 = c.m_p_hat0;
  // (9) with (10) needs β_max >= |β̂ − β| over Ω = (−0.00001, 6.00001) and m_p in [0, 6]: 6.00001.
  // The paper's β_max = 6 misses it by 1e-5 kg (Checks.Assumption9PaperBoxExceedsBetaMax).
  design.beta_max = 6.00001;
  auto p = scara_preset(c.preset, GainSet::simulation, design);
  p.K_xi = c.K_xi.asDiagonal();
  if (p.robust.kind == RobustKind::smoothing1) {
    p.robust.phi.phi0 = c.phi;
    p.robust.alpha1 = c.alpha1;
  } else if (p.robust.kind == RobustKind::smoothing2) {
    p.robust.phi.phi0 = c.phi;
    p.robust.epsilon2 = c.epsilon2;
    p.robust.K_tau_s = c.K_tau_s.asDiagonal();
  }
  if (c.gamma_beta > 0.0) use_continuous_modification(p, design, c.gamma_beta);
  if (c.disturbed) plant.effects.disturbances = {disturbance_of(c, p.robust.h_f)};
  const PaperTrajectory traj;
  const auto d0 = traj(0.0);
  const Vec<2> q0 = d0.q_d + c.e0, q0_dot = d0.q_d_dot + c.e0_dot;
  // ξ(0) = ė(0) + C_z z(0) + D_z e(0) (5): z(0) for the drawn ξ(0).
  if (c.xi0.norm() > 0.0) p.z0 = Vec<2>(c.xi0 - c.e0_dot - p.compensator.D_z * c.e0);
  SimOptions opt;
  opt.mode = LoopMode::continuous;
  opt.T_f = T_f;
  opt.dt = dt;
  // Resolve the fastest random gains (the integration guard would make the case not applicable).
  opt.integrator.substeps = substeps > 0 ? substeps : c.preset == "SMC" ? 20 : 8;
  return testing::run_and_check(plant, p, traj, q0, q0_dot, opt, inertia_bounds(plant.model));
}

// Worst margin and tightness per check over the cases where it applied, printed when the binary ends
// (the property suite's worst cases, to read how loose each bound is).
struct Worst {
  double margin = std::numeric_limits<double>::infinity(), tightness = 0.0;
  long cases = 0, violated = 0;
};
std::map<std::string, Worst>& worst_seen() {
  static std::map<std::string, Worst> w;
  return w;
}
class WorstReport : public ::testing::Environment {
 public:
  void TearDown() override {
    if (worst_seen().empty()) return;
    std::cout << std::defaultfloat << std::setprecision(4)
              << "property suite: worst margin and tightness per check where it applied\n";
    for (const auto& [name, w] : worst_seen())
      std::cout << "  " << name << ": " << w.cases << " cases, min margin " << w.margin << ", max tightness "
                << w.tightness << ", violated " << w.violated << "\n";
  }
};
[[maybe_unused]] const auto* const worst_report = ::testing::AddGlobalTestEnvironment(new WorstReport);

// remark9_literal is the reading of Remark 9 as printed; it is reported, not required (see
// Remark9.LiteralReadingFailsInsideItsAssumptions). So is theorem4_convergence: a finite-horizon
// surrogate (the tail error and β̃ below 0.1 of their peaks by T_f = 2 s) of limits the theorems
// state without a rate, so a random case may sit above it at 2 s without contradicting Theorems 4
// and 5 (found: SASMC I with (42), γ_β = 0.1, ratio at 0.1 exactly, RC seed 12624419956461424882).
// Its fixed cases are in test_checks.cpp (it holds on 6-4's case and fails with f̃ ≠ 0).
void assert_nothing_violated(const std::vector<checks::CheckResult>& r, const std::vector<std::string>& tag,
                             const std::vector<std::string>& may_fail = {}) {
  for (const auto& x : r) {
    if (x.verdict != checks::Verdict::not_applicable && x.evaluated()) {
      auto& w = worst_seen()[x.name];
      ++w.cases;
      w.violated += x.verdict == checks::Verdict::violated;
      w.margin = std::min(w.margin, x.min_margin);
      if (std::isfinite(x.max_tightness)) w.tightness = std::max(w.tightness, x.max_tightness);
    }
    if (x.verdict == checks::Verdict::violated && x.name != "remark9_literal" && x.name != "theorem4_convergence" &&
        std::find(may_fail.begin(), may_fail.end(), x.name) == may_fail.end())
      RC_FAIL(x.name + " violated: min margin " + std::to_string(x.min_margin) + " at t = " + std::to_string(x.t_min) +
              " (tolerance " + std::to_string(x.tolerance) + ")");
  }
  for (const auto& name : tag) {
    const auto& x = testing::get(r, name);
    // For n/a, the first assumption that failed, without its numbers.
    RC_TAG(name + (x.verdict == checks::Verdict::holds       ? std::string(" holds")
                   : x.verdict == checks::Verdict::violated ? std::string(" violated")
                                                            : " n/a: " + x.reason.substr(0, x.reason.find_first_of("(;", 1))));
  }
}

// Theorem 1 (13), (15) for the ideal law (11) with any ξ(0).
RC_GTEST_PROP(Theorem1, Bounds13And15, ()) {
  const LoopCase c = *loop_case({"SMC"});
  assert_nothing_violated(run_case(c), {"theorem1_15"});
}

// Theorem 2 (19), (20) for SSMC I (smoothing 1 (18), fixed β̂).
RC_GTEST_PROP(Theorem2, XiBall19AndLyapunov20, ()) {
  assert_nothing_violated(run_case(*loop_case({"SSMC I(i)"})), {"theorem2_19", "lyapunov_20"});
}

// Theorem 3 (23), (24) for SSMC II (smoothing 2 (22), fixed β̂).
RC_GTEST_PROP(Theorem3, XiBall23AndPointwise24, ()) {
  assert_nothing_violated(run_case(*loop_case({"SSMC II"})), {"theorem3_23", "pointwise_24"});
}

// Theorem 5 (43), (20) with Ω_β invariance (36) and conditions i, ii for SASMC I.
RC_GTEST_PROP(Theorem5, XiBall43WithProjection, ()) {
  assert_nothing_violated(run_case(*loop_case({"SASMC I"})), {"theorem5_43", "omega_beta_36", "condition_ii"});
}

// Theorem 4 (31) for AC (26) + (27) with f̃ = 0: V̇_a = −ξᵀK_ξξ and V_a non-increasing.
RC_GTEST_PROP(Theorem4, LyapunovEquality31, ()) {
  LoopCase c = *loop_case({"AC(i)"});
  c.disturbed = false;
  assert_nothing_violated(run_case(c), {"theorem4_31", "theorem4_Va"});
}

// (42) in the closed loop: conditions i, ii, iv (37) and the bound (41) with the constants of
// proofs_checks/README.md, and Theorem 5 (43).
RC_GTEST_PROP(Modification42, ConditionsAndBound41InClosedLoop, ()) {
  LoopCase c = *loop_case({"SASMC I"});
  c.gamma_beta = *real_in(0.1, 100.0, 10.0);
  // (42) does not keep β̂ in Ω_β: it lets it into the ramp and, in general, into the ball of (41).
  // The paper's design for (42) takes h_β over that ball (after (41): "Ω_β̂ ... condition iii"); this
  // suite's design takes it over Ω_β (β_max = 6.00001), so (9) can fail, and the checks that assume
  // it then say "not applicable". Found at 3000 cases: Modification42.Assumption9OutsideOmegaBeta.
  assert_nothing_violated(run_case(c), {"condition_iv_37", "bound_41", "theorem5_43"}, {"assumption_9"});
}

// The case the property above shrank to (RapidCheck, 606 tests and 62 shrinks, max_success=3000):
// γ_β = 0.1 and m̂_p(0) = 5.987 near Ω's edge; β̂ rises past 6.00001 into (42)'s ramp, so
// ‖Y_E β̃_E‖ exceeds h_β = ‖Y_E‖ β_max (margin −4e-5 at t = 0.017 s) and Theorem 5's (43) is not
// applicable there. (41) and condition iv (37) still hold.
TEST(Modification42, Assumption9OutsideOmegaBeta) {
  LoopCase c;
  c.preset = "SASMC I";
  c.m_p_hat0 = 5.98714;
  c.K_xi = Vec<2>(5, 5.82343);
  c.K_tau_s = Vec<2>(10, 2);
  c.phi = 0.857697;
  c.alpha1 = 0.002;
  c.epsilon2 = 0.1;
  c.e0 = Vec<2>(-0.0215265, 0.0437788);
  c.e0_dot = Vec<2>(-0.0314421, 0.0620522);
  c.disturbed = true;
  c.dist = static_cast<DisturbanceKind>(4);
  c.scale = 0.581113;
  c.freq = 0.1;
  c.gamma_beta = 0.1;
  const auto r = run_case(c);
  const auto& a9 = testing::get(r, "assumption_9");
  EXPECT_EQ(a9.verdict, checks::Verdict::violated);
  EXPECT_LT(a9.min_margin, -1e-5);
  const auto& t5 = testing::get(r, "theorem5_43");
  EXPECT_EQ(t5.verdict, checks::Verdict::not_applicable);
  EXPECT_NE(t5.reason.find("‖Yβ̃‖ > h_β"), std::string::npos) << t5.reason;
  EXPECT_EQ(testing::get(r, "bound_41").verdict, checks::Verdict::holds);
  EXPECT_EQ(testing::get(r, "condition_iv_37").verdict, checks::Verdict::holds);
}

// Remark 9, consistent reading (2/k')(1 + ε2), for SASMC II.
RC_GTEST_PROP(Remark9, ConsistentReadingHolds, ()) {
  assert_nothing_violated(run_case(*loop_case({"SASMC II"})), {"remark9_consistent", "remark9_literal"});
}

// Finding: Remark 9 as printed ("the coefficient 1/(2k'α1) in (43) is changed to (1 + ε2)") gives a
// bound ‖ξ‖² <= (1 + ε2) ∫φ that fails inside every assumption (continuous time, ξ(0) = 0 by (17),
// f̃ = 0, ‖Yβ̃‖ <= h_β), while the consistent reading (2/k')(1 + ε2) ∫φ, which is (23) with V_s0 = 0,
// holds. The literal one also has the wrong units (N·m·rad against rad²/s²).
TEST(Remark9, LiteralReadingFailsInsideItsAssumptions) {
  // The case Remark9.ConsistentReadingHolds shrank to when it still required the literal reading
  // (RapidCheck, 40 tests and 31 shrinks); sampled every 0.1 ms, since the excess lasts about 3 ms.
  LoopCase c;
  c.preset = "SASMC II";
  c.m_p_hat0 = 2.82798;
  c.K_xi = Vec<2>(5, 2);
  c.K_tau_s = Vec<2>(10, 2);
  c.phi = 13.2657;
  c.epsilon2 = 0.36674;
  c.e0 = Vec<2>(-0.0261672, -0.0325032);
  c.e0_dot = Vec<2>(-0.267505, -0.223681);
  for (int substeps : {10, 100}) {  // converged: the margin agrees to 3 digits
    const auto r = run_case(c, 0.05, 1e-4, substeps);
    const auto& lit = testing::get(r, "remark9_literal");
    const auto& con = testing::get(r, "remark9_consistent");
    EXPECT_EQ(con.verdict, checks::Verdict::holds) << con.reason;
    EXPECT_EQ(lit.verdict, checks::Verdict::violated) << lit.reason;
    EXPECT_LT(lit.min_margin, -0.014) << "tolerance " << lit.tolerance;
    EXPECT_LT(lit.min_margin, -10.0 * lit.tolerance);
    EXPECT_GT(lit.max_tightness, 1.05);
    EXPECT_LT(con.max_tightness, 0.25);
  }
}

}  // namespace
}  // namespace sasmc
