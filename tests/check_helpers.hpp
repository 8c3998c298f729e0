// Helpers for the theorem-check tests: run one controller on a plant in either loop and observe it
// with the monitors, for any model and trajectory (tests need a constant q_d and a broken model).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include "sasmc/proofs_checks/checks.hpp"

namespace sasmc::testing {

struct ConstantTrajectory {
  Vec<2> q;
  Desired<2> operator()(double) const noexcept { return {q, Vec<2>::Zero(), Vec<2>::Zero()}; }
};

// Run and check. `check_params` (default: the run's) lets a test observe a run with a controller
// description that differs from the one that ran (an injected implementation defect).
template <RobotModel Model, typename Traj>
std::vector<checks::CheckResult> run_and_check(const Plant<Model>& plant, const ControllerParams<Model>& params,
                                               const Traj& traj, const Vec<Model::n>& q0, const Vec<Model::n>& q0_dot,
                                               SimOptions opt, const InertiaBounds& kb,
                                               const std::function<void(checks::TheoremConstants&)>& edit = {},
                                               const ControllerParams<Model>* check_params = nullptr,
                                               RunStatus* status = nullptr) {
  opt.record = true;
  const Controller<Model> ctrl(params);
  const auto run = simulate(plant, ctrl, traj, q0, q0_dot, opt);
  if (status) *status = run.status;
  const Controller<Model> observed(check_params ? *check_params : params);
  checks::CheckContext<Model, Model::n> ctx;
  ctx.plant = plant;
  ctx.controller = &observed;
  ctx.trajectory = [traj](double t) { return traj(t); };
  ctx.options = opt;
  if (opt.mode == LoopMode::continuous) {
    SimOptions fine = opt;
    fine.integrator = opt.integrator.refined();
    const auto est = checks::integration_check(run, simulate(plant, ctrl, traj, q0, q0_dot, fine));
    ctx.integration_error = est.max_dxi;
    ctx.integration_why = est.why;
    ctx.integration_error_at = est.dxi;
  }
  ctx.stated = kb;
  ctx.constants = checks::theorem_constants(observed.params(), kb);
  if (edit) edit(ctx.constants);
  return checks::evaluate_checks(ctx, run);
}

inline const checks::CheckResult& get(const std::vector<checks::CheckResult>& v, const std::string& name) {
  for (const auto& r : v)
    if (r.name == name) return r;
  throw std::runtime_error("no check " + name);
}

}  // namespace sasmc::testing
