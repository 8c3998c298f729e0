// libFuzzer harness for the MCAP record reader (hw_replay/mcap.hpp). Any input must either read to
// the end, each message's channel known, or throw mcap::McapError naming the file and the offset.
// Anything else (another exception, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "sasmc/hw_replay/mcap.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/sasmc_fuzz_mcap_" + std::to_string(getpid()) + ".mcap";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    std::abort();
  }
  try {
    sasmc::mcap::Reader r(path);
    sasmc::mcap::Message m;
    long n = 0;
    while (r.next(m)) {
      if (!r.channels().count(m.channel)) std::abort();  // next() must refuse an unknown channel
      if (m.index != n++) std::abort();
    }
  } catch (const sasmc::mcap::McapError& e) {
    const std::string msg = e.what();
    if (msg.rfind(path + ":", 0) != 0) {
      std::fprintf(stderr, "fuzz_mcap: an error that does not name the file: %s\n", msg.c_str());
      std::abort();
    }
  }
  return 0;
}
