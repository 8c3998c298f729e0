// A sweep's store loaded for statistics (`summary`, `compare`, `report`): per controller and
// metric the values of runs with status ok, status counts, and the theorem-check observations.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "sasmc/analysis/store.hpp"

namespace sasmc {

// controller → metric → (sample → value) of the runs that ran to the end (ok, failed_limit); plus
// status counts.
struct SweepTable {
  RunInfo info;
  std::vector<SampleRow> samples;
  std::map<std::string, std::map<std::string, std::map<long, double>>> values;
  std::map<std::string, std::map<std::string, long>> status;  // controller → status → count
  std::map<std::string, long> runs;
  // Theorem checks (sweep.checks), from every run whatever its status:
  // controller → check → per sample (verdict code, tightness, margin).
  struct CheckObs {
    int verdict;
    double tightness, margin;
  };
  std::map<std::string, std::map<std::string, std::vector<CheckObs>>> checks;
};

inline SweepTable load_sweep_table(const std::string& db) {
  const ResultStore st = ResultStore::open(db);
  SweepTable t;
  t.info = st.run_info();
  t.samples = st.samples();
  for (const auto& r : st.results()) {
    ++t.runs[r.controller];
    ++t.status[r.controller][r.status];
    std::map<std::string, SweepTable::CheckObs> ck;
    for (const auto& [k, v] : r.metrics) {
      if (k.rfind("check.", 0) != 0) continue;
      const auto dot = k.rfind('.');
      const std::string name = k.substr(6, dot - 6), field = k.substr(dot + 1);
      auto& c = ck.try_emplace(name, SweepTable::CheckObs{-1, std::nan(""), std::nan("")}).first->second;
      if (field == "verdict") c.verdict = std::isfinite(v) ? static_cast<int>(v) : -1;
      else if (field == "tightness") c.tightness = v;
      else if (field == "margin") c.margin = v;
    }
    for (const auto& [name, c] : ck) t.checks[r.controller][name].push_back(c);
    // Metrics of the runs that ran to the end: ok, and failed_limit (finite indices above a
    // [limits] threshold; leaving them out would bias every distribution low).
    if (r.status != "ok" && r.status != "failed_limit") continue;
    for (const auto& [k, v] : r.metrics)
      if (std::isfinite(v)) t.values[r.controller][k][r.sample] = v;
  }
  return t;
}

// Runs of a controller with the given status.
inline long status_count(const SweepTable& t, const std::string& controller, const std::string& status) {
  auto it = t.status.find(controller);
  if (it == t.status.end()) return 0;
  auto jt = it->second.find(status);
  return jt == it->second.end() ? 0 : jt->second;
}

// Ok runs of a controller that chatter: max_i L[Δu_i] > threshold.
inline long chatter_count(const SweepTable& t, const std::string& controller, double threshold) {
  if (!t.values.count(controller)) return 0;
  const auto& mm = t.values.at(controller);
  std::map<long, double> worst;
  for (const char* k : {"Ldu[1]", "Ldu[2]"})
    if (mm.count(k))
      for (const auto& [i, v] : mm.at(k)) worst[i] = std::max(worst[i], v);
  long chatter = 0;
  for (const auto& [i, v] : worst) chatter += v > threshold;
  return chatter;
}

// The unit of a store metric (the indices of 6-2, the estimate, the checks' fields).
inline std::string metric_unit(const std::string& m) {
  const std::string base = m.substr(0, m.find('['));
  if (base == "L2_e" || base == "eM" || base == "eF" || base == "Lef") return "rad";
  if (base == "Lu" || base == "Ldu") return "N*m";
  if (base == "mp_hat_final") return "kg";
  // The DFKI arm's base parameters (dfki_arm.hpp): inertias, and the gravity terms g1, g2.
  if (base == "a_hat_final" || base == "b_hat_final" || base == "d_hat_final" || base == "p3_hat_final") return "kg*m^2";
  if (base == "g1_hat_final" || base == "g2_hat_final") return "N*m";
  if (base == "xi_max") return "rad/s";
  if (m.rfind("check.", 0) == 0) {
    const std::string field = m.substr(m.rfind('.') + 1);
    return field == "verdict" ? "code" : field == "tightness" ? "observed/bound" : "the bound's unit";
  }
  return "-";
}

// The unit of a sweep parameter, for axis labels: the aliases' and the common key paths' (s, kg,
// samples, ...; "1" when dimensionless), else "the scenario file's unit" (scenarios/README.md lists
// every key's).
inline std::string parameter_unit(const std::string& name) {
  static const std::map<std::string, std::string> units = {
      {"payload", "kg"}, {"m_p_hat0", "kg"}, {"h_f", "N*m"}, {"rho", "1"}, {"noise_std", "rad"}, {"omega_f", "rad/s"},
      {"zeta_f", "1"}, {"friction_scale", "1"}, {"velocity_cutoff_hz", "Hz"}, {"robot.payload", "kg"},
      {"design.m_p_hat0", "kg"}, {"design.h_f", "N*m"}, {"simulation.dt", "s"}, {"simulation.T_f", "s"},
      {"actuator.delay", "samples"}, {"flexible_mode.omega_f", "rad/s"}, {"flexible_mode.zeta_f", "1"},
      {"sensor.velocity_cutoff_hz", "Hz"}, {"payload_step.time", "s"}, {"payload_step.payload", "kg"}};
  if (const auto it = units.find(name); it != units.end()) return it->second;
  const auto leaf = name.substr(name.find_last_of('.') + 1);
  if (leaf.rfind("frequency_hz", 0) == 0) return "Hz";
  if (leaf.rfind("F_c", 0) == 0 || leaf.rfind("tau_max", 0) == 0) return "N*m";
  return "the scenario file's unit";
}

inline std::vector<double> column(const std::map<long, double>& m) {
  std::vector<double> v;
  for (const auto& [i, x] : m) v.push_back(x);
  return v;
}

}  // namespace sasmc
