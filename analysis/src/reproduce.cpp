#include "sasmc/analysis/reproduce.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/output.hpp"

namespace sasmc {

std::vector<std::pair<std::string, double>> flatten(const ScaraIndices& x) {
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
  v.emplace_back("mp_hat_final", x.beta_hat_E_final[0]);
  v.emplace_back("xi_max", x.xi_max);
  return v;
}

double relative_difference(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::infinity();
  const double s = std::max(std::abs(a), std::abs(b));
  return s == 0.0 ? 0.0 : std::abs(a - b) / s;
}

ScaraRun run_case(const PaperSim& sim, const PaperSimCase& c, const SimOptions& opt) {
  const Controller<Scara2> ctrl(c.controller);
  return simulate(sim.plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, opt);
}

ConvergenceReport verify_convergence(const PaperSim& sim, const PaperSimCase& c, const SimOptions& opt,
                                     const ScaraRun& base, double contract) {
  ConvergenceReport rep;
  rep.case_name = c.name;
  SimOptions fine = opt;
  fine.record = false;
  fine.integrator = opt.integrator.refined();
  const ScaraRun refined = run_case(sim, c, fine);
  if (base.status != RunStatus::ok || refined.status != RunStatus::ok) {
    rep.verdict = "failed";
    rep.worst_rel = std::numeric_limits<double>::infinity();
    return rep;
  }
  // The same run with q(0) moved by 1e-12 rad: how much the loop itself amplifies tiny differences.
  SimOptions pert = opt;
  pert.record = false;
  const Controller<Scara2> ctrl(c.controller);
  Vec<2> q0p = sim.q0;
  q0p.array() += 1e-12;
  const ScaraRun perturbed = simulate(sim.plant, ctrl, sim.trajectory, q0p, sim.q0_dot, pert);

  const auto a = flatten(base.indices), b = flatten(refined.indices), p = flatten(perturbed.indices);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = relative_difference(a[i].second, b[i].second);
    if (d > rep.worst_rel || rep.worst_index.empty()) {
      rep.worst_rel = d;
      rep.worst_index = a[i].first;
    }
    if (d > contract) {
      if (relative_difference(a[i].second, p[i].second) > contract) rep.sensitive_indices.push_back(a[i].first);
      else rep.unconverged_indices.push_back(a[i].first);
    }
  }
  rep.verdict = !rep.unconverged_indices.empty() ? "not converged"
                : !rep.sensitive_indices.empty() ? "sensitive"
                                                 : "converged";
  return rep;
}

int reproduce_paper_sim(const ReproduceOptions& o, std::ostream& out) {
  const auto t_start = std::chrono::steady_clock::now();
  const PaperSim sim = paper_sim(o.design, o.true_payload);
  SimOptions opt = o.sim;
  opt.record = !o.csv_dir.empty();

  CaseResults results;
  std::vector<std::pair<std::string, ScaraRun>> runs;
  for (const auto& c : sim.cases) {
    runs.emplace_back(c.name, run_case(sim, c, opt));
    results[c.name] = runs.back().second.indices;
  }
  int code = 0;

  out << "sasmc reproduce paper-sim: Yao & Tomizuka (1996), section 6-4\n";
  out << "  loop " << to_string(opt.mode) << ", dT = " << opt.dt << " s, delay " << opt.delay
      << " sample(s), T_f = " << opt.T_f << " s, integrator " << to_string(opt.integrator.stepper);
  if (opt.integrator.stepper == StepperKind::rk4) out << " x" << opt.integrator.substeps << " per sample";
  else out << " (abs " << opt.integrator.abs_tol << ", rel " << opt.integrator.rel_tol << ")";
  out << "\n  true m_p = " << o.true_payload << " kg, controller h_f = " << o.design.h_f
      << ", m_p_hat(0) = " << o.design.m_p_hat0 << " kg\n\n";
  print_index_table(out, runs);

  for (const auto& [name, r] : runs)
    if (r.status != RunStatus::ok) {
      out << "CHECK FAIL  " << name << ": " << to_string(r.status) << " at t = " << r.t_end << " s (" << r.reason << ")\n";
      code = 1;
    }

  if (code == 0) {
    out << "\nClaims of 6-4 (thresholds: final error <= 0.1 x min SSMC, |m_p_hat - m_p| <= 0.06 kg, effort within 10%):\n";
    for (const auto& c : check_paper_claims(results, o.true_payload)) {
      out << (c.pass ? "PASS" : "FAIL") << "  claim " << c.id << ": " << c.statement << "\n";
      for (const auto& d : c.details) out << "    " << d << "\n";
      if (!c.pass) code = 1;
    }
  }

  if (o.verify_convergence) {
    out << "\nAccuracy contract: every index within " << o.contract << " relative of a run with "
        << (opt.integrator.stepper == StepperKind::rk4 ? "half the step" : "tenfold tighter tolerance") << "\n";
    double worst = 0.0;
    for (std::size_t i = 0; i < sim.cases.size(); ++i) {
      const auto rep = verify_convergence(sim, sim.cases[i], opt, runs[i].second, o.contract);
      worst = std::max(worst, rep.worst_rel);
      char line[256];
      std::snprintf(line, sizeof line, "  %-11s worst %.3e (%s): %s", rep.case_name.c_str(), rep.worst_rel,
                    rep.worst_index.c_str(), rep.verdict.c_str());
      out << line;
      if (!rep.sensitive_indices.empty()) {
        out << " (a 1e-12 rad change of q(0) also moves these beyond the contract):";
        for (const auto& s : rep.sensitive_indices) out << ' ' << s;
      }
      if (!rep.unconverged_indices.empty()) {
        out << "; NOT converged:";
        for (const auto& s : rep.unconverged_indices) out << ' ' << s;
      }
      out << "\n";
      if (rep.verdict == "not converged" || rep.verdict == "failed") code = 1;
    }
    char line[96];
    std::snprintf(line, sizeof line, "  worst relative difference over all cases: %.3e\n", worst);
    out << line;
  }

  if (!o.json_path.empty()) write_json(o.json_path, runs);
  if (!o.csv_dir.empty()) write_csv_dir(o.csv_dir, runs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  char line[64];
  std::snprintf(line, sizeof line, "\nwall time %.3f s\n", wall);
  out << line;
  return code;
}

}  // namespace sasmc
