#include "sasmc/proofs_checks/falsify.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include <nlopt.hpp>
#include <toml++/toml.h>

#include "sasmc/scenarios/toml_write.hpp"

#include "sasmc/core/random.hpp"

namespace sasmc::checks {

namespace {

const ControllerSpec& pick_controller(const Scenario& s, const std::string& name) {
  if (name.empty()) {
    if (s.controllers.size() != 1) {
      std::string names;
      for (const auto& c : s.controllers) names += (names.empty() ? "" : ", ") + c.name;
      throw InputError("--controller", "(none)", "one of the scenario's controllers (" + names + ")");
    }
    return s.controllers.front();
  }
  for (const auto& c : s.controllers)
    if (c.name == name) return c;
  std::string names;
  for (const auto& c : s.controllers) names += (names.empty() ? "" : ", ") + c.name;
  throw InputError("--controller", "\"" + name + "\"", "one of the scenario's controllers (" + names + ")");
}

FalsifyEval evaluate_point(const Scenario& sc, const std::string& check, FalsifyPoint p, const CheckRunOptions& ro,
                           bool by_tightness) {
  const RunSetup setup = make_setup(sc);
  const CaseCheck cc = check_case(setup, setup.cases.front(), sc.sim.mode, ro, true_inertia_bounds(setup));
  FalsifyEval e;
  e.point = p;
  for (const auto& r : cc.checks)
    if (r.name == check) {
      e.margin = r.evaluated() ? r.min_margin : std::numeric_limits<double>::infinity();
      e.t_min = r.t_min;
      e.tightness = r.max_tightness;
      e.verdict = r.verdict;
      e.reason = r.reason;
    }
  e.objective = by_tightness ? (std::isfinite(e.tightness) ? -e.tightness : std::numeric_limits<double>::infinity())
                             : e.margin;
  return e;
}

}  // namespace

FalsifyPoint decode(const std::array<double, falsify_dims>& x, const FalsifyOptions& o, double h_f) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  FalsifyPoint p;
  p.payload = o.payload_lo + (o.payload_hi - o.payload_lo) * x[0];
  p.e0 = Vec<2>((2 * x[1] - 1) * o.e0_max, (2 * x[2] - 1) * o.e0_max);
  p.e0_dot = Vec<2>((2 * x[3] - 1) * o.e0_dot_max, (2 * x[4] - 1) * o.e0_dot_max);
  const double F = o.disturbance_scale * h_f;
  const double r1 = x[5], r2 = x[7];
  p.d = r1 * F * Vec<2>(std::cos(two_pi * x[6]), std::sin(two_pi * x[6]));
  p.a = r2 * (1.0 - r1) * F * Vec<2>(std::cos(two_pi * x[8]), std::sin(two_pi * x[8]));
  p.frequency_hz = 0.1 + 19.9 * x[9];
  p.phase = two_pi * x[10];
  return p;
}

Scenario apply_point(const Scenario& base, const FalsifyPoint& p, const std::string& controller, LoopMode mode) {
  Scenario s = base;
  s.payload = p.payload;
  s.e0 = p.e0;
  s.e0_dot = p.e0_dot;
  s.sim.mode = mode;
  s.effects.disturbances.clear();
  Disturbance<2> c;
  c.kind = DisturbanceKind::constant;
  c.value = p.d;
  Disturbance<2> w;
  w.kind = DisturbanceKind::sinusoids;
  w.sinusoids = {Sinusoid<2>{p.a, p.frequency_hz, p.phase}};
  s.effects.disturbances = {c, w};
  s.controllers = {pick_controller(base, controller)};
  return s;
}

FalsifyResult falsify(const Scenario& base, const FalsifyOptions& o) {
  const CheckInfo* info = find_check(o.check);
  if (info == nullptr) {
    std::string names;
    for (const auto& c : check_catalogue()) names += (names.empty() ? "" : ", ") + std::string(c.name);
    throw InputError("--check", "\"" + o.check + "\"", "one of " + names);
  }
  if (o.evaluations < 2) throw InputError("--evals", std::to_string(o.evaluations), "an integer >= 2");
  if (!(o.payload_lo >= 0.0) || !(o.payload_hi >= o.payload_lo) || !std::isfinite(o.payload_hi))
    throw InputError("--payload-range", format_value(o.payload_lo) + "," + format_value(o.payload_hi),
                     "0 <= lo <= hi, finite [kg]");
  require_nonnegative("--e0-max", o.e0_max);
  require_nonnegative("--e0-dot-max", o.e0_dot_max);
  require_nonnegative("--disturbance-scale", o.disturbance_scale);
  if (o.objective != "margin" && o.objective != "tightness")
    throw InputError("--objective", "\"" + o.objective + "\"", "margin or tightness");
  const bool by_tightness = o.objective == "tightness";
  const ControllerSpec& spec = pick_controller(base, o.controller);
  const double h_f = spec.params.robust.h_f > 0.0 ? spec.params.robust.h_f : base.design.h_f;
  CheckRunOptions ro;

  FalsifyResult res;
  res.check = o.check;
  res.controller = spec.name;
  {
    Scenario s = base;
    s.sim.mode = o.mode;
    s.controllers = {spec};
    res.nominal = evaluate_point(s, o.check, FalsifyPoint{}, ro, by_tightness);
    if (res.nominal.verdict == Verdict::not_applicable && res.nominal.reason.rfind("the ", 0) == 0 &&
        std::isinf(res.nominal.margin))
      throw InputError("--check", "\"" + o.check + "\"", "a check that fits the law of " + spec.name + " (" + res.nominal.reason + ")");
  }
  for (const auto& r : check_catalogue())
    if (o.check == r.name) res.units = "";
  auto eval_x = [&](const std::array<double, falsify_dims>& x) {
    const FalsifyPoint p = decode(x, o, h_f);
    return evaluate_point(apply_point(base, p, spec.name, o.mode), o.check, p, ro, by_tightness);
  };

  // The optimizer.
  nlopt::algorithm alg = nlopt::GN_CRS2_LM;
  if (o.algorithm == "direct") alg = nlopt::GN_DIRECT_L;
  else if (o.algorithm == "sbplx") alg = nlopt::LN_SBPLX;
  else if (o.algorithm != "crs2") throw InputError("--algorithm", "\"" + o.algorithm + "\"", "crs2, direct or sbplx");
  nlopt::srand(o.seed);
  nlopt::opt opt(alg, falsify_dims);
  opt.set_lower_bounds(std::vector<double>(falsify_dims, 0.0));
  opt.set_upper_bounds(std::vector<double>(falsify_dims, 1.0));
  opt.set_maxeval(o.evaluations);
  // CRS2's default population, 10 (n + 1) = 120, would spend a small budget on its initial random
  // set alone: keep a quarter of the budget for it (at least n + 2).
  if (alg == nlopt::GN_CRS2_LM)
    opt.set_population(static_cast<unsigned>(std::max(falsify_dims + 2, std::min(10 * (falsify_dims + 1), o.evaluations / 4))));
  res.optimizer.margin = res.optimizer.objective = std::numeric_limits<double>::infinity();
  struct Ctx {
    decltype(eval_x)* f;
    FalsifyResult* r;
    bool require_applicable;
  } ctx{&eval_x, &res, o.require_applicable};
  opt.set_min_objective(
      [](const std::vector<double>& xv, std::vector<double>&, void* data) -> double {
        auto* c = static_cast<Ctx*>(data);
        std::array<double, falsify_dims> x{};
        for (int i = 0; i < falsify_dims; ++i) x[static_cast<std::size_t>(i)] = std::min(1.0, std::max(0.0, xv[static_cast<std::size_t>(i)]));
        const FalsifyEval e = (*c->f)(x);
        ++c->r->optimizer_evals;
        const bool counts = !c->require_applicable || e.verdict != Verdict::not_applicable;
        if (!counts) ++c->r->optimizer_skipped;
        if (counts && e.objective < c->r->optimizer.objective) c->r->optimizer = e;
        c->r->optimizer_trace.push_back(c->r->optimizer.objective);
        // NLopt needs a finite objective: a check without a margin, or one that does not apply,
        // counts as a large one.
        if (!counts) return 1e3 + (std::isfinite(e.objective) ? std::abs(e.objective) : 1e3);
        return std::isfinite(e.objective) ? e.objective : 1e300;
      },
      &ctx);
  std::vector<double> x0(falsify_dims, 0.5);
  x0[5] = 0.0;  // start without disturbance for the local method
  x0[7] = 0.0;
  double fmin = 0.0;
  try {
    const auto st = opt.optimize(x0, fmin);
    res.nlopt_status = st == nlopt::MAXEVAL_REACHED ? "maxeval reached" : "converged (" + std::to_string(static_cast<int>(st)) + ")";
  } catch (const nlopt::roundoff_limited&) {
    res.nlopt_status = "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    res.nlopt_status = "forced stop";
  } catch (const std::runtime_error& e) {
    res.nlopt_status = std::string("NLopt: ") + e.what();
  }

  // Random sampling at the same number of simulations, from (seed, sample, "falsify/random/<dim>").
  if (o.random_baseline) {
    res.random.margin = res.random.objective = std::numeric_limits<double>::infinity();
    std::array<RandomStream, falsify_dims> streams = [&]<std::size_t... I>(std::index_sequence<I...>) {
      return std::array<RandomStream, falsify_dims>{RandomStream(o.seed, 0, "falsify/random/" + std::to_string(I))...};
    }(std::make_index_sequence<falsify_dims>{});
    for (int i = 0; i < res.optimizer_evals; ++i) {
      std::array<double, falsify_dims> x{};
      for (int j = 0; j < falsify_dims; ++j)
        x[static_cast<std::size_t>(j)] = streams[static_cast<std::size_t>(j)].uniform(static_cast<std::uint64_t>(i));
      const FalsifyEval e = eval_x(x);
      ++res.random_evals;
      const bool counts = !o.require_applicable || e.verdict != Verdict::not_applicable;
      if (!counts) ++res.random_skipped;
      if (counts && e.objective < res.random.objective) res.random = e;
      res.random_trace.push_back(res.random.objective);
    }
  }
  return res;
}

std::string worst_case_toml(const std::string& original_path, const FalsifyPoint& p, const std::string& controller,
                            LoopMode mode, const std::string& note) {
  std::ifstream f(original_path, std::ios::binary);
  if (!f) throw InputError("scenario", original_path, "a readable file");
  std::stringstream ss;
  ss << f.rdbuf();
  toml::table root = toml::parse(ss.str(), original_path);
  auto sub = [&](const char* key) -> toml::table& {
    if (!root.contains(key)) root.insert(key, toml::table{});
    return *root[key].as_table();
  };
  auto vec = [](const Vec<2>& v) { return toml::array{v[0], v[1]}; };
  auto& sc = sub("scenario");
  const std::string name = sc["name"].value_or(std::string("scenario"));
  sc.insert_or_assign("name", name + " (falsify worst case)");
  sc.insert_or_assign("description", note);
  sub("robot").insert_or_assign("payload", p.payload);
  sub("initial").insert_or_assign("e0", vec(p.e0));
  sub("initial").insert_or_assign("e0_dot", vec(p.e0_dot));
  sub("simulation").insert_or_assign("mode", std::string(to_string(mode)));
  toml::array dist;
  dist.push_back(toml::table{{"kind", "constant"}, {"value", vec(p.d)}});
  toml::array waves;
  waves.push_back(toml::table{{"amplitude", vec(p.a)}, {"frequency_hz", p.frequency_hz}, {"phase", p.phase}});
  dist.push_back(toml::table{{"kind", "sinusoids"}, {"sinusoids", waves}});
  root.insert_or_assign("disturbance", dist);
  toml::array ctrl;
  if (auto* arr = root["controller"].as_array())
    for (auto& c : *arr)
      if (auto* t = c.as_table()) {
        const std::string preset = (*t)["preset"].value_or(std::string());
        const std::string nm = (*t)["name"].value_or(preset);
        if (nm == controller) ctrl.push_back(*t);
      }
  root.insert_or_assign("controller", ctrl);
  std::ostringstream out;
  out << "# Written by sasmc falsify: the worst case found (see [scenario].description).\n";
  out << write_toml(root) << "\n";
  return out.str();
}

}  // namespace sasmc::checks
