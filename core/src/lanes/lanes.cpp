// Dispatch and packing of the lane kernels (sasmc/core/lanes.hpp).
#include "sasmc/core/lanes.hpp"

#include <sleef.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "batch.hpp"
#include "sasmc/core/random.hpp"

namespace sasmc::lanes {
namespace {

bool has_fma() noexcept { return __builtin_cpu_supports("fma"); }
bool has_avx2() noexcept { return __builtin_cpu_supports("avx2") && has_fma(); }
bool has_avx512() noexcept { return __builtin_cpu_supports("avx512f") && has_fma(); }

void desired_of(const void* traj, double t, double* out) {
  const Desired<2> d = (*static_cast<const PaperTrajectory*>(traj))(t);
  out[0] = d.q_d[0]; out[1] = d.q_d[1];
  out[2] = d.q_d_dot[0]; out[3] = d.q_d_dot[1];
  out[4] = d.q_d_ddot[0]; out[5] = d.q_d_ddot[1];
}

struct Context {
  int W = 1;
  Desired<2> d0;
  const Job* jobs[kMaxLanes] = {};
  std::vector<RandomStream> noise;  // lane i, joint a at 2 i + a
};

void noise_draws_of(const void* c, long k, double* out) {
  const auto& ctx = *static_cast<const Context*>(c);
  for (int i = 0; i < ctx.W; ++i)
    for (int a = 0; a < 2; ++a) out[a * ctx.W + i] = ctx.noise[static_cast<std::size_t>(2 * i + a)].normal(static_cast<std::uint64_t>(k));
}

// Controller::initial_state from the first measurement: z(0) of (17), or params.z0.
void initial_z_of(const void* c, const double* q_m, const double* v_m, double* z0) {
  const auto& ctx = *static_cast<const Context*>(c);
  for (int i = 0; i < ctx.W; ++i) {
    const auto& p = *ctx.jobs[i]->controller;
    const Vec<2> q(q_m[i], q_m[ctx.W + i]), v(v_m[i], v_m[ctx.W + i]);
    const Compensator<2, 2> comp{p.compensator};
    const Vec<2> z = p.z0 ? *p.z0 : comp.initial_state(q - ctx.d0.q_d, v - ctx.d0.q_d_dot);  // (17)
    z0[i] = z[0];
    z0[ctx.W + i] = z[1];
  }
}

Vec<2> vec2(const double* a) { return Vec<2>(a[0], a[1]); }

SampleRecord<2, 2, 1> sample_record(const LaneSample& l) {
  SampleRecord<2, 2, 1> r;
  r.t = l.t;
  r.q = vec2(l.q); r.q_dot = vec2(l.q_dot); r.q_d = vec2(l.q_d); r.e = vec2(l.e); r.xi = vec2(l.xi);
  r.q_meas = vec2(l.q_meas); r.q_dot_meas = vec2(l.q_dot_meas); r.u = vec2(l.u); r.tau_cmd = vec2(l.tau_cmd);
  r.xi_true = vec2(l.xi_true); r.f_tilde = vec2(l.f_tilde);
  r.beta_hat_E[0] = l.beta_hat_E;
  r.beta_hat_E_dot[0] = l.beta_hat_E_dot;
  r.beta_clamp[0] = l.beta_clamp;
  r.z = vec2(l.z);
  return r;
}

void set4(Row* r, int i, const Mat<2, 2>& m) {
  r[0][i] = m(0, 0); r[1][i] = m(0, 1); r[2][i] = m(1, 0); r[3][i] = m(1, 1);
}

}  // namespace

int widest_supported() noexcept { return has_avx512() ? 16 : has_avx2() ? 4 : 1; }

std::string cpu_features() {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += ", ";
    s += name;
  };
  add(__builtin_cpu_supports("avx512f"), "avx512f");
  add(__builtin_cpu_supports("avx2"), "avx2");
  add(has_fma(), "fma");
  return s.empty() ? "none of avx512f, avx2, fma" : s;
}

int resolve(int requested, const std::string& field) { return resolve(requested, field, widest_supported()); }

int resolve(int requested, const std::string& field, int widest) {
  if (requested == 0) return widest;
  if (requested != 1 && requested != 4 && requested != 8 && requested != 16)
    throw InputError(field, std::to_string(requested), "1, 4, 8 or 16 lanes (or auto: the widest this CPU runs)");
  if (requested > widest)
    throw InputError(field, std::to_string(requested),
                     std::string("at most ") + std::to_string(widest) + " lanes on this CPU (" +
                         (requested >= 8 ? std::to_string(requested) + " lanes need AVX-512F and FMA" : "4 lanes need AVX2 and FMA") +
                         "; it has " + cpu_features() + ")");
  return requested;
}

std::string math_path() {
  const std::string sleef = "SLEEF " + std::to_string(SLEEF_VERSION_MAJOR) + "." + std::to_string(SLEEF_VERSION_MINOR) + "." +
                            std::to_string(SLEEF_VERSION_PATCHLEVEL);
  return sleef + (has_fma() ? " finz u10 with FMA" : " portable purec u10 (no FMA)") + ", -ffp-contract=off";
}

std::string isa_of(int W) { return W == 16 ? "avx512f+fma, two batches of 8 interleaved" : W == 8 ? "avx512f+fma" : W == 4 ? "avx2+fma" : has_fma() ? "scalar+fma" : "scalar, no fma"; }

// The allow-list: every enum value of the parts a run is made of is named here, either as what the
// kernel implements or with the reason it does not; a value outside the enum (a kind added later
// and not yet listed, or a corrupted one) is refused with its number. The switches have no
// default, so adding an enumerator without listing it here does not compile (-Wswitch -Werror).
namespace {

std::string unknown(const char* what, int value) {
  return std::string("an unknown ") + what + " (enum value " + std::to_string(value) + ", not on the lanes' allow-list)";
}

// The laws and their kernel codes (batch.hpp); -1 for a value outside the enum.
int robust_code(RobustKind k) noexcept {
  switch (k) {
    case RobustKind::none: return kRobustNone;
    case RobustKind::ideal: return kRobustIdeal;            // (11)
    case RobustKind::smoothing1: return kRobustSmoothing1;  // (18)
    case RobustKind::smoothing2: return kRobustSmoothing2;  // (22)
  }
  return -1;
}
int adaptation_code(AdaptationKind k) noexcept {
  switch (k) {
    case AdaptationKind::none: return kAdaptNone;
    case AdaptationKind::gradient: return kAdaptGradient;                   // (27)
    case AdaptationKind::projection: return kAdaptProjection;               // (36)
    case AdaptationKind::continuous_modification: return kAdaptModification;  // (34) with (42)
  }
  return -1;
}

std::string law_unsupported(const ControllerParams<Scara2>& c) {
  if (robust_code(c.robust.kind) < 0) return unknown("robust term kind", static_cast<int>(c.robust.kind));
  if (adaptation_code(c.adaptation.kind) < 0) return unknown("adaptation kind", static_cast<int>(c.adaptation.kind));
  return {};
}

std::string why_not(LoopMode m) {
  switch (m) {
    case LoopMode::sampled: return {};
    case LoopMode::continuous: return "the continuous-time loop";
  }
  return unknown("loop mode", static_cast<int>(m));
}
std::string why_not(StepperKind k) {
  switch (k) {
    case StepperKind::rk4: return {};
    case StepperKind::rkck54:
    case StepperKind::dopri5:
    case StepperKind::rkf78: return std::string("the adaptive stepper ") + to_string(k);
  }
  return unknown("stepper", static_cast<int>(k));
}
std::string why_not(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::constant:
    case DisturbanceKind::proportional:
    case DisturbanceKind::worst_case: return {};
    case DisturbanceKind::sinusoids:
    case DisturbanceKind::random: return "a sinusoidal or random disturbance";
  }
  return unknown("disturbance kind", static_cast<int>(k));
}
std::string why_not(VelocitySource v) {
  switch (v) {
    case VelocitySource::exact:
    case VelocitySource::filtered_difference: return {};
  }
  return unknown("velocity source", static_cast<int>(v));
}

std::string loop_unsupported(const SimOptions& o) {
  if (std::string why = why_not(o.mode); !why.empty()) return why;
  if (std::string why = why_not(o.integrator.stepper); !why.empty()) return why;
  if (o.state_jitter > 0.0) return "the sensitivity probe (state_jitter)";
  return {};
}

// Friction, the sensor's noise and quantisation, saturation and the DAC are numbers the kernel
// takes for every run (zero: off).
std::string effects_unsupported(const PlantEffects<2>& fx) {
  if (fx.elasticity.enabled) return "joint elasticity";
  if (fx.flexible_mode.enabled && !TorquePathSolution<2>::applicable(fx.flexible_mode)) return "an overdamped torque-path mode";
  if (fx.payload_step) return "a payload step";
  for (const auto& d : fx.disturbances)
    if (std::string why = why_not(d.kind); !why.empty()) return why;
  return why_not(fx.sensor.velocity);
}

}  // namespace

// The model is Scara2 (45) by the signature: the kernel's regressor and M, C are its closed forms.
std::string unsupported(const Plant<Scara2>& plant, const ControllerParams<Scara2>& c, const SimOptions& o) {
  if (mutation::generic_active())
    return std::string("the mutation build's active mutant ") + mutation::active_name() + " (in the generic loop)";
  if (std::string why = loop_unsupported(o); !why.empty()) return why;
  if (std::string why = effects_unsupported(plant.effects); !why.empty()) return why;
  return law_unsupported(c);
}

BatchKey batch_key(const Plant<Scara2>& plant, const ControllerParams<Scara2>& c, const SimOptions& o) {
  BatchKey k;
  k.robust = static_cast<int>(c.robust.kind);
  k.adaptation = static_cast<int>(c.adaptation.kind);
  k.friction = plant.effects.friction.enabled();
  for (const auto& d : plant.effects.disturbances) {
    k.constant = k.constant || d.kind == DisturbanceKind::constant;
    k.proportional = k.proportional || d.kind == DisturbanceKind::proportional;
    k.worst_case = k.worst_case || d.kind == DisturbanceKind::worst_case;
  }
  const auto& fx = plant.effects;
  k.noise = (fx.sensor.noise_std.array() > 0.0).any();
  k.quantised = fx.sensor.quantised();
  k.filtered = fx.sensor.velocity != VelocitySource::exact;
  k.dac = fx.actuator.dac_bits > 0;
  k.mode = fx.flexible_mode.enabled;
  k.dt = o.dt;
  k.T_f = o.T_f;
  k.q_bound = o.q_bound;
  k.q_dot_bound = o.q_dot_bound;
  k.delay = o.delay;
  k.substeps = o.integrator.substeps;
  return k;
}

void validate(const Job& j, const SimOptions& o) {
  j.controller->validate();  // Controller's constructor
  o.validate();              // simulate()
  if (!j.q0.allFinite() || !j.q0_dot.allFinite())
    throw InputError("initial state (q, q_dot)", format_value(j.q0) + ", " + format_value(j.q0_dot), "finite values");
  j.plant->effects.validate();  // RealPlant's constructor
}

namespace {

// The batch's uniform data, the lanes' parameters and the callbacks' context, from the jobs.
void pack(int W, const PaperTrajectory& traj, const SimOptions& o, std::span<const Job> jobs, BatchSpec& s, LaneParams& p,
          Context& ctx) {
  if (W != 1 && W != 4 && W != 8 && W != 16) throw InputError("lanes", std::to_string(W), "1, 4, 8 or 16");
  if (jobs.empty() || static_cast<int>(jobs.size()) > W)
    throw InputError("lane batch", std::to_string(jobs.size()) + " jobs", "1 to " + std::to_string(W) + " jobs");
  if (o.record && W != 1) throw InputError("lanes", std::to_string(W), "1 lane for a recorded run (the series is kept at W = 1)");
  const BatchKey key = batch_key(*jobs[0].plant, *jobs[0].controller, o);
  // The laws through the allow-list: a kind the kernel does not implement never runs as another.
  if (const std::string why = law_unsupported(*jobs[0].controller); !why.empty())
    throw InputError("lane batch", why, "a law the lane kernel implements (lanes::unsupported())");
  s = BatchSpec{};
  s.W = W;
  s.robust = robust_code(jobs[0].controller->robust.kind);
  s.adaptation = adaptation_code(jobs[0].controller->adaptation.kind);
  s.friction = key.friction;
  s.constant = key.constant;
  s.proportional = key.proportional;
  s.worst_case = key.worst_case;
  s.noise = key.noise;
  s.quantised = key.quantised;
  s.filtered = key.filtered;
  s.dac = key.dac;
  s.mode = key.mode;
  s.samples = o.samples();
  s.dt = o.dt;
  s.delay = o.delay;
  s.substeps = o.integrator.substeps;
  s.window_s = std::min(3.0, o.T_f);  // 6-2: the last 3 s (IndexAccumulator)
  s.final_window = std::lround(s.window_s / o.dt);
  s.q_bound = o.q_bound;
  s.q_dot_bound = o.q_dot_bound;
  s.desired = &desired_of;
  s.traj = &traj;

  p = LaneParams{};
  const Desired<2> d0 = traj(0.0);
  for (int i = 0; i < W; ++i) {
    // Lanes beyond the jobs repeat the first job; their results are dropped.
    const Job& j = jobs[static_cast<std::size_t>(i < static_cast<int>(jobs.size()) ? i : 0)];
    if (!(batch_key(*j.plant, *j.controller, o) == key))
      throw InputError("lane batch", "jobs of different laws, plant terms or grids", "one batch key per batch");
    const auto& c = *j.controller;
    const auto& fx = j.plant->effects;
    set4(p.Az, i, c.compensator.A_z);
    set4(p.Bz, i, c.compensator.B_z);
    set4(p.Cz, i, c.compensator.C_z);
    set4(p.Dz, i, c.compensator.D_z);
    set4(p.Kxi, i, c.K_xi);
    set4(p.Kts, i, c.robust.K_tau_s);
    for (int r = 0; r < 3; ++r) p.beta_R[r][i] = c.beta_nominal[r];
    p.h_f[i] = c.robust.h_f;
    p.beta_max[i] = c.robust.beta_max;
    p.eps[i] = c.robust.epsilon;
    p.alpha1[i] = c.robust.alpha1;
    p.phi0[i] = c.robust.phi.phi0;
    p.lambda_phi[i] = c.robust.phi.lambda_phi;
    p.eps1[i] = c.robust.epsilon1;
    p.eps2[i] = c.robust.epsilon2;
    p.Gamma[i] = c.adaptation.Gamma(0, 0);
    p.bmin[i] = c.adaptation.beta_min[0];
    p.bmax[i] = c.adaptation.beta_max[0];
    p.Gw[i] = c.adaptation.Gamma_w(0, 0);
    p.beta_a[i] = c.adaptation.beta_a[0];
    p.delta_beta[i] = c.adaptation.delta_beta;
    p.gamma_beta[i] = c.adaptation.gamma_beta;
    p.eps3[i] = c.adaptation.epsilon3;
    const Scara2& m = j.plant->model;
    p.p1[i] = m.p1();
    p.p2[i] = m.p2();
    p.p3[i] = m.p3();
    for (int a = 0; a < 2; ++a) {
      p.Fv[a][i] = fx.friction.F_v[a];
      p.Fc[a][i] = fx.friction.F_c[a];
      p.tau_max[a][i] = fx.actuator.tau_max[a];
      p.q0[a][i] = j.q0[a];
      p.q0_dot[a][i] = j.q0_dot[a];
    }
    p.vb[i] = fx.friction.velocity_band;
    // f̃ terms of one kind are summed (RealPlant sums them term by term).
    for (const auto& d : fx.disturbances) {
      if (d.kind == DisturbanceKind::constant)
        for (int a = 0; a < 2; ++a) p.f_const[a][i] += d.value[a];
      if (d.kind == DisturbanceKind::proportional)
        for (int a = 0; a < 2; ++a) p.f_coef[a][i] += d.coefficient[a];
      if (d.kind == DisturbanceKind::worst_case) p.rho_h_f[i] += d.rho * c.robust.h_f;  // DisturbanceTerm::realise
    }
    // Sensors, DAC, mode (a) (effects.hpp)
    for (int a = 0; a < 2; ++a) {
      p.noise_std[a][i] = fx.sensor.noise_std[a];
      if (fx.actuator.dac_bits > 0) p.dac_step[a][i] = 2.0 * fx.actuator.dac_full_scale[a] / std::ldexp(1.0, fx.actuator.dac_bits);
    }
    p.count[i] = fx.sensor.quantised() ? fx.sensor.count() : 1.0;
    p.filter_a[i] = VelocityFilter<2>(fx.sensor.velocity_cutoff_hz, o.dt).a;
    p.dac_half[i] = fx.actuator.dac_bits > 0 ? std::ldexp(1.0, fx.actuator.dac_bits) / 2 : 1.0;
    const TorquePathSolution<2> mode(fx.flexible_mode);
    p.sigma[i] = mode.sigma;
    p.omega_d[i] = mode.omega_d;
    p.omega2[i] = mode.omega2;
    p.bhat0[i] = c.beta_hat_E0()[0];
  }
  // The generic loop's noise streams and (17), per lane, for the kernel's callbacks.
  ctx.W = W;
  ctx.d0 = d0;
  for (int i = 0; i < W; ++i) {
    const Job& j = jobs[static_cast<std::size_t>(i < static_cast<int>(jobs.size()) ? i : 0)];
    ctx.jobs[i] = &j;
    for (int a = 0; a < 2; ++a)
      ctx.noise.emplace_back(j.plant->effects.seed, j.plant->effects.sample, "sensor/noise/joint" + std::to_string(a));
  }
  s.noise_draws = &noise_draws_of;
  s.initial_z = &initial_z_of;
  s.ctx = &ctx;
}

}  // namespace

std::vector<RunResult<2, 2, 1>> run(int W, const PaperTrajectory& traj, const SimOptions& o, std::span<const Job> jobs) {
  BatchSpec s;
  LaneParams p;
  Context ctx;
  pack(W, traj, o, jobs, s, p, ctx);
  std::vector<double> scratch(static_cast<std::size_t>(2 * (o.delay + 1) * W), 0.0);
  LaneOutcome out[kMaxLanes];
  std::vector<LaneSample> series;
  if (o.record) {  // W = 1 (pack): the same kernel with the series recorder
    LaneSample unset{};
    unset.t = std::numeric_limits<double>::quiet_NaN();
    series.assign(static_cast<std::size_t>(s.samples + 1), unset);
    s.series = series.data();
    if (has_fma()) run_batch_w1_recorded(s, p, scratch.data(), out);
    else run_batch_w1_nofma_recorded(s, p, scratch.data(), out);
  } else if (W == 16) run_batch_w16(s, p, scratch.data(), out);
  else if (W == 8) run_batch_w8(s, p, scratch.data(), out);
  else if (W == 4) run_batch_w4(s, p, scratch.data(), out);
  else if (has_fma()) run_batch_w1(s, p, scratch.data(), out);
  else run_batch_w1_nofma(s, p, scratch.data(), out);

  std::vector<RunResult<2, 2, 1>> res(jobs.size());
  const long N = s.samples;
  const double T_f = static_cast<double>(N) * o.dt;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const LaneOutcome& r = out[i];
    auto& rr = res[i];
    rr.status = static_cast<RunStatus>(r.status);
    rr.t_end = r.t_end;
    rr.reason = r.reason;
    rr.integrator_steps = r.steps;
    if (o.record) {  // the samples before a stop (the rest keep t = NaN)
      rr.series.reserve(series.size());
      for (const LaneSample& l : series) {
        if (std::isnan(l.t)) break;
        rr.series.push_back(sample_record(l));
      }
    }
    if (r.status != 0) {
      rr.indices = Indices<2, 1>::nan();
      continue;
    }
    // IndexAccumulator::finish
    auto& x = rr.indices;
    x.L2_e = std::sqrt(r.L2_e * o.dt / T_f);
    for (int a = 0; a < 2; ++a) {
      x.eM[a] = r.eM[a];
      x.eF[a] = r.eF[a];
      x.Lef[a] = r.Lef[a] * (o.dt / s.window_s);
      x.Lu[a] = r.Lu[a] * (o.dt / T_f);
      x.Ldu[a] = r.Ldu[a] / static_cast<double>(N);
    }
    x.beta_hat_E_final[0] = r.beta_hat_E;
    x.xi_max = r.xi_max;
  }
  return res;
}

double bench_kernel(int W, const PaperTrajectory& traj, const SimOptions& o, std::span<const Job> jobs, long reps, KernelPart part) {
  BatchSpec s;
  LaneParams p;
  Context ctx;
  pack(W, traj, o, jobs, s, p, ctx);
  const int what = part == KernelPart::controller_step ? 0 : 1;
  if (W == 16) return bench_kernel_w16(s, p, reps, what);
  if (W == 8) return bench_kernel_w8(s, p, reps, what);
  if (W == 4) return bench_kernel_w4(s, p, reps, what);
  return has_fma() ? bench_kernel_w1(s, p, reps, what) : bench_kernel_w1_nofma(s, p, reps, what);
}

}  // namespace sasmc::lanes
