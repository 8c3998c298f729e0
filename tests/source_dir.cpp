#include "source_dir.hpp"

namespace sasmc::test {

const std::string& source_dir() {
  static const std::string dir = SASMC_SOURCE_DIR;
  return dir;
}

}  // namespace sasmc::test
