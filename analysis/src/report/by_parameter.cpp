// Groups along a parameter (by_parameter.hpp).
#include "sasmc/analysis/by_parameter.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "sasmc/analysis/stats.hpp"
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
  for (const auto& s : t.samples) distinct.insert(s.params[j]);
  char b[96];
  if (distinct.size() <= 12) {
    const std::vector<double> v(distinct.begin(), distinct.end());
    for (double x : v) {
      std::snprintf(b, sizeof b, "%.6g", x);
      g.labels.push_back(b);
      g.centers.push_back(x);
    }
    for (const auto& s : t.samples)
      g.group_of[s.index] = static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), s.params[j]) - v.begin());
    return g;
  }
  g.binned = true;
  std::vector<double> all;
  for (const auto& s : t.samples) all.push_back(s.params[j]);
  std::vector<double> edges;
  for (int k = 0; k <= bins; ++k) edges.push_back(stats::quantile(all, static_cast<double>(k) / bins));
  for (int k = 0; k < bins; ++k) {
    std::snprintf(b, sizeof b, k + 1 < bins ? "[%.4g, %.4g)" : "[%.4g, %.4g]", edges[static_cast<std::size_t>(k)],
                  edges[static_cast<std::size_t>(k) + 1]);
    g.labels.push_back(b);
  }
  std::vector<std::vector<double>> members(static_cast<std::size_t>(bins));
  for (const auto& s : t.samples) {
    const double x = s.params[j];
    std::size_t k = static_cast<std::size_t>(std::upper_bound(edges.begin() + 1, edges.end() - 1, x) - (edges.begin() + 1));
    k = std::min(k, static_cast<std::size_t>(bins - 1));
    g.group_of[s.index] = k;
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
      if (const auto it = g.group_of.find(i); it != g.group_of.end() && it->second == k) v.push_back(x);
  return v;
}

std::map<std::string, std::vector<GroupRuns>> runs_per_group(const std::string& db, const ParameterGroups& g) {
  std::map<std::string, std::vector<GroupRuns>> out;
  for (const auto& r : ResultStore::open(db).results()) {
    const auto it = g.group_of.find(r.sample);
    if (it == g.group_of.end()) continue;
    auto& v = out[r.controller];
    v.resize(g.labels.size());
    ++v[it->second].runs;
    v[it->second].diverged += r.status == "diverged";
  }
  return out;
}

}  // namespace sasmc
