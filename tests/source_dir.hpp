// The source tree's root, for tests and benchmarks that read the repository's scenarios and the
// shared data next to it. Only tests/source_dir.cpp is compiled with the absolute path
// (SASMC_SOURCE_DIR), so the other files' compile commands do not depend on where the clone is and
// a clone at another path hits the compiler cache.
#pragma once

#include <string>

namespace sasmc::test {

const std::string& source_dir();

}  // namespace sasmc::test
