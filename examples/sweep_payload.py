#!/usr/bin/env python3
"""A payload sweep from Python, plotted: L[e_f] of both joints against the true payload, per
controller of section 6-4. Runs headless (Agg) and writes sweep_payload.png.

    PYTHONPATH=build/python python3 examples/sweep_payload.py [OUT.png] [SAMPLES]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sasmc  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
out = sys.argv[1] if len(sys.argv) > 1 else "sweep_payload.png"
samples = int(sys.argv[2]) if len(sys.argv) > 2 else 300

rows = sasmc.sweep({
    "sweep": {"name": "example-payload", "base": os.path.join(root, "scenarios", "paper-sim.toml"),
              "samples": samples, "design": "lhs", "seed": 1},
    "parameter": [{"name": "payload", "distribution": "uniform", "low": 0.0, "high": 6.0}],
}, threads=0, progress=lambda done, total: print(f"\r{done}/{total} samples", end="", file=sys.stderr))
print(file=sys.stderr)

fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
for c in rows.definition["controllers"]:
    r = rows.where(c)
    ok = np.array(r["status"]) == "ok"
    order = np.argsort(r["payload"][ok])
    for j, ax in enumerate(axes):
        ax.plot(r["payload"][ok][order], r[f"Lef[{j + 1}]"][ok][order], ".", ms=3, label=c)
for j, ax in enumerate(axes):
    ax.set_yscale("log")
    ax.set_xlabel("true payload m_p [kg]")
    ax.set_ylabel(f"L[e{j + 1}f] [rad]")
    ax.set_title(f"joint {j + 1}: mean |e| over the last 3 s")
    ax.grid(True, which="both", alpha=0.3)
axes[1].legend(fontsize=7, ncol=2)
fig.suptitle(f"sasmc {sasmc.__version__}: {samples} payloads, the 7 cases of 6-4 ({rows.report['peak_workers']} worker threads)")
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
