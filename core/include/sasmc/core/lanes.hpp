// Samples in SIMD lanes (issue 16, item 3): the sampled-data closed loop of the paper's SCARA,
// W runs of one controller law advanced together, one per lane of a vector register (W = 8 on
// AVX-512F, 4 on AVX2, 1 as the scalar path; all need FMA for the same bits). W = 16 is two
// AVX-512 batches of 8 interleaved: the loop is a chain of divisions, square roots and sin/cos,
// and a second independent batch fills the core while one waits (19 % more samples per second). The kernel is
// written once over the lane type (core/src/lanes/): branches of the laws, the (22) regions, the
// projection's boundary tests, divergence of one lane while the others go on, are per-lane
// selects. sin, cos and exp come from SLEEF's finz functions, which give the same bits in every
// width, so a run's result does not depend on W, on its neighbours in the batch, on the thread
// count or on the ISA (tests/test_lanes.cpp). It differs from the generic loop of closed_loop.hpp
// (glibc's libm, Eigen's evaluation order) in the last bits only; the tests bound the difference.
//
// The subset the lanes cover is an allow-list of the parts' enum values (unsupported() names what a
// run has outside it, a value it does not list included): the sampled loop, RK4 with fixed
// substeps, the SCARA (45), the robust terms none, (11), (18), (22) and the adaptation laws none,
// (27), (36), (42), the rigid plant with friction, constant, proportional or worst-case f̃ and the
// torque-path mode (a) solved exactly over the held torque (0 <= ζ_f < 1), sensor noise,
// quantisation and the filtered velocity, saturation and the DAC; no joint elasticity, payload
// step, sinusoidal or random f̃ or probe. A run outside it goes through simulate() as before, and
// the sweep says how many did. Recording the series (SimOptions::record) is in the subset at W = 1:
// it is a compile-time policy of the same loop, so a recorded run gives the bits of an unrecorded one.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sasmc/core/closed_loop.hpp"
#include "sasmc/core/scara.hpp"
#include "sasmc/core/trajectory.hpp"

namespace sasmc::lanes {

// The widest lane count this CPU runs: 16 (AVX-512F and FMA: 8 lanes twice), 4 (AVX2 and FMA) or 1.
int widest_supported() noexcept;
// The CPU's vector features, e.g. "avx512f, avx2, fma" ("none of avx512f, avx2, fma").
std::string cpu_features();
// The lane count for a request (0: the widest this CPU runs). InputError naming `field`, the value
// and what this CPU has when it cannot run it, or when it is not 0, 1, 4, 8 or 16.
int resolve(int requested, const std::string& field = "--lanes");
// The same against a CPU that runs at most `widest` lanes (what the checks are tested with).
int resolve(int requested, const std::string& field, int widest);
// What decides the last bits of a lane run, for the store (the same for every W on this CPU):
// "SLEEF 3.5.1 finz u10 with FMA, -ffp-contract=off", or without FMA SLEEF's portable functions.
std::string math_path();
// The ISA a width runs on here: "avx512f+fma", "avx2+fma", "scalar+fma" or "scalar, no fma".
std::string isa_of(int W);

// Why a run of `c` on `plant` with options `o` is not in the lanes' subset; empty when it is. Every
// loop mode, stepper, robust term, adaptation law, disturbance kind and velocity source is listed by
// its enum value; a value not listed is refused with its number.
std::string unsupported(const Plant<Scara2>& plant, const ControllerParams<Scara2>& c, const SimOptions& o);

// Runs that may share a batch: the same laws, the same plant terms and the same grid.
struct BatchKey {
  int robust = 0, adaptation = 0;
  bool friction = false, constant = false, proportional = false, worst_case = false;
  bool noise = false, quantised = false, filtered = false, dac = false, mode = false;
  double dt = 0, T_f = 0, q_bound = 0, q_dot_bound = 0;
  int delay = 0, substeps = 0;
  bool operator==(const BatchKey&) const = default;
};
BatchKey batch_key(const Plant<Scara2>& plant, const ControllerParams<Scara2>& c, const SimOptions& o);

struct Job {
  const Plant<Scara2>* plant = nullptr;
  const ControllerParams<Scara2>* controller = nullptr;
  Vec<2> q0 = Vec<2>::Zero(), q0_dot = Vec<2>::Zero();
};

// The checks simulate() and Controller's constructor make, in their order: InputError as they
// throw it.
void validate(const Job& j, const SimOptions& o);

// Runs up to W jobs of one batch key (each supported and validated) in one batch of W lanes on
// `traj` (the paper's trajectory; its table is used when it has the time). Results in job order,
// as simulate() reports them (status, t_end, reason, indices, integrator steps, and with o.record the
// series, which needs W = 1: InputError otherwise). A law outside the allow-list is an InputError.
std::vector<RunResult<2, 2, 1>> run(int W, const PaperTrajectory& traj, const SimOptions& o, std::span<const Job> jobs);

// For bench/: the time of the kernel's pieces per width. `reps` controller steps (one sin/cos and
// evaluate(), q_d precomputed) or plant right-hand sides (one sin/cos, friction and f̃ as the batch
// key has them, M⁻¹), chained as the loop chains them; the jobs are packed as run() packs them.
enum class KernelPart { controller_step, plant_rhs };
double bench_kernel(int W, const PaperTrajectory& traj, const SimOptions& o, std::span<const Job> jobs, long reps, KernelPart part);

}  // namespace sasmc::lanes
