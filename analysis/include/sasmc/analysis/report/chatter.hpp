// When a run of a sweep "chatters": the one definition that `sasmc summary` (text and --json),
// `sasmc report` (its rate figure and summary section), `sasmc compare` and the Python module use.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "sasmc/analysis/report/sweep_table.hpp"

namespace sasmc {

// A run chatters when max_i L[Δu_i] exceeds its controller's threshold [N*m].
struct ChatterThreshold {
  std::map<std::string, double> per_controller;  // every controller of the store
  // "given" (--chatter-threshold), "median plant" (the default below) or "fallback" (no median-plant
  // run possible: 1 N*m, with the reason in `how`).
  std::string origin;
  double factor = 5.0;  // the multiple of the median plant's max_i L[Δu_i] (origin "median plant")
  std::string how;      // one line for the output: the rule, its origin and what it was computed from
};

// The threshold of each controller of the table's store: `given` (> 0) for every controller when
// set; else 5 x max_i L[Δu_i] of the controller's run on the sweep's median plant (chatter.cpp says
// why); else 1 N*m, said so.
ChatterThreshold chatter_threshold(const SweepTable& t, std::optional<double> given);

// {"origin", "factor", "how", "per_controller": {name: N*m}} for --json and Python.
nlohmann::json chatter_json(const ChatterThreshold& c);

}  // namespace sasmc
