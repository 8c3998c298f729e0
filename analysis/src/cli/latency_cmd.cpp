#include "sasmc/analysis/cli/latency_cmd.hpp"
#include "sasmc/analysis/run/json_file.hpp"
#include "sasmc/analysis/run/source_paths.hpp"
#include "sasmc/bench/latency_harness.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <vector>

#include <nlohmann/json.hpp>

#include "sasmc/core/dfki_presets.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/scenarios/dfki_params.hpp"
#include "sasmc/hw_replay/log_csv.hpp"
#include "sasmc/hw_replay/replay.hpp"
#include "sasmc/scenarios/paper_sim.hpp"

namespace sasmc {

constinit std::atomic<long> g_heap_allocations{0};

namespace {

using bench::Stream;
using bench::TscClock;
using bench::SteadyClock;
using bench::LoopResult;
using bench::calibrate_tsc;
using bench::timed_loop;
using bench::timer_overhead;
using bench::clock_resolution;


template <typename Run, typename Traj>
Stream stream_from_run(const Run& r, const Traj& traj, double dt, std::string what) {
  Stream s;
  s.what = std::move(what);
  for (const auto& x : r.series) {
    s.t.push_back(x.t);
    s.dt.push_back(dt);
    s.q.push_back(x.q_meas);
    s.q_dot.push_back(x.q_dot_meas);
    s.d.push_back(traj(x.t));
    s.tau.push_back(x.tau_cmd);
  }
  return s;
}

// q1, q2, q_dot1, q_dot2 of a log (DFKI files: the measured columns; sasmc logs: q, q_dot); every
// other column is ignored. dt of a row is the step to the next row (the last repeats the one before).
template <typename Traj>
Stream stream_from_log(const std::string& path, const Traj& traj) {
  const auto header = log_header(path);
  const bool dfki = std::find(header.begin(), header.end(), "pos_meas1") != header.end();
  ColumnMap map;
  if (dfki) map.source = {{"q1", "pos_meas1"}, {"q2", "pos_meas2"}, {"q_dot1", "vel_meas1"}, {"q_dot2", "vel_meas2"}};
  const std::vector<std::string> wanted = {"q1", "q2", "q_dot1", "q_dot2"};
  for (const auto& h : header) {
    bool used = h == "time";
    for (const auto& w : wanted) used = used || h == (map.source.count(w) ? map.source.at(w) : w);
    if (!used) map.ignored.push_back(h);
  }
  LogReader r(path, wanted, map);
  Stream s;
  s.what = "log " + path + (dfki ? " (DFKI columns pos_meas, vel_meas)" : " (columns q, q_dot)");
  double t;
  std::vector<double> v;
  while (r.next(t, v)) {
    s.t.push_back(t);
    s.q.emplace_back(v[0], v[1]);
    s.q_dot.emplace_back(v[2], v[3]);
    s.d.push_back(traj(t));
  }
  if (s.t.size() < 2) throw InputError("--log", path, "a log with at least 2 data rows");
  for (std::size_t i = 0; i + 1 < s.t.size(); ++i) s.dt.push_back(s.t[i + 1] - s.t[i]);
  s.dt.push_back(s.dt.back());
  return s;
}

std::string errno_text(int e) { return std::string(std::strerror(e)); }

template <RobotModel Model, typename Traj>
int run_latency(const LatencyOptions& o, const Controller<Model>& ctrl, const Traj& traj, const Stream& s,
                std::ostream& out) {
  const bool tsc = o.clock == "tsc";
  const double ticks_per_ns = tsc ? calibrate_tsc() : 1.0;
  const double overhead_ns = static_cast<double>(tsc ? timer_overhead<TscClock>() : timer_overhead<SteadyClock>()) / ticks_per_ns;
  const double resolution_ns = static_cast<double>(tsc ? clock_resolution<TscClock>() : clock_resolution<SteadyClock>()) / ticks_per_ns;

  // The counter must see a probe allocation, or a zero below would mean nothing.
  {
    const long before = g_heap_allocations.load();
    int* volatile p = new int(7);
    delete p;
    if (g_heap_allocations.load() - before < 1)
      throw std::runtime_error("the allocation counter is not installed in this binary (alloc_counter.cpp)");
  }

  std::vector<std::uint64_t> ticks(static_cast<std::size_t>(o.steps), 0);  // allocated and touched before timing

  std::string pin_text = "not pinned";
  if (o.pin) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(*o.pin, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
      throw InputError("--pin", std::to_string(*o.pin), "a CPU this process may run on (" + errno_text(errno) + ")");
    pin_text = "pinned to CPU " + std::to_string(*o.pin);
  }
  std::string fifo_text = "not tried (--no-realtime)", mlock_text = "not tried (--no-realtime)";
  bool fifo = false;
  if (o.realtime) {
    sched_param sp{};
    sp.sched_priority = std::min(50, sched_get_priority_max(SCHED_FIFO));
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      fifo = true;
      fifo_text = "SCHED_FIFO priority " + std::to_string(sp.sched_priority);
    } else {
      fifo_text = "SCHED_FIFO not permitted (" + errno_text(errno) + "), normal scheduling";
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) mlock_text = "locked (mlockall)";
    else mlock_text = "not locked: mlockall not permitted (" + errno_text(errno) + ")";
  }

  const bool eval = o.reference == "evaluate";
  LoopResult r;
  if (tsc) r = eval ? timed_loop<TscClock, true>(ctrl, traj, s, o.warmup, o.steps, ticks, g_heap_allocations)
                    : timed_loop<TscClock, false>(ctrl, traj, s, o.warmup, o.steps, ticks, g_heap_allocations);
  else r = eval ? timed_loop<SteadyClock, true>(ctrl, traj, s, o.warmup, o.steps, ticks, g_heap_allocations)
                : timed_loop<SteadyClock, false>(ctrl, traj, s, o.warmup, o.steps, ticks, g_heap_allocations);

  if (fifo) {
    sched_param sp{};
    sched_setscheduler(0, SCHED_OTHER, &sp);
  }
  if (o.realtime) munlockall();

  std::sort(ticks.begin(), ticks.end());
  const auto n = ticks.size();
  auto pct = [&](double p) {  // nearest rank
    const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
    return static_cast<double>(ticks[std::min(n - 1, rank == 0 ? 0 : rank - 1)]) / ticks_per_ns;
  };
  double mean = 0.0;
  for (auto x : ticks) mean += static_cast<double>(x);
  mean /= static_cast<double>(n) * ticks_per_ns;
  const std::array<double, 6> ps = {50, 90, 99, 99.9, 99.99, 100};
  std::array<double, 6> v{};
  for (std::size_t j = 0; j < ps.size(); ++j) v[j] = pct(ps[j]);

  char b[512];
  out << "sasmc latency: " << ctrl.params().name << " on " << o.model << ", " << o.steps << " timed steps after "
      << o.warmup << " warm-up steps\n";
  out << "  stream: " << s.what << ", " << s.t.size() << " samples, replayed cyclically (controller state restarted at its end)\n";
  out << "  timed step: " << (eval ? "q_d(t) evaluated + " : "") << "Controller::evaluate + advance_euler"
      << (eval ? "" : " (reference q_d(t) precomputed)") << "\n";
  if (tsc)
    std::snprintf(b, sizeof b, "  clock: TSC (rdtsc/rdtscp with lfence), %.4f ticks/ns calibrated against steady_clock\n", ticks_per_ns);
  else
    std::snprintf(b, sizeof b, "  clock: steady_clock\n");
  out << b;
  std::snprintf(b, sizeof b, "  clock resolution %.1f ns; timer overhead (median of an empty interval) %.1f ns, included in every figure below\n",
                resolution_ns, overhead_ns);
  out << b;
  out << "  scheduling: " << fifo_text << "\n  memory: " << mlock_text << "\n  cpu: " << pin_text << "\n";
  if (r.compared > 0)
    out << "  torques on the first pass: " << (r.mismatched == 0 ? "bit-identical to" : "DIFFERENT from")
        << " the recorded run's (" << r.compared << " steps, " << r.mismatched << " differ)\n";
  out << "\n  percentile     p50      p90      p99    p99.9   p99.99      max     mean\n  ns        ";
  for (double x : v) {
    std::snprintf(b, sizeof b, " %8.1f", x);
    out << b;
  }
  std::snprintf(b, sizeof b, " %8.1f\n\n  histogram [ns]:\n", mean);
  out << b;
  const std::array<double, 21> edges = {0, 10, 15, 20, 25, 30, 35, 40, 50, 60, 80, 100, 150, 200, 300, 500, 1000, 2000, 5000, 10000, 100000};
  std::array<long, edges.size()> count{};
  for (auto x : ticks) {
    const double ns = static_cast<double>(x) / ticks_per_ns;
    std::size_t j = edges.size() - 1;
    while (j > 0 && ns < edges[j]) --j;
    ++count[j];
  }
  const long top = *std::max_element(count.begin(), count.end());
  std::size_t first = 0, last = edges.size() - 1;
  while (first < last && count[first] == 0) ++first;
  while (last > first && count[last] == 0) --last;
  for (std::size_t j = first; j <= last; ++j) {
    char range[64];
    if (j + 1 < edges.size()) std::snprintf(range, sizeof range, "[%6g, %6g)", edges[j], edges[j + 1]);
    else std::snprintf(range, sizeof range, "[%6g,    inf)", edges[j]);
    const int bar = top > 0 ? static_cast<int>(std::lround(50.0 * static_cast<double>(count[j]) / static_cast<double>(top))) : 0;
    std::snprintf(b, sizeof b, "    %s %9ld %8.4f%% %s\n", range, count[j],
                  100.0 * static_cast<double>(count[j]) / static_cast<double>(n), std::string(static_cast<std::size_t>(bar), '#').c_str());
    out << b;
  }
  out << "\n  heap allocations in the timed loop: " << r.allocations << (r.allocations == 0 ? "" : "  (must be 0)") << "\n";
  if (!r.finite) out << "  controller output NOT finite\n";

  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["preset"] = ctrl.params().name;
    j["model"] = o.model;
    j["steps"] = o.steps;
    j["warmup"] = o.warmup;
    j["reference"] = o.reference;
    j["clock"] = o.clock;
    j["ticks_per_ns"] = ticks_per_ns;
    j["timer_overhead_ns"] = overhead_ns;
    j["clock_resolution_ns"] = resolution_ns;
    j["scheduling"] = fifo_text;
    j["memory"] = mlock_text;
    j["cpu"] = pin_text;
    j["stream"] = s.what;
    j["p50_ns"] = v[0];
    j["p90_ns"] = v[1];
    j["p99_ns"] = v[2];
    j["p99_9_ns"] = v[3];
    j["p99_99_ns"] = v[4];
    j["max_ns"] = v[5];
    j["mean_ns"] = mean;
    j["allocations"] = r.allocations;
    j["torques_compared"] = r.compared;
    j["torques_mismatched"] = r.mismatched;
    write_json_file(o.json_path, j);
  }
  return (r.allocations == 0 && r.finite && r.mismatched == 0) ? 0 : 1;
}

}  // namespace

int latency_command(const LatencyOptions& o, std::ostream& out) {
  if (o.model != "scara2" && o.model != "dfki") throw InputError("--model", "\"" + o.model + "\"", "scara2 or dfki");
  if (o.steps <= 0 || o.steps > 100000000)
    throw InputError("--steps", std::to_string(o.steps), "an integer in [1, 100000000] (timed steps)");
  if (o.warmup < 0) throw InputError("--warmup", std::to_string(o.warmup), "an integer >= 0");
  if (o.clock != "tsc" && o.clock != "steady") throw InputError("--clock", "\"" + o.clock + "\"", "tsc or steady");
  if (o.reference != "precomputed" && o.reference != "evaluate")
    throw InputError("--reference", "\"" + o.reference + "\"", "precomputed or evaluate");
  if (o.pin) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) CPU_SET(0, &allowed);
    std::string list;
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &allowed)) list += (list.empty() ? "" : ", ") + std::to_string(c);
    if (*o.pin < 0 || *o.pin >= CPU_SETSIZE || !CPU_ISSET(*o.pin, &allowed))
      throw InputError("--pin", std::to_string(*o.pin), "a CPU this process may run on (" + list + ")");
  }
  if (o.clock == "tsc") {
    // The TSC is a clock only when it runs at a constant rate through sleep states.
    std::ifstream ci("/proc/cpuinfo");
    std::string line;
    bool constant = false, nonstop = false;
    while (std::getline(ci, line)) {
      if (line.rfind("flags", 0) != 0) continue;
      constant = line.find(" constant_tsc") != std::string::npos;
      nonstop = line.find(" nonstop_tsc") != std::string::npos;
      break;
    }
    if (!constant || !nonstop)
      throw InputError("--clock", "\"tsc\"", "steady on this CPU (no constant_tsc/nonstop_tsc in /proc/cpuinfo)");
  }

  if (o.model == "scara2") {
    const auto& names = preset_names();
    std::string all;
    for (const auto& nm : names) all += (all.empty() ? "" : ", ") + nm;
    if (std::find(names.begin(), names.end(), o.preset) == names.end())
      throw InputError("--preset", "\"" + o.preset + "\"", "one of " + all + " (model scara2)");
    const PaperSim sim = paper_sim();
    const Controller<Scara2> ctrl(scara_preset(o.preset, GainSet::simulation));
    Stream s;
    if (o.log.empty()) {
      SimOptions opt = sim.options;
      opt.record = true;
      const auto run = simulate(sim.plant, ctrl, sim.trajectory, sim.q0, sim.q0_dot, opt);
      if (run.status != RunStatus::ok) throw std::runtime_error("the simulated stream's run ended " + std::string(to_string(run.status)));
      s = stream_from_run(run, sim.trajectory, opt.dt, "simulated 10-s closed-loop run of " + o.preset + " on the paper's plant (6-4)");
    } else {
      s = stream_from_log(o.log, sim.trajectory);
    }
    return run_latency(o, ctrl, sim.trajectory, s, out);
  }
  if (o.preset != "SASMC I" && o.preset != "SASMC I (DFKI)")
    throw InputError("--preset", "\"" + o.preset + "\"", "SASMC I (model dfki: dfki_sasmc1, the DFKI arm's SASMC I)");
  const std::string params = o.dfki_params.empty() ? default_dfki_dir() + "/design_C.0_model_3.0_parameters.yml" : o.dfki_params;
  const DfkiArm truth = load_dfki_arm(params);
  const Controller<DfkiArm> ctrl(dfki_sasmc1(truth));
  if (o.log.empty()) {
    const DfkiSwing traj;
    Plant<DfkiArm> plant;
    plant.model = truth;
    SimOptions opt = dfki_swing_options();
    opt.record = true;
    const auto d0 = traj(0.0);
    const auto run = simulate(plant, ctrl, traj, d0.q_d, d0.q_d_dot, opt);
    if (run.status != RunStatus::ok) throw std::runtime_error("the simulated stream's run ended " + std::string(to_string(run.status)));
    const Stream s = stream_from_run(run, traj, opt.dt, "simulated 10-s closed-loop run (1 ms, no delay) of the DFKI arm (" + params + ") tracking a swing");
    return run_latency(o, ctrl, traj, s, out);
  }
  const DfkiHanging traj;  // the regulation case the DFKI preset is for
  const Stream s = stream_from_log(o.log, traj);
  return run_latency(o, ctrl, traj, s, out);
}

}  // namespace sasmc
