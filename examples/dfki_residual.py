#!/usr/bin/env python3
"""A real arm's model residual from Python: the DFKI double pendulum's recorded run through the
model (sasmc replay --mode residual), and the histogram of ||f~|| = ||tau - (M qdd + C qd + G + F_f)||,
the quantity the bound h_f of (3) must cover. Headless (Agg); writes
dfki_residual.png.

    PYTHONPATH=build/python python3 examples/dfki_residual.py [OUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sasmc  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
data = os.path.join(root, "..", "shared", "data", "dfki_double_pendulum_sysid")
out = sys.argv[1] if len(sys.argv) > 1 else "dfki_residual.png"

fig, ax = plt.subplots(figsize=(7, 4.2))
for log in ("design_C.0_sysid_trajectory_00.csv", "design_C.0_sysid_trajectory_02.csv"):
    r = sasmc.replay(os.path.join(data, log), modes="residual", model="dfki",
                     params=os.path.join(data, "design_C.0_model_3.0_parameters.yml"), map="dfki")["residual"]
    f = np.hypot(r["series"]["f_tilde1"], r["series"]["f_tilde2"])
    q = r["norm_quantiles"]  # sasmc's own quantiles of ||f~|| (the rows with a centred differentiator window)
    ax.hist(f[np.isfinite(f)], bins=60, histtype="step", lw=1.5, label=f"{log}: p99 {q['p99']:.3f}, max {q['max']:.3f} N*m")
ax.axvline(0.5, color="k", ls="--", lw=1, label="h_f = 0.5 N*m of the DFKI presets")
ax.set_xlabel("||f~|| [N*m]")
ax.set_ylabel("samples")
ax.set_title("DFKI double pendulum (model 3.0): model residual of two recorded runs")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
