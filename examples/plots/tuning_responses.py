#!/usr/bin/env python3
"""Scenario-B responses to the 100 Hz 1.5 um PWM (analogues of the paper's
Fig. 11 and 12) from the CSV written by sloop_paper_tuning.

usage: tuning_responses.py tuning_scenario_b.csv output_dir"""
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


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "tuning_scenario_b.csv"
    out = sys.argv[2] if len(sys.argv) > 2 else "."
    with open(src) as f:
        rows = list(csv.DictReader(f))
    col = lambda k: [float(r[k]) for r in rows]
    t = [1e3 * v for v in col("t")]
    um = lambda k: [1e6 * v for v in col(k)]
    labels = {"nominal": "nominal (2, 8, 5)", "paper": "paper (10.31, 6.0e3, 2.50)",
              "nelder_mead": "sloop nelder_mead", "bfgs": "sloop bfgs"}

    fig, ax = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    ax[0].plot(t, um("r"), "k--", lw=1.2, label="reference")
    for k, style in (("nominal", ":"), ("paper", "-."), ("nelder_mead", "-"), ("bfgs", "-")):
        ax[0].plot(t, um("y_" + k), style, lw=1.0, label=labels[k])
    ax[0].set_ylabel("displacement [um]")
    ax[0].set_title("Scenario B: 100 kHz PID, 0..180 V drive, 100 Hz PWM")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[0].grid(alpha=0.3)
    for k in ("nominal", "paper", "nelder_mead", "bfgs"):
        ax[1].plot(t, col("v_" + k), lw=0.8, label=labels[k])
    ax[1].set_xlabel("time [ms]")
    ax[1].set_ylabel("actuator voltage [V]")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[1].grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out, "tuning_scenario_b.png")
    fig.savefig(path, dpi=120)

    # Zoom on the first rising edge (Fig. 11 analogue: the step response).
    fig, ax = plt.subplots(figsize=(8, 4))
    n = next(i for i, v in enumerate(t) if v > 2.0)
    ax.plot(t[:n], um("r")[:n], "k--", lw=1.2, label="reference")
    for k, style in (("nominal", ":"), ("paper", "-."), ("nelder_mead", "-"), ("bfgs", "-")):
        ax.plot(t[:n], um("y_" + k)[:n], style, lw=1.0, label=labels[k])
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("displacement [um]")
    ax.set_title("Scenario B: first 2 ms of the PWM response")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path2 = os.path.join(out, "tuning_scenario_b_edge.png")
    fig.savefig(path2, dpi=120)
    print("wrote", path, "and", path2)


if __name__ == "__main__":
    main()
