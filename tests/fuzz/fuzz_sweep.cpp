// libFuzzer harness for sweep files (sweep.hpp): parse_sweep, then the mapping of a few sample
// indices to parameter values, run set-ups and sample scenario files. Any input must either be
// refused with sasmc::InputError or map every tried sample to values (whose set-up may be refused
// with InputError: the engine records such a sample as failed). Anything else (another exception,
// a sanitizer report, a timeout, running out of memory) is a finding.
//
// The input is the text of a sweep file at SASMC_SOURCE_DIR/tests/sweeps/fuzz.toml (no such file:
// only its folder matters), so the seeds' base = "../../scenarios/paper-sim.toml" names a real
// scenario file; a base the input names elsewhere is read as sasmc sweep would read it. Seeds in
// tests/fuzz/sweep_corpus/: tests/sweeps, tests/sweeps_bad and the sweep files of scenarios/.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

#ifndef SASMC_SOURCE_DIR
#error "SASMC_SOURCE_DIR: the source tree, for the seeds' base scenarios"
#endif

namespace {

[[noreturn]] void finding(const char* what, const std::string& msg) {
  std::fprintf(stderr, "fuzz_sweep: %s: %s\n", what, msg.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = std::string(SASMC_SOURCE_DIR) + "/tests/sweeps/fuzz.toml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  sasmc::Sweep s;
  try {
    s = sasmc::parse_sweep(text, path);
  } catch (const sasmc::InputError&) {
    return 0;
  }
  if (s.samples < 1 || s.samples > sasmc::kMaxSweepSamples) finding("sample count out of range", std::to_string(s.samples));
  if (s.controllers.empty()) finding("parsed without a controller", s.name);
  (void)sasmc::sweep_hash(s);
  // A Latin hypercube point costs O(samples) (its stratum's rank): a few of a huge one time out.
  if (s.design == sasmc::Design::lhs && s.samples > 20000) return 0;
  for (const long i : {0L, 1L, s.samples / 2, s.samples - 1}) {
    if (i < 0 || i >= s.samples) continue;
    const std::vector<double> v = sasmc::sample_point(s, i);
    if (v.size() != s.parameters.size()) finding("sample_point: not one value per parameter", std::to_string(v.size()));
    try {
      if (s.base.model == "dfki") (void)sasmc::dfki_sample_setup(s, i, v);
      else (void)sasmc::sample_setup(s, i, v);
      (void)sasmc::sample_scenario_text(s, i, v);
    } catch (const sasmc::InputError&) {
    }
    if (s.parameters.empty()) break;
  }
  return 0;
}
