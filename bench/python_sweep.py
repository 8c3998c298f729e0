#!/usr/bin/env python3
"""The Python module's sweep timing: a 200-sample sweep from Python against `sasmc sweep`
(a process, store included), and a sweep on 1 and 2 worker threads. Python timing, not Google
Benchmark: the call under test is a Python call. Best of REPS; state the machine load with it.

    PYTHONPATH=build/python python3 bench/python_sweep.py [REPS]
"""
import os
import subprocess
import sys
import tempfile
import time

import sasmc

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
cli = os.path.join(root, "build", "analysis", "sasmc")
reps = int(sys.argv[1]) if len(sys.argv) > 1 else 5
s200 = os.path.join(root, "tests", "sweeps", "python_200.toml")
# The nightly sweep (scenarios/nightly.toml: flexible mode, noise, six controllers) cut to 1000 samples.
import tomllib  # noqa: E402
with open(os.path.join(root, "scenarios", "nightly.toml"), "rb") as f:
    big = tomllib.load(f)
big["sweep"]["samples"] = 1000
big["sweep"]["base"] = os.path.join(root, "scenarios", big["sweep"]["base"])


def best(f):
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        t.append(time.perf_counter() - t0)
    return min(t)


with tempfile.TemporaryDirectory() as d:
    n = [0]

    def cli_run():
        n[0] += 1
        subprocess.run([cli, "sweep", s200, "--db", os.path.join(d, f"c{n[0]}.db"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)

    def py_run():
        n[0] += 1
        sasmc.sweep(s200, db=os.path.join(d, f"p{n[0]}.db"))

    print(f"load {os.getloadavg()[0]:.2f}; {sasmc.math_path}")
    print(f"200-sample sweep (2 controllers, store written): CLI {best(cli_run) * 1e3:.1f} ms, Python {best(py_run) * 1e3:.1f} ms")
    t1 = best(lambda: sasmc.sweep(big, threads=1))
    t2 = best(lambda: sasmc.sweep(big, threads=2))
    print(f"nightly.toml at 1000 samples from Python: 1 thread {t1:.3f} s, 2 threads {t2:.3f} s, speed-up {t1 / t2:.2f}x")
    print(f"load {os.getloadavg()[0]:.2f} at the end")
