#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::checks {

const std::vector<CheckInfo>& check_catalogue() {
  static const std::vector<CheckInfo> c = {
      {"property1", "Property 1", "k' I <= M(q(t)) <= k'' I along the run, k', k'' of the true plant over all q (holds by construction when k', k'' "
       "are computed from the same model; it fails only for stated k', k'' (--k-prime) or a broken model)"},
      {"property2", "Property 2", "Ṁ − 2C skew-symmetric: max |(N + Nᵀ)_ij| / scale <= 1e-7 (Ṁ by central difference)"},
      {"property3", "Property 3, (2)", "Y β = M q̈_r + C q̇_r + G + F_f at the run's q, q̇, q̇_r, q̈_r"},
      {"assumption_3", "(3)", "‖f̃(t)‖ <= h_f: the disturbance bound the robust term is designed for"},
      {"assumption_9", "(9), (10)", "‖Y β̃‖ <= h_β = ‖Y_E‖ β_max along the run"},
      {"corollary1_17", "Corollary 1, (17)", "z(0) from (17) gives ξ(0) = 0"},
      {"theorem1_13", "Theorem 1, (13)", "reaching time t_r <= (1/c1) ln(1 + sqrt(2 V_s0/k')/c2) (ideal law (11))"},
      {"theorem1_15", "Theorem 1, (15)", "‖ξ(t)‖ <= (sqrt(2 V_s0/k') + c2) e^{−c1 t} − c2 (+ the discrete sliding band)"},
      {"theorem2_19", "Theorem 2, (19)", "‖ξ‖² <= (2/k')[e^{−λ_V t} V_s0 + (1/(4α1)) ∫ e^{−λ_V (t−ν)} φ dν] (18)"},
      {"lyapunov_20", "Theorem 2, (20)", "V̇_s <= −λ_V V_s + φ(t)/(4α1) pointwise, V̇_s = ξᵀ(τ − Yβ − f̃) by (8)"},
      {"theorem3_23", "Theorem 3, (23)", "‖ξ‖² <= (2/k')[e^{−λ_V t} V_s0 + (1 + ε2) ∫ e^{−λ_V (t−ν)} φ dν] (22)"},
      {"pointwise_24", "Theorem 3, (24)", "h‖ξ‖ + ξᵀ τ_s'' <= (1 + ε2) φ(t) along the run"},
      {"lyapunov_23", "Theorem 3, proof", "V̇_s <= −λ_V V_s + (1 + ε2) φ(t) pointwise (22)"},
      {"remark2_25", "Remark 2, (25)", "φ = φ0 e^{−λ_φ t}: ‖ξ‖² <= (2/k')[e^{−λ_V t} V_s0 + c φ0 (e^{−λ_φ t} − e^{−λ_V t})/(λ_V − λ_φ)]"},
      {"remark3", "Remark 3", "G_ξ^{-1}(s) = s/(s² + k_p s + k_i), constant f̃ and q_d: e(T_f) = 0 (to 1e-6 rad)"},
      {"theorem4_31", "Theorem 4, (31)", "V̇_a = −ξᵀ K_ξ ξ for (26) + (27), f̃ = 0"},
      {"theorem4_Va", "Theorem 4, (31) integrated", "V_a(t) <= V_a(0)"},
      {"pe_28", "Theorem 4, (28)", "PE: λmin ∫_t^{t+T} Y_Eᵀ Y_E(q_d, q̇_d, q̇_d, q̈_d) dν > 0 for every window"},
      {"theorem4_convergence", "Theorem 4 b, c / Theorem 5 B",
       "finite-horizon surrogate: max‖e‖ on the last 10% <= 0.1 max‖e‖ and, with PE, ‖β̃(T_f)‖ <= 0.1 ‖β̃(0)‖"},
      {"omega_beta_36", "(35)/(36), Remark 4", "β̂_E stays in the closed box Ω̄_βE whatever ξ does: at the boundary the applied rate never points outward, and the clamp removes no more than one step's travel (the integration error in continuous time)"},
      {"condition_i", "(34) condition i", "l_β(β̂_E) = 0 when β̂_E ∈ Ω_βE"},
      {"condition_ii", "(34) condition ii", "β̃_Eᵀ l_β(β̂_E) >= 0 when β̂_E ∉ Ω_βE"},
      {"condition_iv_37", "(37) condition iv", "β̃_Eᵀ l_β >= k'_β ‖β̃_E‖² − k''_β for (42)"},
      {"bound_41", "(41)", "‖β̃_E(t)‖ <= sqrt(2 V_amax λmax(Γ)) for (42)"},
      {"theorem5_43", "Theorem 5, (43)", "ξ(0) = 0: ‖ξ‖² <= (1/(2k'α1)) ∫ e^{−λ_V (t−ν)} φ dν (32) + (34)"},
      {"theorem5_44", "Theorem 5, (44)", "f̃ = 0: V̇_a <= −ξᵀ K_ξ ξ pointwise"},
      {"remark8_restart", "Remark 8",
       "after a payload step at t_s, the ξ-ball restarted from the state there: ‖ξ‖² <= (2/k') e^{−λ_V (t−t_s)} "
       "V_s(t_s) + a_φ ∫_{t_s}^t e^{−λ_V (t−ν)} φ dν for (18)/(22)"},
      {"remark9_consistent", "Remark 9 (consistent reading)", "ξ(0) = 0: ‖ξ‖² <= (2/k')(1 + ε2) ∫ e^{−λ_V (t−ν)} φ dν (22) + (34)"},
      {"remark9_literal", "Remark 9 (literal reading)", "ξ(0) = 0: ‖ξ‖² <= (1 + ε2) ∫ e^{−λ_V (t−ν)} φ dν (22) + (34)"},
      {"law_conformance", "(4), (5), (12), (2), (10), (11), (18), (22), (26)-(27), (32)-(36), (42)",
       "conformance: the torque and the adaptation rate the loop applied at every sample are the law's, recomputed "
       "from the recorded measurement, z and β̂ by a second transcription of the equations (law_oracle.hpp)"},
      {"loop_conformance", "PAPER_NOTES sampled data",
       "conformance: u_k = actuator(τ_{k−d}) (0 before t_d), z and β̂_E advanced by forward Euler at ΔT and the "
       "estimate clamped to its box (sampled loop); u = sat(τ) (continuous loop)"},
      {"plant_conformance", "(1), PAPER_NOTES sampled data",
       "conformance: every sample interval, integrated again from the recorded state under the held torque u_k "
       "(the run's stepper), ends on the next recorded state to 1e-9 relative (sampled loop, rigid plant)"},
      {"trajectory_derivatives", "(6-2)", "conformance: q̇_d and q̈_d are the derivatives of q_d and q̇_d (central "
       "differences, 1e-6 relative)"},
  };
  return c;
}

const CheckInfo* find_check(const std::string& name) {
  for (const auto& c : check_catalogue())
    if (name == c.name) return &c;
  return nullptr;
}

}  // namespace sasmc::checks
