// libFuzzer harness for the YAML files read from elsewhere: an input is written as a bag folder's
// metadata.yaml (hw_replay/bag.hpp: the split bag's file list, confined to its folder) and read
// through BagRows, and as a DFKI model_parameters.yml (scenarios/dfki_params.hpp). The folder holds
// two empty MCAP files (a_0.mcap, a_1.mcap) and its parent one more (outside.mcap), so that file
// lists reach the reader and paths out of the folder are tried. Each read must succeed or throw an
// InputError naming the file it read; anything else (another exception, YAML::Exception included, a
// sanitizer report, a hang) is a finding. Seeds: tests/fuzz/yaml_corpus/ (the fixtures'
// metadata.yaml files and the DFKI parameters).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/scenarios/dfki_params.hpp"

namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& bytes) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

// An MCAP file without messages (https://mcap.dev/spec): magic, Header (profile "ros2", library ""),
// DataEnd, Footer (no summary), magic.
std::string empty_mcap() {
  const std::string magic("\x89MCAP0\r\n", 8);
  auto rec = [](char op, const std::string& content) {
    std::string r(1, op);
    const std::uint64_t n = content.size();
    r.append(reinterpret_cast<const char*>(&n), 8);
    return r + content;
  };
  return magic + rec(0x01, std::string("\4\0\0\0ros2\0\0\0\0", 12)) + rec(0x0F, std::string(4, '\0')) + rec(0x02, std::string(20, '\0')) + magic;
}

void check(const sasmc::InputError& e, const std::string& file) {
  if (std::string(e.what()).find(file) == std::string::npos) {
    std::fprintf(stderr, "fuzz_yaml: an error that does not name %s: %s\n", file.c_str(), e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path root = fs::temp_directory_path() / ("sasmc_fuzz_yaml_" + std::to_string(getpid()));
  static const fs::path bag = root / "bag";
  static const bool made = [] {
    fs::create_directories(bag);
    for (const char* f : {"a_0.mcap", "a_1.mcap"}) write(bag / f, empty_mcap());
    write(root / "outside.mcap", empty_mcap());
    return true;
  }();
  (void)made;
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const sasmc::BagMapping map = [] {
    sasmc::BagMapping m;
    m.path = "fuzz.toml";
    m.joints = {"shoulder", "elbow"};
    return m;
  }();
  const fs::path meta = bag / "metadata.yaml";
  write(meta, text);
  try {
    sasmc::BagRows rows(bag.string(), map);
    double t = 0;
    std::vector<double> v;
    while (rows.next(t, v)) {
    }
  } catch (const sasmc::InputError& e) {
    // The metadata's errors name it, a listed file's errors that file (inside the folder), the
    // mapping's (a topic the empty files have not) the mapping.
    if (std::string(e.what()).find("fuzz.toml") == std::string::npos) check(e, bag.string());
  }
  const fs::path params = root / "model_parameters.yml";
  write(params, text);
  try {
    (void)sasmc::load_dfki_parameters(params.string());
  } catch (const sasmc::InputError& e) {
    check(e, params.string());
  }
  return 0;
}
