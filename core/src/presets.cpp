#include "sasmc/core/presets.hpp"

#include "sasmc/core/dfki_presets.hpp"

#include <array>
#include <cmath>
#include <optional>

namespace sasmc {
namespace {

struct Gains {
  std::array<double, 2> K_xi;
  std::array<double, 2> K_tau_s;  // (22) only
  double phi;
  double Gamma;
};

struct PresetRow {
  const char* name;
  RobustKind robust;
  AdaptationKind adaptation;
  std::optional<Gains> sim;  // (6-4)
  std::optional<Gains> exp;  // (6-5)
};

constexpr double alpha1 = 0.01, epsilon1 = 1.0, epsilon2 = 0.5;  // (6-4), kept in (6-5)
constexpr double epsilon_ideal = 1.0;                             // project choice for SMC

const std::array<PresetRow, 8>& table() {
  static const std::array<PresetRow, 8> rows = {{
      {"SASMC I", RobustKind::smoothing1, AdaptationKind::projection,
       Gains{{300, 20}, {0, 0}, 1.0, 100}, Gains{{30, 4}, {0, 0}, 5.0, 5}},
      {"SSMC I(i)", RobustKind::smoothing1, AdaptationKind::none,
       Gains{{300, 20}, {0, 0}, 1.0, 100}, Gains{{30, 4}, {0, 0}, 5.0, 5}},
      {"SSMC I(ii)", RobustKind::smoothing1, AdaptationKind::none,
       Gains{{300, 20}, {0, 0}, 0.5, 100}, std::nullopt},
      {"SASMC II", RobustKind::smoothing2, AdaptationKind::projection,
       Gains{{300, 20}, {350, 40}, 20.0, 100}, Gains{{30, 4}, {40, 6}, 150.0, 5}},
      {"SSMC II", RobustKind::smoothing2, AdaptationKind::none,
       Gains{{300, 20}, {350, 40}, 20.0, 100}, Gains{{30, 4}, {40, 6}, 150.0, 5}},
      {"AC(i)", RobustKind::none, AdaptationKind::gradient,
       Gains{{300, 20}, {0, 0}, 1.0, 100}, Gains{{30, 4}, {0, 0}, 1.0, 5}},
      {"AC(ii)", RobustKind::none, AdaptationKind::gradient,
       Gains{{650, 60}, {0, 0}, 1.0, 100}, Gains{{70, 10}, {0, 0}, 1.0, 5}},
      {"SMC", RobustKind::ideal, AdaptationKind::none,
       Gains{{300, 20}, {0, 0}, 1.0, 100}, Gains{{30, 4}, {0, 0}, 1.0, 5}},
  }};
  return rows;
}

}  // namespace

const std::vector<std::string>& preset_names();

namespace {

// The row of a preset; InputError naming it and every preset when there is none.
const PresetRow& find_row(std::string_view name) {
  for (const auto& r : table())
    if (name == r.name) return r;
  std::string all;
  for (const auto& n : preset_names()) all += (all.empty() ? "" : ", ") + n;
  throw InputError("preset", "\"" + std::string(name) + "\"", "one of " + all);
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& r : table()) v.emplace_back(r.name);
    return v;
  }();
  return names;
}

const std::vector<std::string>& paper_sim_cases() {
  static const std::vector<std::string> names = {"SASMC I", "SSMC I(i)", "SSMC I(ii)", "SASMC II",
                                                 "SSMC II", "AC(i)", "AC(ii)"};
  return names;
}

ControllerParams<Scara2> scara_preset(std::string_view name, GainSet set, const ScaraDesign& design) {
  const PresetRow* row = &find_row(name);
  const auto& g = (set == GainSet::simulation) ? row->sim : row->exp;
  if (!g)
    throw InputError("preset", "\"" + std::string(name) + "\" with experiment gains",
                     "a preset that section 6-5 defines (it runs no SSMC I(ii))");

  ControllerParams<Scara2> p;
  p.name = row->name;
  p.compensator = CompensatorParams<2, 2>::pi_form(design.k_i, design.k_p);  // (6-3)
  p.K_xi = Vec<2>(g->K_xi[0], g->K_xi[1]).asDiagonal();
  p.robust.kind = row->robust;
  p.robust.h_f = design.h_f;
  p.robust.beta_max = design.beta_max;
  p.robust.epsilon = epsilon_ideal;
  p.robust.alpha1 = alpha1;
  p.robust.phi = BoundaryLayer{g->phi, 0.0};
  p.robust.K_tau_s = Vec<2>(g->K_tau_s[0], g->K_tau_s[1]).asDiagonal();
  p.robust.epsilon1 = epsilon1;
  p.robust.epsilon2 = epsilon2;
  p.adaptation.kind = row->adaptation;
  p.adaptation.Gamma(0, 0) = g->Gamma;
  p.adaptation.beta_min[0] = design.m_p_min;
  p.adaptation.beta_max[0] = design.m_p_max_box;
  const Scara2 nominal;  // β_R known: p_a1, p_a2, p_a3 of (45)
  p.beta_nominal << nominal.p_a1, nominal.p_a2, nominal.p_a3, design.m_p_hat0;
  p.validate();
  return p;
}

ControllerParams<DfkiArm> dfki_preset(std::string_view name, const DfkiArm& nominal, const DfkiDesign& design) {
  const PresetRow* row = &find_row(name);
  require_nonnegative("h_f", design.h_f);
  if (!(std::isfinite(design.nominal_error) && design.nominal_error > -0.5 && design.nominal_error < 0.5))
    throw InputError("nominal_error", format_value(design.nominal_error),
                     "a number in (-0.5, 0.5): beta_hat_E(0) = (1 + nominal_error) beta_E inside the box [0.5, 1.5] beta_E");
  ControllerParams<DfkiArm> p = dfki_sasmc1(nominal, design.nominal_error);
  p.name = row->name;
  p.compensator = CompensatorParams<2, 2>::pi_form(design.k_i, design.k_p);
  const Gains& base = *table()[0].sim;  // SASMC I of 6-4
  const Gains& g = *row->sim;
  const Vec<2> K = p.K_xi.diagonal();
  p.K_xi = Vec<2>(K[0] * g.K_xi[0] / base.K_xi[0], K[1] * g.K_xi[1] / base.K_xi[1]).asDiagonal();
  p.robust.kind = row->robust;
  p.robust.h_f = design.h_f;
  p.robust.phi.phi0 *= g.phi / base.phi;
  p.robust.epsilon = epsilon_ideal;
  const Vec<2> K_new = p.K_xi.diagonal();
  p.robust.K_tau_s = Vec<2>(K_new[0] * g.K_tau_s[0] / g.K_xi[0], K_new[1] * g.K_tau_s[1] / g.K_xi[1]).asDiagonal();
  p.robust.epsilon1 = epsilon1;
  p.robust.epsilon2 = epsilon2;
  p.adaptation.kind = row->adaptation;
  p.validate();
  return p;
}

void use_continuous_modification(ControllerParams<Scara2>& p, const ScaraDesign& design, double gamma_beta) {
  if (p.adaptation.kind == AdaptationKind::none)
    throw InputError("adaptation of preset " + p.name, "none", "an adapting preset for the continuous modification (42)");
  p.adaptation.kind = AdaptationKind::continuous_modification;
  p.adaptation.Gamma_w.setIdentity();
  p.adaptation.beta_a[0] = 0.5 * (design.m_p_min + design.m_p_max_box);
  p.adaptation.delta_beta = 0.5 * (design.m_p_max_box - design.m_p_min);
  p.adaptation.epsilon3 = 0.01 * p.adaptation.delta_beta;
  p.adaptation.gamma_beta = gamma_beta;
  p.validate();
}

}  // namespace sasmc
