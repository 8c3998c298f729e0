// The `sasmc` command: the top layer (DESIGN.md). Exit codes: 0 ok, 1 a claim or check failed,
// 2 usage or input error.
#include <filesystem>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include "sasmc/core/mutation.hpp"
#include "sasmc/analysis/source_paths.hpp"
#include "sasmc/analysis/check_cmd.hpp"
#include "sasmc/analysis/estimate.hpp"
#include "sasmc/analysis/falsify_cmd.hpp"
#include "sasmc/analysis/latency_cmd.hpp"
#include "sasmc/analysis/merge.hpp"
#include "sasmc/analysis/mpi_sweep.hpp"
#include "sasmc/analysis/replay_cmd.hpp"
#include "sasmc/hw_replay/bag.hpp"
#include "sasmc/analysis/report.hpp"
#include "sasmc/analysis/reproduce.hpp"
#include "sasmc/analysis/reproduce_cmd.hpp"
#include "sasmc/analysis/sample_cmd.hpp"
#include "sasmc/analysis/store.hpp"
#include "sasmc/analysis/summary.hpp"
#include "sasmc/analysis/sweep.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/key_path.hpp"

#ifndef SASMC_VERSION
#define SASMC_VERSION "unknown"
#endif

namespace {

// Ctrl-C during a sweep (issue 15, item 6): the first SIGINT asks the engine to stop (the samples in
// flight finish and are committed, the store is marked interrupted); a second one exits at once,
// which leaves the store as consistent as a kill -9 does (every commit is one SQLite transaction).
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler needs a lock-free flag");
extern "C" void on_sigint(int) {
  if (g_stop.exchange(true)) _exit(130);
  static const char msg[] = "\nsasmc: interrupted: finishing the samples in flight (Ctrl-C again to quit at once)\n";
  [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
}
void stop_on_sigint() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
}

// The candidate nearest to word, if it is near enough to be a typo of it; else "".
std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = sasmc::edit_distance(word, c);  // scenarios/key_path.hpp
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

// The option names of a command, with its option groups' (CLI11 keeps those as unnamed subcommands).
void option_names(const CLI::App* app, std::vector<std::string>& out) {
  for (const CLI::Option* o : app->get_options()) {
    for (const auto& l : o->get_lnames()) out.push_back("--" + l);
    for (const auto& s : o->get_snames()) out.push_back("-" + s);
  }
  for (const CLI::App* g : app->get_subcommands([](const CLI::App* a) { return a->get_name().empty(); }))
    option_names(g, out);
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); }))
    names.push_back(c->get_name());
  return names;
}

// " (did you mean ...?)" for the first unknown command or option on the command line, or "".
std::string suggestion(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  const std::vector<std::string> commands = command_names(app);
  const std::string first = argv[1];
  const CLI::App* cmd = nullptr;
  if (std::find(commands.begin(), commands.end(), first) != commands.end()) {
    cmd = app.get_subcommand(first);
  } else if (!first.empty() && first[0] != '-') {
    const std::string n = nearest(first, commands);
    return n.empty() ? "; the commands are: " + CLI::detail::join(commands, ", ") : " (did you mean " + n + "?)";
  }
  std::vector<std::string> known;
  option_names(&app, known);
  if (cmd) option_names(cmd, known);
  for (int i = cmd ? 2 : 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") break;
    if (a.size() < 2 || a[0] != '-' || (a[1] >= '0' && a[1] <= '9') || a[1] == '.') continue;  // values, negative numbers
    if (const auto eq = a.find('='); eq != std::string::npos) a.resize(eq);
    if (std::find(known.begin(), known.end(), a) != known.end()) continue;
    const std::string n = nearest(a, known);
    return "; unknown option " + a + (n.empty() ? std::string() : " (did you mean " + n + "?)");
  }
  return "";
}

// --lanes: "auto" (0) or a lane count; resolve() then checks it against the CPU.
int parse_lanes(const std::string& text) {
  if (text == "auto") return 0;
  if (text == "1" || text == "4" || text == "8" || text == "16") return std::stoi(text);
  throw sasmc::InputError("--lanes", "\"" + text + "\"", "auto, 1, 4, 8 or 16");
}

void add_output_options(CLI::App* app, sasmc::OutputOptions& o) {
  app->add_option("--json", o.json_path, "Write {case: {index: value}} to this JSON file");
  app->add_option("--csv", o.csv_dir, "Write the time series of every case as CSV into this directory");
  app->add_option("--report", o.report_dir, "Write a report (index.html, PNG/SVG figures by gnuplot) into this directory");
  app->add_flag("--verify-convergence", o.verify_convergence,
                "Rerun every case at tenfold tighter tolerance (or half the step) and report the worst relative "
                "difference of the indices");
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sasmc: Monte Carlo robustness analysis and verification of the controllers of\n"
               "Yao & Tomizuka (1996), Smooth Robust Adaptive Sliding Mode Control of Manipulators"};
  app.set_version_flag("--version", std::string("sasmc ") + SASMC_VERSION +
                                         (sasmc::mutation::build ? " (MUTATION BUILD: seeded faults, not for use)" : "") +
                                         "\nmath path: " + sasmc::math_path_description());
  app.require_subcommand(1);

  auto* rep = app.add_subcommand("reproduce", "Reproduce a case of the paper and check its claims");
  std::string which;
  rep->add_option("case", which, "paper-sim (section 6-4) or paper-experiment (6-5, from a scenario file)")
      ->required()
      ->check(CLI::IsMember({"paper-sim", "paper-experiment"}));
  sasmc::ReproduceOptions o;
  std::string stepper = "rk4", mode = "sampled";
  std::string experiment_file = sasmc::default_scenario_dir() + "/paper-experiment.toml";
  add_output_options(rep, o);
  rep->add_option("--scenario", experiment_file, "paper-experiment: the scenario file")->capture_default_str();
  auto* g = rep->add_option_group("paper-sim conventions", "Change one convention of 6-4 at a time (paper-sim only)");
  g->add_option("--mode", mode, "Loop: sampled (the paper's simulation) or continuous (controller inside the ODE)")
      ->capture_default_str();
  g->add_option("--stepper", stepper, "Odeint stepper: rk4 (fixed), rkck54, dopri5, rkf78 (controlled)")
      ->capture_default_str();
  g->add_option("--substeps", o.sim.integrator.substeps, "rk4 steps per sample interval")->capture_default_str();
  g->add_option("--abs-tol", o.sim.integrator.abs_tol, "Absolute tolerance of controlled steppers")->capture_default_str();
  g->add_option("--rel-tol", o.sim.integrator.rel_tol, "Relative tolerance of controlled steppers")->capture_default_str();
  g->add_option("--max-steps", o.sim.integrator.max_steps_per_sample, "Step budget per sample interval")
      ->capture_default_str();
  g->add_option("--dt", o.sim.dt, "Sample time dT [s]")->capture_default_str();
  g->add_option("--delay", o.sim.delay, "Delay in samples")->capture_default_str();
  g->add_option("--hf", o.design.h_f, "h_f used by the controllers (bound on ||f~||, (3))")->capture_default_str();
  g->add_option("--payload", o.true_payload, "True payload m_p of the plant [kg]")->capture_default_str();
  g->add_option("--mp-hat0", o.design.m_p_hat0, "Initial payload estimate [kg]")->capture_default_str();

  auto* run = app.add_subcommand("run", "Run every controller of a scenario file and print the indices");
  std::string scenario_file;
  sasmc::OutputOptions ro;
  run->add_option("scenario", scenario_file, "Scenario file (TOML), see scenarios/README.md")->required();
  add_output_options(run, ro);
  run->add_option("--log", ro.log_path,
                  "Write each controller's run log (CSV: time, q, q_dot, tau, u, q_d, xi, beta_hat_E, z, dt_ctrl); "
                  "several controllers: FILE.<name>.csv");

  auto* sw = app.add_subcommand("sweep", "Run a Monte Carlo sweep into a SQLite results store");
  std::string sweep_file;
  sasmc::SweepOptions so;
  sw->add_option("sweep", sweep_file, "Sweep file (TOML), see scenarios/README.md")->required();
  sw->add_option("--db", so.db_path, "Results store (SQLite) to create, or to continue with --resume")->required();
  sw->add_flag("--resume", so.resume, "Continue an interrupted sweep in --db (same sweep file and seed)");
  sw->add_option("--threads", so.threads, "Worker threads (0: all cores)")->capture_default_str();
  sw->add_option("--batch", so.batch, "Samples per store transaction (0: 64 x threads)")->capture_default_str();
  sw->add_flag("--quiet", so.quiet, "No progress on stderr");
  std::string sw_lanes = "auto";
  sw->add_option("--lanes", sw_lanes,
                 "Samples per SIMD batch: auto (the widest this CPU runs: 16 with AVX-512F, i.e. two interleaved batches of "
                 "8 lanes, 4 with AVX2, else 1), 1, 4, 8 or 16. The rows do not depend on it")
      ->capture_default_str();
  std::string sw_shard;
  sw->add_option("--shard", sw_shard,
                 "Run only shard i of N (0 <= i < N): the samples k with k mod N = i, into a store of its own; "
                 "join the shards with sasmc merge. Under mpirun the ranks split the sweep instead");

  auto* mrg = app.add_subcommand("merge", "Merge the shard stores of one sweep (sweep --shard i/N) into one store");
  std::string mrg_out;
  std::vector<std::string> mrg_in;
  mrg->add_option("out", mrg_out, "Results store to create")->required();
  mrg->add_option("shards", mrg_in, "Shard stores, of the same sweep file and seed, every sample once")->required();

  auto* sum = app.add_subcommand("summary", "Statistics of a sweep's results store");
  std::string sum_db;
  sasmc::SummaryOptions sumo;
  sum->add_option("db", sum_db, "Results store")->required();
  sum->add_option("--metrics", sumo.metrics, "Metrics to report")->delimiter(',');
  auto* sum_chatter = sum->add_option("--chatter-threshold", sumo.chatter_threshold,
                                      "max_i L[du_i] above which a run chatters [N*m] (default: 5 x the sweep's median plant's)");
  sum->add_option("--by", sumo.by, "A parameter of the sweep (e.g. actuator.delay): the metrics per value or bin of it");
  sum->add_option("--bins", sumo.bins, "Bins of equal counts for --by on a parameter with more than 12 values")
      ->capture_default_str();
  sum->add_option("--json", sumo.json_path, "The figures of the report to this JSON file (full precision; NaN as null)");
  sum->add_flag("--full", sumo.full, "Every statistic (mean, sd, quantiles), every controller pair, sensitivity from 10 samples");

  auto* rpt = app.add_subcommand("report", "A report (index.html, PNG/SVG figures by gnuplot) of sweep stores, newest first");
  std::vector<std::string> rpt_dbs;
  std::string rpt_out;
  sasmc::report::SweepReportOptions rpto;
  rpt->add_option("--db", rpt_dbs, "Results store; repeat for older runs (the nightly trend), newest first")->required();
  rpt->add_option("--out", rpt_out, "Report directory")->required();
  rpt->add_option("--metrics", rpto.metrics, "Metrics to plot")->delimiter(',');
  auto* rpt_chatter = rpt->add_option("--chatter-threshold", rpto.chatter_threshold,
                                      "max_i L[du_i] above which a run chatters [N*m] (default: 5 x the sweep's median plant's)");
  rpt->add_flag("--allow-different-sweeps", rpto.allow_different_sweeps, "A trend over stores of different sweeps");
  rpt->add_option("--by", rpto.by, "A parameter of the sweep: each metric and the divergence rate against it");
  rpt->add_option("--bins", rpto.bins, "Bins of equal counts for --by on a parameter with more than 12 values")->capture_default_str();
  rpt->add_option("--worst-samples", rpto.worst_samples,
                  "Per controller this many samples of largest L2_e as scenario files (sasmc sample) linked from the page")
      ->capture_default_str();

  auto* cmp = app.add_subcommand("compare", "Compare two sweeps' stores; exit 1 on a regression");
  std::string cmp_old, cmp_new;
  sasmc::CompareOptions cmpo;
  cmp->add_option("old", cmp_old, "Older results store")->required();
  cmp->add_option("new", cmp_new, "Newer results store")->required();
  cmp->add_option("--metrics", cmpo.metrics, "Metrics to compare")->delimiter(',');
  cmp->add_option("--alpha", cmpo.alpha, "Significance level of the two-sample test")->capture_default_str();
  cmp->add_option("--threshold", cmpo.threshold, "Relative median increase that counts as a regression")
      ->capture_default_str();
  cmp->add_flag("--allow-missing", cmpo.allow_missing, "Compare the common controllers when a store lacks some");
  cmp->add_flag("--paired", cmpo.paired,
                "Also compare every index sample by sample (same design points, e.g. one sweep on two integrators): "
                "the median relative difference must be <= --paired-max");
  cmp->add_option("--paired-max", cmpo.paired_max, "Limit of the paired median relative difference")->capture_default_str();
  cmp->add_option("--by-distribution", cmpo.by_distribution,
                  "Indices --paired compares by distribution instead (Mann-Whitney), e.g. Ldu[1],Ldu[2],xi_max on a "
                  "quantised plant")
      ->delimiter(',');
  cmp->add_flag("--allow-different-sweeps", cmpo.allow_different_sweeps,
                "Compare stores of different sweeps (sweep file, base scenario, seed, samples or parameters); "
                "the differences are printed first");

  auto* est = app.add_subcommand("estimate", "Estimate the probability that a sample fails ([[failure]] in the sweep file): "
                                              "Monte Carlo with a sequential stop, subset simulation or cross-entropy importance sampling");
  std::string est_file, est_method = "monte_carlo", est_sprt;
  sasmc::EstimateOptions esto;
  est->add_option("sweep", est_file, "Sweep file (TOML) with [[failure]] or [limits]")->required();
  est->add_option("--db", esto.db_path, "Results store for the points (SQLite) to create, or to continue with --resume")->required();
  est->add_option("--method", est_method, "monte_carlo (mc), subset or cross_entropy (ce)")->capture_default_str();
  est->add_option("--budget", esto.budget, "monte_carlo: most points to evaluate (0: the sweep's samples)")->capture_default_str();
  est->add_option("--rel-precision", esto.rel_precision,
                  "monte_carlo: stop when the Clopper-Pearson half-width is below this fraction of the estimate")->capture_default_str();
  est->add_option("--sprt", est_sprt, "monte_carlo: Wald's test of p <= p0 against p >= p1: p0,p1,alpha,beta");
  est->add_option("--batch", esto.batch, "monte_carlo: points between stopping decisions")->capture_default_str();
  est->add_option("--level-size", esto.level_size, "subset: points per level of each replicate (0: 300); cross_entropy: per iteration (0: 500)")
      ->capture_default_str();
  est->add_option("--replicates", esto.replicates, "subset: independent runs, their spread the interval (0: 4)")->capture_default_str();
  est->add_option("--ce-components", esto.ce_components, "cross_entropy: Gaussians of the density, 2+ for several failure regions (0: 1)")
      ->capture_default_str();
  est->add_option("--ce-defensive", esto.ce_defensive, "cross_entropy: the nominal density's share of the mixture (0: 0.1)")
      ->capture_default_str();
  est->add_option("--p-level", esto.p_level, "subset: conditional probability per level; cross_entropy: elite fraction")
      ->capture_default_str();
  est->add_option("--max-levels", esto.max_levels, "subset, cross_entropy: most levels or iterations")->capture_default_str();
  est->add_option("--confidence", esto.confidence, "Level of the interval")->capture_default_str();
  est->add_flag("--resume", esto.resume, "Continue the estimate in --db (same sweep file, method and options)");
  est->add_option("--threads", esto.threads, "Worker threads (0: all cores)")->capture_default_str();
  est->add_flag("--quiet", esto.quiet, "No progress on stderr");

  auto* smp = app.add_subcommand("sample", "Write one sample of a sweep's store as a standalone scenario file (sasmc run reproduces its rows)");
  sasmc::SampleCommandOptions smpo;
  smp->add_option("db", smpo.db, "Results store")->required();
  smp->add_option("index", smpo.index, "Sample index")->required();
  smp->add_option("--out", smpo.out, "Scenario file to write (TOML)")->required();
  smp->add_flag("--force", smpo.force, "Replace --out if it exists");

  auto* exp = app.add_subcommand("export", "Export a results store as CSV or JSON");
  std::string exp_db, exp_csv, exp_json;
  exp->add_option("db", exp_db, "Results store")->required();
  exp->add_option("--csv", exp_csv, "CSV file to write (- for standard output)");
  exp->add_option("--json", exp_json, "JSON file to write (- for standard output)");

  auto* chk = app.add_subcommand("check", "Run every theorem check on a scenario; exit 1 when one that applies is violated");
  std::string chk_file;
  sasmc::CheckCommandOptions cko;
  double chk_kp = 0.0, chk_kpp = 0.0;
  chk->add_option("scenario", chk_file, "Scenario file (TOML)")->required();
  chk->add_option("--mode", cko.mode, "Loops to check: both, continuous (the theorems as stated) or sampled")
      ->capture_default_str();
  chk->add_option("--controller", cko.controllers, "Only these controllers (by name; repeatable)");
  chk->add_option("--json", cko.json_path, "Write every verdict and margin to this JSON file");
  chk->add_flag("--all", cko.show_all, "Also list the checks that do not fit a controller's law");
  auto* kp_opt = chk->add_option("--k-prime", chk_kp, "State k' instead of computing it (tests the monitors)");
  auto* kpp_opt = chk->add_option("--k-double-prime", chk_kpp, "State k'' instead of computing it");

  auto* fal = app.add_subcommand("falsify", "Search for the smallest margin of one check (NLopt vs random sampling)");
  std::string fal_file;
  sasmc::FalsifyCommandOptions fo;
  std::vector<double> payload_range;
  fal->add_option("scenario", fal_file, "Scenario file (TOML)")->required();
  fal->add_option("--check", fo.search.check, "The check to falsify (see sasmc check --all)")->required();
  fal->add_option("--controller", fo.search.controller, "The controller (required when the scenario has several)");
  fal->add_option("--mode", fo.mode, "Loop: continuous (the theorems as stated) or sampled")->capture_default_str();
  fal->add_option("--evals", fo.search.evaluations, "Simulations for the optimizer, and again for random sampling")
      ->capture_default_str();
  fal->add_option("--seed", fo.search.seed, "Seed of the optimizer and of the random sampling")->capture_default_str();
  fal->add_option("--algorithm", fo.search.algorithm, "crs2 (NLopt GN_CRS2_LM), direct (GN_DIRECT_L) or sbplx (LN_SBPLX)")
      ->capture_default_str();
  fal->add_option("--payload-range", payload_range, "True payload range lo,hi [kg] (default 0,6)")->delimiter(',')->expected(2);
  fal->add_option("--e0-max", fo.search.e0_max, "Largest |e_i(0)| [rad]")->capture_default_str();
  fal->add_option("--e0-dot-max", fo.search.e0_dot_max, "Largest |e_dot_i(0)| [rad/s]")->capture_default_str();
  fal->add_option("--disturbance-scale", fo.search.disturbance_scale, "rho: |f~| <= rho h_f (1 keeps assumption (3))")
      ->capture_default_str();
  fal->add_flag("--no-random", [&](std::int64_t) { fo.search.random_baseline = false; }, "Skip the random-sampling baseline");
  fal->add_option("--objective", fo.search.objective, "What to minimise: margin, or tightness (maximise observed/bound)")
      ->capture_default_str();
  fal->add_flag("--count-outside", fo.count_outside,
                "Count every simulation, also where the check does not apply (default in the sampled loop)");
  fal->add_option("--out", fo.out_path, "Worst-case scenario file to write (default falsify-CHECK.toml)");
  fal->add_option("--json", fo.json_path, "Write the search results to this JSON file");

  auto* cnv = app.add_subcommand("convert", "Write a ROS 2 bag as a CSV log (the columns of its mapping file), for other tools");
  std::string cnv_bag, cnv_map, cnv_out;
  cnv->add_option("bag", cnv_bag, "The bag: .mcap, .db3, or a bag folder with metadata.yaml")->required();
  cnv->add_option("--map", cnv_map, "The bag mapping file (README: ROS 2 bags)")->required();
  cnv->add_option("--out", cnv_out, "The CSV log to write (must not exist)")->required();

  auto* rpl = app.add_subcommand("replay", "Replay a robot log through the same kernels: controller, indices, model residual, "
                                            "open-loop re-simulation");
  std::string rpl_log;
  sasmc::ReplayCommandOptions rpo;
  rpl->add_option("log", rpl_log, "Log file: CSV with a header row and a time column, or a ROS 2 bag (.mcap, .db3, a bag folder)")->required();
  rpl->add_option("--mode", rpo.modes, "Modes, comma-separated: controller, indices, residual, resim")
      ->delimiter(',')
      ->capture_default_str();
  rpl->add_option("--model", rpo.model, "Robot model: scara2 (plant and controller of --scenario) or dfki (--params)")
      ->capture_default_str();
  rpl->add_option("--params", rpo.params, "dfki: upstream's model_parameters.yml");
  rpl->add_option("--scenario", rpo.scenario, "scara2: the scenario file (plant, controller, q_d)");
  rpl->add_option("--controller", rpo.controller, "The controller (required when the scenario has several)");
  rpl->add_option("--map", rpo.map, "Column map: sasmc (logs of sasmc run --log), dfki, or a column-map file NAME.toml; for a bag its mapping file")
      ->capture_default_str();
  rpl->add_flag("--skip-bad-rows", rpo.skip_bad_rows, "Skip malformed data rows, and list every one skipped");
  rpl->add_flag("--indices", rpo.indices, "Also the indices mode (the same as adding it to --mode)");
  rpl->add_option("--out", rpo.out_path, "controller: write the replayed time, tau, xi, beta_hat_E, z per row to this CSV");
  rpl->add_option("--residual-out", rpo.residual_out, "residual: write time, q_dot, q_ddot, f_tilde per row to this CSV");
  rpl->add_option("--torque", rpo.torque,
                  "Logical torque columns for indices/residual/resim: u, tau or tau_meas (default u when the log has it, else tau)");
  rpl->add_option("--velocity", rpo.velocity, "residual/resim: q_dot from sg (Savitzky-Golay of q) or log")->capture_default_str();
  rpl->add_option("--sg-half-width", rpo.sg_half_width, "Savitzky-Golay window: samples on each side")->capture_default_str();
  rpl->add_option("--sg-degree", rpo.sg_degree, "Savitzky-Golay polynomial degree")->capture_default_str();
  rpl->add_option("--window", rpo.window, "residual: least-squares window [s]")->capture_default_str();
  rpl->add_option("--horizon", rpo.horizon, "resim: window length [s]")->capture_default_str();
  rpl->add_option("--stride", rpo.stride, "resim: time between window starts [s] (0: the horizon)")->capture_default_str();
  rpl->add_option("--reference", rpo.reference,
                  "The controller's q_d: log (q_d1.. columns; derivatives by Savitzky-Golay when absent), scenario, zero, "
                  "or auto (scara2: the scenario; dfki: the log's q_d when it has them, else zero)")
      ->capture_default_str();
  rpl->add_option("--json", rpo.json_path, "Every figure of the report, per mode, to this JSON file (NaN as null)");

  auto* lat = app.add_subcommand("latency", "Time every control step of a preset (percentiles, histogram, heap allocations)");
  sasmc::LatencyOptions lo;
  int lat_pin = -1;
  lat->add_option("--preset", lo.preset, "Preset name")->required();
  lat->add_option("--model", lo.model, "scara2 or dfki")->capture_default_str();
  lat->add_option("--steps", lo.steps, "Timed steps")->capture_default_str();
  lat->add_option("--warmup", lo.warmup, "Untimed steps before them")->capture_default_str();
  auto* lat_pin_opt = lat->add_option("--pin", lat_pin, "CPU to pin the thread to");
  lat->add_option("--clock", lo.clock, "tsc or steady")->capture_default_str();
  lat->add_option("--reference", lo.reference, "precomputed or evaluate")->capture_default_str();
  lat->add_option("--log", lo.log, "Measurement stream from a log instead of a simulated run");
  lat->add_option("--params", lo.dfki_params, "DFKI model file");
  lat->add_option("--json", lo.json_path, "Write the figures as JSON");
  lat->add_flag("!--no-realtime", lo.realtime, "Do not try SCHED_FIFO and mlockall");

  auto* hlp = app.add_subcommand("help", "Print the help of sasmc or of one command: sasmc help [COMMAND]");
  std::string hlp_cmd;
  hlp->add_option("command", hlp_cmd, "The command");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    // Every usage error through the same path as the others: "sasmc: error: ", with the nearest valid
    // command or option (issue 15, item 7).
    std::cerr << "sasmc: error: " << e.what() << suggestion(app, argc, argv) << "\n"
              << "Run 'sasmc help' or 'sasmc help COMMAND' for the options.\n";
    return 2;
  }
  try {
    if (hlp->parsed()) {
      if (hlp_cmd.empty()) {  // app.help() would print the selected command's (help's own)
        std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
        return 0;
      }
      const auto names = command_names(app);
      if (std::find(names.begin(), names.end(), hlp_cmd) == names.end()) {
        const std::string n = nearest(hlp_cmd, names);
        throw sasmc::InputError("help", "\"" + hlp_cmd + "\"",
                                n.empty() ? "one of " + CLI::detail::join(names, ", ") : "a command (did you mean " + n + "?)");
      }
      std::cout << app.get_subcommand(hlp_cmd)->help();
      return 0;
    }
    if (lat->parsed()) {
      if (lat_pin_opt->count() > 0) lo.pin = lat_pin;
      return sasmc::latency_command(lo, std::cout);
    }
    if (rpl->parsed()) return sasmc::replay_command(rpl_log, rpo, std::cout);
    if (cnv->parsed()) {
      if (!sasmc::is_bag(cnv_bag))
        throw sasmc::InputError("bag", "\"" + cnv_bag + "\"", "a ROS 2 bag: a .mcap or .db3 file, or a bag folder with metadata.yaml");
      if (std::filesystem::exists(cnv_out))
        throw sasmc::InputError("--out", "\"" + cnv_out + "\" (exists)", "a path where no file exists yet");
      const auto map = sasmc::load_bag_mapping(cnv_map);
      const long rows = sasmc::convert_bag(cnv_bag, map, cnv_out);
      std::cout << "convert " << cnv_bag << " -> " << cnv_out << ": " << rows << " rows (" << sasmc::bag_alignment(map) << ")\n";
      return 0;
    }
    if (fal->parsed()) {
      if (payload_range.size() == 2) {
        fo.search.payload_lo = payload_range[0];
        fo.search.payload_hi = payload_range[1];
      }
      return sasmc::falsify_command(fal_file, fo, std::cout);
    }
    if (chk->parsed()) {
      if (kp_opt->count() > 0) cko.k_prime = chk_kp;
      if (kpp_opt->count() > 0) cko.k_double_prime = chk_kpp;
      return sasmc::check_command(chk_file, cko, std::cout);
    }
    if (run->parsed()) return sasmc::run_scenario_file(scenario_file, ro, std::cout);
    if (sw->parsed() && !sw_shard.empty())
      std::tie(so.shard_index, so.shard_count) = sasmc::parse_shard("--shard", sw_shard);
    if (sw->parsed()) so.lanes = parse_lanes(sw_lanes);
    if (sw->parsed() && sasmc::launched_by_mpi()) return sasmc::mpi_sweep_command(sweep_file, so, std::cout);
    if (mrg->parsed()) {
      const auto m = sasmc::merge_stores(mrg_out, mrg_in);
      std::cout << "merge -> " << mrg_out << ": " << m.samples << " samples from " << m.inputs << " shard stores, "
                << m.seconds << " s\n";
      if (!m.math_path_note.empty()) std::cerr << "sasmc merge: note: " << m.math_path_note << "\n";
      return 0;
    }
    if (sw->parsed()) {
      so.stop = &g_stop;
      stop_on_sigint();
      const auto r = sasmc::run_sweep(sasmc::load_sweep(sweep_file), so, std::cerr);
      if (r.interrupted) {
        std::cerr << "sasmc: sweep interrupted: " << r.samples_run << " samples run and committed, "
                  << r.samples_skipped << " were in the store before; " << so.db_path
                  << " is marked interrupted. Continue it with:\n  sasmc sweep " << sweep_file << " --db " << so.db_path
                  << (sw_shard.empty() ? std::string() : " --shard " + sw_shard) << " --resume\n";
        return 130;
      }
      std::cout << "sweep " << sweep_file << " -> " << so.db_path << ": " << r.samples_run << " samples run, "
                << r.samples_skipped << " already in the store; results ok " << r.ok << ", diverged "
                << r.diverged << ", failed " << r.failed << ", above a limit " << r.failed_limit << "; " << r.wall_seconds << " s, "
                << (r.wall_seconds > 0 ? static_cast<double>(r.samples_run) / r.wall_seconds : 0.0)
                << " samples/s; store " << r.store_seconds << " s\n";
      std::cout << "paths: " << r.lane_runs << " runs in batches of " << r.lanes << " lanes (" << r.isa << "), "
                << r.generic_runs << " through the generic loop"
                << (r.generic_runs > 0 ? " (" + r.generic_reason + (r.generic_runs > 1 ? ", first sample" : "") + ")" : std::string())
                << "; math path: " << r.math_path << "\n";
      return 0;
    }
    if (sum->parsed()) {
      sumo.chatter_given = sum_chatter->count() > 0;
      return sasmc::summary_command(sum_db, sumo, std::cout);
    }
    if (rpt->parsed()) {
      rpto.chatter_given = rpt_chatter->count() > 0;
      std::cout << "report: " << sasmc::report::sweep_report(rpt_dbs, rpt_out, rpto) << "\n";
      return 0;
    }
    if (cmp->parsed()) return sasmc::compare_command(cmp_old, cmp_new, cmpo, std::cout);
    if (smp->parsed()) return sasmc::sample_command(smpo, std::cout);
    if (est->parsed()) {
      esto.method = sasmc::parse_estimate_method("--method", est_method);
      if (!est_sprt.empty()) sasmc::parse_sprt(est_sprt, esto);
      if (!(esto.confidence > 0 && esto.confidence < 1))
        throw sasmc::InputError("--confidence", sasmc::format_value(esto.confidence), "a level in (0, 1)");
      return sasmc::estimate_command(est_file, esto, std::cout, std::cerr);
    }
    if (exp->parsed()) {
      if (exp_csv.empty() && exp_json.empty())
        throw sasmc::InputError("export", "(no output)", "--csv FILE and/or --json FILE");
      const auto store = sasmc::ResultStore::open(exp_db);
      if (!exp_csv.empty()) store.export_csv(exp_csv);
      if (!exp_json.empty()) store.export_json(exp_json);
      return 0;
    }
    o.sim.integrator.stepper = sasmc::parse_stepper("--stepper", stepper);
    o.sim.mode = sasmc::parse_loop_mode("--mode", mode);
    if (which == "paper-experiment") {
      if (g->count_all() > 0)
        throw sasmc::InputError("reproduce paper-experiment", "a paper-sim convention option",
                                "no --mode/--stepper/--dt/... (edit the scenario file instead)");
      return sasmc::reproduce_paper_experiment(experiment_file, o, std::cout);
    }
    return sasmc::reproduce_paper_sim(o, std::cout);
  } catch (const sasmc::InputError& e) {
    std::cerr << "sasmc: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sasmc: internal error: " << e.what() << "\n";
    return 3;
  }
}
