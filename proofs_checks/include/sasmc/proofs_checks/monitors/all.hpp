// evaluate_checks (checks.hpp) with every group of checks: include this where a model other than
// sasmc's own (Scara2, DfkiArm: compiled in the library) calls evaluate_checks.
#pragma once

#include "sasmc/proofs_checks/monitors/adaptive.hpp"
#include "sasmc/proofs_checks/monitors/conformance.hpp"
#include "sasmc/proofs_checks/monitors/evaluate.hpp"
#include "sasmc/proofs_checks/monitors/properties.hpp"
#include "sasmc/proofs_checks/monitors/sliding.hpp"
