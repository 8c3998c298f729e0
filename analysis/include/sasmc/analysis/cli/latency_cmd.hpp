// `sasmc latency --preset NAME [--model scara2|dfki] [--steps N] [--pin CPU]`: the cost of
// one control step as a deployed 1-kHz loop sees it. The controller is driven by a measurement
// stream (a simulated closed-loop run of the same preset, or a log); every step after a warm-up is
// timed on its own (the TSC calibrated against steady_clock, or steady_clock), and the command
// prints p50, p90, p99, p99.9, p99.99, max and a histogram. A timed step is
//   [q_d(t) from the trajectory, with --reference evaluate]  Controller::evaluate  advance_euler
// Heap allocations inside the timed loop are counted by the counting global operator new of the
// `sasmc` binary (alloc_counter.cpp); any → exit 1. SCHED_FIFO and mlockall are tried and the
// output says whether they were granted.
#pragma once

#include <atomic>
#include <optional>
#include <ostream>
#include <string>

namespace sasmc {

// Incremented by every global operator new of a binary that links analysis/src/alloc_counter.cpp
// (the `sasmc` command). latency_command checks that a probe allocation is counted before it
// trusts a zero.
extern constinit std::atomic<long> g_heap_allocations;

struct LatencyOptions {
  std::string preset;                      // preset_names() for scara2; "SASMC I" for dfki
  std::string model = "scara2";            // scara2 | dfki
  long steps = 1000000;                    // timed steps
  long warmup = 20000;                     // untimed steps before them
  std::optional<int> pin;                  // CPU to run on
  std::string clock = "tsc";               // tsc | steady
  std::string reference = "precomputed";   // precomputed | evaluate (q_d(t) inside the timed step)
  std::string log;                         // measurement stream from a log; empty: simulated run
  std::string dfki_params;                 // DFKI model file (default: the design C.0 model 3.0 file)
  std::string json_path;                   // write the figures as JSON
  bool realtime = true;                    // try SCHED_FIFO and mlockall
};

// 0 ok; 1 when the timed loop allocated or the controller's output was not finite. Bad options
// throw InputError (exit 2 in main).
int latency_command(const LatencyOptions& o, std::ostream& out);

}  // namespace sasmc
