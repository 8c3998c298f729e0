#include "sasmc/core/errors.hpp"

#include <cmath>

namespace sasmc {

InputError::InputError(const std::string& field, const std::string& value, const std::string& expected)
    : std::invalid_argument(field + " = " + value + ": expected " + expected), field_(field), value_(value),
      expected_(expected) {}

std::string format_value(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void require_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) throw InputError(field, format_value(v), "a finite number");
}

void require_positive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) throw InputError(field, format_value(v), "a finite number > 0");
}

void require_nonnegative(const std::string& field, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) throw InputError(field, format_value(v), "a finite number >= 0");
}

}  // namespace sasmc
