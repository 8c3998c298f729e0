// Internal to analysis/src/sweep/: a number as a person writes it (6 significant digits), for the
// texts of failure conditions and of the estimators' stops.
#pragma once

#include <cstdio>
#include <string>

namespace sasmc {

inline std::string short_value(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace sasmc
