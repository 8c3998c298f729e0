// The sampled-data closed loop of closed_loop.hpp (run_sampled), written once over the lane type L
// of lane_types.hpp: W runs of one controller law on the paper's SCARA (45), each lane its own
// sample (plant, gains, initial state, disturbance). Included by lanes_w*.cpp after lane_types.hpp.
//
// The subset it covers (lanes.cpp: unsupported() is its allow-list, and names what a run has outside
// it): rigid plant with friction, constant / proportional / worst-case f̃, sensors, DAC and the
// exactly solved torque-path mode, no payload step, RK4 with fixed substeps. Recording the series is
// a policy of the loop (Recorder: NoRecorder, or SeriesRecorder at W = 1) that only reads the loop's
// values, so a recorded run computes the same bits as an unrecorded one. The equations are those of
// the scalar path, in the same order of evaluation where that is cheap; the math library (SLEEF,
// lane_types.hpp) and the evaluation order differ from it in the last bits, so the two agree to a
// tolerance (tests/test_lanes.cpp), while the lanes agree with each other bit for bit.
#pragma once

#include "batch.hpp"
#include "sasmc/core/mutation.hpp"

namespace sasmc::lanes {
namespace {

struct V2 {
  L a, b;
};
inline V2 operator+(V2 x, V2 y) noexcept { return {x.a + y.a, x.b + y.b}; }
inline V2 operator-(V2 x, V2 y) noexcept { return {x.a - y.a, x.b - y.b}; }
inline V2 operator*(L s, V2 x) noexcept { return {s * x.a, s * x.b}; }
inline V2 operator-(V2 x) noexcept { return {-x.a, -x.b}; }
inline V2 vabs(V2 x) noexcept { return {vabs(x.a), vabs(x.b)}; }
inline V2 vmax(V2 x, V2 y) noexcept { return {vmax(x.a, y.a), vmax(x.b, y.b)}; }
inline V2 vmin(V2 x, V2 y) noexcept { return {vmin(x.a, y.a), vmin(x.b, y.b)}; }
inline V2 select(L::M m, V2 x, V2 y) noexcept { return {select(m, x.a, y.a), select(m, x.b, y.b)}; }
inline L dot(V2 x, V2 y) noexcept { return x.a * y.a + x.b * y.b; }
inline L norm(V2 x) noexcept { return vsqrt(dot(x, x)); }  // Eigen's norm(): sqrt(squaredNorm())
inline V2 v2(double a, double b) noexcept { return {L::set1(a), L::set1(b)}; }

struct M2 {
  L m00, m01, m10, m11;
};
inline V2 operator*(const M2& m, V2 x) noexcept { return {m.m00 * x.a + m.m01 * x.b, m.m10 * x.a + m.m11 * x.b}; }
inline M2 load_m2(const Row* r) noexcept { return {L::load(r[0].data()), L::load(r[1].data()), L::load(r[2].data()), L::load(r[3].data())}; }
inline L ld(const Row& r) noexcept { return L::load(r.data()); }
inline V2 ld2(const Row* r) noexcept { return {L::load(r[0].data()), L::load(r[1].data())}; }

struct Ref {
  V2 q_d, q_d_dot, q_d_ddot;
};
inline Ref reference(const BatchSpec& s, double t) noexcept {
  double d[6];
  s.desired(s.traj, t, d);
  return {v2(d[0], d[1]), v2(d[2], d[3]), v2(d[4], d[5])};
}

// Everything a lane keeps fixed over its run, loaded once.
struct Params {
  M2 Az, Bz, Cz, Dz, Kxi, Kts;
  L pa1, pa2, pa3;
  L h_f, beta_max, eps, alpha1, phi0, lambda_phi, eps1, eps2;
  L Gamma, bmin, bmax, Gw, beta_a, delta_beta, gamma_beta, eps3;
  L p1, p2, p3;
  V2 Fv, Fc;
  L vb;
  V2 f_const, f_coef;
  L rho_h_f;
  V2 tau_max;
  explicit Params(const LaneParams& p) noexcept
      : Az(load_m2(p.Az)), Bz(load_m2(p.Bz)), Cz(load_m2(p.Cz)), Dz(load_m2(p.Dz)), Kxi(load_m2(p.Kxi)),
        Kts(load_m2(p.Kts)), pa1(ld(p.beta_R[0])), pa2(ld(p.beta_R[1])), pa3(ld(p.beta_R[2])), h_f(ld(p.h_f)),
        beta_max(ld(p.beta_max)), eps(ld(p.eps)), alpha1(ld(p.alpha1)), phi0(ld(p.phi0)), lambda_phi(ld(p.lambda_phi)),
        eps1(ld(p.eps1)), eps2(ld(p.eps2)), Gamma(ld(p.Gamma)), bmin(ld(p.bmin)), bmax(ld(p.bmax)), Gw(ld(p.Gw)),
        beta_a(ld(p.beta_a)), delta_beta(ld(p.delta_beta)), gamma_beta(ld(p.gamma_beta)), eps3(ld(p.eps3)),
        p1(ld(p.p1)), p2(ld(p.p2)), p3(ld(p.p3)), Fv(ld2(p.Fv)), Fc(ld2(p.Fc)), vb(ld(p.vb)), f_const(ld2(p.f_const)),
        f_coef(ld2(p.f_coef)), rho_h_f(ld(p.rho_h_f)), tau_max(ld2(p.tau_max)) {}
};

// Payload coefficients of (45) (Scara2::c_p1..c_p3).
constexpr double c_p1 = 0.194, c_p2 = 0.0644, c_p3 = 0.0864;

struct Control {
  V2 tau, xi, z_dot;
  L beta_hat_E_dot;
  L xi_norm;  // ‖ξ‖, for max‖ξ‖ of the indices
};

// φ(t) = φ0 e^{−λ_φ t} (Remark 2); λ_φ = 0: φ0.
inline L phi_of(const Params& P, double t) noexcept {
  return select(P.lambda_phi == zero(), P.phi0, P.phi0 * vexp(-(P.lambda_phi * L::set1(t))));
}

// Controller::evaluate for the SCARA, given sin q2, cos q2 of the measured q.
inline Control evaluate(const BatchSpec& s, const Params& P, double t, V2 z, L beta_hat_E, V2 q, V2 q_dot, const Ref& d,
                        L s2, L c2) noexcept {
  // Compensator (4), (5), (12)
  const V2 e = q - d.q_d, e_dot = q_dot - d.q_d_dot;
  const V2 y_z = P.Cz * z + P.Dz * e;                                  // (4)
  Control o;
  o.z_dot = P.Az * z + P.Bz * e;                                       // (4)
  const V2 q_r_dot = d.q_d_dot - y_z;                                  // (5)
  const V2 q_r_ddot = d.q_d_ddot - (P.Cz * o.z_dot + P.Dz * e_dot);    // (12)
  o.xi = e_dot + y_z;                                                  // (5)
  // Regressor (2), (45): Scara2::Y_cs
  const L a1 = q_r_ddot.a, a2 = q_r_ddot.b, v1 = q_r_dot.a, v2_ = q_r_dot.b;
  const L w1 = c2 * (2.0 * a1 + a2) - s2 * (q_dot.b * v1 + (q_dot.a + q_dot.b) * v2_);
  const L w2 = c2 * a1 + s2 * q_dot.a * v1;
  L y03 = c_p1 * a1 + c_p2 * a2 + c_p3 * w1;
  const L a12 = a1 + a2;
  L y13 = c_p2 * a12 + c_p3 * w2;
  if (SASMC_MUTANT(lanes_regressor_m_p_scaled)) {
    y03 = 1.01 * y03;
    y13 = 1.01 * y13;
  }
  // Y β̂ with β̂ = [β_R; β̂_E]
  const V2 Yb{a1 * P.pa1 + a2 * P.pa2 + w1 * P.pa3 + y03 * beta_hat_E, a12 * P.pa2 + w2 * P.pa3 + y13 * beta_hat_E};
  const V2 Y_E{y03, y13};
  V2 tau_r{zero(), zero()};
  const L nx = norm(o.xi);
  o.xi_norm = nx;
  if (s.robust != kRobustNone) {
    const L h = P.h_f + norm(Y_E) * P.beta_max;  // (11), (33), h_β by (10)
    if (s.robust == kRobustIdeal) {              // ideal (11)
      tau_r = select(nx == zero(), V2{zero(), zero()}, -((h + P.eps) / nx) * o.xi);
    } else if (s.robust == kRobustSmoothing1) {  // smoothing 1 (18)
      tau_r = -(((1.0 + P.alpha1 * h) * h) / (nx + phi_of(P, t))) * o.xi;
    } else {  // smoothing 2 (22): kRobustSmoothing2, pack() lets no other code through
      const L phi_h = phi_of(P, t) / (h + P.eps1);
      const V2 Kx = P.Kts * o.xi;
      const L c3 = (nx - phi_h) / (P.eps2 * phi_h);
      const V2 inner = -Kx;
      const L h_nx = h / nx;  // one division for the band and beyond
      const V2 band = (-(1.0 - c3)) * Kx - (c3 * h_nx) * o.xi;
      const V2 outer = -h_nx * o.xi;
      tau_r = select(nx <= phi_h, inner, select(nx <= (1.0 + P.eps2) * phi_h, band, outer));
    }
    if (SASMC_MUTANT(lanes_robust_sign)) tau_r = -tau_r;
  }
  o.tau = Yb - P.Kxi * o.xi + tau_r;  // (11), (18), (22), (26), (32)
  // Adaptation (27), (34), (36), (42) with ρ = Y_Eᵀ ξ
  const L rho = dot(Y_E, o.xi);
  switch (s.adaptation) {
    case kAdaptNone: o.beta_hat_E_dot = zero(); break;
    case kAdaptGradient: o.beta_hat_E_dot = -(P.Gamma * rho); break;  // (27)
    case kAdaptProjection: {                                             // (36)
      const L g = P.Gamma * rho;
      const L::M stop = mask_or(mask_and(beta_hat_E >= P.bmax, g < zero()), mask_and(beta_hat_E <= P.bmin, g > zero()));
      o.beta_hat_E_dot = select(stop, zero(), -g);
      break;
    }
    default: {  // kAdaptModification, (34) with l_β of (42): pack() lets no other code through
      const L dd = beta_hat_E - P.beta_a;
      const L wd = P.Gw * dd;
      const L r = vsqrt(wd * wd);
      const L w2d = P.Gw * wd;
      const L ramp = ((P.gamma_beta * (r - P.delta_beta)) / P.eps3) * w2d;
      const L out = P.gamma_beta * w2d;
      const L l = select(r <= P.delta_beta, zero(), select(r <= P.delta_beta + P.eps3, ramp, out));
      o.beta_hat_E_dot = -(P.Gamma * (rho + l));
    }
  }
  return o;
}

// Friction and f̃ of (1) at q̇, ξ for a worst-case term, for the recorder (with u − τ_a:
// RealPlant::lumped_f_tilde). The same terms as plant_rhs()'s lhs, written out there again: with
// plant_rhs() calling this, GCC schedules the W = 16 loop differently (17 more instructions).
// tests/test_lanes_record.cpp holds this to the generic loop's f_tilde, plant_rhs() to its q.
inline V2 friction_and_f_tilde(const BatchSpec& s, const Params& P, V2 q_dot, V2 xi) noexcept {
  V2 lhs{zero(), zero()};
  if (s.friction) {
    const V2 sg = vmin(vmax({q_dot.a / P.vb, q_dot.b / P.vb}, v2(-1.0, -1.0)), v2(1.0, 1.0));
    lhs = lhs + V2{P.Fv.a * q_dot.a + P.Fc.a * sg.a, P.Fv.b * q_dot.b + P.Fc.b * sg.b};
  }
  if (s.constant) lhs = lhs + P.f_const;
  if (s.proportional) lhs = lhs + V2{P.f_coef.a * q_dot.a, P.f_coef.b * q_dot.b};
  if (s.worst_case) {  // f̃ = −ρ h_f ξ/‖ξ‖ (0 at ξ = 0)
    const L nx = norm(xi);
    lhs = lhs + select(nx > zero(), -(P.rho_h_f / nx) * xi, V2{zero(), zero()});
  }
  return lhs;
}

// ẋ of the rigid plant (1) with its effects (RealPlant::rhs), given sin q2, cos q2.
inline void plant_rhs(const BatchSpec& s, const Params& P, V2 q_dot, V2 u, V2 xi, L s2, L c2, V2& q_ddot) noexcept {
  V2 lhs{zero(), zero()};
  if (s.friction) {
    const V2 sg = vmin(vmax({q_dot.a / P.vb, q_dot.b / P.vb}, v2(-1.0, -1.0)), v2(1.0, 1.0));
    lhs = lhs + V2{P.Fv.a * q_dot.a + P.Fc.a * sg.a, P.Fv.b * q_dot.b + P.Fc.b * sg.b};
  }
  if (s.constant) lhs = lhs + P.f_const;
  if (s.proportional) lhs = lhs + V2{P.f_coef.a * q_dot.a, P.f_coef.b * q_dot.b};
  if (s.worst_case) {  // f̃ = −ρ h_f ξ/‖ξ‖ (0 at ξ = 0)
    const L nx = norm(xi);
    lhs = lhs + select(nx > zero(), -(P.rho_h_f / nx) * xi, V2{zero(), zero()});
  }
  const V2 tau = u - lhs;
  // (45): M(q), C(q, q̇) q̇
  const L m00 = P.p1 + 2.0 * P.p3 * c2, m01 = P.p2 + P.p3 * c2, m11 = P.p2;
  const L c00 = -(P.p3 * q_dot.b * s2), c01 = -(P.p3 * (q_dot.a + q_dot.b) * s2), c10 = P.p3 * q_dot.a * s2;
  const V2 r{tau.a - (c00 * q_dot.a + c01 * q_dot.b), tau.b - c10 * q_dot.a};
  // M⁻¹ r, the closed-form 2 × 2 inverse (as Eigen's)
  const L inv_det = L::set1(1.0) / (m00 * m11 - m01 * m01);
  q_ddot = {(m11 * inv_det) * r.a + (-(m01 * inv_det)) * r.b, (-(m01 * inv_det)) * r.a + (m00 * inv_det) * r.b};
}

// ξ(t) at a stage time from the true state and the held z_k (RealPlant::needs_xi): the
// compensator's (4), (5) in the order of evaluate(), so at the sample time it gives its bits.
inline V2 stage_xi(const Ref& d, const Params& P, V2 z, V2 q, V2 q_dot) noexcept {
  const V2 e = q - d.q_d, e_dot = q_dot - d.q_d_dot;
  return e_dot + (P.Cz * z + P.Dz * e);  // (4), (5)
}

// The torque-path mode (a) under the held input (TorquePathSolution): τ_a, τ̇_a at s = t − t0.
struct Mode {
  V2 tau_a0, tau_a_dot0, u;
  void at(L sigma, L omega_d, L omega2, double s, V2& tau_a, V2& tau_a_dot) const noexcept {
    const L S = L::set1(s);
    const L e = vexp(-(sigma * S));
    L sn, c;
    vsincos(omega_d * S, sn, c);
    const V2 y0 = tau_a0 - u;
    const L so = sn / omega_d;
    tau_a = u + e * (c * y0 + so * (tau_a_dot0 + sigma * y0));
    tau_a_dot = e * (c * tau_a_dot0 - so * (sigma * tau_a_dot0 + omega2 * y0));
  }
};

// Recording policies of the loop. NoRecorder compiles to nothing. SeriesRecorder (W = 1) keeps what
// run_sampled's recording keeps (SampleRecord) at the same instants; it only reads the loop's values.
struct NoRecorder {
  static constexpr bool on = false;
  static NoRecorder of(const BatchSpec&) noexcept { return {}; }
};
struct SeriesRecorder {
  static constexpr bool on = true;
  LaneSample* series;
  long n = 0;
  double beta_clamp = 0.0;  // what the clamp (36) removed at the last update
  static SeriesRecorder of(const BatchSpec& s) noexcept { return {s.series}; }
};
inline void put2(double* d, V2 v) noexcept {
  d[0] = lane(v.a, 0);
  d[1] = lane(v.b, 0);
}

template <class Recorder>
void run_batch_impl(const BatchSpec& s, const LaneParams& lp, double* scratch, LaneOutcome* out) noexcept {
  constexpr int W = L::W;
  static_assert(W == 1 || !Recorder::on, "the series is recorded at W = 1");
  [[maybe_unused]] Recorder rec = Recorder::of(s);
  const Params P(lp);
  const long N = s.samples;
  const double dt = s.dt;
  const int D = s.delay;
  V2 q = ld2(lp.q0), q_dot = ld2(lp.q0_dot), z{zero(), zero()};
  L bh = ld(lp.bhat0);
  const V2 q0 = q, q0_dot = q_dot;
  const L bh0 = bh;
  V2 z0 = z;
  // Sensors and actuator (effects.hpp)
  const V2 noise_std = ld2(lp.noise_std);
  const L count = ld(lp.count), filter_a = ld(lp.filter_a), dac_half = ld(lp.dac_half);
  const V2 dac_step = ld2(lp.dac_step);
  const L sigma = ld(lp.sigma), omega_d = ld(lp.omega_d), omega2 = ld(lp.omega2);
  // q_meas = q: the controller's sin q2, cos q2 serve the first RK4 stage; and with the exact
  // velocity its ξ is the first stage's ξ too.
  const bool exact_q = !s.noise && !s.quantised, exact_xi = exact_q && !s.filtered;
  V2 vf_v{zero(), zero()}, vf_q_prev{zero(), zero()};
  Mode mode{{zero(), zero()}, {zero(), zero()}, {zero(), zero()}};
  double mode_t0 = 0.0;
  // Indices (IndexAccumulator): raw sums, finished by the caller.
  V2 eM{zero(), zero()}, eF = eM, Lef = eM, Lu = eM, Ldu = eM, u_prev = eM;
  L xi_max = zero(), sum_e2 = zero();
  bool active[W];
  int n_active = W;
  for (int i = 0; i < W; ++i) active[i] = true;
  for (int i = 0; i < W; ++i) out[i] = LaneOutcome{};
  auto put = [&](int slot, V2 v) {
    v.a.store(scratch + (2 * slot) * W);
    v.b.store(scratch + (2 * slot + 1) * W);
  };
  auto get = [&](int slot) { return V2{L::load(scratch + (2 * slot) * W), L::load(scratch + (2 * slot + 1) * W)}; };
  // A lane that stops: its outcome now; its state is reset to the initial one, so that its
  // neighbours' registers never hold NaN or overflowing values on its account (no effect on them).
  auto stop_lanes = [&](L::M bad, double t, int status, const char* why, long steps) {
    bool any = false;
    for (int i = 0; i < W; ++i)
      if (active[i] && mask_lane(bad, i)) {
        active[i] = false;
        --n_active;
        any = true;
        out[i].status = status;
        out[i].t_end = t;
        out[i].reason = why;
        out[i].steps = steps;
      }
    if (!any) return;
    q = select(bad, q0, q);
    q_dot = select(bad, q0_dot, q_dot);
    z = select(bad, z0, z);
    bh = select(bad, bh0, bh);
    vf_v = select(bad, q0_dot, vf_v);
    mode.tau_a0 = select(bad, V2{zero(), zero()}, mode.tau_a0);
    mode.tau_a_dot0 = select(bad, V2{zero(), zero()}, mode.tau_a_dot0);
    mode.u = select(bad, V2{zero(), zero()}, mode.u);
  };
  const int subs = s.substeps;
  long steps = 0;
  double buf[2 * W], buf2[2 * W], buf3[2 * W];
  for (long k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) * dt;
    // out_of_bounds: non-finite, or |q|∞ > q_bound, |q̇|∞ > q_dot_bound
    {
      const L::M fin = mask_and(mask_and(finite(q.a), finite(q.b)), mask_and(finite(q_dot.a), finite(q_dot.b)));
      const L::M far = mask_or(vmax(vabs(q.a), vabs(q.b)) > L::set1(s.q_bound),
                               vmax(vabs(q_dot.a), vabs(q_dot.b)) > L::set1(s.q_dot_bound));
      stop_lanes(mask_or(mask_not(fin), far), t, 1, "state non-finite or beyond bounds", steps);
      if (n_active == 0) return;
    }
    // Sensors: noise, quantisation, velocity (run_sampled).
    V2 qm = q;
    if (s.noise) {
      s.noise_draws(s.ctx, k, buf);
      qm = {qm.a + noise_std.a * L::load(buf), qm.b + noise_std.b * L::load(buf + W)};
    }
    if (s.quantised) qm = {vround(qm.a / count) * count, vround(qm.b / count) * count};
    V2 vm = q_dot;
    if (s.filtered) {
      if (k == 0) {
        vf_v = q_dot;  // the filter starts from the known initial velocity
      } else {
        const L one_a = 1.0 - filter_a;
        vf_v = {filter_a * vf_v.a + (one_a * (qm.a - vf_q_prev.a)) / L::set1(dt),
                filter_a * vf_v.b + (one_a * (qm.b - vf_q_prev.b)) / L::set1(dt)};
      }
      vf_q_prev = qm;
      vm = vf_v;
    }
    const Ref d = reference(s, t);
    if (k == 0) {  // (17) from the first measurement
      qm.a.store(buf2); qm.b.store(buf2 + W);
      vm.a.store(buf3); vm.b.store(buf3 + W);
      s.initial_z(s.ctx, buf2, buf3, buf);
      z = {L::load(buf), L::load(buf + W)};
      z0 = z;
    }
    L s2, c2;
    vsincos(qm.b, s2, c2);  // exact sensors: shared with the first RK4 stage (q_meas = q)
    const Control o = evaluate(s, P, t, z, bh, qm, vm, d, s2, c2);
    stop_lanes(mask_not(mask_and(finite(o.tau.a), finite(o.tau.b))), t, 1, "controller output non-finite", steps);
    if (n_active == 0) return;
    // Actuator: saturation, DAC, saturation (ActuatorModel::apply)
    V2 act = vmin(vmax(o.tau, -P.tau_max), P.tau_max);
    if (s.dac) {
      const L lo = -dac_half, hi = dac_half - 1.0;
      act = {vclamp(vround(act.a / dac_step.a), lo, hi) * dac_step.a, vclamp(vround(act.b / dac_step.b), lo, hi) * dac_step.b};
      act = vmin(vmax(act, -P.tau_max), P.tau_max);
    }
    put(static_cast<int>(k % (D + 1)), act);
    const V2 u = SASMC_MUTANT(lanes_delay_dropped) ? act : k >= D ? get(static_cast<int>((k - D) % (D + 1))) : V2{zero(), zero()};
    if (s.mode) {  // TorquePathSolution::restart(t, u)
      V2 a, b;
      mode.at(sigma, omega_d, omega2, t - mode_t0, a, b);
      mode_t0 = t;
      mode.tau_a0 = a;
      mode.tau_a_dot0 = b;
      mode.u = u;
    }
    // Indices (6-2)
    const V2 e = q - d.q_d;
    const V2 ae = vabs(e);
    eM = vmax(eM, ae);
    xi_max = vmax(xi_max, o.xi_norm);
    if (k >= N - s.final_window) eF = vmax(eF, ae);
    if (k >= 1) {
      sum_e2 = sum_e2 + dot(e, e);
      if (k > N - s.final_window) Lef = Lef + ae;
      Lu = Lu + vabs(u);
      Ldu = Ldu + vabs(u - u_prev);
    }
    u_prev = u;
    if constexpr (Recorder::on) {  // run_sampled's SampleRecord at t_k
      LaneSample& r = rec.series[rec.n++];
      r.t = t;
      put2(r.q, q); put2(r.q_dot, q_dot); put2(r.q_d, d.q_d); put2(r.e, e); put2(r.xi, o.xi);
      put2(r.q_meas, qm); put2(r.q_dot_meas, vm); put2(r.u, u); put2(r.tau_cmd, o.tau);
      put2(r.xi_true, stage_xi(d, P, z, q, q_dot));  // (5) from the true state and z_k
      // f̃ relative to u: u − τ_a (the mode's output at t_k, else u), friction, f̃ at the controller's ξ
      V2 tau_a = u;
      if (s.mode) {
        V2 b;
        mode.at(sigma, omega_d, omega2, t - mode_t0, tau_a, b);
      }
      put2(r.f_tilde, (u - tau_a) + friction_and_f_tilde(s, P, q_dot, o.xi));
      r.beta_hat_E = lane(bh, 0);
      r.beta_hat_E_dot = lane(o.beta_hat_E_dot, 0);
      r.beta_clamp = rec.beta_clamp;
      put2(r.z, z);
    }
    if (k == N) break;
    // RK4 over [t, t + ΔT] with the held u (odeint's runge_kutta4 stages and times)
    const double t1 = t + dt, h = (t1 - t) / subs;
    // The torque into the link at a stage time: u, or the mode's output τ_a(t).
    auto torque = [&](double ts) {
      if (!s.mode) return u;
      V2 a, b;
      mode.at(sigma, omega_d, omega2, ts - mode_t0, a, b);
      return a;
    };
    for (int i = 0; i < subs; ++i) {
      const double ti = t + i * h;
      const L hL = L::set1(h), half = L::set1(0.5 * h);
      // ξ at a stage from the true state and the held z_k when a worst-case term asks for it (the
      // first stage of the first substep is the sample itself: with exact sensors the controller's
      // ξ, the same bits), else the held ξ_k.
      auto f = [&](V2 xv, V2 xi, V2 tau, L sn, L cs, V2& dq, V2& dv) {
        dq = xv;
        plant_rhs(s, P, xv, tau, xi, sn, cs, dv);
      };
      V2 k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
      L sn = s2, cs = c2;
      if (i > 0 || !exact_q) vsincos(q.b, sn, cs);
      const V2 xi1 = s.worst_case && (i > 0 || !exact_xi) ? stage_xi(reference(s, ti), P, z, q, q_dot) : o.xi;
      f(q_dot, xi1, torque(ti), sn, cs, k1q, k1v);
      // The two middle stages are at one time: one look-up of q_d, one τ_a.
      const Ref d_mid = s.worst_case ? reference(s, ti + 0.5 * h) : d;
      const V2 tau_mid = torque(ti + 0.5 * h);
      V2 xq = q + half * k1q, xv = q_dot + half * k1v;
      vsincos(xq.b, sn, cs);
      f(xv, s.worst_case ? stage_xi(d_mid, P, z, xq, xv) : o.xi, tau_mid, sn, cs, k2q, k2v);
      xq = q + half * k2q;
      xv = q_dot + half * k2v;
      vsincos(xq.b, sn, cs);
      f(xv, s.worst_case ? stage_xi(d_mid, P, z, xq, xv) : o.xi, tau_mid, sn, cs, k3q, k3v);
      xq = q + hL * k3q;
      xv = q_dot + hL * k3v;
      vsincos(xq.b, sn, cs);
      f(xv, s.worst_case ? stage_xi(reference(s, ti + 1.0 * h), P, z, xq, xv) : o.xi, torque(ti + 1.0 * h), sn, cs, k4q, k4v);
      const L h6 = L::set1(h / 6.0), h3 = L::set1(h / 3.0);
      q = q + h6 * k1q + h3 * k2q + h3 * k3q + h6 * k4q;
      q_dot = q_dot + h6 * k1v + h3 * k2v + h3 * k3v + h6 * k4v;
    }
    steps += subs;
    // advance_euler: forward Euler at ΔT, a projected estimate clamped to its box
    z = z + L::set1(dt) * o.z_dot;
    bh = bh + L::set1(dt) * o.beta_hat_E_dot;
    if (s.adaptation == kAdaptProjection && !SASMC_MUTANT(lanes_clamp_dropped)) {
      if constexpr (Recorder::on) rec.beta_clamp = lane(bh, 0);
      bh = vmin(vmax(bh, P.bmin), P.bmax);  // (36): the closed box
      if constexpr (Recorder::on) rec.beta_clamp = rec.beta_clamp - lane(bh, 0);  // what the clamp removed
    }
  }
  for (int i = 0; i < W; ++i) {
    if (!active[i]) continue;
    LaneOutcome& r = out[i];
    r.status = 0;
    r.t_end = static_cast<double>(N) * dt;
    r.steps = steps;
    r.L2_e = lane(sum_e2, i);
    r.eM[0] = lane(eM.a, i); r.eM[1] = lane(eM.b, i);
    r.eF[0] = lane(eF.a, i); r.eF[1] = lane(eF.b, i);
    r.Lef[0] = lane(Lef.a, i); r.Lef[1] = lane(Lef.b, i);
    r.Lu[0] = lane(Lu.a, i); r.Lu[1] = lane(Lu.b, i);
    r.Ldu[0] = lane(Ldu.a, i); r.Ldu[1] = lane(Ldu.b, i);
    r.beta_hat_E = lane(bh, i);
    r.xi_max = lane(xi_max, i);
  }
}

// The kernel's pieces alone (bench/): a chain of `reps` controller steps (5 sin/cos-free
// evaluate() after one sin/cos each, with q_d precomputed) or plant right-hand sides, each fed back
// into the next through q2 (a term 1e-300 times the output, which leaves q2's value as it is), as
// the loop chains them. Returns lane 0 of the sum of the outputs.
inline double bench_impl(const BatchSpec& s, const LaneParams& lp, long reps, int what) noexcept {
  const Params P(lp);
  V2 q = ld2(lp.q0), q_dot = ld2(lp.q0_dot), z{zero(), zero()};
  const L bh = ld(lp.bhat0);
  const Ref d = reference(s, 0.0);
  const V2 u{L::set1(10.0), L::set1(1.0)}, xi{L::set1(0.01), L::set1(-0.02)};
  L acc = zero();
  for (long r = 0; r < reps; ++r) {
    L s2, c2;
    vsincos(q.b, s2, c2);
    V2 out;
    if (what == 0) out = evaluate(s, P, 0.0, z, bh, q, q_dot, d, s2, c2).tau;
    else plant_rhs(s, P, q_dot, u, xi, s2, c2, out);
    acc = acc + out.a;
    q.b = q.b + 1e-300 * out.b;
  }
  return lane(acc, 0);
}

}  // namespace
}  // namespace sasmc::lanes
