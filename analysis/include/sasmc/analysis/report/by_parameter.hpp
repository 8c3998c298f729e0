// Groups of a sweep's samples along one parameter (sasmc summary --by, the report's sensitivity
// figure): its distinct values when it has at most 12 (a grid, a choice, an integer
// key), else `bins` groups of equal counts between quantiles.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "sasmc/analysis/report/sweep_table.hpp"

namespace sasmc {

struct ParameterGroups {
  std::string parameter;
  bool binned = false;
  std::vector<std::string> labels;  // "2", or "[0.5, 1.2)" for a bin
  std::vector<double> centers;      // the value, or the bin's median, for plots
  std::vector<long> sample;         // the store's samples, sorted
  std::vector<std::size_t> group;   // group[k]: the group of sample[k]
  // The group of sample i; npos when the store has no such sample.
  std::size_t group_of(long i) const {
    const auto it = std::lower_bound(sample.begin(), sample.end(), i);
    return it == sample.end() || *it != i ? static_cast<std::size_t>(-1) : group[static_cast<std::size_t>(it - sample.begin())];
  }
};

// InputError naming the store's parameters when `parameter` is none of them, or bins < 2.
ParameterGroups group_by(const SweepTable& t, const std::string& parameter, int bins = 5);

// The values of `metric` of `controller`'s runs that ran to the end, in group k.
std::vector<double> group_values(const SweepTable& t, const ParameterGroups& g, const std::string& controller,
                                 const std::string& metric, std::size_t k);

// Per controller and group: the runs, and those that diverged (the store's every row, whatever its status).
struct GroupRuns {
  std::size_t runs = 0, diverged = 0;
};
std::map<std::string, std::vector<GroupRuns>> runs_per_group(const SweepTable& t, const ParameterGroups& g);

}  // namespace sasmc
