// Groups along a parameter (by_parameter.hpp).
#include "sasmc/analysis/report/by_parameter.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "sasmc/analysis/stats/stats.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

ParameterGroups group_by(const SweepTable& t, const std::string& parameter, int bins) {
  const auto& names = t.info.parameters;
  const auto it = std::find(names.begin(), names.end(), parameter);
  if (it == names.end()) {
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    throw InputError("--by", "\"" + parameter + "\"", names.empty() ? "a parameter of the store (it has none)"
                                                                    : "a parameter of the store: " + all);
  }
  if (bins < 2) throw InputError("--bins", std::to_string(bins), "an integer >= 2");
  const auto j = static_cast<std::size_t>(it - names.begin());
  ParameterGroups g;
  g.parameter = parameter;
  std::set<double> distinct;
  const std::vector<double>& x_of = t.samples.param[j];
  const std::size_t n = t.samples.size();
  g.sample = t.samples.index;
  g.group.assign(n, 0);
  for (const double x : x_of) distinct.insert(x);
  char b[96];
  if (distinct.size() <= 12) {
    const std::vector<double> v(distinct.begin(), distinct.end());
    for (double x : v) {
      std::snprintf(b, sizeof b, "%.6g", x);
      g.labels.push_back(b);
      g.centers.push_back(x);
    }
    for (std::size_t k = 0; k < n; ++k)
      g.group[k] = static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), x_of[k]) - v.begin());
    return g;
  }
  g.binned = true;
  const std::vector<double>& all = x_of;
  std::vector<double> edges;
  for (int k = 0; k <= bins; ++k) edges.push_back(stats::quantile(all, static_cast<double>(k) / bins));
  for (int k = 0; k < bins; ++k) {
    std::snprintf(b, sizeof b, k + 1 < bins ? "[%.4g, %.4g)" : "[%.4g, %.4g]", edges[static_cast<std::size_t>(k)],
                  edges[static_cast<std::size_t>(k) + 1]);
    g.labels.push_back(b);
  }
  std::vector<std::vector<double>> members(static_cast<std::size_t>(bins));
  for (std::size_t kk = 0; kk < n; ++kk) {
    const double x = x_of[kk];
    std::size_t k = static_cast<std::size_t>(std::upper_bound(edges.begin() + 1, edges.end() - 1, x) - (edges.begin() + 1));
    k = std::min(k, static_cast<std::size_t>(bins - 1));
    g.group[kk] = k;
    members[k].push_back(x);
  }
  for (const auto& m : members) g.centers.push_back(m.empty() ? 0.0 : stats::quantile(m, 0.5));
  return g;
}

std::vector<double> group_values(const SweepTable& t, const ParameterGroups& g, const std::string& controller,
                                 const std::string& metric, std::size_t k) {
  std::vector<double> v;
  if (t.values.count(controller) && t.values.at(controller).count(metric))
    for (const auto& [i, x] : t.values.at(controller).at(metric))
      if (g.group_of(i) == k) v.push_back(x);
  return v;
}

std::map<std::string, std::vector<GroupRuns>> runs_per_group(const SweepTable& t, const ParameterGroups& g) {
  std::map<std::string, std::vector<GroupRuns>> out;
  for (const auto& [c, samples] : t.run_samples) {
    const auto& status = t.run_status.at(c);
    auto& v = out[c];
    v.resize(g.labels.size());
    for (std::size_t k = 0; k < samples->size(); ++k) {
      const std::size_t grp = g.group_of((*samples)[k]);
      if (grp >= v.size()) continue;
      ++v[grp].runs;
      v[grp].diverged += std::string(StoreColumns::kStatus[status[k]]) == "diverged";
    }
  }
  return out;
}

}  // namespace sasmc
