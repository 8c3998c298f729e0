// The interface between the lane dispatcher (lanes.cpp) and the kernels compiled once per width
// (lanes_w*.cpp). Plain data only: the kernels' translation units are compiled for other ISAs
// (-mavx512f, -mavx2), so they include nothing whose inline functions the rest of the program
// could pick up from them.
#pragma once

#include <array>

namespace sasmc::lanes {

inline constexpr int kMaxLanes = 16;
using Row = std::array<double, kMaxLanes>;  // one parameter, one entry per lane

// The laws a kernel implements, as BatchSpec carries them. lanes.cpp maps RobustKind and
// AdaptationKind onto these through its allow-list (unsupported()), never by a cast, so a kind the
// kernel does not know cannot reach it as another.
inline constexpr int kRobustNone = 0, kRobustIdeal = 1, kRobustSmoothing1 = 2, kRobustSmoothing2 = 3;  // -, (11), (18), (22)
inline constexpr int kAdaptNone = 0, kAdaptGradient = 1, kAdaptProjection = 2, kAdaptModification = 3;  // -, (27), (36), (42)

// One sample of a recorded W = 1 run: SampleRecord<2, 2, 1> (closed_loop.hpp) as plain doubles, the
// same fields at the same instant t_k with the same meaning.
struct LaneSample {
  double t;
  double q[2], q_dot[2], q_d[2], e[2], xi[2];  // true link state and error; the controller's ξ
  double q_meas[2], q_dot_meas[2];             // what the controller saw
  double u[2];                                 // torque applied on [t_k, t_{k+1})
  double tau_cmd[2];                           // torque computed from the sample at t_k
  double xi_true[2];                           // ξ from the true state and z_k (5)
  double f_tilde[2];                           // f̃ of (1) relative to u at t_k (RealPlant::lumped_f_tilde)
  double beta_hat_E, beta_hat_E_dot;           // β̂_E(t_k) and the rate applied from t_k
  double beta_clamp;                           // what the clamp (36) removed at the update ending at t_k
  double z[2];
};

// Uniform over a batch: the laws, which plant terms exist, the loop's grid.
struct BatchSpec {
  int W = 1;
  int robust = kRobustNone;      // kRobust*
  int adaptation = kAdaptNone;   // kAdapt*
  bool friction = false, constant = false, proportional = false, worst_case = false;
  bool noise = false, quantised = false, filtered = false, dac = false, mode = false;  // sensors, DAC, (a)
  long samples = 0;     // N = T_f / ΔT
  double dt = 1e-3;
  int delay = 1;
  int substeps = 1;
  long final_window = 0;  // W of the indices (3 s / ΔT)
  double window_s = 3.0;
  double q_bound = 1e3, q_dot_bound = 1e4;
  // q_d, q̇_d, q̈_d at time t (the run's trajectory, its shared table first): 6 doubles.
  void (*desired)(const void* traj, double t, double* out) = nullptr;
  const void* traj = nullptr;
  // Sensor noise of sample k: out[j W + i] = the normal draw of lane i, joint j (the generic loop's
  // streams "sensor/noise/joint<j>"), computed outside the kernels.
  void (*noise_draws)(const void* ctx, long k, double* out) = nullptr;
  // z(0) of every lane from its first measurement (Controller::initial_state, (17)):
  // q_m[j W + i], v_m[j W + i] -> z0[j W + i].
  void (*initial_z)(const void* ctx, const double* q_m, const double* v_m, double* z0) = nullptr;
  const void* ctx = nullptr;
  // The recorded kernels' output: room for samples + 1 samples, their t set to NaN beforehand
  // (a run that stops early leaves the rest NaN). Unused by the unrecorded kernels.
  LaneSample* series = nullptr;
};

// Per lane (row-major 2×2 matrices as four rows).
struct LaneParams {
  Row Az[4], Bz[4], Cz[4], Dz[4];          // compensator (4)
  Row Kxi[4];                              // K_ξ
  Row beta_R[3];                           // p_a1, p_a2, p_a3 of β̂ (known, β_R)
  Row h_f, beta_max, eps, alpha1, phi0, lambda_phi, Kts[4], eps1, eps2;  // robust term (11), (18), (22)
  Row Gamma, bmin, bmax, Gw, beta_a, delta_beta, gamma_beta, eps3;      // adaptation (27), (34), (36), (42)
  Row p1, p2, p3;                          // the true plant's p_1, p_2, p_3 (45)
  Row Fv[2], Fc[2], vb;                    // friction
  Row f_const[2], f_coef[2], rho_h_f;      // f̃: constant, proportional, worst case
  Row tau_max[2];                          // actuator saturation
  Row q0[2], q0_dot[2], bhat0;             // initial state, β̂_E(0)
  Row noise_std[2], count, filter_a;       // sensor: noise σ, quantum 2π/counts, exp(−2π f_c ΔT)
  Row dac_step[2], dac_half;               // DAC: 2 FS / 2^bits, 2^{bits−1}
  Row sigma, omega_d, omega2;              // torque-path mode (a): ζ_f ω_f, ω_f sqrt(1 − ζ_f²), ω_f²
};

// What a lane's run ended with (RunStatus as int: 0 ok, 1 diverged, 2 step budget).
struct LaneOutcome {
  int status = 0;
  double t_end = 0.0;
  const char* reason = "";
  double L2_e = 0, eM[2] = {}, eF[2] = {}, Lef[2] = {}, Lu[2] = {}, Ldu[2] = {}, beta_hat_E = 0, xi_max = 0;
  long steps = 0;
};

// One kernel per width; `scratch` holds 2 (delay + 1) W doubles (the torques in flight).
void run_batch_w16(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
void run_batch_w8(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
void run_batch_w4(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
void run_batch_w1(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
void run_batch_w1_nofma(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
// The same W = 1 kernels, recording every sample into s.series: the same arithmetic as the
// unrecorded ones (the recording is a compile-time policy of the loop that only reads), so the same
// bits. A run that stops early records the samples before the stop, as the generic loop's series.
void run_batch_w1_recorded(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;
void run_batch_w1_nofma_recorded(const BatchSpec& s, const LaneParams& p, double* scratch, LaneOutcome* out) noexcept;

// Microbenchmarks (lanes::bench_kernel): `reps` controller steps (what = 0) or plant right-hand
// sides (1) in a chain on the batch's initial state; returns a value that depends on every one.
double bench_kernel_w16(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept;
double bench_kernel_w8(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept;
double bench_kernel_w4(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept;
double bench_kernel_w1(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept;
double bench_kernel_w1_nofma(const BatchSpec& s, const LaneParams& p, long reps, int what) noexcept;

}  // namespace sasmc::lanes
