// A sweep's store loaded for statistics (`summary`, `compare`, `report`): per controller and
// metric the values of runs with status ok, status counts, and the theorem-check observations.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

// One metric of one controller: its finite values of the runs that ran to the end (ok,
// failed_limit), by sample. Stored as a column aligned with the controller's runs (NaN where a run did
// not run to the end or the value is not finite), the runs' samples shared by the controller's
// columns: 8 bytes per run and metric. Iterates as (sample, value) pairs in sample order.
class MetricColumn {
 public:
  MetricColumn(std::shared_ptr<const std::vector<long>> sample, std::vector<double> value)
      : sample_(std::move(sample)), value_(std::move(value)) {
    for (const double v : value_) n_ += !std::isnan(v);
  }
  struct const_iterator {
    const MetricColumn* c;
    std::size_t k;
    std::pair<long, double> operator*() const { return {(*c->sample_)[k], c->value_[k]}; }
    const_iterator& operator++() {
      ++k;
      skip();
      return *this;
    }
    bool operator==(const const_iterator& o) const { return k == o.k; }
    void skip() {
      while (k < c->value_.size() && std::isnan(c->value_[k])) ++k;
    }
  };
  const_iterator begin() const {
    const_iterator it{this, 0};
    it.skip();
    return it;
  }
  const_iterator end() const { return {this, value_.size()}; }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  // The value of sample i, or NaN when it has none.
  double value_of(long i) const {
    const auto it = std::lower_bound(sample_->begin(), sample_->end(), i);
    return it == sample_->end() || *it != i ? std::nan("") : value_[static_cast<std::size_t>(it - sample_->begin())];
  }
  std::size_t count(long i) const { return !std::isnan(value_of(i)); }
  double at(long i) const { return value_of(i); }
  // Aligned access: the controller's runs (runs_of) and the value of run k (NaN: none).
  const std::vector<long>& runs() const { return *sample_; }
  const std::vector<double>& aligned() const { return value_; }

 private:
  std::shared_ptr<const std::vector<long>> sample_;
  std::vector<double> value_;
  std::size_t n_ = 0;
};

// The samples of the store with their parameter values, as columns.
struct SampleColumns {
  std::vector<long> index;                 // sorted
  std::vector<std::vector<double>> param;  // param[j][k]: parameter j of sample index[k]
  std::size_t size() const { return index.size(); }
};

// controller → metric → (sample → value) of the runs that ran to the end (ok, failed_limit); plus
// status counts. Read with ResultStore::columns(): the store's metrics column by column, once.
struct SweepTable {
  RunInfo info;
  SampleColumns samples;
  std::map<std::string, std::map<std::string, MetricColumn>> values;
  std::vector<std::string> metrics_left_out;  // in the store, not read (load_sweep_table's `metrics`)
  std::map<std::string, std::map<std::string, long>> status;  // controller → status → count
  std::map<std::string, long> runs;
  // Per controller its runs' samples (sorted) and their status codes (StoreColumns::kStatus).
  std::map<std::string, std::shared_ptr<const std::vector<long>>> run_samples;
  std::map<std::string, std::vector<unsigned char>> run_status;
  // Theorem checks (sweep.checks), from every run whatever its status:
  // controller → check → per sample (verdict code, tightness, margin).
  struct CheckObs {
    int verdict;
    double tightness, margin;
  };
  std::map<std::string, std::map<std::string, std::vector<CheckObs>>> checks;
};

// `metrics` non-empty: only those, and what the chatter rate, the checks and the DFKI arm's estimates
// need (Ldu[i], check.*, *_hat_final), are read.
inline SweepTable load_sweep_table(const std::string& db, const std::vector<std::string>& metrics = {}) {
  const ResultStore st = ResultStore::open(db);
  SweepTable t;
  t.info = st.run_info();
  std::function<bool(const std::string&)> keep;
  if (!metrics.empty())
    keep = [&](const std::string& m) {
      return std::find(metrics.begin(), metrics.end(), m) != metrics.end() || m.rfind("Ldu[", 0) == 0 || m.rfind("check.", 0) == 0 ||
             m.find("_hat_final") != std::string::npos;
    };
  StoreColumns cols = st.columns(keep);
  t.metrics_left_out = std::move(cols.left_out);
  t.samples.index = std::move(cols.sample);
  t.samples.param = std::move(cols.param);
  for (std::size_t c = 0; c < cols.controllers.size(); ++c) {
    auto& cc = cols.controllers[c];
    const std::string& name = t.info.controllers[c];
    if (cc.sample.empty()) continue;
    t.runs[name] = static_cast<long>(cc.sample.size());
    for (const unsigned char code : cc.status) ++t.status[name][StoreColumns::kStatus[code]];
    const auto runs = std::make_shared<const std::vector<long>>(std::move(cc.sample));
    t.run_samples[name] = runs;
    // Checks: check.NAME.verdict|tightness|margin of every run that has the check.
    std::map<std::string, std::array<const std::vector<double>*, 3>> ck;
    for (std::size_t m = 0; m < cc.metric_names.size(); ++m) {
      const std::string& k = cc.metric_names[m];
      if (k.rfind("check.", 0) != 0) continue;
      const auto dot = k.rfind('.');
      const std::string check = k.substr(6, dot - 6), field = k.substr(dot + 1);
      const int f = field == "verdict" ? 0 : field == "tightness" ? 1 : field == "margin" ? 2 : -1;
      if (f >= 0) ck[check][static_cast<std::size_t>(f)] = &cc.metric[m];
    }
    for (const auto& [check, fields] : ck) {
      auto& obs = t.checks[name][check];
      for (std::size_t k = 0; k < runs->size(); ++k) {
        SweepTable::CheckObs o{-1, std::nan(""), std::nan("")};
        bool present = false;
        for (std::size_t f = 0; f < 3; ++f)
          if (fields[f]) present = present || !std::isnan((*fields[f])[k]);
        if (!present) continue;
        if (fields[0] && std::isfinite((*fields[0])[k])) o.verdict = static_cast<int>((*fields[0])[k]);
        if (fields[1]) o.tightness = (*fields[1])[k];
        if (fields[2]) o.margin = (*fields[2])[k];
        obs.push_back(o);
      }
    }
    // Metrics of the runs that ran to the end: ok, and failed_limit (finite indices above a
    // [limits] threshold; leaving them out would bias every distribution low).
    for (std::size_t m = 0; m < cc.metric_names.size(); ++m) {
      std::vector<double>& v = cc.metric[m];
      for (std::size_t k = 0; k < v.size(); ++k)
        if (!(cc.status[k] == 0 || cc.status[k] == 3) || !std::isfinite(v[k])) v[k] = std::nan("");
      MetricColumn col(runs, std::move(v));
      if (!col.empty()) t.values[name].emplace(cc.metric_names[m], std::move(col));
    }
    t.run_status[name] = std::move(cc.status);
  }
  return t;
}

// InputError naming --metrics and the store's metrics when one of `metrics` is not in the store.
inline void check_metrics(const SweepTable& t, const std::vector<std::string>& metrics, const std::string& db) {
  std::set<std::string> known;
  for (const auto& [c, mm] : t.values)
    for (const auto& [k, v] : mm) known.insert(k);
  if (!known.empty()) known.insert(t.metrics_left_out.begin(), t.metrics_left_out.end());
  for (const auto& m : metrics)
    if (!known.empty() && !known.count(m)) {
      std::string all;
      for (const auto& k : known) all += (all.empty() ? "" : ", ") + k;
      throw InputError("--metrics", "\"" + m + "\"", "a metric of " + db + ": " + all);
    }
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
  std::vector<double> worst;
  for (const char* k : {"Ldu[1]", "Ldu[2]"})
    if (mm.count(k)) {
      const auto& v = mm.at(k).aligned();
      worst.resize(v.size(), -std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isnan(v[i])) worst[i] = std::max(worst[i], v[i]);
    }
  long chatter = 0;
  for (const double v : worst) chatter += v > threshold;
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

// The finite values of a column, in sample order.
inline std::vector<double> column(const MetricColumn& m) {
  std::vector<double> v;
  v.reserve(m.size());
  for (const double x : m.aligned())
    if (!std::isnan(x)) v.push_back(x);
  return v;
}

}  // namespace sasmc
