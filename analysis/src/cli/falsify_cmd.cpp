#include "sasmc/analysis/cli/falsify_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/core/atomic_file.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {

namespace {

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string describe(const checks::FalsifyPoint& p) {
  return "payload " + num(p.payload) + " kg, e0 [" + num(p.e0[0]) + ", " + num(p.e0[1]) + "] rad, e0_dot [" +
         num(p.e0_dot[0]) + ", " + num(p.e0_dot[1]) + "] rad/s, d [" + num(p.d[0]) + ", " + num(p.d[1]) +
         "] N·m, a [" + num(p.a[0]) + ", " + num(p.a[1]) + "] N·m at " + num(p.frequency_hz) + " Hz, phase " +
         num(p.phase);
}

nlohmann::json point_json(const checks::FalsifyEval& e) {
  nlohmann::json j;
  j["margin"] = std::isfinite(e.margin) ? nlohmann::json(e.margin) : nlohmann::json(nullptr);
  j["t_min"] = std::isfinite(e.t_min) ? nlohmann::json(e.t_min) : nlohmann::json(nullptr);
  j["max_tightness"] = std::isfinite(e.tightness) ? nlohmann::json(e.tightness) : nlohmann::json(nullptr);
  j["verdict"] = checks::to_string(e.verdict);
  j["reason"] = e.reason;
  const auto& p = e.point;
  j["payload"] = p.payload;
  j["e0"] = {p.e0[0], p.e0[1]};
  j["e0_dot"] = {p.e0_dot[0], p.e0_dot[1]};
  j["d"] = {p.d[0], p.d[1]};
  j["a"] = {p.a[0], p.a[1]};
  j["frequency_hz"] = p.frequency_hz;
  j["phase"] = p.phase;
  return j;
}

}  // namespace

int falsify_command(const std::string& scenario_path, FalsifyCommandOptions o, std::ostream& out) {
  o.search.mode = parse_loop_mode("--mode", o.mode);
  if (o.count_outside) o.search.require_applicable = false;
  else if (o.search.mode == LoopMode::sampled) o.search.require_applicable = false;  // nothing dynamic applies there
  const Scenario base = load_scenario(scenario_path);
  if (o.out_path.empty()) o.out_path = "falsify-" + o.search.check + ".toml";
  // Opened before the search, so that an unwritable --out fails at once; the file appears only
  // when it is complete (an error or Ctrl-C during the search leaves nothing behind).
  AtomicFile worst_file(o.out_path, "--out");
  const auto r = checks::falsify(base, o.search);
  out << "sasmc falsify --check " << r.check << " " << scenario_path << " (controller " << r.controller << ", "
      << o.mode << " loop)\n";
  out << "search: payload in [" << num(o.search.payload_lo) << ", " << num(o.search.payload_hi) << "] kg, |e0| <= "
      << num(o.search.e0_max) << " rad, |e0_dot| <= " << num(o.search.e0_dot_max)
      << " rad/s, f~ = d + a sin(2 pi f t + psi) with |d| + |a| <= " << num(o.search.disturbance_scale)
      << " h_f; " << o.search.evaluations << " simulations each\n";
  out << (o.search.require_applicable ? "counting only simulations where the check applies\n"
                                      : "counting every simulation (also outside the check's assumptions)\n");
  auto row = [&](const char* who, const checks::FalsifyEval& e, int n, int skipped) {
    out << "  " << who << ": min margin " << num(e.margin) << " at t = " << num(e.t_min) << " s, max tightness "
        << num(e.tightness) << " (" << n
        << " simulations";
    if (skipped > 0) out << ", " << skipped << " where it did not apply";
    out << "), verdict " << checks::to_string(e.verdict);
    if (!e.reason.empty()) out << " (" << e.reason << ")";
    out << "\n      at " << describe(e.point) << "\n";
  };
  row("scenario as given", r.nominal, 1, 0);
  row(("optimizer " + o.search.algorithm + " (NLopt, " + r.nlopt_status + ")").c_str(), r.optimizer, r.optimizer_evals,
      r.optimizer_skipped);
  if (o.search.random_baseline) row("random sampling", r.random, r.random_evals, r.random_skipped);
  if (!std::isfinite(r.optimizer.objective) && !std::isfinite(r.random.objective))
    throw InputError("--check", "\"" + o.search.check + "\"", "a check that applies in at least one simulation of the search");
  const bool opt_better = !(r.random.objective < r.optimizer.objective);
  const checks::FalsifyEval& worst = opt_better ? r.optimizer : r.random;
  if (o.search.random_baseline) {
    out << "  worst (by " << o.search.objective << "): " << (opt_better ? "optimizer" : "random sampling")
        << "; optimizer − random = "
        << (o.search.objective == "margin" ? num(r.optimizer.margin - r.random.margin)
                                           : num(r.optimizer.tightness - r.random.tightness) + " in tightness")
        << "\n";
    // Simulations each method needed to reach the final margin of the other.
    auto first_below = [](const std::vector<double>& trace, double level) {
      for (std::size_t i = 0; i < trace.size(); ++i)
        if (trace[i] <= level) return static_cast<long>(i) + 1;
      return -1L;
    };
    const long n_opt = first_below(r.optimizer_trace, r.random.objective);
    const long n_rnd = first_below(r.random_trace, r.optimizer.objective);
    out << "  simulations to reach the other's best: optimizer " << (n_opt < 0 ? std::string("never") : std::to_string(n_opt))
        << ", random " << (n_rnd < 0 ? std::string("never") : std::to_string(n_rnd)) << "\n";
  }
  const std::string note = "sasmc falsify: check " + r.check + ", controller " + r.controller + ", " + o.mode +
                           " loop; min margin " + num(worst.margin) + " at t = " + num(worst.t_min) + " s (" +
                           (opt_better ? "optimizer " + o.search.algorithm : std::string("random sampling")) +
                           ", seed " + std::to_string(o.search.seed) + ")";
  worst_file.write(checks::worst_case_toml(scenario_path, worst.point, r.controller, o.search.mode, note));
  worst_file.commit();
  // Reproduce from the file.
  const Scenario again = load_scenario(o.out_path);
  const RunSetup setup = make_setup(again);
  const auto cc = checks::check_case(setup, setup.cases.front(), again.sim.mode, {}, checks::true_inertia_bounds(setup));
  double m = std::nan("");
  checks::Verdict v = checks::Verdict::not_applicable;
  for (const auto& c : cc.checks)
    if (c.name == r.check) { m = c.min_margin; v = c.verdict; }
  const bool same = m == worst.margin || (std::isnan(m) && std::isinf(worst.margin));
  out << "worst case written to " << o.out_path << "; re-run from the file: min margin " << num(m) << ", verdict "
      << checks::to_string(v) << (same ? " (reproduced bit for bit)" : " (DIFFERS from the search)") << "\n";
  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["check"] = r.check;
    j["controller"] = r.controller;
    j["mode"] = o.mode;
    j["evaluations"] = o.search.evaluations;
    j["seed"] = o.search.seed;
    j["nominal"] = point_json(r.nominal);
    j["optimizer"] = point_json(r.optimizer);
    j["optimizer"]["algorithm"] = o.search.algorithm;
    j["optimizer"]["trace"] = r.optimizer_trace;
    if (o.search.random_baseline) {
      j["random"] = point_json(r.random);
      j["random"]["trace"] = r.random_trace;
    }
    j["worst_case_file"] = o.out_path;
    j["reproduced"] = same;
    write_json_file(o.json_path, j);
  }
  if (!same) return 3;
  return v == checks::Verdict::violated ? 1 : 0;
}

}  // namespace sasmc
