#include "sasmc/core/closed_loop.hpp"

namespace sasmc {

StepperKind parse_stepper(const std::string& field, const std::string& s) {
  if (s == "rk4") return StepperKind::rk4;
  if (s == "rkck54") return StepperKind::rkck54;
  if (s == "dopri5") return StepperKind::dopri5;
  if (s == "rkf78") return StepperKind::rkf78;
  throw InputError(field, "\"" + s + "\"", "one of rk4, rkck54, dopri5, rkf78");
}

LoopMode parse_loop_mode(const std::string& field, const std::string& s) {
  if (s == "sampled") return LoopMode::sampled;
  if (s == "continuous") return LoopMode::continuous;
  throw InputError(field, "\"" + s + "\"", "sampled or continuous");
}

}  // namespace sasmc
