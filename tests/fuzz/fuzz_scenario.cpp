// libFuzzer harness for the scenario parser. Any input must either parse into a scenario that
// passes the core's own checks, or throw sasmc::InputError whose message starts with
// "fuzz.toml:LINE: " (every error is located). Anything else (another exception escaping, a
// sanitizer report, an unlocated message, a parsed scenario that the core rejects) is a finding.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sasmc/scenarios/scenario.hpp"

namespace {

constexpr const char* path = "fuzz.toml";

bool located(const std::string& msg) {
  const std::string prefix = std::string(path) + ":";
  if (msg.rfind(prefix, 0) != 0) return false;
  std::size_t i = prefix.size();
  const std::size_t first = i;
  while (i < msg.size() && std::isdigit(static_cast<unsigned char>(msg[i]))) ++i;
  return i > first && msg[first] != '0' && msg.compare(i, 2, ": ") == 0;
}

[[noreturn]] void finding(const char* what, const std::string& msg) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, msg.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sasmc::Scenario s;
  try {
    s = sasmc::parse_scenario(text, path);
  } catch (const sasmc::InputError& e) {
    if (!located(e.what())) finding("InputError without FILE:LINE", e.what());
    return 0;
  }
  if (s.name.empty() || s.controllers.empty()) finding("parsed without a name or a controller", s.name);
  try {
    s.sim.validate();
    s.effects.validate();
    for (const auto& c : s.controllers) c.params.validate();
  } catch (const sasmc::InputError& e) {
    finding("parsed scenario rejected by the core", e.what());
  }
  return 0;
}
