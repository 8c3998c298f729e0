// The source tree's root, for tests and benchmarks that read the repository's scenarios and the
// shared data next to it. Only tests/source_dir.cpp is compiled with the absolute path
// (SASMC_SOURCE_DIR), so the other files' compile commands do not depend on where the clone is and
// a clone at another path hits the compiler cache.
#pragma once

#include <string>

namespace sasmc::test {

const std::string& source_dir();

// A fresh, empty folder of this process for one test: TMPDIR/sasmc_test_NAME_PID, emptied if it was
// there. The process id keeps two test runs at once (a CI clone beside a developer's build, ctest
// --parallel across binaries) out of each other's files.
std::string scratch_dir(const std::string& name);

}  // namespace sasmc::test
