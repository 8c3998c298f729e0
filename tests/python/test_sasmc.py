"""The Python module against the command line: the same numbers bit for bit, threads,
Ctrl-C, bad input. Run by ctest (python.pytest) with PYTHONPATH=BUILD/python, SASMC_BIN (the CLI)
and SASMC_SOURCE (the source tree)."""
import json
import math
import os
import re
import signal
import sqlite3
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sasmc

SRC = os.environ.get("SASMC_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("SASMC_BIN", os.path.join(SRC, "build", "analysis", "sasmc"))


def cli(*args, ok=(0,)):
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert p.returncode in ok, f"sasmc {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}"
    return p


def same(a, b):
    """Bit equality of two floats (NaN equals NaN; JSON null is NaN)."""
    a = math.nan if a is None else a
    b = math.nan if b is None else b
    return (math.isnan(a) and math.isnan(b)) or np.float64(a).tobytes() == np.float64(b).tobytes()


def same_column(a, b):
    """Two columns of Rows hold the same values (NaN equals NaN in float columns)."""
    return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


def flat(entry):
    """The CLI's run JSON for one case ({"eM": [a, b], ...}) as the flat names of sasmc export."""
    out = {}
    for k, v in entry.items():
        if isinstance(v, list):
            for i, x in enumerate(v):
                out[f"{k}[{i + 1}]"] = x
        else:
            out[k] = v
    return out


def assert_indices_equal(got, ref):
    """Every index of every case of a Python result equals the CLI's JSON bit for bit."""
    for name, r in got.items():
        want = flat(ref[name])
        for k, v in r["indices"].items():
            assert same(v, want[k]), (name, k)


@pytest.mark.parametrize("record", [False, True])
def test_run_equals_cli_bit_for_bit(tmp_path, record):
    # A recorded run takes the same loop as an unrecorded one (recording is a policy of the lane loop),
    # so both equal the CLI's plain run bit for bit.
    path = os.path.join(SRC, "scenarios", "paper-sim.toml")
    cli("run", path, "--json", tmp_path / "r.json")
    ref = json.load(open(tmp_path / "r.json"))
    got = sasmc.run(sasmc.load_scenario(path), record=record)
    assert sorted(got) == sorted(ref)
    for name, r in got.items():
        want = flat(ref[name])
        assert set(r["indices"]) == set(want), name
        for k, v in r["indices"].items():
            assert same(v, want[k]), (name, k, v, want[k])
        if not record:
            assert "t" not in r
            continue
        n = r["t"].shape[0]
        assert n == 10001 and r["q"].shape == (n, 2) and r["beta_hat"].shape == (n, 1)
        assert r["q"].base is not None  # the array owns its C++ buffer through a capsule, no copy
        # the recorded series and the indices agree: e^M of joint 1 is the max of |e_1|
        assert r["indices"]["eM[1]"] == np.abs(r["e"][:, 0]).max()


def test_dfki_run_equals_cli(tmp_path):
    path = os.path.join(SRC, "scenarios", "dfki-swing.toml")
    cli("run", path, "--json", tmp_path / "d.json")
    ref = json.load(open(tmp_path / "d.json"))
    got = sasmc.run(path, record=True)
    for name, r in got.items():
        assert r["status"] == ref[name]["status"]
        for k, v in r["indices"].items():
            assert same(v, ref[name][k]), (name, k)
        assert r["beta_hat"].shape == (10001, 6)


def test_reproduce_equals_cli(tmp_path):
    cli("reproduce", "paper-sim", "--json", tmp_path / "p.json", ok=(0, 1))  # 1: a claim that does not reproduce
    ref = json.load(open(tmp_path / "p.json"))
    got = sasmc.reproduce("paper-sim")
    assert sorted(got) == sorted(ref)
    assert_indices_equal(got, ref)
    assert all("t" not in r for r in got.values())  # record=False by default


def claims_of(text):
    """The PASS/FAIL lines of the CLI's printed claims: {id: passed}."""
    return {int(m.group(2)): m.group(1) == "PASS" for m in re.finditer(r"^(PASS|FAIL)  claim (\d+):", text, re.M)}


def test_reproduce_claims_and_report_as_the_cli(tmp_path):
    # reproduce() with a report: the CLI's numbers (taken without a report) bit for bit, the CLI's
    # claims and exit code, and the report's page written.
    p = cli("reproduce", "paper-sim", "--json", tmp_path / "p.json", ok=(0, 1))
    ref = json.load(open(tmp_path / "p.json"))
    got = sasmc.reproduce("paper-sim", report=tmp_path / "rep")
    assert isinstance(got, sasmc.Reproduction)
    assert_indices_equal(got, ref)
    assert {c["id"]: c["passed"] for c in got.claims} == claims_of(p.stdout) and len(got.claims) == 4
    assert all(c["statement"] and c["details"] for c in got.claims)
    assert got.code == p.returncode and got.passed == (p.returncode == 0)
    assert got.report == str(tmp_path / "rep" / "index.html") and os.path.getsize(got.report) > 0
    assert "claim 1" in got.text and got.text.endswith("report: " + got.report + "\n")
    assert sasmc.reproduce("paper-sim", claims=False).claims == []


def test_reproduce_conventions_are_the_clis_options(tmp_path):
    # The same list makes both: every keyword of conventions() is an option of the CLI's
    # "paper-sim conventions" group and nothing else is.
    help_text = cli("reproduce", "--help").stdout
    group = help_text[help_text.index("[Option Group: paper-sim conventions]"):]
    cli_flags = set(re.findall(r"^\s+(--[a-z0-9-]+)", group, re.M))
    flags = {v.split(":")[0] for v in sasmc.conventions().values()}
    assert flags == cli_flags, (flags, cli_flags)
    cli("reproduce", "paper-sim", "--dt", "0.002", "--delay", "0", "--stepper", "dopri5", "--payload", "1.5",
        "--json", tmp_path / "c.json", ok=(0, 1))
    ref = json.load(open(tmp_path / "c.json"))
    got = sasmc.reproduce(dt=0.002, delay=0, stepper="dopri5", payload=1.5)
    assert sorted(got) == sorted(ref)
    assert_indices_equal(got, ref)
    with pytest.raises(TypeError, match="m_p_hat0"):
        sasmc.reproduce(sample_time=0.002)
    with pytest.raises(TypeError, match="int"):
        sasmc.reproduce(delay=1.5)
    with pytest.raises(ValueError, match="--stepper"):
        sasmc.reproduce(stepper="euler")
    with pytest.raises(ValueError, match="dt = -0.001"):
        sasmc.reproduce(dt=-0.001)


def test_reproduce_paper_experiment_as_the_cli(tmp_path):
    p = cli("reproduce", "paper-experiment", "--json", tmp_path / "e.json")
    ref = json.load(open(tmp_path / "e.json"))
    got = sasmc.reproduce("paper-experiment")
    assert sorted(got) == sorted(ref)
    assert_indices_equal(got, ref)
    assert [(c["id"], c["passed"]) for c in got.claims] == list(claims_of(p.stdout).items()) == [(5, True)]
    with pytest.raises(ValueError, match="paper-sim convention"):
        sasmc.reproduce("paper-experiment", dt=0.002)
    with pytest.raises(ValueError, match="no-such.toml"):
        sasmc.reproduce("paper-experiment", scenario=tmp_path / "no-such.toml")


def test_check_equals_cli(tmp_path):
    path = os.path.join(SRC, "scenarios", "paper-sim.toml")
    cli("check", path, "--mode", "sampled", "--json", tmp_path / "c.json", ok=(0, 1))
    ref = json.load(open(tmp_path / "c.json"))["results"]
    got = sasmc.check(path, mode="sampled")
    assert [c["case"] for c in got] == [c["case"] for c in ref]
    n = 0
    for g, w in zip(got, ref):
        for x in g["checks"]:
            if x["name"] not in w["checks"]:
                continue
            y = w["checks"][x["name"]]
            assert x["verdict"] == y["verdict"], (g["case"], x["name"])
            assert same(x["min_margin"], y["min_margin"]), (g["case"], x["name"])
            n += 1
    assert n > 50


def export_rows(db, tmp_path):
    cli("export", db, "--json", tmp_path / "e.json")
    return json.load(open(tmp_path / "e.json"))["rows"]


def test_sweep_200_equals_cli_export(tmp_path):
    sweep = os.path.join(SRC, "tests", "sweeps", "python_200.toml")
    t0 = time.perf_counter()
    cli("sweep", sweep, "--db", tmp_path / "cli.db", "--quiet")
    t_cli = time.perf_counter() - t0
    t0 = time.perf_counter()
    rows = sasmc.sweep(sweep, db=tmp_path / "py.db")
    t_py = time.perf_counter() - t0
    print(f"200-sample sweep: CLI {t_cli:.3f} s (process), Python {t_py:.3f} s")
    ref = export_rows(tmp_path / "cli.db", tmp_path)
    assert len(rows) == len(ref) == 400
    for i, w in enumerate(ref):
        assert rows["sample"][i] == w["sample"] and rows["controller"][i] == w["controller"]
        assert rows["status"][i] == w["status"]
        for k, v in w["params"].items():
            assert same(rows[k][i], v), (i, k)
        for k, v in w["metrics"].items():
            assert same(rows[k][i], v), (i, k)
    # the Python store is the CLI's store: same rows through sasmc export
    again = export_rows(tmp_path / "py.db", tmp_path)
    assert again == ref
    store = sasmc.open_store(tmp_path / "py.db")
    assert store.definition["samples"] == 200 and store.definition["status"] == "complete"
    back = store.rows()
    for k in rows:
        a, b = rows[k], back[k]
        assert same_column(a, b), k
    # summary: the CLI's statistics (bootstrap intervals, rates, pairs), its text and its JSON bit for bit
    p = cli("summary", tmp_path / "py.db", "--json", tmp_path / "s.json")
    s = store.summary()
    assert s["text"] == p.stdout
    with open(tmp_path / "s.json") as f:
        same_tree({k: v for k, v in s.items() if k != "text"}, json.load(f))
    m = s["metrics"]["SASMC II"]["L2_e"]
    ok = rows.where("SASMC II")
    ok = ok["L2_e"][np.array(ok["status"]) != "diverged"]
    assert m["n"] == ok.size and m["p50"] == np.median(ok)
    assert m["median_ci"]["lo"] <= m["p50"] <= m["median_ci"]["hi"] < m["max"]
    # the median's interval is exact (no resampling): the order statistics x_(l), x_(u) at the binomial
    # ranks of Conover 3.2, computed here on their own from exact integer binomial sums
    srt, n = np.sort(ok), ok.size
    cdf = [0] * (n + 1)  # cdf[k] = 2^n P(B <= k - 1), B ~ Binomial(n, 1/2)
    for k in range(1, n + 1):
        cdf[k] = cdf[k - 1] + math.comb(n, k - 1)
    l = max(l for l in range(0, n + 1) if 40 * cdf[l] <= 2**n)               # P(B < l) <= 0.025
    u = n + 1 - l  # symmetric at p = 1/2: P(B >= u) = P(B <= n - u)
    assert 40 * cdf[n + 1 - u] <= 2**n < 40 * cdf[n + 2 - u]                 # P(B >= u) <= 0.025 < P(B >= u - 1)
    assert m["median_ci"]["lo"] == srt[l - 1] and m["median_ci"]["hi"] == srt[u - 1]
    assert abs(m["median_ci_coverage"] - (cdf[u] - cdf[l]) / 2**n) < 1e-12
    assert f"{m['p50']:.4g}" in p.stdout and f"[{m['median_ci']['lo']:.4g}, {m['median_ci']['hi']:.4g}]" in p.stdout
    r = s["rates"]["SASMC II"]
    assert r["runs"] == 200 and 0 <= r["diverged"]["ci"]["lo"] <= r["diverged"]["rate"] <= r["diverged"]["ci"]["hi"]
    by = store.summary(metrics=["L2_e"], by=store.definition["parameters"][0])
    p = cli("summary", tmp_path / "py.db", "--metrics", "L2_e", "--by", store.definition["parameters"][0])
    assert by["text"] == p.stdout and by["by"]["rows"] and set(by) == {"store", "by", "text"}
    with pytest.raises(ValueError, match="--metrics"):
        store.summary(["no_such_metric"])


def test_sweep_from_a_dict_and_without_a_store():
    d = {"sweep": {"name": "dict", "base": os.path.join(SRC, "scenarios", "paper-sim.toml"), "samples": 8, "seed": 2,
                   "controllers": ["SASMC I"]},
         "parameter": [{"name": "payload", "distribution": "uniform", "low": 0.0, "high": 6.0}]}
    calls = []
    rows = sasmc.sweep(d, progress=lambda done, total: calls.append((done, total)))
    assert len(rows) == 8 and rows.db is None
    assert calls and calls[-1] == (8, 8)  # the progress callback ran on this thread, the last call at the end


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs 2 cores")
def test_sweep_uses_two_worker_threads_at_once():
    sweep = os.path.join(SRC, "tests", "sweeps", "python_200.toml")
    rows = sasmc.sweep(sweep, threads=2)
    assert rows.report["peak_workers"] == 2
    one = sasmc.sweep(sweep, threads=1)
    assert one.report["peak_workers"] == 1
    for k in rows:  # the thread count does not change a bit
        a, b = rows[k], one[k]
        assert same_column(a, b), k


def test_keyboard_interrupt_stops_the_sweep_and_resume_completes_it(tmp_path):
    sweep = os.path.join(SRC, "tests", "sweeps", "python_interrupt.toml")
    db = tmp_path / "int.db"
    sent = []

    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sasmc.sweep(sweep, db=db, threads=2)
    stopped = time.perf_counter()
    timer.join()
    assert stopped - sent[0] < 1.0, f"stopped {stopped - sent[0]:.2f} s after the signal"
    store = sasmc.open_store(db)
    assert store.definition["status"] == "interrupted"
    partial = len(store.rows())
    assert 0 <= partial < 8000
    rows = sasmc.sweep(sweep, db=db, resume=True)
    assert rows.report["samples_skipped"] * 2 == partial
    assert len(rows) == 8000 and sasmc.open_store(db).definition["status"] == "complete"
    full = sasmc.sweep(sweep)  # the same sweep uninterrupted: the same rows
    for k in full:
        a, b = rows[k], full[k]
        assert same_column(a, b), k


def sweep_folders(*dirs):
    return {os.path.join(d, n) for d in dirs for n in os.listdir(d) if n.startswith("sasmc_sweep_")}


@pytest.mark.parametrize("how", ["callback", "keyboard_interrupt"])
def test_sweep_without_a_store_removes_its_temporary_folder_on_an_exception(tmp_path, monkeypatch, how):
    # The temporary store goes to $TMPDIR; /tmp is watched too (where older versions put it), for a
    # folder left behind by this call.
    tmp = tmp_path / "tmpdir"
    tmp.mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp))
    before = sweep_folders("/tmp", tmp)
    sweep = os.path.join(SRC, "tests", "sweeps", "python_interrupt.toml")
    seen = []

    def progress(done, total):
        seen.append(sweep_folders("/tmp", tmp) - before)
        if how == "callback":
            raise RuntimeError("callback failed")
        os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(RuntimeError if how == "callback" else KeyboardInterrupt):
        sasmc.sweep(sweep, threads=1, progress=progress)
    assert seen and seen[0], "the sweep's temporary folder was not seen while it ran"
    assert not (sweep_folders("/tmp", tmp) - before) & seen[0], "the temporary folder was left behind"


def cli_error(*args):
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert p.returncode == 2, p
    return re.sub(r"^sasmc: error: ", "", p.stderr.strip().splitlines()[0])


def test_bad_input_raises_with_the_cli_message(tmp_path):
    bad = os.path.join(SRC, "tests", "scenarios_bad", "bad_delay.toml")
    with pytest.raises(ValueError) as e:
        sasmc.load_scenario(bad)
    assert str(e.value) == cli_error("run", bad)
    missing = tmp_path / "nope.toml"
    with pytest.raises(ValueError) as e:
        sasmc.load_scenario(missing)
    assert str(e.value) == cli_error("run", missing)
    sweep = os.path.join(SRC, "tests", "sweeps", "python_200.toml")
    with pytest.raises(ValueError) as e:
        sasmc.sweep(sweep, threads=-1)
    assert str(e.value) == cli_error("sweep", sweep, "--db", tmp_path / "x.db", "--threads", "-1")
    bad_sweep = os.path.join(SRC, "tests", "sweeps_bad", "dfki_checks.toml")
    with pytest.raises(ValueError) as e:
        sasmc.sweep(bad_sweep)
    assert str(e.value) == cli_error("sweep", bad_sweep, "--db", tmp_path / "y.db")
    with pytest.raises(ValueError, match=r"^<dict>: scenario.nmae = \"x\": expected one of the keys of \[scenario\]"):
        sasmc.scenario_from_dict({"scenario": {"nmae": "x"}, "controller": [{"preset": "SASMC I"}]})
    with pytest.raises(ValueError, match=r"^<dict>: controller\[0\].K_xi"):
        sasmc.scenario_from_dict({"scenario": {"name": "x"}, "controller": [{"preset": "SASMC I", "K_xi": [1.0]}]})
    with pytest.raises(TypeError, match=r"controller\[0\].phi: a value of type complex"):
        sasmc.scenario_from_dict({"scenario": {"name": "x"}, "controller": [{"preset": "SASMC I", "phi": 1j}]})
    with pytest.raises(TypeError):
        sasmc.scenario_from_dict(["not", "a", "dict"])
    with pytest.raises(TypeError):
        sasmc.sweep(42)
    with pytest.raises(ValueError, match="paper-sim"):
        sasmc.reproduce("paper-nope")
    with pytest.raises(ValueError):
        sasmc.open_store(tmp_path / "missing.db")
    with pytest.raises(ValueError, match="--mode"):
        sasmc.check(os.path.join(SRC, "scenarios", "paper-sim.toml"), mode="sideways")
    assert not (tmp_path / "x.db").exists()


def test_scenario_from_dict_equals_the_file():
    import tomllib
    path = os.path.join(SRC, "scenarios", "paper-sim.toml")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    a = sasmc.run(sasmc.scenario_from_dict(d), record=False)
    b = sasmc.run(sasmc.load_scenario(path), record=False)
    for name in a:
        for k, v in a[name]["indices"].items():
            assert same(v, b[name]["indices"][k]), (name, k)


def same_tree(py, js, where=""):
    """A result of the module (dicts, lists, NumPy arrays, floats) against the CLI's JSON of it, bit
    for bit (JSON null is NaN or an infinity, which JSON cannot hold)."""
    if isinstance(js, dict):
        assert isinstance(py, dict) and set(py) - {"series"} == set(js), (where, sorted(py), sorted(js))
        for k in js:
            same_tree(py[k], js[k], f"{where}.{k}")
    elif isinstance(js, list) and js and all(isinstance(x, (int, float)) or x is None for x in js):
        assert isinstance(py, np.ndarray) and py.dtype == np.float64 and py.shape == (len(js),), where
        for a, b in zip(py, js):
            assert same(a, b) or (b is None and not math.isfinite(a)), (where, a, b)
    elif isinstance(js, list):
        assert isinstance(py, list) and len(py) == len(js), where
        for i, (a, b) in enumerate(zip(py, js)):
            same_tree(a, b, f"{where}[{i}]")
    elif js is None:
        assert py is None or not math.isfinite(py), (where, py)
    elif isinstance(js, (bool, str)):
        assert py == js and type(py) is type(js), (where, py, js)
    else:
        assert same(py, js), (where, py, js)


def test_replay_equals_cli(tmp_path):
    d = os.path.join(os.path.dirname(os.path.abspath(SRC)), "shared", "data", "dfki_double_pendulum_sysid")
    log = os.path.join(d, "design_C.0_sysid_trajectory_00.csv")
    params = os.path.join(d, "design_C.0_model_3.0_parameters.yml")
    modes = "controller,indices,residual,resim"
    p = cli("replay", log, "--model", "dfki", "--params", params, "--map", "dfki", "--mode", modes,
            "--out", tmp_path / "c.csv", "--residual-out", tmp_path / "r.csv", "--json", tmp_path / "r.json")
    got = sasmc.replay(log, modes=modes.split(","), model="dfki", params=params, map="dfki")
    assert got["code"] == 0 and got["text"] == p.stdout
    with open(tmp_path / "r.json") as f:
        js = json.load(f)
    assert set(js) == {"log", "model", "map", "through", "controller", "indices", "residual", "resim"}
    same_tree({k: v for k, v in got.items() if k not in ("code", "text")}, js)
    # The dicts hold what the text prints, at full precision.
    assert f"L2[e] {got['indices']['L2_e']:.4e}" in p.stdout
    assert f"p99 {got['residual']['norm_quantiles']['p99']:.4g}" in p.stdout
    assert f"windows {got['resim']['windows']}, diverged {got['resim']['diverged']}" in p.stdout
    assert got["indices"]["eM"].shape == (2,) and len(got["residual"]["windows"]) >= 1
    for mode, f in (("controller", "c.csv"), ("residual", "r.csv")):
        with open(tmp_path / f) as fh:
            names = fh.readline().strip().split(",")
            rows = [list(map(float, line.split(","))) for line in fh]
        series = got[mode]["series"]
        assert list(series) == names
        for i, n in enumerate(names):
            col = series[n]
            assert col.shape == (len(rows),)
            assert all(same(a, r[i]) for a, r in zip(col, rows)), (mode, n)
    with pytest.raises(TypeError, match="unknown option"):
        sasmc.replay(log, model="dfki", params=params, map="dfki", bogus=1)
    with pytest.raises(ValueError):
        sasmc.replay(tmp_path / "missing.csv", model="dfki", params=params, map="dfki")


def test_to_pandas():
    import pandas as pd  # .ci/setup installs python3-pandas: this test runs in CI, it does not skip
    rows = sasmc.sweep(os.path.join(SRC, "tests", "sweeps", "python_200.toml"))
    df = rows.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 400 and list(df.columns) == rows.columns
    for c in rows.columns:  # every column's values, in order (NaN where the row has none)
        want, got = rows[c], df[c].to_numpy()
        if want.dtype.kind == "f":
            assert np.array_equal(got.astype(float), want, equal_nan=True), c
        else:
            assert list(got) == list(want), c
    assert df.groupby("controller").size().to_dict() == {"SASMC I": 200, "SASMC II": 200}


def test_rows_are_arrays_and_name_what_they_have(tmp_path):
    rows = sasmc.sweep(os.path.join(SRC, "tests", "sweeps", "python_200.toml"), db=tmp_path / "r.db")
    for c in rows.columns:
        assert isinstance(rows[c], np.ndarray), c
    assert rows["status"].dtype.kind == "U" and rows["controller"].dtype.kind == "U"
    assert (rows["status"] == "ok").sum() + (rows["status"] != "ok").sum() == len(rows)
    assert rows.controllers == ["SASMC I", "SASMC II"]
    with pytest.raises(KeyError, match=r"'payload_kg': no such column; the columns are sample, controller, .*payload"):
        rows["payload_kg"]
    with pytest.raises(ValueError, match=r"'SASMC 2': no such controller in these rows; they have 'SASMC I', 'SASMC II'"):
        rows.where("SASMC 2")
    two = rows.where("SASMC II")
    assert len(two) == 200 and set(two["controller"]) == {"SASMC II"}
    assert np.array_equal(two["sample"], rows["sample"][rows["controller"] == "SASMC II"])
    stored = sasmc.open_store(tmp_path / "r.db").rows()  # a store read back: the same arrays
    assert stored.columns == rows.columns
    for c in rows.columns:
        assert stored[c].dtype == rows[c].dtype and np.array_equal(stored[c], rows[c], equal_nan=rows[c].dtype.kind == "f"), c


def test_import_without_numpy_names_the_package(tmp_path):
    # An interpreter whose numpy import fails: a stub package that raises ImportError.
    (tmp_path / "numpy").mkdir()
    (tmp_path / "numpy" / "__init__.py").write_text("raise ImportError('no numpy here')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run([sys.executable, "-c", "import sasmc"], capture_output=True, text=True, env=env)
    assert p.returncode != 0
    assert "sasmc needs NumPy" in p.stderr and "apt install python3-numpy" in p.stderr, p.stderr


def test_replay_of_a_bag_equals_cli(tmp_path):
    d = os.path.join(os.path.dirname(os.path.abspath(SRC)), "shared", "data", "dfki_double_pendulum_sysid")
    params = os.path.join(d, "design_C.0_model_3.0_parameters.yml")
    bag = os.path.join(SRC, "tests", "bags", "dfki_00_zstd.mcap")
    mapping = os.path.join(SRC, "tests", "bags", "dfki.toml")
    p = cli("replay", bag, "--model", "dfki", "--params", params, "--map", mapping, "--mode", "residual",
            "--residual-out", tmp_path / "r.csv")
    got = sasmc.replay(bag, modes="residual", model="dfki", params=params, map=mapping)
    assert got["text"] == p.stdout and "bag: time from the JointState header stamps" in got["text"]
    ref = np.loadtxt(tmp_path / "r.csv", delimiter=",", skiprows=1)
    assert np.array_equal(got["residual"]["series"]["f_tilde1"], ref[:, 5])


def test_a_malformed_bag_is_a_value_error(tmp_path):
    # A bag from elsewhere whose MCAP summary is broken (the first Schema record's name runs past the
    # record) is bad input, ValueError naming the file, not a RuntimeError ("internal error").
    import struct
    b = bytearray(open(os.path.join(SRC, "tests", "bags", "dfki_00.mcap"), "rb").read())
    p = 8
    while b[p] != 0x0F:  # the DataEnd record; the summary's first record (a Schema) follows it
        p += 9 + struct.unpack_from("<Q", b, p + 1)[0]
    schema = p + 9 + 4
    assert b[schema] == 0x03
    struct.pack_into("<I", b, schema + 9 + 2, 0xFFFFFF00)
    bad = tmp_path / "bad_summary.mcap"
    bad.write_bytes(bytes(b))
    d = os.path.join(os.path.dirname(os.path.abspath(SRC)), "shared", "data", "dfki_double_pendulum_sysid")
    params = os.path.join(d, "design_C.0_model_3.0_parameters.yml")
    with pytest.raises(ValueError, match="bad_summary.mcap: offset"):
        sasmc.replay(str(bad), modes="residual", model="dfki", params=params,
                     map=os.path.join(SRC, "tests", "bags", "dfki.toml"))
