"""sasmc from Python: the controllers of Yao & Tomizuka (1996) on the paper's SCARA and the DFKI arm.

The functions run the same C++ as the ``sasmc`` command line, so their numbers equal the CLI's bit
for bit. C++ runs without the GIL; a sweep uses every core (oneTBB) while the calling thread handles
its progress callback and Ctrl-C. Bad input raises ``ValueError`` (or ``TypeError`` for a value of
the wrong type) with the command line's message, which names the file or key, the value and what
was expected.

    import sasmc
    sc = sasmc.load_scenario("scenarios/paper-sim.toml")
    runs = sasmc.run(sc)                       # {controller: {"indices": {...}, "t": array, ...}}
    rows = sasmc.sweep("scenarios/nightly.toml", db="nightly.db", threads=0)
    df = rows.to_pandas()                      # when pandas is installed
"""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, List, Optional, Union

try:
    import numpy as _np
except ImportError as _e:  # checked here, not at the first call that returns an array
    raise ImportError("sasmc needs NumPy: its columns and time series are NumPy arrays "
                      "(Debian: apt install python3-numpy; pip: pip install numpy)") from _e

from . import _sasmc

__version__: str = _sasmc.__version__
math_path: str = _sasmc.math_path
Scenario = _sasmc.Scenario

__all__ = ["Scenario", "Rows", "Store", "Reproduction", "load_scenario", "scenario_from_dict", "run", "reproduce",
           "conventions", "check",
           "sweep", "open_store", "replay", "math_path", "__version__"]


class Rows(dict):
    """A sweep's rows as columns, each a NumPy array with one entry per (sample, controller), in the
    store's order: ``sample`` (int64), ``controller``, ``status``, ``reason`` (str arrays), ``t_end``,
    one column per swept parameter and one per metric (float64, NaN where a run has no value).
    An unknown column raises ``KeyError`` naming the columns there are.

    ``definition`` is the sweep (its file's text, base scenario, seed, controllers, parameters,
    math path); ``report`` what the run did (samples run, lane and generic runs, peak workers).
    """

    def __init__(self, columns: Dict[str, Any], definition: Dict[str, Any], report: Optional[Dict[str, Any]] = None,
                 db: Optional[str] = None):
        super().__init__({k: (_np.asarray(v, dtype=str) if isinstance(v, list) else v) for k, v in columns.items()})
        self.definition = definition
        self.report = report or {}
        self.db = db

    def __len__(self) -> int:  # the number of rows, not of columns
        return len(self["sample"]) if "sample" in self else 0

    def __missing__(self, key):
        raise KeyError(f"{key!r}: no such column; the columns are {', '.join(self.keys())}")

    @property
    def columns(self) -> List[str]:
        """The column names, in order."""
        return list(self.keys())

    @property
    def controllers(self) -> List[str]:
        """The controllers of the rows, in the order of their first row."""
        return list(dict.fromkeys(self["controller"].tolist())) if "controller" in self else []

    def to_pandas(self):
        """The rows as a pandas DataFrame (needs pandas: ``apt install python3-pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Rows.to_pandas needs pandas (Debian: apt install python3-pandas)") from e
        return pd.DataFrame(dict(self.items()))

    def where(self, controller: str) -> "Rows":
        """The rows of one controller. ValueError naming the controllers there are for another name."""
        if controller not in self.controllers:
            raise ValueError(f"{controller!r}: no such controller in these rows; they have "
                             f"{', '.join(repr(c) for c in self.controllers)}")
        keep = self["controller"] == controller
        return Rows({k: v[keep] for k, v in self.items()}, self.definition, self.report, self.db)


class Store:
    """A sasmc results store (SQLite), as ``sasmc sweep`` or ``sasmc.sweep(..., db=...)`` wrote it."""

    def __init__(self, db: Union[str, os.PathLike]):
        self.db = os.fspath(db)
        self.definition: Dict[str, Any] = _sasmc.store_definition(self.db)

    def rows(self) -> Rows:
        """Every row of the store (see Rows)."""
        return Rows(_sasmc.store_columns(self.db), self.definition, db=self.db)

    def summary(self, metrics: Optional[List[str]] = None, by: Optional[str] = None, bins: int = 5,
                chatter_threshold: Optional[float] = None, full: bool = False) -> Dict[str, Any]:
        """The statistics of ``sasmc summary`` (the same code, the same function), as dicts at
        full precision (those of ``sasmc summary --json``; intervals as ``{"lo", "hi"}``):

        - ``store``: sweep hash, seed, samples, status, base scenario, controllers, parameters, level;
        - ``metrics``: per controller and metric, ``unit``, ``n`` (runs that ran to the end), ``mean``,
          ``sd``, ``p5``, ``p50``, ``p95``, ``p99``, ``max``, ``median_ci`` and ``p95_ci`` (exact
          distribution-free intervals from order statistics at binomial ranks, with their coverage
          ``median_ci_coverage``, ``p95_ci_coverage``), ``mean_ci`` with ``full`` (percentile
          bootstrap, the one resampled statistic), ``adapted`` for an estimate;
        - ``chatter_threshold``: ``origin`` (``given``, ``median plant``, ``fallback``), ``factor``,
          ``how`` and ``per_controller`` [N*m] (the one definition of summary, report and compare);
        - ``rates``: per controller ``runs``, ``chatter_threshold`` and ``diverged``, ``failed``,
          ``above_limit``, ``chatter``, each ``{k, rate, ci}`` (Clopper-Pearson);
        - ``checks``: per controller and theorem check, the verdict counts, their intervals and the
          tightness quantiles;
        - ``pairs``: each SASMC against its SSMC counterpart (every pair with ``full``): win rate with
          its interval, median ratio, Wilcoxon p, for the costs only (``pairs_skipped`` names the
          estimates left out and why);
        - ``sensitivity``: Spearman's rho with its interval and S1 per controller, metric, parameter
          (from 100 samples; 10 with ``full``);
        - ``text``: the report ``sasmc summary`` prints.

        With ``by`` (a parameter of the sweep): ``store`` and ``by`` (``parameter``, ``binned``,
        ``labels``, ``rows``: per controller, metric and group the median, its interval and the
        divergence rate) instead. ``metrics`` default to the paper's indices of 6-2 and the final
        estimates; ``chatter_threshold`` [N*m] to 5 x the max_i L[du_i] of the sweep's median plant
        (the base scenario with every parameter at its median, its noise included)."""
        text, res = _sasmc.summary(self.db, list(metrics or []), by or "", int(bins), chatter_threshold, bool(full))
        res["text"] = text
        return res


def load_scenario(path: Union[str, os.PathLike]) -> Scenario:
    """Parse and validate a scenario file (scenarios/README.md lists every key). ValueError with the
    located message of ``sasmc run`` on bad input."""
    return _sasmc.load_scenario(os.fspath(path))


def scenario_from_dict(d: Dict[str, Any]) -> Scenario:
    """A scenario from a dict with the keys of the TOML file (``{"scenario": {"name": ...},
    "controller": [{"preset": "SASMC I"}], ...}``). The parser's validation and messages, located by
    key (``<dict>: controller[0].phi = -1.0: expected ...``); TypeError for a value of a type TOML
    has not."""
    return _sasmc.scenario_from_dict(d)


def run(scenario: Union[Scenario, str, os.PathLike], record: bool = True) -> Dict[str, Dict[str, Any]]:
    """Run every controller of a scenario as ``sasmc run`` does. Per controller: ``status``,
    ``t_end``, ``reason``, ``indices`` (the names of ``sasmc export``: L2_e, eM[1], ...), and with
    ``record`` the time series as NumPy arrays that own their buffers: ``t`` (N), ``q``, ``q_d``,
    ``e``, ``xi``, ``u`` (the applied torque), ``tau_cmd`` (N x 2) and ``beta_hat`` (N x k_E).

    ``record`` changes no number: the series are recorded inside the loop that runs the case (the
    SIMD lanes at W = 1 for the SCARA's runs in their allow-list, as plain ``sasmc run`` and sweeps
    run them), so the indices equal ``sasmc run``'s bit for bit with or without it."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _sasmc.run(scenario, record)


class Reproduction(dict):
    """A reproduction of the paper (``sasmc reproduce CASE``): a dict of the cases' runs, as ``run``
    returns them, with what the command prints and decides.

    ``claims`` is a list of dicts (``id``, ``statement``, ``passed``, ``details``: one line per
    inequality, with the numbers); ``passed`` is True when the command would exit 0 (every claim
    and, with ``verify_convergence``, the accuracy contract held, and every run reached T_f);
    ``code`` that exit code; ``text`` the command's printed text; ``report`` the report's
    index.html (with ``report=DIR``) or None.
    """

    def __init__(self, out: Dict[str, Any]):
        super().__init__(out["runs"])
        self.claims: List[Dict[str, Any]] = out["claims"]
        self.code: int = out["code"]
        self.passed: bool = out["code"] == 0
        self.text: str = out["text"]
        self.report: Optional[str] = out["report"]

    def __repr__(self) -> str:
        claims = ", ".join(f"{c['id']}: {'PASS' if c['passed'] else 'FAIL'}" for c in self.claims)
        return f"Reproduction(cases={list(self)}, claims={{{claims}}}, passed={self.passed})"


def reproduce(case: str = "paper-sim", claims: bool = True, report: Optional[Union[str, os.PathLike]] = None,
              json: Optional[Union[str, os.PathLike]] = None, csv: Optional[Union[str, os.PathLike]] = None,
              verify_convergence: bool = False, record: bool = False,
              scenario: Optional[Union[str, os.PathLike]] = None, **conventions: Any) -> Reproduction:
    """``sasmc reproduce CASE`` from Python, with everything the command has: ``case`` is
    "paper-sim" (section 6-4: the seven cases and claims 1-4) or "paper-experiment" (6-5 from
    ``scenario``, by default scenarios/paper-experiment.toml: claim 5).

    ``claims=False`` skips the claims; ``report``, ``json`` and ``csv`` write what ``--report``,
    ``--json`` and ``--csv`` write; ``verify_convergence`` reruns every case refined (the accuracy
    contract); ``record=True`` adds the time series to the runs. The keyword arguments left are the
    conventions of 6-4 the CLI's options change, one at a time (paper-sim only), by the names of
    ``conventions()``: ``mode``, ``stepper``, ``substeps``, ``abs_tol``, ``rel_tol``, ``max_steps``,
    ``dt``, ``delay``, ``h_f``, ``payload``, ``m_p_hat0``. The numbers equal the CLI's bit for bit,
    with or without a report. An unknown convention raises TypeError naming them."""
    out = _sasmc.reproduce(case, claims, report, json, csv, verify_convergence, record, scenario, conventions)
    return Reproduction(out)


def conventions() -> Dict[str, str]:
    """The conventions ``reproduce`` takes, by keyword, with the CLI option and help of each."""
    return {key: f"{flag}: {help}" for key, flag, help in _sasmc.conventions()}


def check(scenario: Union[Scenario, str, os.PathLike], mode: str = "both") -> List[Dict[str, Any]]:
    """The theorem checks of ``sasmc check`` (SCARA scenarios): per case and loop mode its run's
    status and, per check, verdict ("holds", "violated", "not applicable"), min_margin, t_min,
    tightness, units, reason and note."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return _sasmc.check(scenario, mode)


def sweep(sweep: Union[str, os.PathLike, Dict[str, Any]], db: Optional[Union[str, os.PathLike]] = None, threads: int = 0,
          progress: Optional[Callable[[int, int], None]] = None, lanes: int = 0, resume: bool = False) -> Rows:
    """Run a sweep (a sweep file's path, or a dict with its keys) on ``threads`` cores (0: all).

    With ``db`` the rows go to that SQLite store, as ``sasmc sweep --db`` writes it (``resume=True``
    continues one); without, to a temporary store that is removed. ``progress(done, total)`` is
    called on the calling thread about every 0.2 s. The GIL is released for the whole run.
    KeyboardInterrupt (Ctrl-C) stops the sweep within a second: the samples in flight finish and are
    committed, the store says "interrupted" and ``resume=True`` (or ``sasmc sweep --resume``)
    completes it."""
    if not isinstance(sweep, dict):
        sweep = os.fspath(sweep)
    out = _sasmc.sweep(sweep, None if db is None else os.fspath(db), threads, progress, lanes, resume)
    return Rows(out["columns"], out["definition"], out["report"], out["db"])


def open_store(db: Union[str, os.PathLike]) -> Store:
    """Open a results store: ``.rows()``, ``.definition``, ``.summary()``. ValueError naming the path
    when it is missing or not a sasmc store."""
    return Store(db)


def replay(log: Union[str, os.PathLike], modes=("controller",), **options: Any) -> Dict[str, Any]:
    """A robot log through the controllers' kernels (``sasmc replay LOG --mode ...``): the same code,
    so the same numbers. ``modes``: any of "controller", "indices", "residual", "resim". Options as
    the command's, without "--" and with "_" for "-": ``model`` ("scara2" or "dfki"), ``params``
    (dfki: upstream's model_parameters.yml), ``scenario``, ``controller``, ``map`` ("sasmc", "dfki"
    or a column-map file), ``skip_bad_rows``, ``torque``, ``velocity``, ``sg_half_width``,
    ``sg_degree``, ``window``, ``horizon``, ``stride``, ``reference``, ``out``, ``residual_out``,
    ``json`` (also write the files the command would).

    Returns ``code`` (0, or 1 when Ω_β invariance fails or a replayed torque is not finite),
    ``text`` (the command's report), ``log``, ``model``, ``map``, ``through`` (the controller and
    where its q_d comes from), ``bag`` (a bag's alignment) and per mode run a dict of its figures at
    full precision (those of ``sasmc replay --json``, with NaN kept; per-joint values and number
    lists as NumPy arrays):

    - ``controller``: rows, time_steps, skipped, max_tau, max_xi, finite, beta_hat_E_final,
      omega_margin (36), has_logged_tau, max_tau_diff, max_tau_diff_at, and ``series`` (time, tau1..,
      xi1.., beta_hat_E1.., z1.. as arrays);
    - ``indices``: t0, t_end, torque, q_d ("log" or "scenario"), L2_e, eM, eF, Lef, Lu, Ldu;
    - ``residual``: rows, fitted, norm_quantiles (p50 ... max), max_at, max_abs, rms, tau_rms,
      beta_E_model, windows (a list of dicts: t0, t1, rows, cond, cond_scaled, rms_fit, rms_model,
      beta_E), whole, and ``series`` (time, q_dot1.., q_ddot1.., f_tilde1..);
    - ``resim``: rows, windows, diverged, first_diverged_at, horizons (a list of dicts: h, windows,
      median, p90, max, first)."""
    import tempfile
    import numpy as np
    modes = [modes] if isinstance(modes, str) else list(modes)
    with tempfile.TemporaryDirectory(prefix="sasmc_replay_") as tmp:
        opts = dict(options)
        opts["modes"] = modes
        if "controller" in modes:
            opts.setdefault("out", os.path.join(tmp, "controller.csv"))
        if "residual" in modes:
            opts.setdefault("residual_out", os.path.join(tmp, "residual.csv"))
        for k in ("params", "scenario", "out", "residual_out", "map", "json"):
            if k in opts and isinstance(opts[k], os.PathLike):
                opts[k] = os.fspath(opts[k])
        code, text, results = _sasmc.replay(os.fspath(log), opts)
        out: Dict[str, Any] = {"code": code, "text": text, **results}
        for mode, key in (("controller", "out"), ("residual", "residual_out")):
            if mode in out and os.path.exists(opts[key]):
                with open(opts[key]) as f:
                    names = f.readline().strip().split(",")
                data = np.loadtxt(opts[key], delimiter=",", skiprows=1, ndmin=2)
                out[mode]["series"] = {n: np.ascontiguousarray(data[:, i]) for i, n in enumerate(names)}
        return out
