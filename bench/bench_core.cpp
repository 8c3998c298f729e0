// Google Benchmark programs for the core kernels (bench/RESULTS.md has the numbers and targets):
//   BM_ControllerStep/<preset>            one Controller<Scara2>::evaluate, simulation gains
//   BM_ControllerStepWithUpdate/<preset>  evaluate + advance_euler (the per-sample controller work)
//   BM_Regressor                          Scara2::Y
//   BM_PlantRhs                           Plant<Scara2>::rhs
//   BM_ClosedLoop10s/<case>               one 10-s sampled-data run of a 6-4 case (default SimOptions)
//   BM_ReproducePaperSim                  the seven 6-4 cases, as `sasmc reproduce paper-sim` runs them
//   BM_ExperimentClosedLoop10s/<case>     one 10-s run of scenarios/paper-experiment.toml (6-5 gains)
//   BM_CheckCase/<case>/<loop>            sasmc check for one 6-4 case: the recorded run (and, in
//                                         continuous time, the refined run) plus every monitor
//   BM_Monitors/<case>                    the monitors alone on a recorded sampled-data run
//   BM_ReadLog, BM_ReplayLog              a 1,000,000-row, 15-column log in the DFKI files' format:
//                                         parsing alone, and controller replay (parsing included)
//                                         through a DFKI SASMC I; rows/s counters
// The kernel benchmarks cycle through kInputs inputs recorded from a closed-loop run of the same
// preset (the paper's trajectory and plant), so neither constant folding nor a perfectly trained
// branch predictor makes the number meaningless. Consecutive kernel calls are independent, so the
// kernel numbers are throughput per call (out-of-order overlap allowed); the closed-loop runs are
// the sequential, latency-bound case.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/controller.hpp"
#include "sasmc/core/plant.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/hw_replay/dfki_params.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/proofs_checks/run_checks.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace {

using namespace sasmc;

using Ctrl = Controller<Scara2>;
constexpr std::size_t kInputs = 1024;  // a power of two: the index wraps with a mask
static_assert((kInputs & (kInputs - 1)) == 0);

struct StepInput {
  double t;
  Ctrl::State s;
  Vec<2> q, q_dot;
  Desired<2> d;
  Vec<2> u;  // torque applied on the sample interval (for the plant benchmark)
};

// kInputs samples spread evenly over a recorded closed-loop run of params on the paper's setup.
std::vector<StepInput> recorded_inputs(const PaperSim& sim, const ControllerParams<Scara2>& params) {
  const Ctrl ctrl(params);
  SimOptions opt = sim.options;
  opt.record = true;
  const auto res = simulate(sim.plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, opt);
  const auto& ser = res.series;  // shorter than N + 1 samples if the run diverged
  std::vector<StepInput> in;
  in.reserve(kInputs);
  for (std::size_t i = 0; i < kInputs; ++i) {
    const auto& r = ser[std::min(ser.size() - 1, i * ser.size() / kInputs)];
    StepInput x;
    x.t = r.t;
    x.s.z = r.z;
    x.s.beta_hat_E = r.beta_hat_E;
    x.q = r.q;
    x.q_dot = r.q_dot;
    x.d = sim.trajectory(r.t);
    x.u = r.u;
    in.push_back(x);
  }
  return in;
}

void BM_ControllerStep(benchmark::State& state, const Ctrl* ctrl, const std::vector<StepInput>* inputs) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const StepInput& x = in[i];
    auto out = ctrl->evaluate(x.t, x.s, x.q, x.q_dot, x.d);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ControllerStepWithUpdate(benchmark::State& state, const Ctrl* ctrl, const std::vector<StepInput>* inputs,
                                 double dt) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const StepInput& x = in[i];
    Ctrl::State s = x.s;
    const auto out = ctrl->evaluate(x.t, s, x.q, x.q_dot, x.d);
    ctrl->advance_euler(s, out, dt);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.tau);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

struct RegressorInput {
  Vec<2> q, q_dot, q_r_dot, q_r_ddot;
};

void BM_Regressor(benchmark::State& state, const std::vector<RegressorInput>* inputs) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const RegressorInput& x = in[i];
    Mat<2, 4> Y = Scara2::Y(x.q, x.q_dot, x.q_r_dot, x.q_r_ddot);
    benchmark::DoNotOptimize(Y);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PlantRhs(benchmark::State& state, const Plant<Scara2>* plant, const std::vector<Vec<4>>* xs,
                 const std::vector<Vec<2>>* taus) {
  std::size_t i = 0;
  for (auto _ : state) {
    Vec<4> dx = plant->rhs((*xs)[i], (*taus)[i]);
    benchmark::DoNotOptimize(dx);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ClosedLoop10s(benchmark::State& state, const PaperSim* sim, const Ctrl* ctrl) {
  for (auto _ : state) {
    auto res = simulate(sim->plant, *ctrl, sim->trajectory, sim->q0, sim->q0_dot, sim->options);
    benchmark::DoNotOptimize(res.indices);
    if (res.status != RunStatus::ok) {
      state.SkipWithError(("run ended " + std::string(to_string(res.status)) + ": " + res.reason).c_str());
      break;
    }
  }
  // items = controller samples (N + 1 per run)
  state.SetItemsProcessed(state.iterations() * (sim->options.samples() + 1));
}

// What `sasmc reproduce paper-sim` computes (analysis/src/reproduce.cpp: paper_sim() and run_case
// for each case), without the printing, the claim checks or --verify-convergence.
void BM_ReproducePaperSim(benchmark::State& state) {
  for (auto _ : state) {
    const PaperSim sim = paper_sim();
    for (const auto& c : sim.cases) {
      const Ctrl ctrl(c.controller);
      auto res = simulate(sim.plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, sim.options);
      benchmark::DoNotOptimize(res.indices);
      if (res.status != RunStatus::ok) {
        state.SkipWithError(("case " + c.name + " ended " + to_string(res.status)).c_str());
        return;
      }
    }
  }
}

void BM_CheckCase(benchmark::State& state, const PaperSim* sim, const PaperSimCase* c, LoopMode mode,
                  const InertiaBounds* kb) {
  for (auto _ : state) {
    auto cc = checks::check_case(*sim, *c, mode, {}, *kb);
    benchmark::DoNotOptimize(cc.checks);
  }
}

void BM_Monitors(benchmark::State& state, const PaperSim* sim, const Ctrl* ctrl, const InertiaBounds* kb) {
  SimOptions opt = sim->options;
  opt.record = true;
  const auto run = simulate(sim->plant, *ctrl, sim->trajectory, sim->q0, sim->q0_dot, opt);
  checks::CheckContext<Scara2, 2> ctx;
  ctx.plant = sim->plant;
  ctx.controller = ctrl;
  ctx.trajectory = [traj = sim->trajectory](double t) { return traj(t); };
  ctx.options = opt;
  ctx.stated = *kb;
  ctx.constants = checks::theorem_constants(ctrl->params(), *kb);
  for (auto _ : state) {
    auto r = checks::evaluate_checks(ctx, run);
    benchmark::DoNotOptimize(r);
  }
}

// A synthetic log in the DFKI files' columns: 1 M rows at a 2 ms step with ±0.1 ms jitter.
std::string make_big_log(long rows) {
  const std::string path = "/tmp/sasmc_bench_log.csv";
  LogWriter w(path, {"pos_meas1", "pos_meas2", "vel_meas1", "vel_meas2", "pos_filt1", "pos_filt2", "vel_filt1",
                     "vel_filt2", "tau_con1", "tau_con2", "tau_fric1", "tau_fric2", "tau_meas1", "tau_meas2"});
  const RandomStream jitter(1, 0, "bench/log/jitter");
  std::vector<double> v(14);
  for (long i = 0; i < rows; ++i) {
    const double t = 0.002 * static_cast<double>(i) + 1e-4 * (jitter.uniform(static_cast<std::uint64_t>(i)) - 0.5);
    const double q1 = 0.5 * std::sin(2.0 * t), q2 = 0.8 * std::sin(2.0 * t + 0.5);
    const double v1 = std::cos(2.0 * t), v2 = 1.6 * std::cos(2.0 * t + 0.5);
    v = {q1, q2, v1, v2, q1, q2, v1, v2, 0.4 * std::sin(10 * t), 0.8 * std::cos(10 * t), 0.0, 0.0, 0.1, 0.2};
    w.row(t, v);
  }
  w.close();
  return path;
}

// Written on first use (about 300 MB), so other benchmark selections do not pay for it.
const std::string& big_log() {
  static const std::string path = make_big_log(1000000);
  return path;
}

void BM_ReadLog(benchmark::State& state) {
  const std::string* path = &big_log();
  long rows = 0;
  for (auto _ : state) {
    LogReader r(*path, {"q1", "q2", "q_dot1", "q_dot2", "tau1", "tau2", "tau_meas1", "tau_meas2"}, ColumnMap::dfki());
    double t;
    std::vector<double> v;
    while (r.next(t, v)) benchmark::DoNotOptimize(v.data());
    rows += r.rows();
  }
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}


void BM_ReplayLog(benchmark::State& state, const Controller<DfkiArm>* ctrl) {
  const std::string* path = &big_log();
  long rows = 0;
  for (auto _ : state) {
    const auto r = replay_controller(*path, ColumnMap::dfki(), *ctrl, DfkiHanging{}, false);
    benchmark::DoNotOptimize(r.max_tau);
    rows += r.rows;
  }
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  // Everything the registered benchmarks point to lives until main returns.
  const PaperSim sim = paper_sim();
  const double dt = sim.options.dt;

  const auto& names = preset_names();
  std::vector<Ctrl> controllers;
  controllers.reserve(names.size());
  std::vector<std::vector<StepInput>> inputs;
  inputs.reserve(names.size());
  for (const auto& name : names) {
    const auto params = scara_preset(name, GainSet::simulation);
    controllers.emplace_back(params);
    inputs.push_back(recorded_inputs(sim, params));
  }

  // Regressor and plant inputs from the SASMC I run: q̇_r, q̈_r from the compensator (5), (12).
  std::vector<RegressorInput> reg_inputs;
  std::vector<Vec<4>> plant_x;
  std::vector<Vec<2>> plant_tau;
  {
    const auto it = std::find(names.begin(), names.end(), "SASMC I");
    const std::size_t p = it == names.end() ? 0 : static_cast<std::size_t>(it - names.begin());
    const auto& in = inputs[p];
    const Compensator<2, 2> comp{controllers[p].params().compensator};
    for (const auto& x : in) {
      const auto sig = comp.eval(x.s.z, x.q, x.q_dot, x.d);
      reg_inputs.push_back({x.q, x.q_dot, sig.q_r_dot, sig.q_r_ddot});
      Vec<4> xs;
      xs << x.q, x.q_dot;
      plant_x.push_back(xs);
      plant_tau.push_back(x.u);
    }
  }

  for (std::size_t p = 0; p < names.size(); ++p)
    benchmark::RegisterBenchmark(("BM_ControllerStep/" + names[p]).c_str(), BM_ControllerStep, &controllers[p],
                                 &inputs[p]);
  for (std::size_t p = 0; p < names.size(); ++p)
    benchmark::RegisterBenchmark(("BM_ControllerStepWithUpdate/" + names[p]).c_str(), BM_ControllerStepWithUpdate,
                                 &controllers[p], &inputs[p], dt);
  benchmark::RegisterBenchmark("BM_Regressor", BM_Regressor, &reg_inputs);
  benchmark::RegisterBenchmark("BM_PlantRhs", BM_PlantRhs, &sim.plant, &plant_x, &plant_tau);

  std::vector<Ctrl> case_controllers;
  case_controllers.reserve(sim.cases.size());
  for (const auto& c : sim.cases) case_controllers.emplace_back(c.controller);
  for (std::size_t c = 0; c < sim.cases.size(); ++c)
    benchmark::RegisterBenchmark(("BM_ClosedLoop10s/" + sim.cases[c].name).c_str(), BM_ClosedLoop10s, &sim,
                                 &case_controllers[c])
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReproducePaperSim", BM_ReproducePaperSim)->Unit(benchmark::kMillisecond);

  // scenarios/paper-experiment.toml: friction, 100 Hz torque-path mode, resolver, filtered
  // velocity, 12-bit DAC, saturation, noise; the scenario's own integrator (dopri5, 1e-9).
  const RunSetup exp = make_setup(load_scenario(std::string(SASMC_SOURCE_DIR) + "/scenarios/paper-experiment.toml"));
  std::vector<Ctrl> exp_controllers;
  exp_controllers.reserve(exp.cases.size());
  for (const auto& c : exp.cases) exp_controllers.emplace_back(c.controller);
  for (std::size_t c = 0; c < exp.cases.size(); ++c)
    benchmark::RegisterBenchmark(("BM_ExperimentClosedLoop10s/" + exp.cases[c].name).c_str(), BM_ClosedLoop10s, &exp,
                                 &exp_controllers[c])
        ->Unit(benchmark::kMillisecond);

  const InertiaBounds kb = checks::true_inertia_bounds(sim);
  for (std::size_t c = 0; c < sim.cases.size(); ++c) {
    for (const LoopMode mode : {LoopMode::continuous, LoopMode::sampled})
      benchmark::RegisterBenchmark(("BM_CheckCase/" + sim.cases[c].name + "/" + to_string(mode)).c_str(), BM_CheckCase,
                                   &sim, &sim.cases[c], mode, &kb)
          ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Monitors/" + sim.cases[c].name).c_str(), BM_Monitors, &sim, &case_controllers[c], &kb)
        ->Unit(benchmark::kMillisecond);
  }

  // Logs (hw_replay).
  const Controller<DfkiArm> dfki_ctrl(dfki_sasmc1(
      load_dfki_arm(std::string(SASMC_SOURCE_DIR) + "/../shared/data/dfki_double_pendulum_sysid/design_C.0_model_3.0_parameters.yml"), 0.0));
  benchmark::RegisterBenchmark("BM_ReadLog", BM_ReadLog)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReplayLog", BM_ReplayLog, &dfki_ctrl)->Unit(benchmark::kMillisecond);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
