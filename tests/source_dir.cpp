#include "source_dir.hpp"

#include <filesystem>
#include <unistd.h>

namespace sasmc::test {

const std::string& source_dir() {
  static const std::string dir = SASMC_SOURCE_DIR;
  return dir;
}

std::string scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("sasmc_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace sasmc::test
