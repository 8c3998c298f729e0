#include "sasmc/analysis/cli/replay_cmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/hw_replay/column_map_toml.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/hw_replay/log_trajectory.hpp"
#include "sasmc/hw_replay/log_indices.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/hw_replay/resim.hpp"
#include "sasmc/hw_replay/residual.hpp"
#include "sasmc/hw_replay/run_log.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

namespace {

const std::vector<std::string> kModes = {"controller", "indices", "residual", "resim"};

struct LogColumns {
  std::vector<std::string> header;
  const ColumnMap* map;
  bool has(const std::string& logical) const {
    auto it = map->source.find(logical);
    const std::string src = it == map->source.end() ? logical : it->second;
    return std::find(header.begin(), header.end(), src) != header.end();
  }
};

void print_stream(std::ostream& out, const char* mode, long rows, long fitted, const JitterStats& j,
                  const std::vector<SkippedRow>& skipped) {
  char b[512];
  std::snprintf(b, sizeof b, "  [%s] rows %ld", mode, rows);
  out << b;
  if (fitted >= 0) {
    std::snprintf(b, sizeof b, " (%ld with a centred differentiator window)", fitted);
    out << b;
  }
  std::snprintf(b, sizeof b, "; time steps: median %.6g s, max %.6g s (at t = %.6g s), %ld steps > 1.25 x median\n",
                j.median_step, j.max_step, j.max_step_time, j.long_steps);
  out << b;
  out << "  skipped rows: " << skipped.size() << "\n";
  for (const auto& sk : skipped) out << "    line " << sk.line << ": " << sk.problem << "\n";
}

// The figures print_stream prints, for --json.
nlohmann::json stream_json(long rows, long fitted, const JitterStats& j, const std::vector<SkippedRow>& skipped) {
  nlohmann::json s = {{"rows", rows},
                      {"time_steps", {{"median", j.median_step}, {"max", j.max_step}, {"max_at", j.max_step_time},
                                      {"long", j.long_steps}}}};
  if (fitted >= 0) s["fitted"] = fitted;
  nlohmann::json sk = nlohmann::json::array();
  for (const auto& x : skipped) sk.push_back({{"line", x.line}, {"problem", x.problem}});
  s["skipped"] = sk;
  return s;
}

std::string vec_str(const std::vector<double>& v, const char* fmt = "%.6g") {
  std::string s = "[";
  char b[64];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(b, sizeof b, fmt, v[i]);
    s += (i ? ", " : "") + std::string(b);
  }
  return s + "]";
}

template <RobotModel Model, int Nc, typename Trajectory>
int run_modes(const std::string& log, const ReplayCommandOptions& o, const std::set<std::string>& modes,
              const ColumnMap& map, const LogColumns& cols, const Model& model, const Controller<Model, Nc>& ctrl,
              const std::string& ctrl_name, const std::string& q_d_text, const Trajectory& traj, std::ostream& out,
              nlohmann::json& res) {
  constexpr int n = Model::n, kE = Model::kE;
  int rc = 0;
  res["through"] = ctrl_name;
  char b[768];
  StateStreamOptions so;
  so.torque = !o.torque.empty() ? o.torque : (cols.has("u1") ? "u" : "tau");
  so.velocity = parse_velocity_from(o.velocity);
  so.sg.half_width = o.sg_half_width;
  so.sg.degree = o.sg_degree;
  so.skip_bad_rows = o.skip_bad_rows;
  so.sg.validate();

  if (modes.count("controller")) {
    std::unique_ptr<LogWriter> w;
    if (!o.out_path.empty()) {
      std::vector<std::string> c;
      for (const char* base : {"tau", "xi"})
        for (int i = 1; i <= n; ++i) c.push_back(base + std::to_string(i));
      for (int j = 1; j <= kE; ++j) c.push_back("beta_hat_E" + std::to_string(j));
      for (int j = 1; j <= Nc; ++j) c.push_back("z" + std::to_string(j));
      w = std::make_unique<LogWriter>(o.out_path, c);
    }
    const auto r = replay_controller(log, map, ctrl, traj, o.skip_bad_rows, w.get());
    if (w) w->close();
    out << "controller replay through " << ctrl_name << "\n";
    print_stream(out, "controller", r.rows, -1, r.jitter, r.skipped);
    std::snprintf(b, sizeof b, "  max |tau| %.6g N*m, max ||xi|| %.6g rad/s, outputs %s\n", r.max_tau, r.max_xi,
                  r.finite ? "finite" : "NOT finite");
    out << b << "  final beta_hat_E " << vec_str(r.beta_hat_E_final, "%.10g") << "\n";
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
    if (!r.finite || (!std::isnan(r.omega_margin) && r.omega_margin < 0.0)) rc = 1;
    nlohmann::json& c = res["controller"] = stream_json(r.rows, -1, r.jitter, r.skipped);
    c["max_tau"] = r.max_tau;
    c["max_xi"] = r.max_xi;
    c["finite"] = r.finite;
    c["beta_hat_E_final"] = r.beta_hat_E_final;
    c["omega_margin"] = r.omega_margin;  // (36); NaN without projection
    c["has_logged_tau"] = r.has_logged_tau;
    c["max_tau_diff"] = r.max_tau_diff;
    c["max_tau_diff_at"] = r.max_tau_diff_time;
  }

  if (modes.count("indices")) {
    const bool q_d_log = cols.has("q_d1");
    const auto li = log_indices<n>(log, map, traj, 3.0, o.skip_bad_rows, so.torque, q_d_log);
    const auto& x = li.indices;
      // q_d as the controller line says it (q_d_text), unless the log's own q_d columns give it.
    std::snprintf(b, sizeof b, "indices (6-2) from the log (q from q1.., u from %s1.., q_d %s) over [%.6g, %.6g] s:\n",
                  so.torque.c_str(), q_d_log ? "from the log" : q_d_text.c_str(), li.t0, li.t_end);
    out << b;
    auto v2 = [](const Vec<n>& v) { return std::vector<double>(v.data(), v.data() + n); };
    std::snprintf(b, sizeof b, "  L2[e] %.4e  eM %s  eF %s  Lef %s\n  Lu %s  Ldu %s\n", x.L2_e,
                  vec_str(v2(x.eM), "%.4e").c_str(), vec_str(v2(x.eF), "%.4e").c_str(), vec_str(v2(x.Lef), "%.4e").c_str(),
                  vec_str(v2(x.Lu), "%.4e").c_str(), vec_str(v2(x.Ldu), "%.4e").c_str());
    out << b;
    res["indices"] = {{"t0", li.t0}, {"t_end", li.t_end}, {"torque", so.torque}, {"q_d", q_d_log ? "log" : "scenario"},
                      {"L2_e", x.L2_e}, {"eM", v2(x.eM)}, {"eF", v2(x.eF)}, {"Lef", v2(x.Lef)}, {"Lu", v2(x.Lu)},
                      {"Ldu", v2(x.Ldu)}};
  }

  if (modes.count("residual")) {
    ResidualOptions ro;
    ro.stream = so;
    ro.window = o.window;
    std::unique_ptr<LogWriter> w;
    if (!o.residual_out.empty()) w = std::make_unique<LogWriter>(o.residual_out, residual_columns(n));
    const auto r = model_residual(log, map, model, ro, w.get());
    if (w) w->close();
    std::snprintf(b, sizeof b,
                  "model residual f = %s - (M qdd + C qd + G + F_f), qdd from Savitzky-Golay (half-width %d, degree %d), "
                  "qd from %s\n",
                  so.torque.c_str(), so.sg.half_width, so.sg.degree, so.velocity == VelocityFrom::sg ? "it" : "the log");
    out << b;
    print_stream(out, "residual", r.stream.rows, r.stream.fitted, r.stream.jitter, r.stream.skipped);
    std::snprintf(b, sizeof b,
                  "  ||f|| quantiles [N*m]: p50 %.4g  p90 %.4g  p95 %.4g  p99 %.4g  p99.9 %.4g  max %.4g (t = %.6g s)\n"
                  "  (the h_f assumption (3) would need: max %.4g; the p99 bound %.4g)\n",
                  r.p50, r.p90, r.p95, r.p99, r.p999, r.max, r.t_max, r.max, r.p99);
    out << b;
    out << "  per joint: max |f_i| " << vec_str(r.max_abs, "%.4g") << ", rms " << vec_str(r.rms, "%.4g")
        << ", rms of the torque itself " << vec_str(r.tau_rms, "%.4g") << "\n";
    out << "  least squares of beta_E (" << kE << " parameters; the model's " << vec_str(r.beta_E_model, "%.6g")
        << ") per " << o.window << "-s window:\n";
    out << "    t0        t1        rows   cond(Y_E)   cond(scaled)  rms fit  rms model  beta_E\n";
    auto line = [&](const LsWindow& lw, const char* label) {
      std::snprintf(b, sizeof b, "    %-9.4g %-9.4g %-6ld %-11.4g %-13.4g %-8.4g %-10.4g %s%s\n", lw.t0, lw.t1, lw.rows, lw.cond,
                    lw.cond_scaled, lw.rms_fit, lw.rms_model, vec_str(lw.beta_E, "%.5g").c_str(), label);
      out << b;
    };
    for (const auto& lw : r.windows) line(lw, "");
    line(r.whole, "  (whole log)");
    auto window = [](const LsWindow& lw) {
      return nlohmann::json{{"t0", lw.t0},     {"t1", lw.t1},     {"rows", lw.rows},   {"cond", lw.cond},
                            {"cond_scaled", lw.cond_scaled},      {"rms_fit", lw.rms_fit}, {"rms_model", lw.rms_model},
                            {"beta_E", lw.beta_E}};
    };
    nlohmann::json& f = res["residual"] = stream_json(r.stream.rows, r.stream.fitted, r.stream.jitter, r.stream.skipped);
    f["torque"] = so.torque;
    f["norm_quantiles"] = {{"p50", r.p50}, {"p90", r.p90}, {"p95", r.p95}, {"p99", r.p99}, {"p99.9", r.p999}, {"max", r.max}};
    f["max_at"] = r.t_max;
    f["max_abs"] = r.max_abs;
    f["rms"] = r.rms;
    f["tau_rms"] = r.tau_rms;
    f["beta_E_model"] = r.beta_E_model;
    f["windows"] = nlohmann::json::array();
    for (const auto& lw : r.windows) f["windows"].push_back(window(lw));
    f["whole"] = window(r.whole);
  }

  if (modes.count("resim")) {
    ResimOptions ro;
    ro.stream = so;
    ro.length = o.horizon;
    ro.stride = o.stride;
    const auto r = open_loop_resim(log, map, model, ro);
    std::snprintf(b, sizeof b,
                  "open-loop re-simulation: the model driven by the logged %s (held to the next row), from the logged "
                  "q and q_dot (%s), windows of %.6g s every %.6g s\n",
                  so.torque.c_str(), so.velocity == VelocityFrom::sg ? "Savitzky-Golay" : "log", ro.length,
                  ro.stride > 0 ? ro.stride : ro.length);
    out << b;
    print_stream(out, "resim", r.stream.rows, r.stream.fitted, r.stream.jitter, r.stream.skipped);
    std::snprintf(b, sizeof b, "  windows %ld, diverged %ld\n", r.windows, r.diverged);
    out << b;
    out << "    ||q_sim - q_log|| [rad] at the horizon, over the windows:\n"
           "    horizon [s]  windows  median     p90        max        first window\n";
    for (const auto& h : r.horizons) {
      std::snprintf(b, sizeof b, "    %-12.4g %-8ld %-10.4g %-10.4g %-10.4g %-10.4g\n", h.h, h.windows, h.median, h.p90,
                    h.max, h.first);
      out << b;
    }
    nlohmann::json& m = res["resim"] = stream_json(r.stream.rows, r.stream.fitted, r.stream.jitter, r.stream.skipped);
    m["torque"] = so.torque;
    m["windows"] = r.windows;
    m["diverged"] = r.diverged;
    m["first_diverged_at"] = r.first_diverged_time;
    m["horizons"] = nlohmann::json::array();
    for (const auto& h : r.horizons)
      m["horizons"].push_back({{"h", h.h}, {"windows", h.windows}, {"median", h.median}, {"p90", h.p90}, {"max", h.max},
                               {"first", h.first}});
  }
  return rc;
}

int replay_modes(const std::string& log, const ReplayCommandOptions& o, std::ostream& out, nlohmann::json& res);

}  // namespace

int replay_command(const std::string& log, const ReplayCommandOptions& o, std::ostream& out, nlohmann::json* results) {
  nlohmann::json res = nlohmann::json::object();
  const int rc = replay_modes(log, o, out, res);
  if (!o.json_path.empty()) write_json_file(o.json_path, res);
  if (results) *results = std::move(res);
  return rc;
}

namespace {

int replay_modes(const std::string& log, const ReplayCommandOptions& o, std::ostream& out, nlohmann::json& res) {
  std::set<std::string> modes;
  for (const auto& m : o.modes) {
    if (std::find(kModes.begin(), kModes.end(), m) == kModes.end())
      throw InputError("--mode", "\"" + m + "\"", "controller, indices, residual or resim (comma-separated)");
    modes.insert(m);
  }
  if (o.indices) modes.insert("indices");
  ColumnMap map;
  std::string map_name = o.map;
  if (is_bag(log)) {  // a ROS 2 bag (bag.hpp): --map is its mapping file
    if (o.map.size() <= 5 || o.map.compare(o.map.size() - 5, 5, ".toml") != 0)
      throw InputError("--map", "\"" + o.map + "\"", "a bag mapping file NAME.toml for the bag " + log + " (README: ROS 2 bags)");
    map.bag = std::make_shared<const BagMapping>(load_bag_mapping(o.map));
  } else if (o.map == "sasmc") map = run_log_map<2, 2, 1>();
  else if (o.map == "dfki") map = ColumnMap::dfki();
  else if (o.map.size() > 5 && o.map.compare(o.map.size() - 5, 5, ".toml") == 0) map = load_column_map(o.map);
  else throw InputError("--map", "\"" + o.map + "\"", "sasmc, dfki or a column-map file NAME.toml");
  const LogColumns cols{log_header(log, map), &map};
  const std::string ref = o.reference;
  if (ref != "auto" && ref != "log" && ref != "scenario" && ref != "zero")
    throw InputError("--reference", "\"" + ref + "\"", "auto, log, scenario or zero");
  bool log_has_q_d = true;
  for (int i = 1; i <= 2; ++i) log_has_q_d = log_has_q_d && cols.has("q_d" + std::to_string(i));
  SgOptions ref_sg;
  ref_sg.half_width = o.sg_half_width;
  ref_sg.degree = o.sg_degree;
  auto load_log_reference = [&] {
    if (!log_has_q_d)
      throw InputError("--reference", "\"log\"", "a log with columns q_d1, q_d2 (after the column map " + map_name + ")");
    return LogTrajectory<2>::load(log, map, [&](const std::string& c) { return cols.has(c); }, o.skip_bad_rows, ref_sg);
  };
  auto describe = [&](const LogTrajectory<2>& tr) {
    return std::string("from the log's q_d columns, ") +
           (tr.derivatives_from_log() ? "q_d_dot and q_d_ddot logged"
            : tr.velocity_from_log()  ? "q_d_dot logged, q_d_ddot by Savitzky-Golay"
                                      : "q_d_dot and q_d_ddot by Savitzky-Golay (half-width " + std::to_string(ref_sg.half_width) +
                                            ", degree " + std::to_string(ref_sg.degree) + ")");
  };
  out << "sasmc replay " << log << " (model " << o.model << ", map " << map_name << ")\n";
  res["log"] = log;
  res["model"] = o.model;
  res["map"] = map_name;
  if (map.bag) {
    out << "  bag: " << bag_alignment(*map.bag) << "\n";
    res["bag"] = bag_alignment(*map.bag);
  }
  if (o.model == "scara2") {
    if (o.scenario.empty()) throw InputError("--scenario", "(none)", "the scenario file (plant, controller, q_d) for --model scara2");
    if (!o.params.empty()) throw InputError("--params", o.params, "no parameter file with --model scara2 (the scenario gives the plant)");
    const RunSetup s = make_setup(load_scenario(o.scenario));
    const RunCase* c = nullptr;
    std::string names;
    for (const auto& rc : s.cases) {
      names += (names.empty() ? "" : ", ") + rc.name;
      if (rc.name == o.controller || (o.controller.empty() && s.cases.size() == 1)) c = &rc;
    }
    if (!c && (modes.count("controller") || !o.controller.empty()))
      throw InputError("--controller", "\"" + o.controller + "\"", "a controller of " + o.scenario + " (" + names + ")");
    const Controller<Scara2> ctrl(c ? c->controller : s.cases.front().controller);
    const std::string name = (c ? c->name : "") + " of " + o.scenario;
    if (ref == "log") {
      const auto tr = load_log_reference();
      return run_modes(log, o, modes, map, cols, s.plant.model, ctrl, name + " (q_d " + describe(tr) + ")", describe(tr), tr, out, res);
    }
    const std::string q_d = ref == "zero" ? "= 0: --reference zero" : "of the scenario";
    if (ref == "zero") return run_modes(log, o, modes, map, cols, s.plant.model, ctrl, name + " (q_d " + q_d + ")", q_d, DfkiHanging{}, out, res);
    return run_modes(log, o, modes, map, cols, s.plant.model, ctrl, name + " (q_d " + q_d + ")", q_d, s.trajectory, out, res);
  }
  if (o.model == "dfki") {
    if (o.params.empty())
      throw InputError("--params", "(none)", "upstream's model_parameters.yml of the DFKI arm for --model dfki");
    if (!o.scenario.empty())
      throw InputError("--scenario", o.scenario,
                       "no scenario with --model dfki (the scenario schema's only trajectory is the SCARA's of 6-2, the "
                       "controller is the built-in SASMC I (DFKI)); q_d comes from the log's q_d columns (--reference log)");
    if (ref == "scenario")
      throw InputError("--reference", "\"scenario\"", "log, zero or auto with --model dfki (no scenario gives its q_d)");
    const DfkiArm arm = load_dfki_arm(o.params);
    const auto p = dfki_sasmc1(arm);
    if (!o.controller.empty() && o.controller != p.name)
      throw InputError("--controller", "\"" + o.controller + "\"", "\"" + p.name + "\" (the DFKI arm's only preset)");
    const Controller<DfkiArm> ctrl(p);
    const std::string of = ", parameters of " + o.params + ")";
    if (ref == "log" || (ref == "auto" && log_has_q_d)) {
      const auto tr = load_log_reference();
      return run_modes(log, o, modes, map, cols, arm, ctrl, p.name + " (q_d " + describe(tr) + of, describe(tr), tr, out, res);
    }
    const std::string q_d = std::string("= 0: ") + (ref == "zero" ? "--reference zero" : "the log has no q_d columns");
    return run_modes(log, o, modes, map, cols, arm, ctrl, p.name + " (q_d " + q_d + of, q_d, DfkiHanging{}, out, res);
  }
  throw InputError("--model", "\"" + o.model + "\"", "scara2 or dfki");
}

}  // namespace

}  // namespace sasmc
