// The runs of a set-up (reproduce.hpp): one case through the lanes or the generic loop, all cases in
// parallel, the convergence verification.
#include "sasmc/analysis/run/reproduce.hpp"

#include <array>
#include <cctype>
#include <algorithm>
#include <exception>
#include <functional>
#include <optional>
#include <span>

#include <tbb/parallel_for.h>

#include "sasmc/core/lanes.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>

namespace sasmc {

namespace {
// The indices every model has (metrics.hpp), with `beta_hat` naming β̂_E(T_f)'s entries.
template <int KE>
std::vector<std::pair<std::string, double>> flatten_indices(const Indices<2, KE>& x, const std::array<const char*, KE>& beta_hat) {
  std::vector<std::pair<std::string, double>> v;
  v.emplace_back("L2_e", x.L2_e);
  auto per_joint = [&](const char* key, const Vec<2>& a) {
    for (int i = 0; i < 2; ++i) v.emplace_back(std::string(key) + "[" + std::to_string(i + 1) + "]", a[i]);
  };
  per_joint("eM", x.eM);
  per_joint("eF", x.eF);
  per_joint("Lef", x.Lef);
  per_joint("Lu", x.Lu);
  per_joint("Ldu", x.Ldu);
  for (int j = 0; j < KE; ++j) v.emplace_back(beta_hat[static_cast<std::size_t>(j)], x.beta_hat_E_final[j]);
  v.emplace_back("xi_max", x.xi_max);
  return v;
}
}  // namespace

std::vector<std::pair<std::string, double>> flatten(const ScaraIndices& x) { return flatten_indices<1>(x, {"mp_hat_final"}); }

std::vector<std::pair<std::string, double>> flatten(const Indices<2, DfkiArm::kE>& x) {
  return flatten_indices<DfkiArm::kE>(
      x, {"a_hat_final", "b_hat_final", "d_hat_final", "p3_hat_final", "g1_hat_final", "g2_hat_final"});
}

const std::vector<std::string>& index_names(const std::string& model) {
  auto names = [](const auto& flat) {
    std::vector<std::string> v;
    for (const auto& [k, x] : flat) v.push_back(k);
    return v;
  };
  static const std::vector<std::string> scara = names(flatten(ScaraIndices::nan()));
  static const std::vector<std::string> dfki = names(flatten(Indices<2, DfkiArm::kE>::nan()));
  if (model == "dfki") return dfki;
  return scara;
}

double relative_difference(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::infinity();
  const double s = std::max(std::abs(a), std::abs(b));
  return s == 0.0 ? 0.0 : std::abs(a - b) / s;
}

ScaraRun run_case_generic(const RunSetup& setup, const RunCase& c, const SimOptions& opt) {
  const Controller<Scara2> ctrl(c.controller);
  return simulate(setup.plant, ctrl, setup.trajectory, setup.q0, setup.q0_dot, opt);
}

// The one place `run`, `reproduce`, the reports and the Python module choose a loop: by what the run
// is (lanes::unsupported()), never by what is kept of it (opt.record).
ScaraRun run_case(const RunSetup& setup, const RunCase& c, const SimOptions& opt) {
  if (!lanes::unsupported(setup.plant, c.controller, opt).empty()) return run_case_generic(setup, c, opt);
  const lanes::Job j{&setup.plant, &c.controller, setup.q0, setup.q0_dot};
  lanes::validate(j, opt);
  return std::move(lanes::run(1, setup.trajectory, opt, std::span(&j, 1))[0]);
}

std::vector<NamedRun> run_all(const RunSetup& setup, const SimOptions& opt) {
  std::vector<std::optional<ScaraRun>> got(setup.cases.size());
  std::vector<std::exception_ptr> err(setup.cases.size());
  tbb::parallel_for(std::size_t{0}, setup.cases.size(), [&](std::size_t i) {
    try {
      got[i] = run_case(setup, setup.cases[i], opt);
    } catch (...) {
      err[i] = std::current_exception();
    }
  });
  std::vector<NamedRun> runs;
  for (std::size_t i = 0; i < setup.cases.size(); ++i) {
    if (err[i]) std::rethrow_exception(err[i]);  // the first case's error, as a sequential loop
    runs.emplace_back(setup.cases[i].name, std::move(*got[i]));
  }
  return runs;
}

std::vector<FlatRun> run_flat(const Scenario& sc, const std::vector<std::string>& controllers) {
  auto wanted = [&](const std::string& name) {
    return controllers.empty() || std::find(controllers.begin(), controllers.end(), name) != controllers.end();
  };
  auto flat = [](const std::string& name, const auto& run) {
    FlatRun f;
    f.name = name;
    f.status = run.status;
    f.t_end = run.t_end;
    f.reason = run.reason;
    f.indices = flatten(run.indices);
    return f;
  };
  std::vector<std::function<FlatRun()>> jobs;
  std::optional<RunSetup> scara;
  std::optional<DfkiRunSetup> dfki;
  if (sc.model == "dfki") {
    dfki = make_dfki_setup(sc);
    for (const auto& c : dfki->cases)
      if (wanted(c.name)) jobs.push_back([&, c] { return flat(c.name, run_dfki_case(*dfki, c, dfki->options)); });
  } else {
    scara = make_setup(sc);
    for (const auto& c : scara->cases)
      if (wanted(c.name)) jobs.push_back([&, c] { return flat(c.name, run_case(*scara, c, scara->options)); });
  }
  std::vector<std::optional<FlatRun>> got(jobs.size());
  std::vector<std::exception_ptr> err(jobs.size());
  tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
    try {
      got[i] = jobs[i]();
    } catch (...) {
      err[i] = std::current_exception();
    }
  });
  std::vector<FlatRun> runs;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (err[i]) std::rethrow_exception(err[i]);
    runs.push_back(std::move(*got[i]));
  }
  return runs;
}

ConvergenceReport verify_convergence(const RunSetup& setup, const RunCase& c, const SimOptions& opt,
                                     const ScaraRun& base, double contract) {
  ConvergenceReport rep;
  rep.case_name = c.name;
  SimOptions fine = opt;
  fine.record = false;
  fine.integrator = opt.integrator.refined();
  const ScaraRun refined = run_case(setup, c, fine);
  if (base.status != RunStatus::ok || refined.status != RunStatus::ok) {
    rep.verdict = "failed";
    rep.worst_rel = std::numeric_limits<double>::infinity();
    return rep;
  }
  // The probe: the same run with q(0) moved by 1e-12 rad and a ±δ jitter of q after every sample
  // interval, δ the size of the refined run's own error (1e-12 rad for rk4, the refined absolute
  // tolerance otherwise). An index that this moves beyond the contract is not determined at that
  // level by any integration (the loop amplifies such differences: chattering, quantisation
  // levels that flip): "sensitive". One that it does not move is "not converged".
  SimOptions pert = opt;
  pert.record = false;
  pert.state_jitter = opt.integrator.stepper == StepperKind::rk4 ? 1e-12 : std::max(1e-12, fine.integrator.abs_tol);
  rep.perturbation = pert.state_jitter;
  RunSetup moved = setup;
  moved.q0.array() += 1e-12;
  const auto p = flatten(run_case(moved, c, pert).indices);

  // A quantised sensor or DAC makes the indices discontinuous in the plant state: a difference of
  // any size can flip a count, so no integration meets the contract; such indices are sensitive.
  const auto& fx = setup.plant.effects;
  const bool quantised = opt.mode == LoopMode::sampled && (fx.sensor.quantised() || fx.actuator.dac_bits > 0);
  const auto a = flatten(base.indices), b = flatten(refined.indices);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = relative_difference(a[i].second, b[i].second);
    if (d > rep.worst_rel || rep.worst_index.empty()) {
      rep.worst_rel = d;
      rep.worst_index = a[i].first;
    }
    if (d > contract)
      (quantised || relative_difference(a[i].second, p[i].second) > contract ? rep.sensitive_indices
                                                                              : rep.unconverged_indices)
          .push_back(a[i].first);
  }
  rep.quantised = quantised;
  rep.verdict = !rep.unconverged_indices.empty() ? "not converged"
                : !rep.sensitive_indices.empty() ? "sensitive"
                                                 : "converged";
  return rep;
}

}  // namespace sasmc
