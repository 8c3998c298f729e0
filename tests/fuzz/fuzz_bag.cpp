// libFuzzer harness for a bag through its rows (hw_replay/bag.hpp): an input is an MCAP file (or a
// .db3 when it starts with SQLite's magic), written to a temporary file and read by BagRows with a
// mapping of the split fixture's three topics: state (JointState), command (Float64MultiArray) and
// reference (the controller state, read by the definition the bag's schema carries). So the bytes
// reach the MCAP reader (summary or none, chunks, redefined channels and schemas), the topic and
// type checks, the ros2msg parser and the CDR decoders. Each row must have the mapping's columns;
// every error must be an InputError naming the bag or the mapping. Anything else (another exception, a sanitizer report, a hang, memory beyond -rss_limit_mb)
// is a finding. Seeds: tests/fuzz/bag_corpus/ (make_bag_seeds.py).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string stem = "/tmp/sasmc_fuzz_bag_" + std::to_string(getpid());
  static const std::string mcap = stem + ".mcap", db3 = stem + ".db3";
  const bool is_db3 = size >= 16 && std::memcmp(data, "SQLite format 3\0", 16) == 0;
  const std::string& path = is_db3 ? db3 : mcap;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    std::abort();
  }
  static const sasmc::BagMapping map = [] {
    sasmc::BagMapping m;
    m.path = "fuzz.toml";
    m.joints = {"shoulder", "elbow"};
    m.command_topic = "/effort_controller/commands";
    m.reference_topic = "/joint_trajectory_controller/controller_state";
    m.reference_positions = "reference.positions";
    m.reference_velocities = "reference.velocities";
    return m;
  }();
  try {
    sasmc::BagRows rows(path, map);
    double t = 0;
    std::vector<double> v;
    long n = 0;
    while (rows.next(t, v) && ++n < 100000) {
      if (v.size() != map.columns().size()) std::abort();
    }
    (void)rows.format();
    (void)rows.alignment();
  } catch (const sasmc::InputError& e) {
    const std::string msg = e.what();
    if (msg.find(path) == std::string::npos && msg.find("fuzz.toml") == std::string::npos) {
      std::fprintf(stderr, "fuzz_bag: an error that names neither the bag nor the mapping: %s\n", msg.c_str());
      std::abort();
    }
  }
  return 0;
}
