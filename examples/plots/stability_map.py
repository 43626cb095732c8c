#!/usr/bin/python3
"""Draws the kp-kd stability maps written by sloop_paper_stability.

usage: stability_map.py <folder with stability_*.csv> <output png>
"""
import csv
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    print("matplotlib/numpy missing: plot skipped")
    sys.exit(0)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    kp = np.array([float(r["kp"]) for r in rows])
    kd = np.array([float(r["kd"]) for r in rows])
    st = np.array([float(r["stable"]) for r in rows])
    ukp, ukd = np.unique(kp), np.unique(kd)
    grid = st.reshape(len(ukd), len(ukp))
    return ukp, ukd, grid


def main():
    folder, out = sys.argv[1], sys.argv[2]
    panels = [("stability_continuous.csv", "continuous, ideal derivative"),
              ("stability_100khz.csv", "sampled 100 kHz, tf = 10 us"),
              ("stability_1mhz.csv", "sampled 1 MHz, tf = 10 us")]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.6), sharey=True)
    for ax, (name, title) in zip(axes, panels):
        kp, kd, g = load(f"{folder}/{name}")
        ax.pcolormesh(kp, kd, g, shading="nearest", cmap="RdYlGn", vmin=0, vmax=1)
        ax.plot([10.3147], [2.4951], "k*", ms=12, label="paper optimized (10.3147, 2.4951)")
        ax.set_title(title)
        ax.set_xlabel("kp [-]")
    axes[0].set_ylabel("kd [s]")
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Stability of the paper's loop over kp and kd (ki = 6.0e3 1/s); green = stable, red = unstable")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
