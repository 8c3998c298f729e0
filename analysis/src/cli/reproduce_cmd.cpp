// sasmc reproduce and sasmc run (reproduce_cmd.hpp): the runs of reproduce.hpp, the claims, the
// outputs and the reproduction report.
#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"

#include <type_traits>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <ostream>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/report/report.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/hw_replay/run_log.hpp"

namespace sasmc {

namespace {

void print_header(std::ostream& out, const std::string& title, const RunSetup& s, const SimOptions& opt) {
  out << title << "\n";
  out << "  loop " << to_string(opt.mode) << ", dT = " << opt.dt << " s, delay " << opt.delay
      << " sample(s), T_f = " << opt.T_f << " s, integrator " << to_string(opt.integrator.stepper);
  if (opt.integrator.stepper == StepperKind::rk4) out << " x" << opt.integrator.substeps << " per sample";
  else out << " (abs " << opt.integrator.abs_tol << ", rel " << opt.integrator.rel_tol << ")";
  out << "\n  true m_p = " << s.true_payload << " kg, controller h_f = " << s.design.h_f
      << ", m_p_hat(0) = " << s.design.m_p_hat0 << " kg\n\n";
}

// Prints failures of runs; returns true when all ran to T_f.
bool print_statuses(std::ostream& out, const std::vector<NamedRun>& runs) {
  bool all = true;
  for (const auto& [name, r] : runs)
    if (r.status != RunStatus::ok) {
      out << "  " << name << ": " << to_string(r.status) << " at t = " << r.t_end << " s (" << r.reason << ")\n";
      all = false;
    }
  return all;
}

// --verify-convergence; returns false when an index is not converged.
bool check_convergence(std::ostream& out, const RunSetup& s, const SimOptions& opt, const std::vector<NamedRun>& runs,
                       double contract) {
  out << "\nAccuracy contract: every index within " << contract << " relative of a run with "
      << (opt.integrator.stepper == StepperKind::rk4 ? "half the step" : "tenfold tighter tolerance") << "\n";
  double worst = 0.0;
  bool ok = true;
  for (std::size_t i = 0; i < s.cases.size(); ++i) {
    const auto rep = verify_convergence(s, s.cases[i], opt, runs[i].second, contract);
    worst = std::max(worst, rep.worst_rel);
    char line[256];
    std::snprintf(line, sizeof line, "  %-11s worst %.3e (%s): %s", rep.case_name.c_str(), rep.worst_rel,
                  rep.worst_index.c_str(), rep.verdict.c_str());
    out << line;
    if (!rep.sensitive_indices.empty()) {
      char buf[128];
      if (rep.quantised)
        std::snprintf(buf, sizeof buf, " (quantised sensor/DAC: indices discontinuous in the state):");
      else
        std::snprintf(buf, sizeof buf, " (moved beyond the contract by a %.0e rad jitter of q, the refined run's error):",
                      rep.perturbation);
      out << buf;
      for (const auto& x : rep.sensitive_indices) out << ' ' << x;
    }
    if (!rep.unconverged_indices.empty()) {
      out << "; NOT converged:";
      for (const auto& x : rep.unconverged_indices) out << ' ' << x;
    }
    out << "\n";
    if (rep.verdict == "not converged" || rep.verdict == "failed") ok = false;
  }
  char line[96];
  std::snprintf(line, sizeof line, "  worst relative difference over all cases: %.3e\n", worst);
  out << line;
  return ok;
}

void print_claims(std::ostream& out, const std::vector<ClaimResult>& claims, int& code) {
  for (const auto& c : claims) {
    out << (c.pass ? "PASS" : "FAIL") << "  claim " << c.id << ": " << c.statement << "\n";
    for (const auto& d : c.details) out << "    " << d << "\n";
    if (!c.pass) code = 1;
  }
}

void write_outputs(const OutputOptions& o, const std::vector<NamedRun>& runs) {
  if (!o.json_path.empty()) write_json(o.json_path, runs);
  if (!o.csv_dir.empty()) write_csv_dir(o.csv_dir, runs);
}

// The text is the reproduction's; with --report DIR the same text and the runs' figures go to the
// report (report.hpp), whose path the text then ends with.
void finish(Reproduction& r, const std::ostringstream& text, const OutputOptions& o, const std::string& scenario,
            const RunSetup& setup, const SimOptions& opt) {
  r.text = text.str();
  if (o.report_dir.empty()) return;
  report::ReproduceReport rep;
  rep.scenario = scenario;
  rep.setup = &setup;
  rep.options = opt;
  rep.runs = r.runs;
  rep.text = r.text;
  r.report = report::reproduce_report(rep, o.report_dir);
  r.text += "report: " + r.report + "\n";
}

void print_wall(std::ostream& out, std::chrono::steady_clock::time_point t0) {
  char line[64];
  std::snprintf(line, sizeof line, "\nwall time %.3f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  out << line;
}

CaseResults to_results(const std::vector<NamedRun>& runs) {
  CaseResults r;
  for (const auto& [name, run] : runs) r[name] = run.indices;
  return r;
}

}  // namespace

Reproduction reproduce_paper_sim(const ReproduceOptions& o) {
  std::ostringstream out;
  const auto t0 = std::chrono::steady_clock::now();
  const RunSetup sim = paper_sim(o.design, o.true_payload);
  SimOptions opt = o.sim;
  opt.record = o.record || !o.csv_dir.empty() || !o.report_dir.empty();
  Reproduction r;
  r.runs = run_all(sim, opt);
  print_header(out, "sasmc reproduce paper-sim: Yao & Tomizuka (1996), section 6-4", sim, opt);
  print_index_table(out, r.runs);
  if (!print_statuses(out, r.runs)) r.code = 1;
  if (r.code == 0 && o.check_claims) {
    out << "\nClaims of 6-4 (thresholds: final error <= 0.1 x min SSMC, |m_p_hat - m_p| <= 0.06 kg, effort within 10%):\n";
    r.claims = check_paper_claims(to_results(r.runs), o.true_payload);
    print_claims(out, r.claims, r.code);
  }
  if (o.verify_convergence && !check_convergence(out, sim, opt, r.runs, o.contract)) r.code = 1;
  write_outputs(o, r.runs);
  print_wall(out, t0);
  finish(r, out, o, "paper-sim (section 6-4)", sim, opt);
  return r;
}

int reproduce_paper_sim(const ReproduceOptions& o, std::ostream& out) {
  const Reproduction r = reproduce_paper_sim(o);
  out << r.text;
  return r.code;
}

namespace {

// One log per controller: FILE as given for one controller, FILE with ".<controller>" before its
// extension for several (characters other than letters, digits, '-' and '_' become '_').
std::string run_log_path(const std::string& path, const std::string& controller, bool several) {
  if (!several) return path;
  std::string name;
  for (char c : controller) name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + "." + name;
  return path.substr(0, dot) + "." + name + path.substr(dot);
}

// The logs are the generic loop's runs (run_case_generic: simulate(), glibc's libm), whose torques
// `sasmc replay` reproduces bit for bit through Controller::evaluate; the printed and written numbers
// stay the lanes' (run_case), log or not. Until the controller is one template for both loops, a
// lane-run case's log differs from its printed run in the last bits (the chattering SSMC I(ii) and
// SASMC I of 6-4 in the 4th digit of some indices).
void write_run_logs(const std::string& path, const RunSetup& setup, const SimOptions& opt) {
  SimOptions rec = opt;
  rec.record = true;
  for (const auto& c : setup.cases)
    write_run_log(run_log_path(path, c.name, setup.cases.size() > 1), run_case_generic(setup, c, rec), opt.dt);
}

}  // namespace

namespace {

// robot.model = "dfki": every controller's indices (one row per index), and --json; the time-series
// outputs and --verify-convergence are the SCARA's (reproduce.hpp).
int run_dfki_scenario(const std::string& path, const Scenario& sc, const OutputOptions& o, std::ostream& out_final) {
  const std::pair<const char*, bool> scara_only[] = {{"--csv", !o.csv_dir.empty()}, {"--log", !o.log_path.empty()},
                                                      {"--report", !o.report_dir.empty()},
                                                      {"--verify-convergence", o.verify_convergence}};
  for (const auto& [flag, given] : scara_only)
    if (given)
      throw InputError(flag, "given", "no " + std::string(flag) + " for " + path + " (robot.model = \"dfki\"): its runs print their indices, and --json writes them");
  std::ostringstream out;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FlatRun> runs = run_flat(sc);
  const SimOptions& opt = sc.sim;
  out << "sasmc run " << path << ": " << sc.name << "\n  DFKI arm of " << sc.robot_parameters << ", tip payload "
      << sc.payload << " kg, reference " << sc.trajectory << "\n  loop " << to_string(opt.mode) << ", dT = " << opt.dt
      << " s, delay " << opt.delay << " sample(s), T_f = " << opt.T_f << " s, integrator " << to_string(opt.integrator.stepper);
  if (opt.integrator.stepper == StepperKind::rk4) out << " x" << opt.integrator.substeps << " per sample";
  out << "\n  controller h_f = " << sc.dfki_design.h_f << " N*m, beta_hat_E(0) = (1 + " << sc.dfki_design.nominal_error
      << ") beta_E of the unloaded arm\n\n";
  char cell[64];
  std::snprintf(cell, sizeof cell, "%-14s", "index");
  out << cell;
  for (const auto& r : runs) {
    std::snprintf(cell, sizeof cell, " %14s", r.name.c_str());
    out << cell;
  }
  out << "\n";
  std::snprintf(cell, sizeof cell, "%-14s", "status");
  out << cell;
  for (const auto& r : runs) {
    std::snprintf(cell, sizeof cell, " %14s", to_string(r.status));
    out << cell;
  }
  out << "\n";
  for (std::size_t k = 0; !runs.empty() && k < runs.front().indices.size(); ++k) {
    std::snprintf(cell, sizeof cell, "%-14s", runs.front().indices[k].first.c_str());
    out << cell;
    for (const auto& r : runs) {
      std::snprintf(cell, sizeof cell, " %14.6e", r.indices[k].second);
      out << cell;
    }
    out << "\n";
  }
  for (const auto& r : runs)
    if (r.status != RunStatus::ok) out << "  " << r.name << ": " << to_string(r.status) << " at t = " << r.t_end << " s (" << r.reason << ")\n";
  if (!o.json_path.empty()) {
    using nlohmann::json;
    json j = json::object();
    for (const auto& r : runs) {
      json c = {{"status", to_string(r.status)}, {"t_end", r.t_end}};
      for (const auto& [k, v] : r.indices) c[k] = std::isfinite(v) ? json(v) : json(nullptr);
      j[r.name] = c;
    }
    write_json_file(o.json_path, j);
  }
  print_wall(out, t0);
  out_final << out.str();
  return 0;
}

}  // namespace

int run_scenario_file(const std::string& path, const OutputOptions& o, std::ostream& out_final) {
  const Scenario sc = load_scenario(path);
  if (sc.model == "dfki") return run_dfki_scenario(path, sc, o, out_final);
  std::ostringstream out;
  const auto t0 = std::chrono::steady_clock::now();
  const RunSetup s = make_setup(sc);
  SimOptions opt = s.options;
  opt.record = o.record || !o.csv_dir.empty() || !o.report_dir.empty();
  Reproduction r;
  r.runs = run_all(s, opt);
  if (!o.log_path.empty()) write_run_logs(o.log_path, s, opt);
  print_header(out, "sasmc run " + path + ": " + s.name, s, opt);
  print_index_table(out, r.runs);
  print_statuses(out, r.runs);  // a diverged controller is a result of the scenario, not an error
  if (o.verify_convergence && !check_convergence(out, s, opt, r.runs, o.contract)) r.code = 1;
  write_outputs(o, r.runs);
  print_wall(out, t0);
  finish(r, out, o, path + " (" + s.name + ")", s, opt);
  out_final << r.text;
  return r.code;
}

Reproduction reproduce_paper_experiment(const std::string& scenario_path, const OutputOptions& o) {
  std::ostringstream out;
  const auto t0 = std::chrono::steady_clock::now();
  const RunSetup exp = make_setup(load_scenario(scenario_path));
  SimOptions opt = exp.options;
  opt.record = o.record || !o.csv_dir.empty() || !o.report_dir.empty();
  Reproduction r;
  r.runs = run_all(exp, opt);
  print_header(out, "sasmc reproduce paper-experiment (" + scenario_path + "): section 6-5", exp, opt);
  print_index_table(out, r.runs);
  print_statuses(out, r.runs);

  if (o.check_claims) {
    // The simulation gains (6-4) on the same experiment plant, against the same gains on the ideal plant.
    RunSetup sim_gains = exp;
    sim_gains.cases.clear();
    for (const auto& c : exp.cases) {
      const std::string preset = c.name == "SSMC I" ? "SSMC I(i)" : c.name;
      sim_gains.cases.push_back({preset + " [6-4 gains]", scara_preset(preset, GainSet::simulation, exp.design)});
    }
    SimOptions opt_sim = opt;
    opt_sim.record = false;
    const auto runs_sim = run_all(sim_gains, opt_sim);
    RunSetup ideal = paper_sim(exp.design, exp.true_payload);
    ideal.cases = sim_gains.cases;
    const auto runs_ideal = run_all(ideal, SimOptions{});
    out << "\nSimulation gains (6-4) on the experiment plant:\n";
    print_index_table(out, runs_sim);
    print_statuses(out, runs_sim);
    out << "\nClaim 5 of 6-5 (thresholds: SASMC L[e_f] < 0.5 x SSMC per joint; AC drift |m_p_hat - m_p| > 0.06 kg;\n"
           "chatter = max_i L[du_i] >= 5 x the same gains on the ideal plant, or divergence):\n";
    r.claims = {check_claim5(to_results(r.runs), exp.true_payload, to_results(runs_sim), to_results(runs_ideal))};
    print_claims(out, r.claims, r.code);
  }
  if (o.verify_convergence && !check_convergence(out, exp, opt, r.runs, o.contract)) r.code = 1;
  write_outputs(o, r.runs);
  print_wall(out, t0);
  finish(r, out, o, "paper-experiment (section 6-5, " + scenario_path + ")", exp, opt);
  return r;
}

int reproduce_paper_experiment(const std::string& scenario_path, const OutputOptions& o, std::ostream& out) {
  const Reproduction r = reproduce_paper_experiment(scenario_path, o);
  out << r.text;
  return r.code;
}

namespace {

double& dt_of(ReproduceOptions& o) { return o.sim.dt; }
int& delay_of(ReproduceOptions& o) { return o.sim.delay; }
int& substeps_of(ReproduceOptions& o) { return o.sim.integrator.substeps; }
double& abs_tol_of(ReproduceOptions& o) { return o.sim.integrator.abs_tol; }
double& rel_tol_of(ReproduceOptions& o) { return o.sim.integrator.rel_tol; }
long& max_steps_of(ReproduceOptions& o) { return o.sim.integrator.max_steps_per_sample; }
double& h_f_of(ReproduceOptions& o) { return o.design.h_f; }
double& payload_of(ReproduceOptions& o) { return o.true_payload; }
double& m_p_hat0_of(ReproduceOptions& o) { return o.design.m_p_hat0; }
void set_mode(ReproduceOptions& o, const std::string& v) { o.sim.mode = parse_loop_mode("--mode", v); }
std::string get_mode(const ReproduceOptions& o) { return to_string(o.sim.mode); }
void set_stepper(ReproduceOptions& o, const std::string& v) { o.sim.integrator.stepper = parse_stepper("--stepper", v); }
std::string get_stepper(const ReproduceOptions& o) { return to_string(o.sim.integrator.stepper); }

Convention text(const char* key, const char* flag, const char* help, void (*set)(ReproduceOptions&, const std::string&),
                std::string (*get)(const ReproduceOptions&)) {
  Convention c{key, flag, help};
  c.set_text = set;
  c.get_text = get;
  return c;
}
template <class F>
Convention number(const char* key, const char* flag, const char* help, F access) {
  Convention c{key, flag, help};
  if constexpr (std::is_same_v<F, double& (*)(ReproduceOptions&)>) c.real = access;
  else if constexpr (std::is_same_v<F, int& (*)(ReproduceOptions&)>) c.integer = access;
  else c.long_integer = access;
  return c;
}

const std::vector<Convention> conventions = {
    text("mode", "--mode", "Loop: sampled (the paper's simulation) or continuous (controller inside the ODE)", set_mode, get_mode),
    text("stepper", "--stepper", "Odeint stepper: rk4 (fixed), rkck54, dopri5, rkf78 (controlled)", set_stepper, get_stepper),
    number("substeps", "--substeps", "rk4 steps per sample interval", &substeps_of),
    number("abs_tol", "--abs-tol", "Absolute tolerance of controlled steppers", &abs_tol_of),
    number("rel_tol", "--rel-tol", "Relative tolerance of controlled steppers", &rel_tol_of),
    number("max_steps", "--max-steps", "Step budget per sample interval", &max_steps_of),
    number("dt", "--dt", "Sample time dT [s]", &dt_of),
    number("delay", "--delay", "Delay in samples", &delay_of),
    number("h_f", "--hf", "h_f used by the controllers (bound on ||f~||, (3))", &h_f_of),
    number("payload", "--payload", "True payload m_p of the plant [kg]", &payload_of),
    number("m_p_hat0", "--mp-hat0", "Initial payload estimate [kg]", &m_p_hat0_of),
};

}  // namespace

std::span<const Convention> reproduce_conventions() { return conventions; }

}  // namespace sasmc
