// The laws the lane tests run beyond the seven cases of 6-4: the ideal SMC (11) (preset "SMC") and
// SASMC I and II with the continuous modification (42) instead of (36) (as
// scenarios/remark5-modification.toml: Γ_w = 1, β_a, δ_β the centre and half width of Ω,
// ε3 = 0.01 δ_β, γ_β = 10).
#pragma once

#include "sasmc/core/presets.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc::test {

inline const char* const kExtraLaws[] = {"SMC", "SASMC I (42)", "SASMC II (42)"};

// Adds the laws of kExtraLaws to a set-up of 6-4 (the simulation gains, the set-up's design).
inline void add_extra_laws(RunSetup& s) {
  s.cases.push_back({"SMC", scara_preset("SMC", GainSet::simulation, s.design)});
  for (const char* base : {"SASMC I", "SASMC II"}) {
    ControllerParams<Scara2> p = scara_preset(base, GainSet::simulation, s.design);
    use_continuous_modification(p, s.design, 10.0);
    s.cases.push_back({std::string(base) + " (42)", p});
  }
}

}  // namespace sasmc::test
