// Google Benchmark programs for the core kernels (bench/RESULTS.md has the numbers and targets;
// `cmake --build BUILD --target bench-record` rewrites it). Templated over the model (Scara2, DfkiArm):
//   BM_ControllerStep/<preset>            one Controller::evaluate, q_d(t) precomputed (scara2 presets
//                                         with the 6-4 gains; "DFKI SASMC I" = dfki_sasmc1)
//   BM_ControllerStepEvalRef/<preset>     q_d(t) evaluated (PaperTrajectory) + evaluate
//   BM_ControllerStepWithUpdate/<preset>  evaluate + advance_euler (the per-sample controller work)
//   BM_Trajectory                         PaperTrajectory (6-2): q_d, q̇_d, q̈_d at t
//   BM_Regressor/<model>                  Model::Y (2)
//   BM_RobustTerm/<kind>                  robust_term: ideal (11), smoothing 1 (18), smoothing 2 (22)
//   BM_Projection/<model>                 adaptation_rate (36) + the Euler update and clamp to the box
//   BM_PlantRhs/<model>                   Plant<Model>::rhs (1)
//   BM_Sensor                             the sensor model of scenarios/paper-experiment.toml: noise,
//                                         resolver quantisation, filtered velocity (both joints)
//   BM_ClosedLoop10s/<case>               one 10-s sampled-data run of a 6-4 case (default SimOptions),
//                                         of SMC on the same set-up, and of DFKI SASMC I (swing, no delay)
//   BM_SweepThroughput/threads:<T>        sasmc sweep of tests/sweeps/small.toml (96 samples x 2
//                                         controllers) into a fresh SQLite store; samples/s
//   BM_SampleSetup/<aliases|key paths>   one sample's set-up for bench/sweeps/paper_sim_sasmc2*.toml
//   BM_SweepPaperSimSasmc2[Paths]         those sweeps (200 samples of SASMC II) into a fresh store
//   BM_ReproducePaperSim                  the seven 6-4 cases, as `sasmc reproduce paper-sim` runs them
//   BM_ExperimentClosedLoop10s/<case>     one 10-s run of scenarios/paper-experiment.toml (6-5 gains)
//   BM_CheckCase/<case>/<loop>            sasmc check for one 6-4 case: the recorded run (and, in
//                                         continuous time, the refined run) plus every monitor
//   BM_Monitors/<case>                    the monitors alone on a recorded sampled-data run
//   BM_ReadLog, BM_ReplayLog              a 1,000,000-row, 15-column log in the DFKI files' format:
//                                         parsing alone, and controller replay (parsing included)
//                                         through a DFKI SASMC I; rows/s counters
//   BM_McapDecode/<compression>           every message of tests/bags/dfki_00*.mcap read and CDR-decoded;
//                                         JointState/s
//   BM_ReplayBag/<csv|mcap|db3>           controller replay of the DFKI bag fixture against the same rows
//                                         as a CSV; rows/s
// The kernel benchmarks cycle through kInputs inputs recorded from a closed-loop run of the same
// preset (the paper's trajectory and plant), so neither constant folding nor a perfectly trained
// branch predictor makes the number meaningless. Consecutive kernel calls are independent, so the
// kernel numbers are throughput per call (out-of-order overlap allowed); the closed-loop runs are
// the sequential, latency-bound case.
#include <fstream>
#include <unistd.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/source_dir.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/hw_replay/cdr.hpp"
#include "sasmc/hw_replay/mcap.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/lanes.hpp"
#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/controller.hpp"
#include "sasmc/core/plant.hpp"
#include "sasmc/core/presets.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/core/trajectory.hpp"
#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/proofs_checks/run_checks.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace {

using namespace sasmc;

using Ctrl = Controller<Scara2>;
constexpr std::size_t kInputs = 1024;  // a power of two: the index wraps with a mask
static_assert((kInputs & (kInputs - 1)) == 0);

template <RobotModel Model>
struct StepInput {
  double t;
  typename Controller<Model>::State s;
  Vec<2> q, q_dot;
  Desired<2> d;
  Vec<2> u;  // torque applied on the sample interval (for the plant benchmark)
};

// kInputs samples spread evenly over a recorded closed-loop run of params.
template <RobotModel Model, typename Traj>
std::vector<StepInput<Model>> recorded_inputs(const Plant<Model>& plant, const Traj& traj, const Vec<2>& q0,
                                              const Vec<2>& q0_dot, SimOptions opt,
                                              const ControllerParams<Model>& params) {
  const Controller<Model> ctrl(params);
  opt.record = true;
  const auto res = simulate(plant, ctrl, traj, q0, q0_dot, opt);
  const auto& ser = res.series;  // shorter than N + 1 samples if the run diverged
  std::vector<StepInput<Model>> in;
  in.reserve(kInputs);
  for (std::size_t i = 0; i < kInputs; ++i) {
    const auto& r = ser[std::min(ser.size() - 1, i * ser.size() / kInputs)];
    StepInput<Model> x;
    x.t = r.t;
    x.s.z = r.z;
    x.s.beta_hat_E = r.beta_hat_E;
    x.q = r.q;
    x.q_dot = r.q_dot;
    x.d = traj(r.t);
    x.u = r.u;
    in.push_back(x);
  }
  return in;
}

template <RobotModel Model>
void BM_ControllerStep(benchmark::State& state, const Controller<Model>* ctrl,
                       const std::vector<StepInput<Model>>* inputs) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = in[i];
    auto out = ctrl->evaluate(x.t, x.s, x.q, x.q_dot, x.d);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The reference evaluated in the step, as a loop without a precomputed trajectory does it.
template <RobotModel Model, typename Traj>
void BM_ControllerStepEvalRef(benchmark::State& state, const Controller<Model>* ctrl,
                              const std::vector<StepInput<Model>>* inputs, Traj traj) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = in[i];
    const Desired<2> d = traj(x.t);
    auto out = ctrl->evaluate(x.t, x.s, x.q, x.q_dot, d);
    benchmark::DoNotOptimize(out);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

template <RobotModel Model>
void BM_ControllerStepWithUpdate(benchmark::State& state, const Controller<Model>* ctrl,
                                 const std::vector<StepInput<Model>>* inputs, double dt) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = in[i];
    auto s = x.s;
    const auto out = ctrl->evaluate(x.t, s, x.q, x.q_dot, x.d);
    ctrl->advance_euler(s, out, dt);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.tau);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Trajectory(benchmark::State& state, const std::vector<StepInput<Scara2>>* inputs) {
  const PaperTrajectory traj;
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = traj((*inputs)[i].t);
    benchmark::DoNotOptimize(d);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The regressor's arguments at recorded samples: q̇_r, q̈_r from the compensator (5), (12).
struct RegressorInput {
  Vec<2> q, q_dot, q_r_dot, q_r_ddot, xi;
  double t;
};

template <RobotModel Model>
std::vector<RegressorInput> regressor_inputs(const Controller<Model>& ctrl, const std::vector<StepInput<Model>>& in) {
  std::vector<RegressorInput> r;
  for (const auto& x : in) {
    const auto sig = ctrl.compensator().eval(x.s.z, x.q, x.q_dot, x.d);
    r.push_back({x.q, x.q_dot, sig.q_r_dot, sig.q_r_ddot, sig.xi, x.t});
  }
  return r;
}

template <RobotModel Model>
void BM_Regressor(benchmark::State& state, const std::vector<RegressorInput>* inputs) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const RegressorInput& x = in[i];
    Mat<2, Model::k> Y = Model::Y(x.q, x.q_dot, x.q_r_dot, x.q_r_ddot);  // (2)
    benchmark::DoNotOptimize(Y);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// ξ, h = h_f + ‖Y_E‖ β_max and t at recorded samples of a preset with that robust term.
struct RobustInput {
  Vec<2> xi;
  double h, t;
};

void BM_RobustTerm(benchmark::State& state, const RobustParams<2>* p, const std::vector<RobustInput>* inputs) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const RobustInput& x = in[i];
    Vec<2> tau = robust_term(*p, x.xi, x.h, x.t);  // (11), (18), (22)
    benchmark::DoNotOptimize(tau);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// The projection (36): β̂̇_E from ρ = Y_Eᵀ ξ, then the Euler step and the clamp to the box.
template <int KE>
struct ProjectionInput {
  Vec<KE> beta_hat_E, rho;
};

template <int KE>
void BM_Projection(benchmark::State& state, const AdaptationParams<KE>* p, const std::vector<ProjectionInput<KE>>* inputs,
                   double dt) {
  const auto& in = *inputs;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = in[i];
    Vec<KE> b = x.beta_hat_E;
    const Vec<KE> rate = adaptation_rate(*p, b, x.rho);  // (36)
    b += dt * rate;
    clamp_to_box(*p, b);
    benchmark::DoNotOptimize(b);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

template <RobotModel Model>
void BM_PlantRhs(benchmark::State& state, const Plant<Model>* plant, const std::vector<StepInput<Model>>* inputs) {
  std::vector<Vec<4>> xs;
  for (const auto& x : *inputs) {
    Vec<4> v;
    v << x.q, x.q_dot;
    xs.push_back(v);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    Vec<4> dx = plant->rhs(xs[i], (*inputs)[i].u);  // (1)
    benchmark::DoNotOptimize(dx);
    i = (i + 1) & (kInputs - 1);
  }
  state.SetItemsProcessed(state.iterations());
}

// One sample of the sensor model as run_sampled applies it (core/closed_loop.hpp): noise from the
// counter-based streams, resolver quantisation, and the filtered backward-difference velocity.
void BM_Sensor(benchmark::State& state, const SensorModel<2>* sensor, const std::vector<StepInput<Scara2>>* inputs,
               double dt) {
  const std::array<RandomStream, 2> noise = {RandomStream(1, 0, "sensor/noise/joint0"),
                                             RandomStream(1, 0, "sensor/noise/joint1")};
  VelocityFilter<2> vf(sensor->velocity_cutoff_hz, dt);
  vf.reset((*inputs)[0].q, (*inputs)[0].q_dot);
  std::size_t i = 0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    Vec<2> q_meas = (*inputs)[i].q;
    for (int j = 0; j < 2; ++j) {
      q_meas[j] += sensor->noise_std[j] * noise[static_cast<std::size_t>(j)].normal(k);
      q_meas[j] = sensor->quantise(q_meas[j]);
    }
    const Vec<2>& v = vf.update(q_meas);
    benchmark::DoNotOptimize(q_meas);
    benchmark::DoNotOptimize(v);
    i = (i + 1) & (kInputs - 1);
    ++k;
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

// What `sasmc reproduce paper-sim` computes (analysis/src/run/reproduce.cpp: paper_sim() and run_case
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


// Decoding a bag. Every message of an MCAP file read (mcap::Reader) and decoded (CDR):
// JointState on /joint_states, Float64MultiArray on the command topic. Counter: JointState/s.
void BM_McapDecode(benchmark::State& state, const std::string* path) {
  long joint_states = 0, messages = 0;
  cdr::JointState js;
  std::vector<double> cmd;
  for (auto _ : state) {
    mcap::Reader r(*path);
    mcap::Message m;
    while (r.next(m)) {
      if (r.channels().at(m.channel).topic == "/joint_states") {
        cdr::decode(m.data, js);
        ++joint_states;
      } else {
        cdr::decode_float64_multi_array(m.data, cmd);
      }
      ++messages;
    }
    benchmark::DoNotOptimize(js.position.data());
  }
  state.counters["JointState/s"] = benchmark::Counter(static_cast<double>(joint_states), benchmark::Counter::kIsRate);
  state.counters["messages/s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
}

// The controller replay of a bag (the DFKI fixture through its mapping) against the same rows as a CSV
// (the DFKI recording cut to the bag's 3.5 s, its times at the bag's nanosecond resolution).
void BM_ReplayBag(benchmark::State& state, const std::string* log, const ColumnMap* map, const Controller<DfkiArm>* ctrl) {
  long rows = 0;
  for (auto _ : state) {
    const auto r = replay_controller(*log, *map, *ctrl, DfkiHanging{}, false);
    benchmark::DoNotOptimize(r.max_tau);
    rows += r.rows;
  }
  state.counters["rows/s"] = benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsRate);
}

std::string bag_csv() {
  const std::string out = "/tmp/sasmc_bench_bag_" + std::to_string(::getpid()) + ".csv";
  std::ifstream in(sasmc::test::source_dir() + "/../shared/data/dfki_double_pendulum_sysid/design_C.0_sysid_trajectory_00.csv");
  std::ofstream o(out);
  std::string line;
  std::getline(in, line);
  o << line << "\n";
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    const double t = std::stod(line.substr(0, comma));
    if (t >= 3.5) continue;
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", static_cast<double>(std::llround(t * 1e9)) / 1e9);
    o << b << line.substr(comma) << "\n";
  }
  return out;
}

void BM_ClosedLoop10sDfki(benchmark::State& state, const Plant<DfkiArm>* plant, const Controller<DfkiArm>* ctrl) {
  const DfkiSwing traj;
  const auto d0 = traj(0.0);
  const SimOptions opt = dfki_swing_options();
  for (auto _ : state) {
    auto res = simulate(*plant, *ctrl, traj, d0.q_d, d0.q_d_dot, opt);
    benchmark::DoNotOptimize(res.indices);
    if (res.status != RunStatus::ok) {
      state.SkipWithError(("run ended " + std::string(to_string(res.status))).c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * (opt.samples() + 1));
}

// The W jobs of a lane benchmark (state.range(0) = W, one per sim), or none (and the benchmark
// skipped) when this CPU cannot run W lanes.
std::vector<lanes::Job> lane_jobs(benchmark::State& state, const std::vector<PaperSim>* sims, const PaperSimCase* c) {
  const int W = static_cast<int>(state.range(0));
  std::vector<lanes::Job> jobs;
  if (std::min(W, 8) > lanes::widest_supported()) {
    state.SkipWithError(("this CPU runs at most " + std::to_string(lanes::widest_supported()) + " lanes").c_str());
    return jobs;
  }
  for (int i = 0; i < W; ++i) {
    const PaperSim& s = (*sims)[static_cast<std::size_t>(i)];
    jobs.push_back({&s.plant, &c->controller, s.q0, s.q0_dot});
  }
  return jobs;
}

// The same run at W = 1 with the series recorded (SimOptions::record: the recorder's loop and the
// 10 001 SampleRecords a report or --csv reads), against BM_Lanes10sWorstCase/W:1.
void BM_Lanes10sRecorded(benchmark::State& state, const std::vector<PaperSim>* sims, const PaperSimCase* c) {
  const std::vector<lanes::Job> jobs = lane_jobs(state, sims, c);
  if (jobs.empty()) return;
  SimOptions o = (*sims)[0].options;
  o.record = true;
  for (auto _ : state) {
    auto res = lanes::run(1, (*sims)[0].trajectory, o, jobs);
    benchmark::DoNotOptimize(res[0].series.data());
    if (res[0].status != RunStatus::ok) {
      state.SkipWithError("the run did not end ok");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations() * (o.samples() + 1));
}

// One batch of W lanes of the 10-s paper simulation (SASMC II, worst-case f̃
// with rho = 1, the shared reference table), W = 1, 4, 8, 16; each lane its own payload. Counter:
// sample-controllers per second on one thread.
void BM_Lanes10sWorstCase(benchmark::State& state, const std::vector<PaperSim>* sims, const PaperSimCase* c) {
  const int W = static_cast<int>(state.range(0));
  const std::vector<lanes::Job> jobs = lane_jobs(state, sims, c);
  if (jobs.empty()) return;
  for (auto _ : state) {
    auto res = lanes::run(W, (*sims)[0].trajectory, (*sims)[0].options, jobs);
    benchmark::DoNotOptimize(res.data());
    if (res[0].status != RunStatus::ok) {
      state.SkipWithError("a lane did not end ok");
      break;
    }
  }
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * W), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(state.iterations() * W * ((*sims)[0].options.samples() + 1));
}

// The kernel's pieces per width (the target: a controller step <= 25 ns with the reference
// precomputed): 1000 chained controller steps or plant right-hand sides of SASMC II with the
// worst-case term, W lanes at once; items = lane-steps.
void BM_LanesKernel(benchmark::State& state, const std::vector<PaperSim>* sims, const PaperSimCase* c, lanes::KernelPart part) {
  const int W = static_cast<int>(state.range(0));
  const std::vector<lanes::Job> jobs = lane_jobs(state, sims, c);
  if (jobs.empty()) return;
  constexpr long reps = 1000;
  for (auto _ : state) benchmark::DoNotOptimize(lanes::bench_kernel(W, (*sims)[0].trajectory, (*sims)[0].options, jobs, reps, part));
  state.SetItemsProcessed(state.iterations() * reps * W);
}

// A sweep's throughput against threads: tests/sweeps/small.toml with 96 samples (x 2 controllers)
// into a fresh store per iteration; the store's creation is inside the timing.
void BM_SweepThroughput(benchmark::State& state, const Sweep* sweep) {
  const std::string db = "/tmp/sasmc_bench_sweep.db";
  long samples = 0;
  for (auto _ : state) {
    std::remove(db.c_str());
    SweepOptions o;
    o.db_path = db;
    o.threads = static_cast<int>(state.range(0));
    o.quiet = true;
    std::ostringstream progress;
    const auto r = run_sweep(*sweep, o, progress);
    samples += r.samples_run;
    if (r.failed > 0) {
      state.SkipWithError("a sweep sample failed");
      break;
    }
  }
  std::remove(db.c_str());
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

// One sample's set-up (sample_setup): the base scenario with the sample's values applied, from the
// aliases (on the parsed scenario) or from key paths (on its TOML tree, parsed again per sample).
void BM_SampleSetup(benchmark::State& state, const Sweep* sweep) {
  long i = 0;
  for (auto _ : state) {
    const RunSetup st = sample_setup(*sweep, i, sample_point(*sweep, i));
    benchmark::DoNotOptimize(st.true_payload);
    i = (i + 1) % sweep->samples;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Everything the registered benchmarks point to lives until main returns.
  // paper_sim() keeps no table (sample times only); the benchmarks of one run give it the table a
  // sweep shares, and BM_ReproducePaperSim measures paper_sim() as reproduce runs it.
  PaperSim sim = paper_sim();
  sim.trajectory.table = paper_reference(sim.options, false);
  const double dt = sim.options.dt;

  const auto& names = preset_names();
  std::vector<Ctrl> controllers;
  controllers.reserve(names.size());
  std::vector<std::vector<StepInput<Scara2>>> inputs;
  inputs.reserve(names.size());
  for (const auto& name : names) {
    const auto params = scara_preset(name, GainSet::simulation);
    controllers.emplace_back(params);
    inputs.push_back(recorded_inputs(sim.plant, sim.trajectory, sim.q0, sim.q0_dot, sim.options, params));
  }
  auto preset_index = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? std::size_t{0} : static_cast<std::size_t>(it - names.begin());
  };

  // The DFKI arm (model 3.0 file) with dfki_sasmc1, tracking a swing.
  const DfkiArm dfki_truth = load_dfki_arm(sasmc::test::source_dir() +
                                           "/../shared/data/dfki_double_pendulum_sysid/design_C.0_model_3.0_parameters.yml");
  Plant<DfkiArm> dfki_plant;
  dfki_plant.model = dfki_truth;
  const Controller<DfkiArm> dfki_swing_ctrl(dfki_sasmc1(dfki_truth));
  const auto dfki_d0 = DfkiSwing{}(0.0);
  const auto dfki_inputs = recorded_inputs(dfki_plant, DfkiSwing{}, dfki_d0.q_d, dfki_d0.q_d_dot, dfki_swing_options(),
                                           dfki_sasmc1(dfki_truth));

  for (std::size_t p = 0; p < names.size(); ++p)
    benchmark::RegisterBenchmark(("BM_ControllerStep/" + names[p]).c_str(), BM_ControllerStep<Scara2>, &controllers[p],
                                 &inputs[p]);
  benchmark::RegisterBenchmark("BM_ControllerStep/DFKI SASMC I", BM_ControllerStep<DfkiArm>, &dfki_swing_ctrl, &dfki_inputs);
  for (std::size_t p = 0; p < names.size(); ++p)
    benchmark::RegisterBenchmark(("BM_ControllerStepEvalRef/" + names[p]).c_str(),
                                 BM_ControllerStepEvalRef<Scara2, PaperTrajectory>, &controllers[p], &inputs[p],
                                 PaperTrajectory{});
  benchmark::RegisterBenchmark("BM_ControllerStepEvalRef/DFKI SASMC I", BM_ControllerStepEvalRef<DfkiArm, DfkiSwing>,
                               &dfki_swing_ctrl, &dfki_inputs, DfkiSwing{});
  for (std::size_t p = 0; p < names.size(); ++p)
    benchmark::RegisterBenchmark(("BM_ControllerStepWithUpdate/" + names[p]).c_str(), BM_ControllerStepWithUpdate<Scara2>,
                                 &controllers[p], &inputs[p], dt);
  benchmark::RegisterBenchmark("BM_ControllerStepWithUpdate/DFKI SASMC I", BM_ControllerStepWithUpdate<DfkiArm>,
                               &dfki_swing_ctrl, &dfki_inputs, dt);
  benchmark::RegisterBenchmark("BM_Trajectory", BM_Trajectory, &inputs[preset_index("SASMC I")]);

  // Kernels at the SASMC I samples (scara2) and the DFKI swing samples.
  const std::size_t p1 = preset_index("SASMC I");
  const auto reg_scara = regressor_inputs(controllers[p1], inputs[p1]);
  const auto reg_dfki = regressor_inputs(dfki_swing_ctrl, dfki_inputs);
  benchmark::RegisterBenchmark("BM_Regressor/scara2", BM_Regressor<Scara2>, &reg_scara);
  benchmark::RegisterBenchmark("BM_Regressor/dfki", BM_Regressor<DfkiArm>, &reg_dfki);

  // Robust terms: (11) at the SMC samples, (18) at SASMC I's, (22) at SASMC II's.
  std::vector<std::vector<RobustInput>> robust_inputs;
  std::vector<const RobustParams<2>*> robust_params;
  const std::vector<std::pair<std::string, std::string>> robust_cases = {
      {"ideal", "SMC"}, {"smoothing1", "SASMC I"}, {"smoothing2", "SASMC II"}};
  robust_inputs.reserve(robust_cases.size());
  for (const auto& [kind, preset] : robust_cases) {
    const std::size_t p = preset_index(preset);
    const auto& rp = controllers[p].params().robust;
    std::vector<RobustInput> ri;
    for (const auto& x : regressor_inputs(controllers[p], inputs[p])) {
      const Mat<2, 4> Y = Scara2::Y(x.q, x.q_dot, x.q_r_dot, x.q_r_ddot);
      ri.push_back({x.xi, rp.h_f + Y.col(3).norm() * rp.beta_max, x.t});  // (10), (11)
    }
    robust_inputs.push_back(std::move(ri));
    robust_params.push_back(&rp);
  }
  for (std::size_t r = 0; r < robust_cases.size(); ++r)
    benchmark::RegisterBenchmark(("BM_RobustTerm/" + robust_cases[r].first).c_str(), BM_RobustTerm, robust_params[r],
                                 &robust_inputs[r]);

  // Projection (36): SASMC I on the SCARA (k_E = 1), DFKI SASMC I (k_E = 6).
  std::vector<ProjectionInput<1>> proj_scara;
  for (std::size_t i = 0; i < kInputs; ++i) {
    const auto& x = reg_scara[i];
    const Mat<2, 4> Y = Scara2::Y(x.q, x.q_dot, x.q_r_dot, x.q_r_ddot);
    proj_scara.push_back({inputs[p1][i].s.beta_hat_E, Vec<1>(Y.col(3).transpose() * x.xi)});
  }
  std::vector<ProjectionInput<6>> proj_dfki;
  for (std::size_t i = 0; i < kInputs; ++i) {
    const auto& x = reg_dfki[i];
    const Mat<2, 10> Y = DfkiArm::Y(x.q, x.q_dot, x.q_r_dot, x.q_r_ddot);
    proj_dfki.push_back({dfki_inputs[i].s.beta_hat_E, Vec<6>(Y.leftCols<6>().transpose() * x.xi)});
  }
  benchmark::RegisterBenchmark("BM_Projection/scara2", BM_Projection<1>, &controllers[p1].params().adaptation,
                               &proj_scara, dt);
  benchmark::RegisterBenchmark("BM_Projection/dfki", BM_Projection<6>, &dfki_swing_ctrl.params().adaptation, &proj_dfki, dt);

  benchmark::RegisterBenchmark("BM_PlantRhs/scara2", BM_PlantRhs<Scara2>, &sim.plant, &inputs[p1]);
  benchmark::RegisterBenchmark("BM_PlantRhs/dfki", BM_PlantRhs<DfkiArm>, &dfki_plant, &dfki_inputs);

  std::vector<Ctrl> case_controllers;
  case_controllers.reserve(sim.cases.size());
  for (const auto& c : sim.cases) case_controllers.emplace_back(c.controller);
  for (std::size_t c = 0; c < sim.cases.size(); ++c)
    benchmark::RegisterBenchmark(("BM_ClosedLoop10s/" + sim.cases[c].name).c_str(), BM_ClosedLoop10s, &sim,
                                 &case_controllers[c])
        ->Unit(benchmark::kMillisecond);
  const Ctrl smc_ctrl(scara_preset("SMC", GainSet::simulation));
  benchmark::RegisterBenchmark("BM_ClosedLoop10s/SMC", BM_ClosedLoop10s, &sim, &smc_ctrl)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ClosedLoop10s/DFKI SASMC I", BM_ClosedLoop10sDfki, &dfki_plant, &dfki_swing_ctrl)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReproducePaperSim", BM_ReproducePaperSim)->Unit(benchmark::kMillisecond);

  // scenarios/paper-experiment.toml: friction, 100 Hz torque-path mode, resolver, filtered
  // velocity, 12-bit DAC, saturation, noise; the scenario's own integrator (dopri5, 1e-9).
  const RunSetup exp = make_setup(load_scenario(sasmc::test::source_dir() + "/scenarios/paper-experiment.toml"));
  std::vector<Ctrl> exp_controllers;
  exp_controllers.reserve(exp.cases.size());
  for (const auto& c : exp.cases) exp_controllers.emplace_back(c.controller);
  for (std::size_t c = 0; c < exp.cases.size(); ++c)
    benchmark::RegisterBenchmark(("BM_ExperimentClosedLoop10s/" + exp.cases[c].name).c_str(), BM_ClosedLoop10s, &exp,
                                 &exp_controllers[c])
        ->Unit(benchmark::kMillisecond);
  // The experiment scenario's sensor model (noise, resolver, filtered velocity) at SASMC I's samples.
  benchmark::RegisterBenchmark("BM_Sensor", BM_Sensor, &exp.plant.effects.sensor, &inputs[p1], dt);

  // A worst-case disturbance (rho = 1) asks q_d at every RK4 stage; with the shared
  // reference table (the sweep's path) and with the trajectory evaluated at each call.
  PaperSim worst = sim;
  {
    Disturbance<2> w;
    w.kind = DisturbanceKind::worst_case;
    w.rho = 1.0;
    worst.plant.effects.disturbances = {w};
    worst.trajectory.table = paper_reference(worst.options, true);
  }
  PaperSim worst_plain = worst;
  worst_plain.trajectory.table.reset();
  PaperSim sim_plain = sim;
  sim_plain.trajectory.table.reset();
  const std::size_t p2 = preset_index("SASMC II");
  benchmark::RegisterBenchmark("BM_ClosedLoop10sWorstCase/SASMC II/table", BM_ClosedLoop10s, &worst, &controllers[p2])
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ClosedLoop10sWorstCase/SASMC II/no table", BM_ClosedLoop10s, &worst_plain,
                               &controllers[p2])
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ClosedLoop10s/SASMC II/no table", BM_ClosedLoop10s, &sim_plain, &controllers[p2])
      ->Unit(benchmark::kMillisecond);
  std::vector<PaperSim> lane_sims;
  for (int i = 0; i < 16; ++i) {
    PaperSim ls = paper_sim({}, 0.375 * i);
    ls.plant.effects.disturbances = worst.plant.effects.disturbances;
    ls.trajectory = worst.trajectory;
    lane_sims.push_back(std::move(ls));
  }
  const PaperSimCase* sasmc2 = nullptr;
  for (const auto& c : sim.cases)
    if (c.name == "SASMC II") sasmc2 = &c;
  benchmark::RegisterBenchmark("BM_Lanes10sWorstCase/SASMC II", BM_Lanes10sWorstCase, &lane_sims, sasmc2)
      ->Arg(1)->Arg(4)->Arg(8)->Arg(16)->ArgName("W")->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Lanes10sRecorded/SASMC II", BM_Lanes10sRecorded, &lane_sims, sasmc2)
      ->Arg(1)->ArgName("W")->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_LanesKernel/controller step/SASMC II", BM_LanesKernel, &lane_sims, sasmc2,
                               lanes::KernelPart::controller_step)
      ->Arg(1)->Arg(4)->Arg(8)->Arg(16)->ArgName("W")->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_LanesKernel/plant rhs/worst case", BM_LanesKernel, &lane_sims, sasmc2,
                               lanes::KernelPart::plant_rhs)
      ->Arg(1)->Arg(4)->Arg(8)->Arg(16)->ArgName("W")->Unit(benchmark::kMicrosecond);
  // The throughput sweep (bench/sweeps/paper_sim_sasmc2.toml: SASMC II, random payload,
  // m_p_hat0 and rho), into a fresh store: samples/s = sample-controllers/s.
  // A sweep on 1 and 2 threads, wall time.
  auto register_sweep = [](const char* name, const Sweep* sw) {
    benchmark::RegisterBenchmark(name, BM_SweepThroughput, sw)
        ->Arg(1)
        ->Arg(2)
        ->ArgName("threads")
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  };
  const Sweep paper_sweep = load_sweep(sasmc::test::source_dir() + "/bench/sweeps/paper_sim_sasmc2.toml");
  register_sweep("BM_SweepPaperSimSasmc2", &paper_sweep);
  const Sweep paths_sweep = load_sweep(sasmc::test::source_dir() + "/bench/sweeps/paper_sim_sasmc2_paths.toml");
  register_sweep("BM_SweepPaperSimSasmc2Paths", &paths_sweep);
  benchmark::RegisterBenchmark("BM_SampleSetup/aliases", BM_SampleSetup, &paper_sweep)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_SampleSetup/key paths", BM_SampleSetup, &paths_sweep)->Unit(benchmark::kMicrosecond);

  Sweep sweep = load_sweep(sasmc::test::source_dir() + "/tests/sweeps/small.toml");
  sweep.samples = 96;
  register_sweep("BM_SweepThroughput", &sweep);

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
      load_dfki_arm(sasmc::test::source_dir() + "/../shared/data/dfki_double_pendulum_sysid/design_C.0_model_3.0_parameters.yml"), 0.0));
  benchmark::RegisterBenchmark("BM_ReadLog", BM_ReadLog)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReplayLog", BM_ReplayLog, &dfki_ctrl)->Unit(benchmark::kMillisecond);
  // ROS 2 bags: MCAP (uncompressed, zstd) and rosbag2 sqlite3.
  const std::string bag_mcap = sasmc::test::source_dir() + "/tests/bags/dfki_00.mcap";
  const std::string bag_zstd = sasmc::test::source_dir() + "/tests/bags/dfki_00_zstd.mcap";
  const std::string bag_db3 = sasmc::test::source_dir() + "/tests/bags/dfki_00_v4.db3";
  const std::string bag_as_csv = bag_csv();
  ColumnMap bag_map;
  bag_map.bag = std::make_shared<const BagMapping>(load_bag_mapping(sasmc::test::source_dir() + "/tests/bags/dfki.toml"));
  const ColumnMap csv_map = ColumnMap::dfki();
  benchmark::RegisterBenchmark("BM_McapDecode/uncompressed", BM_McapDecode, &bag_mcap)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_McapDecode/zstd", BM_McapDecode, &bag_zstd)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_ReplayBag/csv", BM_ReplayBag, &bag_as_csv, &csv_map, &dfki_ctrl)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReplayBag/mcap", BM_ReplayBag, &bag_mcap, &bag_map, &dfki_ctrl)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ReplayBag/db3", BM_ReplayBag, &bag_db3, &bag_map, &dfki_ctrl)->Unit(benchmark::kMillisecond);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
