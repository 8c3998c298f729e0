// Plant effects, sensors and actuators beyond the paper's ideal simulation (section 6-5: friction,
// measurement noise, quantization, flexible modes). Each is off by default; all in SI units.
//
// Sign conventions follow eq. (1): M q̈ + C q̇ + G + F_f + f̃ = τ, so friction F_f and the
// disturbance f̃ are on the left and oppose τ when positive.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <numbers>
#include <string>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/random.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

// F_f = F_v q̇ + F_c sign_b(q̇) per joint (1). The Coulomb sign is regularised: sign_b(v) =
// clamp(v / v_b, −1, 1) with the stated velocity band v_b, a Lipschitz right-hand side that fixed-
// and variable-step integrators handle; stick–slip is approximated by the steep viscous band.
template <int N>
struct Friction {
  Vec<N> F_v = Vec<N>::Zero();  // [N·m·s/rad]
  Vec<N> F_c = Vec<N>::Zero();  // [N·m]
  double velocity_band = 0.01;  // v_b [rad/s]

  bool enabled() const noexcept { return (F_v.array() != 0.0).any() || (F_c.array() != 0.0).any(); }
  Vec<N> operator()(const Vec<N>& q_dot) const noexcept {
    const Vec<N> s = (q_dot / velocity_band).cwiseMax(-1.0).cwiseMin(1.0);
    return F_v.cwiseProduct(q_dot) + F_c.cwiseProduct(s);
  }
  void validate(const std::string& where) const {
    for (int i = 0; i < N; ++i) {
      require_nonnegative(where + ".F_v[" + std::to_string(i) + "]", F_v[i]);
      require_nonnegative(where + ".F_c[" + std::to_string(i) + "]", F_c[i]);
    }
    require_positive(where + ".velocity_band", velocity_band);
  }
};

enum class DisturbanceKind { constant, sinusoids, random, proportional, worst_case };

template <int N>
struct Sinusoid {
  Vec<N> amplitude = Vec<N>::Zero();  // [N·m]
  double frequency_hz = 0.0;
  double phase = 0.0;                 // [rad]
};

// One term of f̃(q, q̇, t); a plant sums any number of them.
template <int N>
struct Disturbance {
  DisturbanceKind kind = DisturbanceKind::constant;
  Vec<N> value = Vec<N>::Zero();            // constant [N·m]
  std::vector<Sinusoid<N>> sinusoids;       // sum of sinusoids
  Vec<N> rms = Vec<N>::Zero();              // random: RMS per joint [N·m]
  double band_lo_hz = 0.1, band_hi_hz = 10.0;
  int components = 32;                      // random: sinusoids per joint
  Vec<N> coefficient = Vec<N>::Zero();      // proportional: f̃ = coefficient ⊙ q̇ [N·m·s/rad]
  double rho = 0.0;                         // worst case: ‖f̃‖ = ρ h_f, opposing the controller

  void validate(const std::string& where) const {
    switch (kind) {
      case DisturbanceKind::constant:
        if (!value.allFinite()) throw InputError(where + ".value", format_value(value), "finite values [N·m]");
        break;
      case DisturbanceKind::sinusoids:
        if (sinusoids.empty()) throw InputError(where + ".sinusoids", "[]", "at least one sinusoid");
        for (std::size_t j = 0; j < sinusoids.size(); ++j) {
          const std::string w = where + ".sinusoids[" + std::to_string(j) + "]";
          if (!sinusoids[j].amplitude.allFinite())
            throw InputError(w + ".amplitude", format_value(sinusoids[j].amplitude), "finite values [N·m]");
          require_nonnegative(w + ".frequency_hz", sinusoids[j].frequency_hz);
          require_finite(w + ".phase", sinusoids[j].phase);
        }
        break;
      case DisturbanceKind::random:
        for (int i = 0; i < N; ++i) require_nonnegative(where + ".rms[" + std::to_string(i) + "]", rms[i]);
        require_positive(where + ".band_lo_hz", band_lo_hz);
        require_positive(where + ".band_hi_hz", band_hi_hz);
        if (!(band_hi_hz >= band_lo_hz))
          throw InputError(where + ".band_hi_hz", format_value(band_hi_hz), "a value >= band_lo_hz = " + format_value(band_lo_hz));
        if (components < 1 || components > 4096)
          throw InputError(where + ".components", std::to_string(components), "an integer in [1, 4096]");
        break;
      case DisturbanceKind::proportional:
        if (!coefficient.allFinite()) throw InputError(where + ".coefficient", format_value(coefficient), "finite values");
        break;
      case DisturbanceKind::worst_case: require_nonnegative(where + ".rho", rho); break;
    }
  }
};

// A realised disturbance term: the random kind's frequencies and phases are drawn once, from
// (seed, sample, "disturbance/<index>/joint<i>"), so evaluation is a pure function of (q̇, ξ, t).
template <int N>
struct DisturbanceTerm {
  DisturbanceKind kind = DisturbanceKind::constant;
  Vec<N> value = Vec<N>::Zero();
  Vec<N> coefficient = Vec<N>::Zero();
  double rho_h_f = 0.0;
  // Sinusoids: one list for all joints (amplitude per joint); random: per joint.
  std::vector<Sinusoid<N>> waves;

  static DisturbanceTerm realise(const Disturbance<N>& d, double h_f, std::uint64_t seed, std::uint64_t sample,
                                 int index) {
    DisturbanceTerm t;
    t.kind = d.kind;
    t.value = d.value;
    t.coefficient = d.coefficient;
    t.rho_h_f = d.rho * h_f;
    if (d.kind == DisturbanceKind::sinusoids) t.waves = d.sinusoids;
    if (d.kind == DisturbanceKind::random) {
      // Sum of `components` sinusoids of equal amplitude A per joint: RMS = A sqrt(J/2).
      for (int i = 0; i < N; ++i) {
        const RandomStream rs(seed, sample, "disturbance/" + std::to_string(index) + "/joint" + std::to_string(i));
        const double A = d.rms[i] * std::sqrt(2.0 / d.components);
        for (int j = 0; j < d.components; ++j) {
          Sinusoid<N> w;
          w.amplitude[i] = A;
          w.frequency_hz = d.band_lo_hz + (d.band_hi_hz - d.band_lo_hz) * rs.uniform(2 * static_cast<std::uint64_t>(j));
          w.phase = 2.0 * std::numbers::pi * rs.uniform(2 * static_cast<std::uint64_t>(j) + 1);
          t.waves.push_back(w);
        }
      }
    }
    return t;
  }

  // f̃ contribution; xi is the controller's ξ (worst case pushes it outward: f̃ = −ρ h_f ξ/‖ξ‖).
  Vec<N> operator()(double t, const Vec<N>& q_dot, const Vec<N>& xi) const noexcept {
    switch (kind) {
      case DisturbanceKind::constant: return value;
      case DisturbanceKind::proportional: return coefficient.cwiseProduct(q_dot);
      case DisturbanceKind::worst_case: {
        const double nx = xi.norm();
        return nx > 0.0 ? Vec<N>(-(rho_h_f / nx) * xi) : Vec<N>::Zero();
      }
      case DisturbanceKind::sinusoids:
      case DisturbanceKind::random: {
        Vec<N> f = Vec<N>::Zero();
        for (const auto& w : waves) f += w.amplitude * std::sin(2.0 * std::numbers::pi * w.frequency_hz * t + w.phase);
        return f;
      }
    }
    return Vec<N>::Zero();
  }
};

// (a) A lightly damped second-order mode on each joint's torque path:
//     τ̈_a + 2 ζ_f ω_f τ̇_a + ω_f² τ_a = ω_f² u (unit DC gain).
struct FlexibleMode {
  bool enabled = false;
  double omega_f = 2.0 * std::numbers::pi * 100.0;  // [rad/s]
  double zeta_f = 0.05;
  void validate(const std::string& where) const {
    if (!enabled) return;
    require_positive(where + ".omega_f", omega_f);
    require_nonnegative(where + ".zeta_f", zeta_f);
  }
};

// The exact solution of the mode (a) under a held input u (zero-order hold, 0 <= ζ_f < 1): with
// y = τ_a − u, σ = ζ_f ω_f, ω_d = ω_f sqrt(1 − ζ_f²), s = t − t0,
//   y(s) = e^{−σ s} [y0 cos ω_d s + (ẏ0 + σ y0)/ω_d sin ω_d s],
//   ẏ(s) = e^{−σ s} [ẏ0 cos ω_d s − (σ ẏ0 + ω_f² y0)/ω_d sin ω_d s].
// The sampled loop uses it when the mode is the only flexible effect: the plant ODE then carries
// only [q, q̇] and its integrator need not resolve the mode's own states.
template <int N>
struct TorquePathSolution {
  double sigma = 0.0, omega_d = 1.0, omega2 = 1.0;
  double t0 = 0.0;
  Vec<N> tau_a0 = Vec<N>::Zero(), tau_a_dot0 = Vec<N>::Zero(), u = Vec<N>::Zero();

  explicit TorquePathSolution(const FlexibleMode& m)
      : sigma(m.zeta_f * m.omega_f), omega_d(m.omega_f * std::sqrt(1.0 - m.zeta_f * m.zeta_f)), omega2(m.omega_f * m.omega_f) {}
  static bool applicable(const FlexibleMode& m) noexcept { return m.enabled && m.zeta_f < 1.0; }

  // τ_a(t) and τ̇_a(t) for t >= t0 under the held input u.
  void at(double t, Vec<N>& tau_a, Vec<N>& tau_a_dot) const noexcept {
    const double s = t - t0, e = std::exp(-sigma * s), c = std::cos(omega_d * s), sn = std::sin(omega_d * s);
    const Vec<N> y0 = tau_a0 - u;
    tau_a = u + e * (c * y0 + (sn / omega_d) * (tau_a_dot0 + sigma * y0));
    tau_a_dot = e * (c * tau_a_dot0 - (sn / omega_d) * (sigma * tau_a_dot0 + omega2 * y0));
  }
  Vec<N> tau_a(double t) const noexcept {
    Vec<N> a, b;
    at(t, a, b);
    return a;
  }
  // Move the reference time to t1 (the state is continuous there) and hold a new input.
  void restart(double t1, const Vec<N>& u_new) noexcept {
    Vec<N> a, b;
    at(t1, a, b);
    t0 = t1;
    tau_a0 = a;
    tau_a_dot0 = b;
    u = u_new;
  }
};

// (b) Joint elasticity, a two-mass model per joint: J_m θ̈ = τ_a − K (θ − q) − D (θ̇ − q̇), the link
//     sees K (θ − q) + D (θ̇ − q̇) as its torque; the sensor is on the motor side (θ).
template <int N>
struct JointElasticity {
  bool enabled = false;
  Vec<N> motor_inertia = Vec<N>::Ones();  // J_m [kg·m²]
  Vec<N> stiffness = Vec<N>::Constant(1e4);   // K [N·m/rad]
  Vec<N> damping = Vec<N>::Constant(1.0);     // D [N·m·s/rad]
  // GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
  // inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
  void validate(const std::string& where) const {
    if (!enabled) return;
    for (int i = 0; i < N; ++i) {
      const std::string j = "[" + std::to_string(i) + "]";
      require_positive(where + ".motor_inertia" + j, motor_inertia[i]);
      require_positive(where + ".stiffness" + j, stiffness[i]);
      require_nonnegative(where + ".damping" + j, damping[i]);
    }
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
};

enum class VelocitySource { exact, filtered_difference };

// Position quantisation to counts per revolution, additive Gaussian noise (before quantisation,
// as in front of the resolver-to-digital converter), velocity exact or the backward difference
// of measured positions through a first-order low-pass filter:
//   v_k = a v_{k−1} + (1 − a) (q_m,k − q_m,k−1)/ΔT,  a = exp(−2π f_c ΔT);  v_0 = q̇(0).
template <int N>
struct SensorModel {
  long counts_per_rev = 0;                // 0: no quantisation
  Vec<N> noise_std = Vec<N>::Zero();      // [rad]
  VelocitySource velocity = VelocitySource::exact;
  double velocity_cutoff_hz = 100.0;

  bool quantised() const noexcept { return counts_per_rev > 0; }
  double count() const noexcept { return 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev); }
  double quantise(double x) const noexcept { return quantised() ? std::round(x / count()) * count() : x; }
  void validate(const std::string& where) const {
    if (counts_per_rev < 0) throw InputError(where + ".counts_per_rev", std::to_string(counts_per_rev), "an integer >= 1");
    for (int i = 0; i < N; ++i) require_nonnegative(where + ".noise_std[" + std::to_string(i) + "]", noise_std[i]);
    require_positive(where + ".velocity_cutoff_hz", velocity_cutoff_hz);
  }
};

// The velocity estimate of SensorModel: backward difference through a first-order low-pass.
template <int N>
struct VelocityFilter {
  double a = 0.0;  // exp(−2π f_c ΔT)
  double dt = 1.0;
  Vec<N> v = Vec<N>::Zero();
  Vec<N> q_prev = Vec<N>::Zero();

  VelocityFilter(double cutoff_hz, double dt_) : a(std::exp(-2.0 * std::numbers::pi * cutoff_hz * dt_)), dt(dt_) {}
  void reset(const Vec<N>& q_meas, const Vec<N>& v0) noexcept { q_prev = q_meas; v = v0; }
  const Vec<N>& update(const Vec<N>& q_meas) noexcept {
    v = a * v + (1.0 - a) * (q_meas - q_prev) / dt;
    q_prev = q_meas;
    return v;
  }
};

// Torque saturation per joint, then DAC quantisation: levels k·s, s = 2 FS / 2^bits,
// k ∈ [−2^{bits−1}, 2^{bits−1} − 1] (bits = 0: no DAC).
template <int N>
struct ActuatorModel {
  Vec<N> tau_max = Vec<N>::Constant(std::numeric_limits<double>::infinity());
  int dac_bits = 0;
  Vec<N> dac_full_scale = Vec<N>::Zero();

  Vec<N> apply(const Vec<N>& tau) const noexcept {
    Vec<N> u = tau.cwiseMax(-tau_max).cwiseMin(tau_max);
    if (dac_bits > 0) {
      const double levels = std::ldexp(1.0, dac_bits);
      for (int i = 0; i < N; ++i) {
        const double s = 2.0 * dac_full_scale[i] / levels;
        const double k = std::clamp(std::round(u[i] / s), -levels / 2, levels / 2 - 1);
        u[i] = k * s;
      }
      u = u.cwiseMax(-tau_max).cwiseMin(tau_max);
    }
    return u;
  }
  void validate(const std::string& where) const {
    for (int i = 0; i < N; ++i) {
      if (!(tau_max[i] > 0.0)) throw InputError(where + ".tau_max[" + std::to_string(i) + "]", format_value(tau_max[i]), "a value > 0 [N·m]");
    }
    if (dac_bits < 0 || dac_bits > 32) throw InputError(where + ".dac_bits", std::to_string(dac_bits), "an integer in [1, 32] (0: no DAC)");
    if (dac_bits > 0)
      for (int i = 0; i < N; ++i) require_positive(where + ".dac_full_scale[" + std::to_string(i) + "]", dac_full_scale[i]);
  }
};

struct PayloadStep {
  double time = 0.0;     // [s]
  double payload = 0.0;  // [kg] from `time` on
};

// Everything the loop needs beyond the ideal paper simulation. Default: all off.
template <int N>
struct PlantEffects {
  Friction<N> friction;
  std::vector<Disturbance<N>> disturbances;
  FlexibleMode flexible_mode;
  JointElasticity<N> elasticity;
  std::optional<PayloadStep> payload_step;
  SensorModel<N> sensor;
  ActuatorModel<N> actuator;
  std::uint64_t seed = 0;    // run seed (random disturbance, sensor noise)
  std::uint64_t sample = 0;  // Monte Carlo sample index

  bool flexible() const noexcept { return flexible_mode.enabled || elasticity.enabled; }
  void validate() const {
    friction.validate("friction");
    for (std::size_t i = 0; i < disturbances.size(); ++i) disturbances[i].validate("disturbance[" + std::to_string(i) + "]");
    flexible_mode.validate("flexible_mode");
    elasticity.validate("joint_elasticity");
    if (payload_step) {
      require_nonnegative("payload_step.time", payload_step->time);
      require_nonnegative("payload_step.payload", payload_step->payload);
    }
    sensor.validate("sensor");
    actuator.validate("actuator");
  }
};

}  // namespace sasmc
