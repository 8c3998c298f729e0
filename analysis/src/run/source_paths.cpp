#include "sasmc/analysis/run/source_paths.hpp"

#ifndef SASMC_SCENARIO_DIR
#define SASMC_SCENARIO_DIR "scenarios"
#endif
#ifndef SASMC_DFKI_DIR
#define SASMC_DFKI_DIR "../shared/data/dfki_double_pendulum_sysid"
#endif

namespace sasmc {

const std::string& default_scenario_dir() {
  static const std::string dir = SASMC_SCENARIO_DIR;
  return dir;
}

const std::string& default_dfki_dir() {
  static const std::string dir = SASMC_DFKI_DIR;
  return dir;
}

}  // namespace sasmc
