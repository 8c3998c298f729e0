// Monte Carlo sweeps: a sweep file (TOML) names a base scenario, the parameters to vary with
// their distributions, the design, the number of samples, the controllers and the seed. The engine
// runs samples in parallel (oneTBB) and writes them to a ResultStore in sample order, so the
// stored rows are bit-identical for any thread count and resume after an interruption.
//
// Sample i's random streams derive from (seed, i, stream name) (core/random.hpp): the design point
// ("design/<param>"), sensor noise and random disturbances (the scenario's effects with
// seed = sweep seed, sample = i). All controllers of a sample see the same plant, noise and
// disturbance realisation (common random numbers).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/scenarios/key_path.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

// The most samples a sweep has: sweep.samples, and the number of points of a grid design.
constexpr long kMaxSweepSamples = 100000000;

enum class Distribution { fixed, uniform, normal, truncated_normal, log_uniform, choice, grid, integer_uniform };
enum class Design { random, lhs, sobol, grid };

struct SweepParameter {
  // One of sweep_parameter_names() (an alias), or a key path of the base scenario as its file spells
  // it (sasmc/scenarios/key_path.hpp: simulation.dt, actuator.delay, controller.*.K_xi[0], ...).
  std::string name;
  Distribution distribution = Distribution::fixed;
  double value = 0, low = 0, high = 1, mean = 0, sd = 1;  // integer_uniform: low..high inclusive
  std::vector<double> values;  // choice, grid
  int line = 0;                // in the sweep file, for messages
  // same_as = "NAME": the value of that parameter (tied; no distribution of its own, no design axis).
  std::string same_as;
  int tied_to = -1;            // its index in Sweep::parameters
  std::shared_ptr<const KeyTarget> target;  // a key path's keys; null for an alias
};

struct Sweep {
  std::string path, text;      // the file and its verbatim text
  std::string name;
  std::string base_path;       // the base scenario (resolved against the sweep file's folder)
  std::string base_text;       // its verbatim text (kept in the store; the sweep's hash covers it)
  Scenario base;
  long samples = 0;            // for grid: the product of the grid sizes
  Design design = Design::random;
  std::uint64_t seed = 0;
  std::vector<std::string> controllers;  // names from the base scenario
  std::vector<SweepParameter> parameters;
  // Theorem checks to run on every sample (sweep.checks: "all" or names; empty: none). Each stores
  // the metrics check.<name>.margin, check.<name>.tightness and check.<name>.verdict (0 holds,
  // 1 violated, 2 not applicable with the bound holding, 3 not applicable with it failing).
  std::vector<std::string> checks;
  // Failure thresholds ([limits]: `eM = 0.05` for every joint, `"eM[2]" = 2e-3` for one, any index
  // of the store): an ok run with a metric above its limit is stored as "failed_limit", the reason
  // naming each index, value and limit. The divergence guard stays as it is.
  struct Limit {
    std::string metric;  // a store metric name, e.g. "eM[2]"
    double above = 0;
    std::string key;     // as the file spells it, for the reason
    int line = 0;
  };
  std::vector<Limit> limits;
  // What counts as a failed sample for `sasmc estimate`: [[failure]] tables, each
  // one condition, combined by [sweep] failure = "any" (default) or "all"; the [limits] count as
  // conditions too (an index above its limit), so compare and estimate share one definition.
  //   index = "eF[2]", above = 2e-3    an index of a run above a value (a run that did not end ok fails it)
  //   status = "diverged"              a run ending with that status ("diverged", "failed")
  //   check = "theorem2_19"            that check violated inside its assumptions (needs it in sweep.checks)
  //   parameter = "payload", above = x a sample's parameter value above x (no simulation needed when
  //                                    every condition is one: for validating the estimators)
  // `controller = "NAME"` limits a run condition to one controller (default: any of the sweep's).
  struct Failure {
    enum class Kind { index, status, check, parameter } kind = Kind::index;
    std::string metric, status, check, controller;
    int parameter = -1;  // index in `parameters`
    double above = 0;
    int line = 0;
    std::string text;    // as the file spells it, for output
  };
  std::vector<Failure> failures;
  bool failure_all = false;
  // The base scenario's tree, where key-path parameters are set (null when there are none).
  std::shared_ptr<const ScenarioTree> tree;
  // q_d on the base scenario's grid, shared read-only by every sample (paper_sim.hpp).
  std::shared_ptr<const PaperReference> reference;
};

// The parameters a sweep may vary: any numeric key of the base scenario by its key path, and these
// aliases, with what each sets:
//   payload [kg]            true m_p of the plant
//   m_p_hat0 [kg]           initial payload estimate of every controller
//   h_f [N·m]               the controllers' bound on ‖f̃‖
//   rho [-]                 a worst-case disturbance ‖f̃‖ = ρ h_f opposing ξ (added if absent)
//   noise_std [rad]         sensor noise on both joints
//   omega_f [rad/s]         torque-path mode frequency (enables the mode)
//   zeta_f [-]              torque-path mode damping (enables the mode)
//   friction_scale [-]      multiplies the scenario's F_v and F_c
//   velocity_cutoff_hz [Hz] the velocity filter's cutoff
const std::vector<std::string>& sweep_parameter_names();

// Parse and validate; errors are InputError "FILE:LINE: key = value: expected ...".
Sweep load_sweep(const std::string& path);
Sweep parse_sweep(const std::string& text, const std::string& path);
// The same from a store's copy of the base scenario (its path as the store records it, and its text)
// instead of the file the sweep names, which may have changed or gone since.
struct StoredBase {
  std::string path, text;
};
Sweep parse_sweep(const std::string& text, const std::string& path, const StoredBase& base);

// The performance of a sample for the failure definition: y >= 1 exactly when it fails (per condition:
// 1 + (value − above)/|above| for an index or a parameter, 1 or 0 for the status, for a check
// 1 + tanh(−margin) when violated and below 1 else; max over controllers, then max (any) or min (all) over conditions). The
// rows are the sample's, one per controller. InputError when the sweep defines no failure.
double failure_performance(const Sweep& s, const std::vector<double>& values, const std::vector<ResultRow>& rows);
// Whether every condition is on parameters alone (the estimators then run no simulation).
bool failure_on_parameters_only(const Sweep& s);

// The design's axes for the estimators: the parameters with a distribution of their own (neither
// fixed nor tied), in order; and the values of a point given u ∈ (0, 1) on each axis (fixed
// parameters keep their value, ties copy theirs). values_at(s, random_unit_point(s, i)) is
// sample_point(s, i) for design = "random".
std::vector<std::size_t> design_axes(const Sweep& s);
std::vector<double> values_at(const Sweep& s, const std::vector<double>& u_axes);
std::vector<double> random_unit_point(const Sweep& s, long i);

// Parameter values of sample i (in Sweep::parameters order).
std::vector<double> sample_point(const Sweep& s, long i);
// The limits an ok run's metrics exceed ([limits]), as "eM[1] = 0.07 > 0.05 (limits.eM)"; empty
// when it is within every limit.
std::string limits_exceeded(const Sweep& s, const std::vector<std::pair<std::string, double>>& metrics);

// The identity of a sweep in its stores: the digest of the sweep file's text and of its base
// scenario's text, so editing either makes another sweep (resume and merge refuse it).
std::string sweep_hash(const Sweep& s);

// The run set-up of sample i: the base scenario with the values applied; throws InputError when a
// value is not admissible (the engine records that sample as "failed").
RunSetup sample_setup(const Sweep& s, long i, const std::vector<double>& values);
// The same for a base scenario with robot.model = "dfki" (sample_setup refuses those).
DfkiRunSetup dfki_sample_setup(const Sweep& s, long i, const std::vector<double>& values);

// Sample i as a standalone scenario file (sasmc sample): the base scenario with the
// sample's values set as keys (key paths as they are, aliases as the keys they act on), its seed and
// sample stream (simulation.seed, simulation.sample) fixed and only the sweep's controllers, so that
// `sasmc run` of it gives the sample's rows bit for bit. Throws InputError as sample_setup does.
std::string sample_scenario_text(const Sweep& s, long i, const std::vector<double>& values);

struct SweepOptions {
  std::string db_path;
  bool resume = false;
  int threads = 0;               // 0: oneTBB's default
  long batch = 0;                // samples per transaction; 0: 64 × threads
  bool quiet = false;
  // Run only shard i of N (--shard i/N): the samples k with k mod N == i, into a store of its own
  // that records the shard; `sasmc merge` joins the shards. 0/1: the whole sweep.
  long shard_index = 0, shard_count = 1;
  // Set (by the command's SIGINT handler, or a caller) to stop: no new sample is started, the
  // samples in flight finish and are committed, and the store is marked "interrupted".
  // Null: runs to the end.
  const std::atomic<bool>* stop = nullptr;
  // Samples per SIMD batch (--lanes): 0 the widest this CPU runs, or 1, 4, 8, 16. The rows do
  // not depend on it; a run outside the lanes' subset (sasmc/core/lanes.hpp) takes the generic loop.
  int lanes = 0;
  // Set (when not null) to the number of samples of this run committed to the store so far, after
  // every transaction: a caller's progress (the Python module's callback runs on its own thread).
  std::atomic<long>* committed = nullptr;
};

// "i/N" (--shard) -> {i, N}; InputError naming `field` unless 0 <= i < N are integers.
std::pair<long, long> parse_shard(const std::string& field, const std::string& text);
// The number of samples k < n with k mod N == i.
long shard_size(long n, long i, long N);

struct SweepReport {
  long samples_run = 0, samples_skipped = 0;
  double wall_seconds = 0;
  double store_seconds = 0;  // time spent in the store's transactions
  long ok = 0, diverged = 0, failed = 0, failed_limit = 0;  // results (sample × controller)
  bool interrupted = false;  // stopped through SweepOptions::stop; the store says "interrupted"
  // Which path the runs took: in batches of `lanes` lanes, or the generic loop (with the first
  // reason a run was outside the lanes' subset, e.g. "an adaptive stepper dopri5"; sweeps with
  // checks run every sample through the checks' loop).
  int lanes = 1;
  std::string isa, math_path;
  long lane_runs = 0, generic_runs = 0;
  std::string generic_reason;
  int peak_workers = 0;  // the most oneTBB tasks that ran samples at one time
};

// What decides the last bits of a run here: the lanes' math (lanes::math_path()) and the generic
// loop's libm, e.g. "lanes: SLEEF 3.5.1 finz u10 with FMA, -ffp-contract=off; generic loop: glibc 2.36"
// (stores, sasmc --version).
std::string math_path_description();

// What a store of this sweep records about it (sweep text and hash, base, seed, controllers,
// parameters, math path); the whole sweep, not a shard.
RunInfo sweep_run_info(const Sweep& s);

// The rows of points with explicit parameter values (sasmc estimate): point k runs as sample ids[k]
// (its random streams), every controller of the sweep, in parallel (oneTBB's current arena) and
// through the lanes as a sweep's samples do; the rows do not depend on the thread count.
std::vector<std::vector<ResultRow>> run_points(const Sweep& s, const std::vector<long>& ids,
                                               const std::vector<std::vector<double>>& values, int lanes = 0);

// Runs the sweep into the store (creates it, or resumes it), with progress on `progress`.
SweepReport run_sweep(const Sweep& s, const SweepOptions& o, std::ostream& progress);

}  // namespace sasmc
