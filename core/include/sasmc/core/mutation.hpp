// Seeded faults for mutation testing (issue 17, item 2; tests/mutation/README.md).
//
// SASMC_MUTANT(name) marks a place where the code can be made wrong on purpose. In a normal build it
// is the constant `false` (the name is still checked against the list below, so a typo does not
// compile), and the optimiser removes the faulty branch: release binaries carry no mutant code and no
// run-time cost. In the mutation build (cmake -DSASMC_MUTATION=ON, its own build folder) every
// mutant is compiled in and at most one is active, chosen by the environment variable SASMC_MUTANT
// read once at program start (core/src/mutation.cpp): an unknown name is an error that lists the
// names, and every program prints a banner naming the active mutant.
//
// Each entry: name, the part of sasmc it corrupts, what it does (with the paper's equation).
// "lanes" mutants corrupt only the SIMD lane kernel (core/src/lanes/); the generic loop, which the
// checks use, stays right, so only the lane kernel's identity tests can catch them. While a generic
// mutant is active, the lane kernel is not used (lanes::unsupported() names the mutant), so every
// command runs the one faulty loop.
#pragma once

#define SASMC_MUTANT_LIST(X)                                                                                 \
  X(robust_sign, "controller", "the robust term's sign flipped in (11), (18), (22)")                          \
  X(ideal_no_epsilon, "controller", "(11) with h instead of h + epsilon")                                     \
  X(s1_no_alpha1_h, "controller", "(18) without the (1 + alpha1 h) factor")                                   \
  X(s1_phi_doubled, "controller", "(18) with 2 phi in the denominator")                                       \
  X(s2_phi_h_no_eps1, "controller", "phi_h of (22) = phi / h instead of phi / (h + epsilon1)")                \
  X(s2_outer_lt, "controller", "the (22) region test < for <= at the outer edge (1 + epsilon2) phi_h")        \
  X(s2_inner_lt, "controller", "the (22) region test < for <= at the inner edge phi_h")                       \
  X(s2_c3_complement, "controller", "(22)'s band with 1 - c3 for c3")                                          \
  X(s2_no_K_tau_s, "controller", "(22) inside the layer without K_tau_s (tau_s = 0)")                          \
  X(K_xi_half_joint2, "controller", "K_xi's second diagonal entry halved in the law (11)")                    \
  X(h_beta_full_Y, "controller", "h_beta of (10) with the norm of Y instead of Y_E")                          \
  X(z0_zero, "controller", "z(0) = 0 instead of (17)")                                                         \
  X(q_r_ddot_no_D_z, "controller", "(12) without the D_z e_dot term")                                          \
  X(xi_sign_y_z, "controller", "(5) xi = e_dot - y_z")                                                         \
  X(gamma_sign, "adaptation", "(27), (34), (36) with +Gamma Y_E^T xi")                                         \
  X(projection_test_inverted, "adaptation", "(36)'s boundary test inverted (stop when the rate points inward)") \
  X(projection_adapts_27, "adaptation", "the law adapts by (27) while claiming (36); the clamp stays")          \
  X(clamp_dropped, "adaptation", "no clamp to the box after a discrete update (36)")                          \
  X(l_beta_sign, "adaptation", "l_beta of (42) with its sign flipped")                                        \
  X(l_beta_no_ramp, "adaptation", "(42) without the ramp over epsilon3 (the full term from delta_beta on)")    \
  X(regressor_m_p_scaled, "plant model", "the regressor's m_p column (45) scaled by 1.01")                     \
  X(coriolis_no_q2_dot, "plant model", "C(q, q_dot) of (45) without its q2_dot terms")                        \
  X(inertia_single_p3, "plant model", "M11 of (45) = p1 + p3 cos q2 (the factor 2 dropped)")                  \
  X(delay_dropped, "sampled loop", "the one sample of delay dropped (u_k = tau_k)")                            \
  X(zoh_mid_interval, "sampled loop", "the zero-order hold replaced by the new torque mid-interval")           \
  X(euler_half_step, "sampled loop", "z and beta_hat advanced by dT/2 instead of dT")                          \
  X(q_d_ddot_sign, "trajectory", "q_d_ddot of the (6-2) trajectory off by a sign")                            \
  X(record_f_tilde_zero, "monitor input", "the recorded f_tilde (RealPlant::lumped_f_tilde) is 0")            \
  X(record_beta_hat_next, "monitor input", "the recorded beta_hat_E is the one after the sample's update")    \
  X(record_u_commanded, "monitor input", "the recorded u is the torque commanded at t_k, not the one applied") \
  X(lanes_regressor_m_p_scaled, "lanes", "the lane kernel's m_p column scaled by 1.01")                        \
  X(lanes_robust_sign, "lanes", "the lane kernel's robust term sign flipped")                                 \
  X(lanes_delay_dropped, "lanes", "the lane kernel's delay dropped")                                           \
  X(lanes_clamp_dropped, "lanes", "the lane kernel's clamp to the box dropped")

namespace sasmc::mutation {

enum class Id : int {
  none = 0,
#define SASMC_MUTANT_ENUM_(name, part, what) name,
  SASMC_MUTANT_LIST(SASMC_MUTANT_ENUM_)
#undef SASMC_MUTANT_ENUM_
};

struct Info {
  const char* name;
  const char* part;
  const char* what;
};

inline constexpr Info infos[] = {
#define SASMC_MUTANT_INFO_(name, part, what) {#name, part, what},
    SASMC_MUTANT_LIST(SASMC_MUTANT_INFO_)
#undef SASMC_MUTANT_INFO_
};

#ifdef SASMC_MUTATION
inline constexpr bool build = true;
// The mutant SASMC_MUTANT names, set once before main (core/src/mutation.cpp).
extern const Id active;
inline bool on(Id id) noexcept { return active == id; }
// The active mutant corrupts the generic loop (not a "lanes" one).
bool generic_active() noexcept;
const char* active_name() noexcept;
#define SASMC_MUTANT(name) (::sasmc::mutation::on(::sasmc::mutation::Id::name))
#else
inline constexpr bool build = false;
inline constexpr bool generic_active() noexcept { return false; }
inline constexpr const char* active_name() noexcept { return "none"; }
#define SASMC_MUTANT(name) (static_cast<void>(::sasmc::mutation::Id::name), false)
#endif

}  // namespace sasmc::mutation
