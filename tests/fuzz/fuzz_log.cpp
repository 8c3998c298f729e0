// libFuzzer harness for the log reader (hw_replay/log_csv.hpp). Any input, read for the columns
// q1, q2 with and without skip_bad_rows, must either give rows with finite values and strictly
// increasing times, or throw sasmc::InputError whose message starts with "PATH:LINE: " (every
// error is located). Anything else is a finding.
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/log_csv.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& msg) {
  std::fprintf(stderr, "fuzz_log: %s: %s\n", what, msg.c_str());
  std::abort();
}

bool located(const std::string& msg, const std::string& path) {
  const std::string prefix = path + ":";
  if (msg.rfind(prefix, 0) != 0) return false;
  std::size_t i = prefix.size();
  const std::size_t first = i;
  while (i < msg.size() && std::isdigit(static_cast<unsigned char>(msg[i]))) ++i;
  return i > first && msg[first] != '0' && (msg.compare(i, 2, ": ") == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/sasmc_fuzz_log_" + std::to_string(getpid()) + ".csv";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  for (bool skip : {false, true}) {
    try {
      sasmc::LogReader r(path, {"q1", "q2"}, {}, skip);
      double t = 0.0, prev = -INFINITY;
      std::vector<double> v;
      while (r.next(t, v)) {
        if (!(t > prev) || !std::isfinite(t)) finding("time not increasing or not finite", std::to_string(t));
        for (double x : v)
          if (!std::isfinite(x)) finding("non-finite value returned", std::to_string(x));
        prev = t;
      }
      (void)r.jitter();
    } catch (const sasmc::InputError& e) {
      if (!located(e.what(), path)) finding("unlocated message", e.what());
    } catch (const std::exception& e) {
      finding("unexpected exception", e.what());
    }
  }
  return 0;
}
