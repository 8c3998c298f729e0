// sasmc latency --preset NAME: the time of every control step (latency_cmd.hpp).
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "../command.hpp"
#include "sasmc/analysis/cli/latency_cmd.hpp"

namespace sasmc::cli {

namespace {
struct Options {
  LatencyOptions o;
  int pin = -1;
  CLI::Option* pin_given = nullptr;
};
}  // namespace

Action setup_latency(CLI::App& lat) {
  auto p = std::make_shared<Options>();
  LatencyOptions& lo = p->o;
  lat.add_option("--preset", lo.preset, "Preset name")->required();
  lat.add_option("--model", lo.model, "scara2 or dfki")->capture_default_str();
  lat.add_option("--steps", lo.steps, "Timed steps")->capture_default_str();
  lat.add_option("--warmup", lo.warmup, "Untimed steps before them")->capture_default_str();
  p->pin_given = lat.add_option("--pin", p->pin, "CPU to pin the thread to");
  lat.add_option("--clock", lo.clock, "tsc or steady")->capture_default_str();
  lat.add_option("--reference", lo.reference, "precomputed or evaluate")->capture_default_str();
  lat.add_option("--log", lo.log, "Measurement stream from a log instead of a simulated run");
  lat.add_option("--params", lo.dfki_params, "DFKI model file");
  lat.add_option("--json", lo.json_path, "Write the figures as JSON");
  lat.add_flag("!--no-realtime", lo.realtime, "Do not try SCHED_FIFO and mlockall");
  return [p] {
    if (p->pin_given->count() > 0) p->o.pin = p->pin;
    return latency_command(p->o, std::cout);
  };
}

}  // namespace sasmc::cli
