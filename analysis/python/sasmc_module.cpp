// The Python module `sasmc`: its compiled part `sasmc._sasmc`, wrapped by
// sasmc/__init__.py. The same code paths as the command line (scenario parser, run_all / run_flat,
// the sweep engine and its SQLite store, the theorem checks), so results equal the CLI's bit for bit.
// The GIL is released while C++ runs; oneTBB's threads never touch a Python object; a sweep's
// progress callback and Ctrl-C are handled on the calling thread. InputError becomes ValueError with
// the CLI's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "sasmc/analysis/cli/replay_cmd.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/cli/reproduce_cmd.hpp"
#include "sasmc/analysis/run/source_paths.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"
#include "sasmc/proofs_checks/run_checks.hpp"
#include "sasmc/scenarios/paper_sim.hpp"
#include "sasmc/scenarios/scenario.hpp"
#include "sasmc/scenarios/toml_write.hpp"

namespace py = pybind11;
using namespace sasmc;

namespace {

// A NumPy array that owns `v` (moved to the heap, freed by the array's capsule): no copy.
py::array_t<double> owned(std::vector<double>&& v, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<double>(std::move(v));
  py::capsule free_it(heap, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(double)));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  return py::array_t<double>(shape, strides, heap->data(), free_it);
}

py::array_t<long long> owned_int(std::vector<long long>&& v) {
  auto* heap = new std::vector<long long>(std::move(v));
  py::capsule free_it(heap, [](void* p) { delete static_cast<std::vector<long long>*>(p); });
  return py::array_t<long long>({static_cast<py::ssize_t>(heap->size())}, {static_cast<py::ssize_t>(sizeof(long long))},
                                heap->data(), free_it);
}

// -- a command's JSON results to Python (exact doubles; NaN stays NaN) ----------------------------

// null → None, numbers → float/int, an array of numbers → a float64 NumPy array, an array of
// anything else → list, an object → dict.
py::object from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      const bool numbers = !j.empty() && std::all_of(j.begin(), j.end(), [](const nlohmann::json& x) { return x.is_number(); });
      if (numbers) {
        std::vector<double> v;
        v.reserve(j.size());
        for (const auto& x : j) v.push_back(x.get<double>());
        const auto n = static_cast<py::ssize_t>(v.size());
        return owned(std::move(v), {n});
      }
      py::list l;
      for (const auto& x : j) l.append(from_json(x));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = from_json(v);
      return d;
    }
    default: return py::none();
  }
}

// -- dicts to TOML (scenario_from_dict, sweep from a dict) ------------------------------------------

std::string type_name(const py::handle& h) { return py::str(py::type::handle_of(h).attr("__name__")); }

toml::array to_toml_array(const py::handle& list, const std::string& where);

toml::table to_toml_table(const py::handle& d, const std::string& where) {
  if (!py::isinstance<py::dict>(d))
    throw py::type_error(where + ": a value of type " + type_name(d) + ": expected a dict (a TOML table)");
  toml::table t;
  for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(d)) {
    if (!py::isinstance<py::str>(k)) throw py::type_error(where + ": a key of type " + type_name(k) + ": expected str keys");
    const std::string key = py::str(k);
    const std::string at = where.empty() ? key : where + "." + key;
    if (py::isinstance<py::bool_>(v)) t.insert(key, v.cast<bool>());
    else if (py::isinstance<py::int_>(v)) t.insert(key, v.cast<std::int64_t>());
    else if (py::isinstance<py::float_>(v)) t.insert(key, v.cast<double>());
    else if (py::isinstance<py::str>(v)) t.insert(key, v.cast<std::string>());
    else if (py::isinstance<py::dict>(v)) t.insert(key, to_toml_table(v, at));
    else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) t.insert(key, to_toml_array(v, at));
    else throw py::type_error(at + ": a value of type " + type_name(v) + ": expected bool, int, float, str, dict or list");
  }
  return t;
}

toml::array to_toml_array(const py::handle& list, const std::string& where) {
  toml::array a;
  int i = 0;
  for (const auto& v : list) {
    const std::string at = where + "[" + std::to_string(i++) + "]";
    if (py::isinstance<py::bool_>(v)) a.push_back(v.cast<bool>());
    else if (py::isinstance<py::int_>(v)) a.push_back(v.cast<std::int64_t>());
    else if (py::isinstance<py::float_>(v)) a.push_back(v.cast<double>());
    else if (py::isinstance<py::str>(v)) a.push_back(v.cast<std::string>());
    else if (py::isinstance<py::dict>(v)) a.push_back(to_toml_table(v, at));
    else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) a.push_back(to_toml_array(v, at));
    else throw py::type_error(at + ": a value of type " + type_name(v) + ": expected bool, int, float, str, dict or list");
  }
  return a;
}

// The parser's messages for a dict: "<dict>: KEY = ...", without the line of the TOML text made from it.
std::string without_line(const std::string& msg) {
  static const std::regex line_of_dict("^<dict>:[0-9]+: ");
  return std::regex_replace(msg, line_of_dict, "<dict>: ", std::regex_constants::format_first_only);
}

// -- runs -------------------------------------------------------------------------------------------

template <int KE>
py::dict run_dict(const std::string& status, double t_end, const std::string& reason,
                  const std::vector<std::pair<std::string, double>>& indices,
                  const std::vector<SampleRecord<2, 2, KE>>* series) {
  py::dict d;
  d["status"] = status;
  d["t_end"] = t_end;
  d["reason"] = reason;
  py::dict ix;
  for (const auto& [k, v] : indices) ix[py::str(k)] = v;
  d["indices"] = ix;
  if (!series) return d;
  const auto N = static_cast<py::ssize_t>(series->size());
  std::vector<double> t(series->size());
  auto pair = [&](auto get) {
    std::vector<double> v(2 * series->size());
    for (std::size_t k = 0; k < series->size(); ++k) {
      const Vec<2> x = get((*series)[k]);
      v[2 * k] = x[0];
      v[2 * k + 1] = x[1];
    }
    return owned(std::move(v), {N, 2});
  };
  for (std::size_t k = 0; k < series->size(); ++k) t[k] = (*series)[k].t;
  d["t"] = owned(std::move(t), {N});
  d["q"] = pair([](const auto& r) { return r.q; });
  d["q_d"] = pair([](const auto& r) { return r.q_d; });
  d["e"] = pair([](const auto& r) { return r.e; });
  d["xi"] = pair([](const auto& r) { return r.xi; });
  d["u"] = pair([](const auto& r) { return r.u; });
  d["tau_cmd"] = pair([](const auto& r) { return r.tau_cmd; });
  std::vector<double> b(static_cast<std::size_t>(KE) * series->size());
  for (std::size_t k = 0; k < series->size(); ++k)
    for (int j = 0; j < KE; ++j) b[k * KE + static_cast<std::size_t>(j)] = (*series)[k].beta_hat_E[j];
  d["beta_hat"] = owned(std::move(b), {N, KE});
  return d;
}

// Every case of a SCARA set-up, as run_all runs them (concurrently, the GIL released).
py::dict scara_runs(const RunSetup& st, bool record) {
  SimOptions opt = st.options;
  opt.record = record;
  std::vector<NamedRun> runs;
  {
    py::gil_scoped_release nogil;
    runs = run_all(st, opt);
  }
  py::dict out;
  for (const auto& [name, r] : runs)
    out[py::str(name)] = run_dict<1>(to_string(r.status), r.t_end, r.reason, flatten(r.indices), record ? &r.series : nullptr);
  return out;
}

// Every controller of a scenario (any robot.model), as `sasmc run` runs it; the GIL is released.
py::dict run_scenario(const Scenario& sc, bool record) {
  py::dict out;
  if (sc.model == "dfki") {
    const DfkiRunSetup st = make_dfki_setup(sc);
    SimOptions opt = st.options;
    opt.record = record;
    std::vector<DfkiRun> runs;
    {
      py::gil_scoped_release nogil;
      for (const auto& c : st.cases) runs.push_back(run_dfki_case(st, c, opt));
    }
    for (std::size_t i = 0; i < runs.size(); ++i)
      out[py::str(st.cases[i].name)] = run_dict<DfkiArm::kE>(to_string(runs[i].status), runs[i].t_end, runs[i].reason,
                                                               flatten(runs[i].indices), record ? &runs[i].series : nullptr);
    return out;
  }
  return scara_runs(make_setup(sc), record);
}

// -- stores -----------------------------------------------------------------------------------------

// The rows of a store as columns: sample, controller, status, t_end, reason, then each parameter and
// each metric (NaN where the store has NULL).
py::dict store_columns(const ResultStore& store) {
  const RunInfo info = store.run_info();
  const auto samples = store.samples();
  const auto rows = store.results();
  std::map<long, const SampleRow*> by_index;
  for (const auto& s : samples) by_index[s.index] = &s;
  std::vector<std::string> metric_names;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.metrics)
      if (std::find(metric_names.begin(), metric_names.end(), k) == metric_names.end()) metric_names.push_back(k);
  const std::size_t n = rows.size();
  std::vector<long long> sample(n);
  std::vector<double> t_end(n);
  py::list controller, status, reason;
  std::vector<std::vector<double>> params(info.parameters.size(), std::vector<double>(n));
  std::vector<std::vector<double>> metrics(metric_names.size(), std::vector<double>(n, std::nan("")));
  for (std::size_t i = 0; i < n; ++i) {
    const auto& r = rows[i];
    sample[i] = r.sample;
    t_end[i] = r.t_end;
    controller.append(r.controller);
    status.append(r.status);
    reason.append(r.reason);
    const auto it = by_index.find(r.sample);
    for (std::size_t p = 0; p < info.parameters.size(); ++p)
      params[p][i] = it != by_index.end() && p < it->second->params.size() ? it->second->params[p] : std::nan("");
    for (const auto& [k, v] : r.metrics)
      metrics[static_cast<std::size_t>(std::find(metric_names.begin(), metric_names.end(), k) - metric_names.begin())][i] = v;
  }
  py::dict d;
  d["sample"] = owned_int(std::move(sample));
  d["controller"] = controller;
  d["status"] = status;
  d["t_end"] = owned(std::move(t_end), {static_cast<py::ssize_t>(n)});
  d["reason"] = reason;
  for (std::size_t p = 0; p < info.parameters.size(); ++p)
    d[py::str(info.parameters[p])] = owned(std::move(params[p]), {static_cast<py::ssize_t>(n)});
  for (std::size_t m = 0; m < metric_names.size(); ++m)
    d[py::str(metric_names[m])] = owned(std::move(metrics[m]), {static_cast<py::ssize_t>(n)});
  return d;
}

py::dict store_definition(const ResultStore& store) {
  const RunInfo i = store.run_info();
  py::dict d;
  d["sweep_text"] = i.sweep_text;
  d["sweep_hash"] = i.sweep_hash;
  d["base_path"] = i.base_path;
  d["base_text"] = i.base_text;
  d["seed"] = i.seed;
  d["samples"] = i.n_samples;
  d["controllers"] = i.controllers;
  d["parameters"] = i.parameters;
  d["math_path"] = i.math_path;
  d["status"] = i.status;
  d["sasmc_version"] = i.sasmc_version;
  return d;
}

// -- sweeps -----------------------------------------------------------------------------------------

Sweep sweep_of(const py::object& spec) {
  if (py::isinstance<py::str>(spec) || py::isinstance(spec, py::module_::import("pathlib").attr("PurePath")))
    return load_sweep(py::str(spec));
  if (py::isinstance<py::dict>(spec)) {
    const std::string text = write_toml(to_toml_table(spec, ""));
    try {
      return parse_sweep(text, "<dict>");
    } catch (const InputError& e) {
      throw py::value_error(without_line(e.what()));
    }
  }
  throw py::type_error("sweep: a value of type " + type_name(spec) + ": expected a sweep file's path (str) or a dict");
}

// Runs the sweep on a thread of its own with the GIL released; the calling thread waits, calls
// `progress(done, total)` about every 0.2 s and checks for signals: on KeyboardInterrupt the sweep
// stops (samples in flight finish and are committed; the store says "interrupted") and the
// exception propagates.
py::dict sweep(const py::object& spec, const py::object& db, int threads, const py::object& progress, int lanes,
               bool resume) {
  const Sweep s = sweep_of(spec);
  if (threads < 0) throw InputError("--threads", std::to_string(threads), "an integer >= 0 (0: all cores)");
  // The temporary folder of a sweep without `db` (in $TMPDIR, else /tmp), removed on every way out:
  // the return, an error, KeyboardInterrupt, a progress callback that raises.
  struct TempDir {
    std::filesystem::path path;
    TempDir() = default;
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    ~TempDir() {
      std::error_code ec;
      if (!path.empty()) std::filesystem::remove_all(path, ec);
    }
  } tmp;
  SweepOptions o;
  if (db.is_none()) {
    std::error_code ec;
    const auto base = std::filesystem::temp_directory_path(ec);
    std::string tmpl = ((ec ? std::filesystem::path("/tmp") : base) / "sasmc_sweep_XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
      throw std::runtime_error("sweep: cannot create a temporary directory for the store in " + tmpl + ": " +
                               std::strerror(errno));
    tmp.path = tmpl;
    o.db_path = (tmp.path / "sweep.db").string();
  } else {
    o.db_path = py::str(db);
  }
  o.threads = threads;
  o.lanes = lanes;
  o.resume = resume;
  o.quiet = true;
  std::atomic<bool> stop{false}, finished{false};
  std::atomic<long> committed{0};
  o.stop = &stop;
  o.committed = &committed;
  SweepReport rep;
  std::exception_ptr err;
  std::mutex m;
  std::condition_variable cv;
  std::ostringstream sink;
  std::thread worker([&] {
    try {
      rep = run_sweep(s, o, sink);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lk(m);
      finished = true;
    }
    cv.notify_all();
  });
  auto join = [&] {
    py::gil_scoped_release nogil;
    worker.join();
  };
  const long total = shard_size(s.samples, 0, 1);
  while (!finished.load()) {
    {
      py::gil_scoped_release nogil;
      std::unique_lock<std::mutex> lk(m);
      cv.wait_for(lk, std::chrono::milliseconds(200), [&] { return finished.load(); });
    }
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      join();
      throw py::error_already_set();
    }
    if (!progress.is_none() && !finished.load()) {
      try {
        progress(committed.load(), total);
      } catch (...) {
        stop = true;
        join();
        throw;
      }
    }
  }
  join();
  if (err) std::rethrow_exception(err);
  if (!progress.is_none()) progress(committed.load(), total);
  py::dict out;
  {
    const ResultStore store = ResultStore::open(o.db_path);
    out["columns"] = store_columns(store);
    out["definition"] = store_definition(store);
  }
  py::dict r;
  r["samples_run"] = rep.samples_run;
  r["samples_skipped"] = rep.samples_skipped;
  r["wall_seconds"] = rep.wall_seconds;
  r["lane_runs"] = rep.lane_runs;
  r["generic_runs"] = rep.generic_runs;
  r["peak_workers"] = rep.peak_workers;
  r["math_path"] = rep.math_path;
  out["report"] = r;
  out["db"] = db.is_none() ? py::object(py::none()) : py::object(py::str(o.db_path));
  return out;
}

// -- checks -----------------------------------------------------------------------------------------

py::list check(const Scenario& sc, const std::string& mode) {
  if (mode != "both" && mode != "continuous" && mode != "sampled")
    throw InputError("--mode", "\"" + mode + "\"", "both, continuous or sampled");
  const RunSetup setup = make_setup(sc);
  checks::CheckRunOptions ro;
  ro.continuous = mode != "sampled";
  ro.sampled = mode != "continuous";
  std::vector<checks::CaseCheck> results;
  {
    py::gil_scoped_release nogil;
    results = checks::run_checks(setup, ro);
  }
  py::list out;
  for (const auto& cc : results) {
    py::dict c;
    c["case"] = cc.case_name;
    c["mode"] = to_string(cc.mode);
    c["status"] = to_string(cc.status);
    c["t_end"] = cc.t_end;
    py::list checks;
    for (const auto& r : cc.checks) {
      py::dict x;
      x["name"] = r.name;
      x["verdict"] = checks::to_string(r.verdict);
      x["structural"] = r.structural;
      x["min_margin"] = r.min_margin;
      x["t_min"] = r.t_min;
      x["tightness"] = r.max_tightness;
      x["units"] = r.units;
      x["reason"] = r.reason;
      x["note"] = r.note;
      checks.append(x);
    }
    c["checks"] = checks;
    out.append(c);
  }
  return out;
}

// -- replay -----------------------------------------------------------------------------------------

// `sasmc replay LOG ...` with the options of a dict (the command's option names without "--", "-" as
// "_"); returns its exit code and its text. The wrapper (sasmc.replay) reads the files it writes.
py::tuple replay(const std::string& log, const py::dict& opts) {
  ReplayCommandOptions o;
  for (const auto& [k, v] : opts) {
    const std::string key = py::str(k);
    auto str = [&] { return py::cast<std::string>(v); };
    if (key == "modes") o.modes = py::cast<std::vector<std::string>>(v);
    else if (key == "model") o.model = str();
    else if (key == "params") o.params = str();
    else if (key == "scenario") o.scenario = str();
    else if (key == "controller") o.controller = str();
    else if (key == "map") o.map = str();
    else if (key == "skip_bad_rows") o.skip_bad_rows = py::cast<bool>(v);
    else if (key == "out") o.out_path = str();
    else if (key == "residual_out") o.residual_out = str();
    else if (key == "torque") o.torque = str();
    else if (key == "velocity") o.velocity = str();
    else if (key == "sg_half_width") o.sg_half_width = py::cast<int>(v);
    else if (key == "sg_degree") o.sg_degree = py::cast<int>(v);
    else if (key == "window") o.window = py::cast<double>(v);
    else if (key == "horizon") o.horizon = py::cast<double>(v);
    else if (key == "stride") o.stride = py::cast<double>(v);
    else if (key == "reference") o.reference = str();
    else if (key == "json") o.json_path = str();
    else
      throw py::type_error("replay: unknown option \"" + key + "\": expected one of modes, model, params, scenario, controller, "
                           "map, skip_bad_rows, out, residual_out, torque, velocity, sg_half_width, sg_degree, window, "
                           "horizon, stride, reference, json");
  }
  std::ostringstream text;
  int code = 0;
  nlohmann::json results;
  {
    py::gil_scoped_release nogil;
    code = replay_command(log, o, text, &results);
  }
  return py::make_tuple(code, text.str(), from_json(results));
}

// -- summary ---------------------------------------------------------------------------------------

// `sasmc summary DB` with the options of the Python call: (its text, its figures).
py::tuple summary(const std::string& db, const std::vector<std::string>& metrics, const std::string& by, int bins,
                  const py::object& chatter_threshold, bool full) {
  SummaryOptions o;
  if (!metrics.empty()) o.metrics = metrics;
  o.by = by;
  o.bins = bins;
  o.full = full;
  if (!chatter_threshold.is_none()) {
    o.chatter_threshold = py::cast<double>(chatter_threshold);
    o.chatter_given = true;
  }
  std::ostringstream text;
  nlohmann::json results;
  {
    py::gil_scoped_release nogil;
    summary_command(db, o, text, &results);
  }
  return py::make_tuple(text.str(), from_json(results));
}

// -- reproductions --------------------------------------------------------------------------------

// `sasmc reproduce CASE` (reproduce_cmd.hpp): the same function makes the runs, the claims, the text
// and the report. The conventions of 6-4 are the CLI's (reproduce_conventions()), by keyword.
py::dict reproduce(const std::string& which, bool claims, const py::object& report, const py::object& json_path,
                   const py::object& csv_dir, bool verify_convergence, bool record, const py::object& scenario,
                   const py::dict& conventions) {
  if (which != "paper-sim" && which != "paper-experiment")
    throw InputError("case", "\"" + which + "\"", "paper-sim (section 6-4) or paper-experiment (6-5)");
  ReproduceOptions o;
  auto path = [](const py::object& x) { return x.is_none() ? std::string() : std::string(py::str(x)); };
  o.report_dir = path(report);
  o.json_path = path(json_path);
  o.csv_dir = path(csv_dir);
  o.verify_convergence = verify_convergence;
  o.record = record;
  o.check_claims = claims;
  std::string keys;
  for (const Convention& c : reproduce_conventions()) keys += std::string(keys.empty() ? "" : ", ") + c.key;
  for (const auto& [k, v] : conventions) {
    const std::string key = py::str(k);
    const Convention* c = nullptr;
    for (const Convention& x : reproduce_conventions())
      if (key == x.key) c = &x;
    if (!c) throw py::type_error("reproduce(): no convention '" + key + "'; the conventions of 6-4 are " + keys);
    const bool is_int = py::isinstance<py::int_>(v) && !py::isinstance<py::bool_>(v);
    if (c->real) {
      if (!is_int && !py::isinstance<py::float_>(v)) throw py::type_error("reproduce(" + key + "=...): expected a number");
      c->real(o) = v.cast<double>();
    } else if (c->integer || c->long_integer) {
      if (!is_int) throw py::type_error("reproduce(" + key + "=...): expected an int");
      const long long x = v.cast<long long>();
      if (c->integer) {
        if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
          throw InputError(key, std::to_string(x), "an integer in the range of int");
        c->integer(o) = static_cast<int>(x);
      } else {
        c->long_integer(o) = static_cast<long>(x);
      }
    } else {
      if (!py::isinstance<py::str>(v)) throw py::type_error("reproduce(" + key + "=...): expected a str");
      c->set_text(o, v.cast<std::string>());
    }
  }
  if (which == "paper-experiment" && !conventions.empty())
    throw InputError("reproduce paper-experiment", "a paper-sim convention (" + keys + ")",
                     "none (edit the scenario file instead)");
  if (which == "paper-sim" && !scenario.is_none())
    throw InputError("reproduce paper-sim", "scenario=" + std::string(py::str(scenario)), "no scenario (paper-sim is section 6-4 as data)");
  const std::string experiment = scenario.is_none() ? default_scenario_dir() + "/paper-experiment.toml" : path(scenario);
  Reproduction r;
  {
    py::gil_scoped_release nogil;  // no Python object from here to the end of the block
    r = which == "paper-sim" ? reproduce_paper_sim(o) : reproduce_paper_experiment(experiment, o);
  }
  py::dict runs;
  for (const auto& [name, run] : r.runs)
    runs[py::str(name)] = run_dict<1>(to_string(run.status), run.t_end, run.reason, flatten(run.indices), record ? &run.series : nullptr);
  py::list cl;
  for (const ClaimResult& c : r.claims) {
    py::dict d;
    d["id"] = c.id;
    d["statement"] = c.statement;
    d["passed"] = c.pass;
    d["details"] = c.details;
    cl.append(d);
  }
  py::dict out;
  out["code"] = r.code;
  out["runs"] = runs;
  out["claims"] = cl;
  out["text"] = r.text;
  out["report"] = r.report.empty() ? py::object(py::none()) : py::object(py::str(r.report));
  return out;
}

}  // namespace

PYBIND11_MODULE(_sasmc, m) {
  m.doc() = "The compiled part of the sasmc module (see sasmc/__init__.py).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("__version__") = SASMC_VERSION;
  m.attr("math_path") = math_path_description();

  py::class_<Scenario>(m, "Scenario", "A parsed and validated scenario (sasmc.load_scenario, sasmc.scenario_from_dict).")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("path", [](const Scenario& s) { return s.path; })
      .def_property_readonly("model", [](const Scenario& s) { return s.model; })
      .def_property_readonly("payload", [](const Scenario& s) { return s.payload; })
      .def_property_readonly("controllers", [](const Scenario& s) {
        std::vector<std::string> v;
        for (const auto& c : s.controllers) v.push_back(c.name);
        return v;
      })
      .def("__repr__", [](const Scenario& s) {
        return "<sasmc.Scenario " + s.name + " (" + s.model + ", " + std::to_string(s.controllers.size()) + " controllers)>";
      });

  m.def("load_scenario", [](const py::object& path) { return load_scenario(py::str(path)); }, py::arg("path"));
  m.def("scenario_from_dict", [](const py::object& d) {
    const std::string text = write_toml(to_toml_table(d, ""));
    try {
      return parse_scenario(text, "<dict>");
    } catch (const InputError& e) {
      throw py::value_error(without_line(e.what()));
    }
  }, py::arg("d"));
  m.def("run", &run_scenario, py::arg("scenario"), py::arg("record") = true);
  m.def("reproduce", &reproduce, py::arg("case"), py::arg("claims"), py::arg("report"), py::arg("json"), py::arg("csv"),
        py::arg("verify_convergence"), py::arg("record"), py::arg("scenario"), py::arg("conventions"));
  m.def("conventions", [] {
    py::list l;
    for (const Convention& c : reproduce_conventions()) l.append(py::make_tuple(c.key, c.flag, c.help));
    return l;
  });
  m.def("check", &check, py::arg("scenario"), py::arg("mode") = "both");
  m.def("sweep", &sweep, py::arg("sweep"), py::arg("db") = py::none(), py::arg("threads") = 0,
        py::arg("progress") = py::none(), py::arg("lanes") = 0, py::arg("resume") = false);
  m.def("replay", &replay, py::arg("log"), py::arg("options"));
  m.def("summary", &summary, py::arg("db"), py::arg("metrics"), py::arg("by"), py::arg("bins"), py::arg("chatter_threshold"), py::arg("full"));
  m.def("store_columns", [](const py::object& db) { return store_columns(ResultStore::open(py::str(db))); }, py::arg("db"));
  m.def("store_definition", [](const py::object& db) { return store_definition(ResultStore::open(py::str(db))); }, py::arg("db"));
}
