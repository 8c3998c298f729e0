// Default folders of the source tree the command line falls back to: the shipped scenarios and the
// shared DFKI data. Only analysis/src/source_paths.cpp is compiled with the absolute paths, so no
// other file's compile command depends on where the clone is (ccache hits in a clone at another
// path).
#pragma once

#include <string>

namespace sasmc {

const std::string& default_scenario_dir();  // scenarios/ of the source tree
const std::string& default_dfki_dir();      // ../shared/data/dfki_double_pendulum_sysid next to it

}  // namespace sasmc
