// Upstream's model_parameters.yml of the DFKI double pendulum (../shared/data/
// dfki_double_pendulum_sysid/), read with yaml-cpp into DfkiPhysical (core/dfki_arm.hpp).
// Strict: a missing, unknown, duplicate or non-numeric key is an InputError naming the file, the
// line and the key.
#pragma once

#include <string>

#include "sasmc/core/dfki_arm.hpp"

namespace sasmc {

DfkiPhysical load_dfki_parameters(const std::string& path);
inline DfkiArm load_dfki_arm(const std::string& path) { return DfkiArm::from_physical(load_dfki_parameters(path)); }

}  // namespace sasmc
