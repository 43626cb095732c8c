#!/usr/bin/env python3
"""Figures 7 and 8 of the paper redone from sloop_paper_identification's CSV:
measured and model displacement over time, and voltage vs displacement.
Usage: python3 identification_paper.py identification_paper.csv [out_dir]"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is missing: no plot drawn")
    sys.exit(0)

path = sys.argv[1] if len(sys.argv) > 1 else "identification_paper.csv"
out = sys.argv[2] if len(sys.argv) > 2 else "."
os.makedirs(out, exist_ok=True)
with open(path) as f:
    rows = list(csv.DictReader(f))
col = lambda k, s=1.0: [float(r[k]) * s for r in rows]
t = col("t_s", 1e3)
v = col("voltage_V")
meas = col("measured_m", 1e6)
n4 = col("n4sid_m", 1e6)
ref = col("refined_m", 1e6)

fig, ax = plt.subplots(figsize=(7.5, 4.2))
ax.plot(t, meas, color="0.6", lw=0.6, label="measured (simulated plant + hysteresis + noise)")
ax.plot(t, n4, "C0--", lw=1.2, label="N4SID order 2 (automatic weighting: MOESP)")
ax.plot(t, ref, "C3", lw=1.0, label="MOESP + simulation-error refinement")
ax.set_xlabel("time [ms]")
ax.set_ylabel("displacement X [µm]")
ax.set_title("90 V, 100 Hz triangle: measured and model output (paper Fig. 7)")
ax.grid(alpha=0.3)
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "identification_fig7_time.png"), dpi=130)

fig, ax = plt.subplots(figsize=(5.8, 4.6))
ax.plot(v, meas, color="0.6", lw=0.6, label="measured")
ax.plot(v, ref, "C3", lw=1.0, label="refined linear model")
ax.set_xlabel("input voltage [V]")
ax.set_ylabel("displacement X [µm]")
ax.set_title("Voltage vs displacement (paper Fig. 8)")
ax.grid(alpha=0.3)
ax.legend(loc="upper left", fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "identification_fig8_hysteresis.png"), dpi=130)
print("wrote", os.path.join(out, "identification_fig7_time.png"), "and identification_fig8_hysteresis.png")
