// Groups of a sweep's samples along one parameter (sasmc summary --by, the report's sensitivity
// figure; issue 18, item 5): its distinct values when it has at most 12 (a grid, a choice, an integer
// key), else `bins` groups of equal counts between quantiles.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep_table.hpp"

namespace sasmc {

struct ParameterGroups {
  std::string parameter;
  bool binned = false;
  std::vector<std::string> labels;  // "2", or "[0.5, 1.2)" for a bin
  std::vector<double> centers;      // the value, or the bin's median, for plots
  std::map<long, std::size_t> group_of;  // sample -> group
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
std::map<std::string, std::vector<GroupRuns>> runs_per_group(const std::string& db, const ParameterGroups& g);

}  // namespace sasmc
