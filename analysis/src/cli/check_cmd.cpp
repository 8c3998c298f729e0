#include "sasmc/analysis/cli/check_cmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/analysis/report/mutation_table.hpp"
#include "sasmc/scenarios/scenario.hpp"

namespace sasmc {

namespace {

std::string num(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

nlohmann::json to_json(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void print_case_checks(const checks::CaseCheck& cc, bool show_all, std::ostream& out) {
  using checks::Verdict;
  out << cc.case_name << " — " << to_string(cc.mode) << " loop (run " << to_string(cc.status);
  if (cc.status != RunStatus::ok) out << " at t = " << num(cc.t_end) << " s: " << cc.run_reason;
  out << ")\n";
  out << "  k' = " << num(cc.stated.k_prime, "%.6g") << ", k'' = " << num(cc.stated.k_double_prime, "%.6g")
      << (cc.stated.k_prime == cc.computed.k_prime && cc.stated.k_double_prime == cc.computed.k_double_prime
              ? " (true plant over all q)"
              : " (stated; true plant: " + num(cc.computed.k_prime, "%.6g") + ", " +
                    num(cc.computed.k_double_prime, "%.6g") + ")")
      << ", λ_V = " << num(cc.constants.lambda_V) << " 1/s\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-21s %-9s %12s %-9s %9s %9s  %s\n", "check", "verdict", "min margin", "units",
                "at t [s]", "tightness", "reason / note");
  out << line;
  std::string structural;
  for (const auto& r : cc.checks) {
    if (r.structural && !show_all) {
      structural += (structural.empty() ? "" : ", ") + r.name;
      continue;
    }
    std::string why = r.reason;
    if (r.verdict == Verdict::not_applicable && r.bound_failed())
      why = "bound fails outside its assumptions from t = " + num(r.t_first_violation) + " s; " + why;
    if (!r.note.empty()) why += (why.empty() ? "" : "; ") + r.note;
    std::snprintf(line, sizeof line, "  %-21s %-9s %12s %-9s %9s %9s  %s\n", r.name.c_str(),
                  checks::to_string(r.verdict), num(r.min_margin, "%.4e").c_str(), r.units.c_str(),
                  num(r.t_min, "%.3f").c_str(), num(r.max_tightness, "%.3g").c_str(), why.c_str());
    out << line;
  }
  if (!structural.empty()) out << "  not applicable to this law: " << structural << "\n";
}

int check_command(const std::string& scenario_path, const CheckCommandOptions& o, std::ostream& out) {
  if (o.mode != "both" && o.mode != "continuous" && o.mode != "sampled")
    throw InputError("--mode", "\"" + o.mode + "\"", "both, continuous or sampled");
  const Scenario sc = load_scenario(scenario_path);
  const RunSetup setup = make_setup(sc);
  checks::CheckRunOptions ro;
  ro.continuous = o.mode != "sampled";
  ro.sampled = o.mode != "continuous";
  ro.cases = o.controllers;
  ro.k_prime = o.k_prime;
  ro.k_double_prime = o.k_double_prime;
  const auto results = checks::run_checks(setup, ro);
  out << "sasmc check " << scenario_path << " (" << setup.name << ")\n";
  out << "Continuous-time loop: the theorems as stated (a violation is a defect or a finding).\n"
         "Sampled-data loop: robustness; bounds are reported outside their assumptions.\n\n";
  for (const auto& cc : results) {
    print_case_checks(cc, o.show_all, out);
    out << "\n";
  }
  const auto t = checks::tally(results);
  out << "verdicts: " << t.holds << " hold, " << t.violated << " violated, " << t.not_applicable
      << " not applicable (" << t.failed_outside << " of them with the bound failing outside its assumptions)\n";
  const MutationTable mk = load_mutation_table();
  {
    if (mk.found) {
      std::vector<std::string> held, never;
      for (const auto& cc : results)
        for (const auto& r : cc.checks)
          if (r.verdict == checks::Verdict::holds && std::find(held.begin(), held.end(), r.name) == held.end())
            held.push_back(r.name);
      for (const auto& h : held)
        if (!mk.killed_by(h)) never.push_back(h);
      out << "mutation table (" << mk.table << ", " << mk.generated << "): " << held.size() - never.size() << " of the "
          << held.size() << " checks that held here were seen to fail under a seeded fault";
      if (!never.empty()) {
        out << "; never:";
        for (const auto& nm : never) out << " " << nm;
      }
      out << "\n";
    }
  }
  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["scenario"] = scenario_path;
    if (!mk.found) {
      j["mutation_table"] = {{"path", mk.path}, {"found", false}};
    } else {
      j["mutation_table"] = {{"path", mk.path}, {"found", true}, {"generated", mk.generated}, {"score", mk.score},
                             {"table", mk.table}};
    }
    for (const auto& cc : results) {
      nlohmann::json c;
      c["case"] = cc.case_name;
      c["mode"] = to_string(cc.mode);
      c["status"] = to_string(cc.status);
      c["k_prime"] = cc.stated.k_prime;
      c["k_double_prime"] = cc.stated.k_double_prime;
      for (const auto& r : cc.checks) {
        nlohmann::json x;
        x["verdict"] = checks::to_string(r.verdict);
        x["reason"] = r.reason;
        x["note"] = r.note;
        x["min_margin"] = to_json(r.min_margin);
        x["t_min"] = to_json(r.t_min);
        x["tolerance"] = r.tolerance;
        x["t_first_violation"] = to_json(r.t_first_violation);
        x["max_tightness"] = to_json(r.max_tightness);
        x["units"] = r.units;
        // What it is, what it assumed (the assumptions that failed make it n/a), and whether a seeded
        // fault has been seen to make it fail.
        x["source"] = r.source;
        x["statement"] = r.statement;
        x["assumptions_failed"] = r.verdict == checks::Verdict::not_applicable ? r.reason : "";
        if (mk.found) {
          const auto* k = mk.killed_by(r.name);
          const nlohmann::json killed = k ? nlohmann::json(*k) : nlohmann::json::array();
          x["mutation"] = {{"killed", killed}, {"shown_able_to_fail", k != nullptr}};
        } else {
          x["mutation"] = nullptr;
        }
        c["checks"][r.name] = x;
      }
      j["results"].push_back(c);
    }
    write_json_file(o.json_path, j);
  }
  return t.violated > 0 ? 1 : 0;
}

}  // namespace sasmc
