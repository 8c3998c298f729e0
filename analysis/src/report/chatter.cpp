// The chatter threshold (chatter.hpp).
//
// Why the sweep's median plant, and not a fixed value in N*m or the base scenario run as it is:
// L[Δu] (6-2) is the mean size of the control's change per sample, so it scales with the plant, the
// gains and ΔT: no one value in N*m fits the paper's SCARA and the DFKI arm, a 1 ms and a 2 ms loop
// (a fixed 1 N*m called every run of a realistic plant chattering). A multiple of a reference run
// scales with them. The reference must see what every run of the sweep sees: sensor noise and
// quantisation feed the control's increments through the gains even when the loop does not chatter,
// and the base scenario of a sweep that varies the noise is often noise-free (its L[Δu] a fraction of
// any noisy run's: 84 % of the runs of one such sweep counted as chattering). So the reference is
// the sweep's median plant: the base scenario with every varied parameter at the median of its
// distribution (the design's unit point 1/2 on each axis, values_at; tied parameters follow; a
// choice or grid at its middle value), built by the sweep's own sample path (sample_scenario_text)
// with the noise stream of sample 0. A run chatters when its max_i L[Δu_i] exceeds 5 times that
// run's: a run at the sweep's largest noise has a few times the median's increments (L[Δu] grows
// about linearly in the noise), while chattering, a switching term flipping sign from sample to
// sample, multiplies them many times (6-4, README's Finding: SASMC I's chattering burst gives
// L[Δu₂] = 0.22 N*m against SASMC II's 0.009).
#include "sasmc/analysis/report/chatter.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

namespace {

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

constexpr double kFallback = 1.0;  // N*m, only when no median-plant run is possible (said so)

}  // namespace

ChatterThreshold chatter_threshold(const SweepTable& t, std::optional<double> given) {
  ChatterThreshold r;
  if (given) {
    if (!(std::isfinite(*given) && *given > 0.0))
      throw InputError("--chatter-threshold", format_value(*given), "a threshold > 0 [N*m] (default: 5 x the sweep's median plant's)");
    r.origin = "given";
    r.how = g4(*given) + " N*m (--chatter-threshold)";
    for (const auto& c : t.info.controllers) r.per_controller[c] = *given;
    return r;
  }
  try {
    if (t.info.base_text.empty()) throw InputError("base scenario", "(not in the store)", "a store written by this sasmc");
    const Sweep s = parse_sweep(t.info.sweep_text, "the sweep file kept in the store", StoredBase{t.info.base_path, t.info.base_text});
    const std::vector<double> median_point = values_at(s, std::vector<double>(design_axes(s).size(), 0.5));
    const std::string text = sample_scenario_text(s, 0, median_point);
    for (const FlatRun& run : run_flat(parse_scenario(text, "the sweep's median plant"), t.info.controllers)) {
      double ldu = -1.0;
      for (const auto& [k, v] : run.indices)
        if (k.rfind("Ldu[", 0) == 0) ldu = std::max(ldu, v);
      if (run.status == RunStatus::ok && std::isfinite(ldu) && ldu > 0.0) r.per_controller[run.name] = r.factor * ldu;
    }
    std::string at;
    for (std::size_t j = 0; j < s.parameters.size(); ++j) at += (at.empty() ? "" : ", ") + s.parameters[j].name + " = " + g4(median_point[j]);
    r.origin = "median plant";
    r.how = g4(r.factor) + " x the max_i L[du_i] of each controller's run on the sweep's median plant (the base scenario" +
            (at.empty() ? std::string() : " with " + at) + ", noise stream of sample 0)";
  } catch (const std::exception& e) {
    r.per_controller.clear();
    r.origin = "fallback";
    r.how = g4(kFallback) + " N*m (no median-plant run: " + e.what() + ")";
  }
  for (const auto& c : t.info.controllers)
    if (!r.per_controller.count(c)) {
      r.per_controller[c] = kFallback;
      if (r.origin == "median plant") r.how += "; " + c + ": " + g4(kFallback) + " N*m (its median-plant run did not run to the end)";
    }
  return r;
}

nlohmann::json chatter_json(const ChatterThreshold& c) {
  return {{"origin", c.origin}, {"factor", c.origin == "median plant" ? nlohmann::json(c.factor) : nlohmann::json()},
          {"how", c.how}, {"per_controller", c.per_controller}};
}

}  // namespace sasmc
