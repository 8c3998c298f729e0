// sasmc_bench_record: runs the benchmark suite and `sasmc latency` for every preset, and rewrites
// bench/RESULTS.md with the machine, compiler and flags, date, load, every figure, and per kernel its
// flop count and the ratio measured time / (flops at one flop per cycle), so the distance to that
// limit is visible. The part of RESULTS.md under "# History" is kept as it is. Run it as
//   cmake --build BUILD --target bench-record
// (the target passes the paths below; it waits for a quiet machine, see --max-load).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

struct Args {
  std::string bench, sasmc, results, work_dir = "/tmp";
  int repetitions = 5;
  double min_time = 0.2;
  double max_load = 1.2;
  int wait_seconds = 900;
  long latency_steps = 1000000;
  std::string filter;  // passed to --benchmark_filter when set
  bool reuse = false;  // --reuse: take the benchmark JSON of the last run instead of running the suite
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "sasmc_bench_record: " << why
            << "\nusage: sasmc_bench_record --bench SASMC_BENCH --sasmc SASMC --results RESULTS.md [--work-dir DIR]"
               " [--repetitions N] [--min-time S] [--max-load L] [--wait S] [--latency-steps N] [--filter REGEX]\n";
  std::exit(2);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

double load1() {
  double l = -1;
  std::ifstream f("/proc/loadavg");
  f >> l;
  return l;
}

struct Machine {
  std::string model;
  int logical = 0;
  double nominal_mhz = 0;
  double measured_ghz = 0;
};

Machine machine() {
  Machine m;
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon)), val = trim(line.substr(colon + 1));
    if (key == "processor") ++m.logical;
    if (key == "model name" && m.model.empty()) m.model = val;
    if (key == "cpu MHz" && m.nominal_mhz == 0) m.nominal_mhz = std::atof(val.c_str());
  }
  // The core clock as the cycles see it: a chain of dependent integer adds retires one per cycle.
  for (int r = 0; r < 8; ++r) {
    long n = 50000000, x = 0;
    const auto t0 = std::chrono::steady_clock::now();
    asm volatile("1:\n add $1, %0\n add $1, %0\n add $1, %0\n add $1, %0\n dec %1\n jnz 1b\n" : "+r"(x), "+r"(n) : : "cc");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m.measured_ghz = std::max(m.measured_ghz, static_cast<double>(x) / s / 1e9);
  }
  return m;
}

int run(const std::string& cmd) {
  std::cerr << "+ " << cmd << "\n";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Hand counts from the code (double-precision +, −, ×, ÷, √ each one flop; comparisons, negations
// and integer work not counted); transcendental calls listed beside them and not counted.
struct Flops {
  double flops;
  std::string calls;  // libm calls per item
  std::string note;
};

const std::map<std::string, Flops>& flop_table() {
  // Step (Scara2): compensator (4), (5), (12) with general 2x2 matrices 52; Y (2) 22; h (10), (11)
  // 6; τ = Y β̂ − K_ξ ξ + τ_r 24; ρ = Y_Eᵀ ξ 3, Γ ρ 1; robust term: (11) 8, (18) 11, (22) 12 inside
  // the layer. advance_euler 6. DFKI step: compensator 52, Y 16, σ_max(Y_E) from the 2x2 Gram
  // matrix 59, h 2, (18) 11, τ 48, ρ 18, Γ ρ (6x6) 66.
  static const std::map<std::string, Flops> t = {
      {"BM_ControllerStep/SASMC I", {119, "1 sincos", "(18) + (36)"}},
      {"BM_ControllerStep/SSMC I(i)", {118, "1 sincos", "(18)"}},
      {"BM_ControllerStep/SSMC I(ii)", {118, "1 sincos", "(18)"}},
      {"BM_ControllerStep/SASMC II", {120, "1 sincos", "(22) inside the layer + (36)"}},
      {"BM_ControllerStep/SSMC II", {119, "1 sincos", "(22) inside the layer"}},
      {"BM_ControllerStep/AC(i)", {102, "1 sincos", "(26) + (27)"}},
      {"BM_ControllerStep/AC(ii)", {102, "1 sincos", "(26) + (27)"}},
      {"BM_ControllerStep/SMC", {115, "1 sincos", "(11)"}},
      {"BM_ControllerStep/DFKI SASMC I", {272, "1 sincos, 2 sin, 2 atan", "(18) + (36), k_E = 6"}},
      {"BM_ControllerStepEvalRef/SASMC I", {145, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/SSMC I(i)", {144, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/SSMC I(ii)", {144, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/SASMC II", {146, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/SSMC II", {145, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/AC(i)", {128, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/AC(ii)", {128, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/SMC", {141, "3 sincos, 1 exp", "step + (6-2)"}},
      {"BM_ControllerStepEvalRef/DFKI SASMC I", {292, "1 sincos, 6 sin, 4 cos, 2 atan", "step + swing"}},
      {"BM_ControllerStepWithUpdate/SASMC I", {125, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/SSMC I(i)", {124, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/SSMC I(ii)", {124, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/SASMC II", {126, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/SSMC II", {125, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/AC(i)", {108, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/AC(ii)", {108, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/SMC", {121, "1 sincos", "step + Euler"}},
      {"BM_ControllerStepWithUpdate/DFKI SASMC I", {288, "1 sincos, 2 sin, 2 atan", "step + Euler"}},
      {"BM_Trajectory", {26, "2 sincos, 1 exp", "(6-2)"}},
      {"BM_Regressor/scara2", {22, "1 sincos", "(2), (45)"}},
      {"BM_Regressor/dfki", {16, "1 sincos, 2 sin, 2 atan", "(2)"}},
      {"BM_RobustTerm/ideal", {8, "", "(11)"}},
      {"BM_RobustTerm/smoothing1", {11, "", "(18)"}},
      {"BM_RobustTerm/smoothing2", {12, "", "(22) inside the layer"}},
      {"BM_Projection/scara2", {3, "", "(36), k_E = 1"}},
      {"BM_Projection/dfki", {78, "", "(36), k_E = 6 (Γ a full 6x6)"}},
      {"BM_PlantRhs/scara2", {46, "1 sincos", "(1), (45)"}},
      {"BM_PlantRhs/dfki", {51, "1 sincos, 2 sin, 2 atan", "(1)"}},
      {"BM_Sensor", {40, "2 log, 2 cos, 2 round", "noise, resolver, filter"}},
  };
  return t;
}
// Per sample of a 10-s closed-loop run: (6-2) 26, step 119, Euler 6, four rhs 184, the RK4
// combinations 56, index accumulation about 20: 411 flops, with 7 sincos and 1 exp.
constexpr double kClosedLoopFlopsPerSample = 411;

struct Figure {
  std::string name;
  double median = 0, cv = 0;  // wall time, in unit
  double cpu = 0;             // CPU time median, in unit
  std::string unit;
  std::map<std::string, double> counters;
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string g_bench_context;  // the benchmark run's own date and load averages (its JSON "context")

std::vector<Figure> read_benchmarks(const std::string& path) {
  std::ifstream f(path);
  if (!f) usage("no benchmark output " + path);
  const auto j = nlohmann::json::parse(f);
  if (j.contains("context")) {
    const auto& c = j.at("context");
    g_bench_context = "started " + c.value("date", std::string("?"));
    if (c.contains("load_avg")) {
      g_bench_context += ", load averages (1, 5, 15 min)";
      for (const auto& v : c.at("load_avg")) g_bench_context += " " + fmt("%.2f", v.get<double>());
    }
  }
  std::map<std::string, Figure> m;
  std::vector<std::string> order;
  for (const auto& b : j.at("benchmarks")) {
    if (b.value("run_type", "") != "aggregate") continue;
    const std::string agg = b.value("aggregate_name", "");
    const std::string name = b.value("run_name", b.value("name", ""));
    if (!m.count(name)) order.push_back(name);
    Figure& fig = m[name];
    fig.name = name;
    if (agg == "median") {
      fig.median = b.at("real_time").get<double>();
      fig.cpu = b.at("cpu_time").get<double>();
      fig.unit = b.value("time_unit", "ns");
      for (const char* c : {"rows/s", "samples/s", "items_per_second"})
        if (b.contains(c)) fig.counters[c] = b.at(c).get<double>();
    } else if (agg == "cv") {
      fig.cv = b.at("real_time").get<double>();
    }
  }
  std::vector<Figure> out;
  for (const auto& n : order) out.push_back(m[n]);
  return out;
}

double to_ns(double v, const std::string& unit) {
  if (unit == "us") return v * 1e3;
  if (unit == "ms") return v * 1e6;
  if (unit == "s") return v * 1e9;
  return v;
}

std::string time_text(double v, const std::string& unit) {
  const double ns = to_ns(v, unit);
  if (ns < 1e3) return fmt("%.1f ns", ns);
  if (ns < 1e6) return fmt("%.2f µs", ns / 1e3);
  if (ns < 1e9) return fmt("%.3g ms", ns / 1e6);
  return fmt("%.3g s", ns / 1e9);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(k + " needs a value");
      return argv[++i];
    };
    if (k == "--bench") a.bench = val();
    else if (k == "--sasmc") a.sasmc = val();
    else if (k == "--results") a.results = val();
    else if (k == "--work-dir") a.work_dir = val();
    else if (k == "--repetitions") a.repetitions = std::atoi(val().c_str());
    else if (k == "--min-time") a.min_time = std::atof(val().c_str());
    else if (k == "--max-load") a.max_load = std::atof(val().c_str());
    else if (k == "--wait") a.wait_seconds = std::atoi(val().c_str());
    else if (k == "--latency-steps") a.latency_steps = std::atol(val().c_str());
    else if (k == "--filter") a.filter = val();
    else if (k == "--reuse") a.reuse = true;
    else usage("unknown option " + k);
  }
  if (a.bench.empty() || a.sasmc.empty() || a.results.empty()) usage("--bench, --sasmc and --results are required");
  if (a.repetitions < 1) usage("--repetitions must be >= 1");

  // A quiet machine: wait (up to --wait s) for the 1-min load average to fall below --max-load.
  double l = load1();
  for (int waited = 0; l >= a.max_load && waited < a.wait_seconds; waited += 15) {
    std::cerr << "load average " << l << " >= " << a.max_load << ", waiting\n";
    std::this_thread::sleep_for(std::chrono::seconds(15));
    l = load1();
  }
  const double load_start = l;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  const Machine mc = machine();

  const std::string json = a.work_dir + "/sasmc-bench-record.json";
  std::string cmd = quote(a.bench) + " --benchmark_repetitions=" + std::to_string(a.repetitions) +
                    " --benchmark_report_aggregates_only=true --benchmark_min_time=" + fmt("%g", a.min_time) +
                    " --benchmark_out_format=json --benchmark_out=" + quote(json);
  if (!a.filter.empty()) cmd += " --benchmark_filter=" + quote(a.filter);
  const std::string bench_cmd = cmd;
  if (!a.reuse && run(cmd + " > /dev/null") != 0) usage("the benchmark run failed");
  const auto figs = read_benchmarks(json);

  // Latency: every SCARA preset and the DFKI arm (simulated stream), precomputed and evaluated reference.
  struct Lat {
    std::string label, reference;
    nlohmann::json j;
    int rc;
  };
  std::vector<Lat> lats;
  const std::vector<std::pair<std::string, std::string>> lat_cases = {
      {"scara2", "SASMC I"}, {"scara2", "SSMC I(i)"}, {"scara2", "SSMC I(ii)"}, {"scara2", "SASMC II"},
      {"scara2", "SSMC II"}, {"scara2", "AC(i)"},     {"scara2", "AC(ii)"},     {"scara2", "SMC"},
      {"dfki", "SASMC I"}};
  std::string lat_cmd_example;
  int lat_index = 0;
  for (const std::string ref : {"precomputed", "evaluate"})
    for (const auto& [model, preset] : lat_cases) {
      const std::string lat_json = a.work_dir + "/sasmc-latency-record-" + std::to_string(lat_index++) + ".json";
      const std::string c = quote(a.sasmc) + " latency --preset " + quote(preset) + " --model " + model + " --steps " +
                            std::to_string(a.latency_steps) + " --pin 1 --reference " + ref + " --json " + quote(lat_json);
      if (lat_cmd_example.empty()) lat_cmd_example = c;
      const int rc = a.reuse ? 0 : run(c + " > /dev/null");
      Lat x{(model == "dfki" ? "DFKI " : "") + preset, ref, nlohmann::json::parse(slurp(lat_json)), rc};
      lats.push_back(x);
    }
  const double load_end = load1();

  // History: everything from "# History" on; a file without one becomes the history as a whole.
  std::string old = slurp(a.results), history;
  const auto h = old.find("\n# History");
  if (h != std::string::npos) {
    history = old.substr(h + 1);
  } else {
    std::string demoted;
    std::istringstream is(old);
    std::string line;
    while (std::getline(is, line)) demoted += (line.rfind("#", 0) == 0 ? "#" + line : line) + "\n";
    history = "# History\n\nHand-recorded results before `bench-record` existed (headings demoted one level, "
              "text unchanged).\n\n" + demoted;
  }

  const double f_nom = mc.nominal_mhz * 1e-3, f_meas = mc.measured_ghz;  // GHz = cycles per ns
  std::ostringstream o;
  o << "# sasmc benchmark results\n\n"
    << "Written by `cmake --build BUILD --target bench-record` (bench/record.cpp); do not edit above \"# History\".\n\n"
    << "## Setup\n\n| | |\n|---|---|\n"
    << "| Date | " << date << " |\n"
    << "| Machine | `" << mc.model << "`, " << mc.logical << " logical CPUs; nominal clock " << fmt("%.0f", mc.nominal_mhz)
    << " MHz (/proc/cpuinfo, the TSC rate); core clock measured " << fmt("%.2f", f_meas)
    << " GHz (a chain of dependent integer adds, best of 8) |\n"
    << "| Load | 1-min load average " << fmt("%.2f", load_start) << " at the start, " << fmt("%.2f", load_end)
    << " at the end (2 cores; another session may be compiling)"
    << (a.reuse ? "; of this regeneration, the benchmark run's own is in the next row" : "") << " |\n"
    << "| Compiler | " << SASMC_CXX << " |\n"
    << "| Flags | `" << SASMC_CXX_FLAGS << "` (CMake " << SASMC_BUILD_TYPE << "); no `-march`: generic x86-64, SSE2, no FMA |\n"
    << "| Benchmarks | `" << bench_cmd << "` (" << g_bench_context << (a.reuse ? "; figures of that earlier run, `--reuse`" : "")
    << ") |\n"
    << "| Latency | `" << lat_cmd_example << "` and the same for every preset, also with `--reference evaluate`"
    << (a.reuse ? " (figures of the earlier run, `--reuse`)" : "") << " |\n\n"
    << "Figures are medians of " << a.repetitions << " repetitions: wall time (\"Median\", its coefficient of "
       "variation \"CV\") and CPU time (\"CPU\"; under load the better figure, the wall time includes preemption). "
       "Per-sample time and ratio use the wall-time median. **Limit** is the time the kernel's flop "
    << "count takes at one flop per cycle, at the measured core clock; **ratio** = median / limit (below 1: faster "
    << "than one flop per cycle, i.e. SIMD or superscalar; above 1: that far from it). Flops are counted by hand from "
    << "the code (+ − × ÷ √ one each; the libm calls listed are not counted, and most of the time above the "
    << "limit is theirs). The ratio at the nominal clock is the given one × " << fmt("%.2f", f_meas / f_nom) << ".\n\n";

  o << "## Kernels\n\n| Benchmark | Median | CV | CPU | flops | libm calls | limit | ratio | what |\n|---|---:|---:|---:|---:|---|---:|---:|---|\n";
  for (const auto& fg : figs) {
    const auto it = flop_table().find(fg.name);
    if (it == flop_table().end()) continue;
    const double ns = to_ns(fg.median, fg.unit), limit = it->second.flops / f_meas;
    o << "| `" << fg.name << "` | " << time_text(fg.median, fg.unit) << " | " << fmt("%.2f %%", 100 * fg.cv) << " | "
      << time_text(fg.cpu, fg.unit) << " | " << fmt("%.0f", it->second.flops) << " | " << it->second.calls << " | " << fmt("%.1f ns", limit) << " | "
      << fmt("%.2f", ns / limit) << " | " << it->second.note << " |\n";
  }
  o << "\n## Closed loop, sweeps, logs\n\n| Benchmark | Median | CV | CPU | per sample | flops/sample | ratio | counters |\n"
       "|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& fg : figs) {
    if (flop_table().count(fg.name)) continue;
    std::string per, ratio, fl, counters;
    if (fg.name.rfind("BM_ClosedLoop10s/", 0) == 0) {
      const double ns = to_ns(fg.median, fg.unit) / 10001.0;
      per = fmt("%.0f ns", ns);
      if (fg.name.find("DFKI") == std::string::npos) {
        fl = fmt("%.0f", kClosedLoopFlopsPerSample);
        ratio = fmt("%.2f", ns / (kClosedLoopFlopsPerSample / f_meas));
      }
    }
    for (const auto& [k, v] : fg.counters)
      if (k != "items_per_second") counters += k + " " + fmt("%.4g", v) + " ";
    o << "| `" << fg.name << "` | " << time_text(fg.median, fg.unit) << " | " << fmt("%.2f %%", 100 * fg.cv) << " | "
      << time_text(fg.cpu, fg.unit) << " | " << per << " | " << fl << " | " << ratio << " | " << counters << " |\n";
  }
  o << "\nClosed-loop flops per sample (SASMC I; the other presets differ by a few): (6-2) 26, step 119, Euler 6, four "
       "plant right-hand sides 184, the RK4 combinations 56, index accumulation about 20; with 7 sincos and 1 exp. "
       "DFKI: no ratio (its rhs has 2 sin and 2 atan more per stage).\n\n";

  o << "## Latency (`sasmc latency`, every step timed on its own)\n\n"
    << "Each step is timed alone between lfence-fenced rdtsc/rdtscp (calibrated against steady_clock), so there is "
       "no overlap between steps and the figures include the timer's own cost (column \"timer\"; the VM's TSC "
       "advances in steps of about 10 ns). "
    << a.latency_steps << " timed steps after 20,000 warm-up steps, pinned to CPU 1.\n\n"
    << "| preset | reference | p50 | p90 | p99 | p99.9 | p99.99 | max | timer | allocations | scheduling | memory |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const auto& x : lats) {
    const auto& j = x.j;
    o << "| " << x.label << " | " << x.reference << " | " << fmt("%.0f", j.value("p50_ns", NAN)) << " | "
      << fmt("%.0f", j.value("p90_ns", NAN)) << " | " << fmt("%.0f", j.value("p99_ns", NAN)) << " | "
      << fmt("%.0f", j.value("p99_9_ns", NAN)) << " | " << fmt("%.0f", j.value("p99_99_ns", NAN)) << " | "
      << fmt("%.0f", j.value("max_ns", NAN)) << " | " << fmt("%.0f", j.value("timer_overhead_ns", NAN)) << " | "
      << j.value("allocations", -1L) << (x.rc == 0 ? "" : " (exit " + std::to_string(x.rc) + ")") << " | "
      << j.value("scheduling", std::string()) << " | " << j.value("memory", std::string()) << " |\n";
  }
  o << "\nAll figures in ns.\n\n";

  std::ifstream notes(std::string(SASMC_BENCH_DIR) + "/RESULTS.notes.md");
  if (notes) o << std::string(std::istreambuf_iterator<char>(notes), {}) << "\n";
  o << history;
  std::ofstream out(a.results);
  out << o.str();
  if (!out) usage("cannot write " + a.results);
  std::cerr << "wrote " << a.results << "\n";
  return 0;
}
