#include "sasmc/proofs_checks/run_checks.hpp"

#include <algorithm>

namespace sasmc::checks {

InertiaBounds true_inertia_bounds(const RunSetup& s) {
  double lo = s.plant.model.m_p, hi = s.plant.model.m_p;
  if (s.plant.effects.payload_step) {
    lo = std::min(lo, s.plant.effects.payload_step->payload);
    hi = std::max(hi, s.plant.effects.payload_step->payload);
  }
  const Scara2 base = s.plant.model;
  return inertia_bounds_over_payload<Scara2>([&](double m) { return base.with_payload_mass(m); }, lo, hi);
}

CaseCheck check_case(const RunSetup& s, const RunCase& c, LoopMode mode, const CheckRunOptions& o,
                     const InertiaBounds& computed) {
  CaseCheck out;
  out.case_name = c.name;
  out.mode = mode;
  out.computed = computed;
  out.stated = computed;
  if (o.k_prime) out.stated.k_prime = *o.k_prime;
  if (o.k_double_prime) out.stated.k_double_prime = *o.k_double_prime;
  const Controller<Scara2> ctrl(c.controller);
  SimOptions opt = s.options;
  opt.mode = mode;
  opt.record = true;
  const auto run = simulate(s.plant, ctrl, s.trajectory, s.q0, s.q0_dot, opt);
  out.status = run.status;
  out.t_end = run.t_end;
  out.run_reason = run.reason;
  out.indices = run.indices;
  CheckContext<Scara2, 2> ctx;
  if (mode == LoopMode::continuous) {
    SimOptions fine = opt;
    fine.integrator = opt.integrator.refined();
    const auto est = integration_check(run, simulate(s.plant, ctrl, s.trajectory, s.q0, s.q0_dot, fine));
    ctx.integration_error = est.max_dxi;
    ctx.integration_why = est.why;
    ctx.integration_error_at = est.dxi;
  }
  ctx.plant = s.plant;
  ctx.controller = &ctrl;
  const PaperTrajectory traj = s.trajectory;
  ctx.trajectory = [traj](double t) { return traj(t); };
  ctx.options = opt;
  ctx.stated = out.stated;
  ctx.constants = theorem_constants(c.controller, out.stated);
  out.constants = ctx.constants;
  out.checks = evaluate_checks(ctx, run, o.monitor);
  return out;
}

std::vector<CaseCheck> run_checks(const RunSetup& s, const CheckRunOptions& o) {
  for (const auto& name : o.cases) {
    const bool found = std::any_of(s.cases.begin(), s.cases.end(), [&](const RunCase& c) { return c.name == name; });
    if (!found) {
      std::string names;
      for (const auto& c : s.cases) names += (names.empty() ? "" : ", ") + c.name;
      throw InputError("--controller", "\"" + name + "\"", "a controller of " + s.name + " (" + names + ")");
    }
  }
  const InertiaBounds kb = true_inertia_bounds(s);
  std::vector<CaseCheck> v;
  for (const auto& c : s.cases) {
    if (!o.cases.empty() && std::find(o.cases.begin(), o.cases.end(), c.name) == o.cases.end()) continue;
    if (o.continuous) v.push_back(check_case(s, c, LoopMode::continuous, o, kb));
    if (o.sampled) v.push_back(check_case(s, c, LoopMode::sampled, o, kb));
  }
  return v;
}

CheckTally tally(const std::vector<CaseCheck>& v) {
  CheckTally t;
  for (const auto& cc : v)
    for (const auto& r : cc.checks) {
      if (r.verdict == Verdict::holds) ++t.holds;
      else if (r.verdict == Verdict::violated) ++t.violated;
      else {
        ++t.not_applicable;
        if (r.bound_failed()) ++t.failed_outside;
      }
    }
  return t;
}

}  // namespace sasmc::checks
