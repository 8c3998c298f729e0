#include "sasmc/analysis/replay_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/log_indices.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/hw_replay/run_log.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

int replay_command(const std::string& log, const ReplayCommandOptions& o, std::ostream& out) {
  if (o.scenario.empty()) throw InputError("--scenario", "(none)", "the scenario file whose controller replays the log");
  ColumnMap map;
  if (o.map == "sasmc") map = run_log_map<2, 2, 1>();
  else if (o.map == "dfki") map = ColumnMap::dfki();
  else throw InputError("--map", "\"" + o.map + "\"", "sasmc or dfki");
  const RunSetup s = make_setup(load_scenario(o.scenario));
  const RunCase* c = nullptr;
  std::string names;
  for (const auto& rc : s.cases) {
    names += (names.empty() ? "" : ", ") + rc.name;
    if (rc.name == o.controller || (o.controller.empty() && s.cases.size() == 1)) c = &rc;
  }
  if (!c) throw InputError("--controller", "\"" + o.controller + "\"", "a controller of " + o.scenario + " (" + names + ")");
  const Controller<Scara2> ctrl(c->controller);
  std::unique_ptr<LogWriter> w;
  if (!o.out_path.empty())
    w = std::make_unique<LogWriter>(o.out_path, std::vector<std::string>{"tau1", "tau2", "xi1", "xi2", "beta_hat_E1", "z1", "z2"});
  const auto r = replay_controller(log, map, ctrl, s.trajectory, o.skip_bad_rows, w.get());
  if (w) w->close();
  char b[512];
  out << "sasmc replay " << log << " through " << c->name << " of " << o.scenario << "\n";
  std::snprintf(b, sizeof b, "  rows %ld; time steps: median %.6g s, max %.6g s (at t = %.6g s), %ld steps > 1.25 x median\n",
                r.rows, r.jitter.median_step, r.jitter.max_step, r.jitter.max_step_time, r.jitter.long_steps);
  out << b;
  out << "  skipped rows: " << r.skipped.size() << "\n";
  for (const auto& sk : r.skipped) out << "    line " << sk.line << ": " << sk.problem << "\n";
  std::snprintf(b, sizeof b, "  max |tau| %.6g N*m, max ||xi|| %.6g rad/s, final beta_hat_E %.10g, outputs %s\n", r.max_tau,
                r.max_xi, r.beta_hat_E_final.empty() ? std::nan("") : r.beta_hat_E_final[0], r.finite ? "finite" : "NOT finite");
  out << b;
  if (!std::isnan(r.omega_margin)) {
    std::snprintf(b, sizeof b, "  Omega_beta invariance (36): %s, min distance to the box %.6g\n",
                  r.omega_margin >= 0.0 ? "holds" : "VIOLATED", r.omega_margin);
    out << b;
  }
  if (r.has_logged_tau) {
    std::snprintf(b, sizeof b, "  commanded torque in the log vs replay: max difference %.6g N*m (at t = %.6g s)%s\n",
                  r.max_tau_diff, r.max_tau_diff_time, r.max_tau_diff == 0.0 ? " - bit for bit" : "");
    out << b;
  } else {
    out << "  the log has no commanded torques to compare with\n";
  }
  if (o.indices) {
    // q and the applied torque: u1, u2 in a sasmc log; tau_con1, tau_con2 in the DFKI files.
    ColumnMap im;
    const auto header = log_header(log);
    if (o.map == "dfki") im.source = {{"q1", "pos_meas1"}, {"q2", "pos_meas2"}, {"u1", "tau_con1"}, {"u2", "tau_con2"}};
    for (const auto& h : header) {
      const bool used = o.map == "dfki" ? (h == "pos_meas1" || h == "pos_meas2" || h == "tau_con1" || h == "tau_con2")
                                        : (h == "q1" || h == "q2" || h == "u1" || h == "u2");
      if (!used && h != "time") im.ignored.push_back(h);
    }
    const auto li = log_indices<2>(log, im, s.trajectory, 3.0, o.skip_bad_rows);
    const auto& x = li.indices;
    std::snprintf(b, sizeof b,
                  "  indices (6-2) from the log, q_d of the scenario, over [%.6g, %.6g] s:\n"
                  "    L2[e] %.4e  eM [%.4e, %.4e]  eF [%.4e, %.4e]  Lef [%.4e, %.4e]\n"
                  "    Lu [%.4e, %.4e]  Ldu [%.4e, %.4e]\n",
                  li.t0, li.t_end, x.L2_e, x.eM[0], x.eM[1], x.eF[0], x.eF[1], x.Lef[0], x.Lef[1], x.Lu[0], x.Lu[1],
                  x.Ldu[0], x.Ldu[1]);
    out << b;
  }
  return (!r.finite || (!std::isnan(r.omega_margin) && r.omega_margin < 0.0)) ? 1 : 0;
}

}  // namespace sasmc
