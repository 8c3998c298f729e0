// Which controllers of a store adapt (metric_traits.hpp): the base scenario's presets.
#include "sasmc/analysis/report/metric_traits.hpp"

#include <algorithm>

#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {

std::map<std::string, bool> controllers_adapt(const RunInfo& info) {
  std::map<std::string, bool> out;
  if (info.base_text.empty()) return out;
  try {
    const Scenario sc = parse_scenario(info.base_text, info.base_path);
    auto keep = [&](const std::string& name, bool adapts) {
      if (std::find(info.controllers.begin(), info.controllers.end(), name) != info.controllers.end()) out[name] = adapts;
    };
    if (sc.model == "dfki") {
      for (const auto& c : make_dfki_setup(sc).cases) keep(c.name, c.controller.adaptation.kind != AdaptationKind::none);
    } else {
      for (const auto& c : make_setup(sc).cases) keep(c.name, c.controller.adaptation.kind != AdaptationKind::none);
    }
  } catch (const std::exception&) {
    out.clear();  // a base this sasmc cannot set up: nothing is claimed
  }
  return out;
}

}  // namespace sasmc
