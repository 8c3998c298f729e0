// Internal to analysis/src/sweep/: what the estimators share (estimate.cpp: validation, the store,
// Monte Carlo, the command; estimate_subset.cpp; estimate_ce.cpp). Split by estimator so each file
// holds one algorithm.
#pragma once

#include <algorithm>
#include <cmath>
#include <iosfwd>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/estimate.hpp"

namespace sasmc::est {

constexpr double kUMin = 1e-16, kUMax = 1.0 - 1e-16;
double Phi(double z);
double Phi_inv(double u);
inline double log_phi(double z) { return -0.5 * z * z - 0.9189385332046727; }  // ln N(z; 0, 1)
double zq(double confidence);         // the two-sided normal quantile
double tq(double confidence, double df);  // the two-sided Student t quantile
std::vector<double> to_unit(const std::vector<double>& z);

EstimateResult subset_simulation(const RareEventProblem& p, const EstimateOptions& o, std::ostream& progress);
EstimateResult cross_entropy(const RareEventProblem& p, const EstimateOptions& o, std::ostream& progress);

}  // namespace sasmc::est
