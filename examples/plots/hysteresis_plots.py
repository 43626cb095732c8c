#!/usr/bin/env python3
"""Figures of docs/hysteresis.md from the CSV files the examples write.

    sloop_piezo_hysteresis --csv piezo.csv
    sloop_boucwen_benchmark --csv boucwen.csv
    sloop_hysteresis_compensation --csv comp      (comp_triangle.csv, comp_pwm.csv, comp_pwm_biased.csv)
    /usr/bin/python3 examples/plots/hysteresis_plots.py DIR_WITH_CSVS docs/figures
"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is missing: no figures drawn")
    sys.exit(0)


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def piezo(src, out):
    d = load(os.path.join(src, "piezo.csv"))
    idx = [i for i, f in enumerate(d["validation"]) if f == 1.0]
    # The last two validation cycles (200 Hz sampling, 1 Hz sine).
    idx = idx[-400:]
    v = [d["voltage_V"][i] for i in idx]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    ax = axes[0]
    ax.plot(v, [d["measured"][i] for i in idx], "k", lw=2.5, label="measured")
    ax.plot(v, [d["affine"][i] for i in idx], "--", label="affine")
    ax.plot(v, [d["prandtl_ishlinskii"][i] for i in idx], label="Prandtl-Ishlinskii (10 plays)")
    ax.plot(v, [d["maxwell_slip"][i] for i in idx], label="Maxwell slip (10 elements)")
    ax.plot(v, [d["bouc_wen"][i] for i in idx], ":", lw=2, label="Bouc-Wen (grey box)")
    ax.set_xlabel("drive voltage (V, before the amplifier)")
    ax.set_ylabel("sensor output minus mean (sensor units)")
    ax.set_title("P-885.91 validation half: voltage vs displacement")
    ax.legend(fontsize=8)
    ax = axes[1]
    t = [d["t_s"][i] for i in idx]
    for key, lab in [("affine", "affine"), ("prandtl_ishlinskii", "Prandtl-Ishlinskii"),
                     ("maxwell_slip", "Maxwell slip"), ("bouc_wen", "Bouc-Wen")]:
        ax.plot(t, [d[key][i] - d["measured"][i] for i in idx], label=lab)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("model minus measured (sensor units)")
    ax.set_title("validation error")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hysteresis_piezo_loops.png"), dpi=110)


def boucwen(src, out):
    d = load(os.path.join(src, "boucwen.csv"))
    t = d["t_s"]
    n = 1500
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    axes[0].plot(t[:n], [1e3 * x for x in d["y_measured_m"][:n]], "k", lw=2, label="benchmark test output")
    axes[0].plot(t[:n], [1e3 * x for x in d["y_fitted_m"][:n]], "--", label="fitted model")
    axes[0].set_ylabel("displacement (mm)")
    axes[0].legend(fontsize=8)
    axes[1].plot(t[:n], [1e6 * (a - b) for a, b in zip(d["y_zoh_m"][:n], d["y_measured_m"][:n])],
                 label="true parameters, zero-order hold of the input")
    axes[1].set_ylabel("simulation error (um)")
    axes[1].legend(fontsize=8)
    for key, lab in [("y_true_params_m", "true parameters, band-limited input"),
                     ("y_fitted_m", "fitted from training data, band-limited input")]:
        axes[2].plot(t[:n], [1e9 * (a - b) for a, b in zip(d[key][:n], d["y_measured_m"][:n])], label=lab)
    axes[2].set_xlabel("time (s)")
    axes[2].set_ylabel("simulation error (nm)")
    axes[2].legend(fontsize=8)
    fig.suptitle("Bouc-Wen benchmark, test multisine (first 2 s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hysteresis_boucwen.png"), dpi=110)


def compensation(src, out):
    cases = [("comp_triangle.csv", "triangle 100 Hz, 3-15 um"), ("comp_pwm_biased.csv", "PWM 100 Hz, 3-4.5 um"),
             ("comp_pwm.csv", "PWM 100 Hz, 0-1.5 um (paper)")]
    fig, axes = plt.subplots(2, 3, figsize=(14, 6.5))
    for c, (name, title) in enumerate(cases):
        d = load(os.path.join(src, name))
        t = [1e3 * x for x in d["t_s"]]
        ax = axes[0][c]
        ax.plot(t, [1e6 * x for x in d["reference_m"]], "k", lw=2, label="reference")
        ax.plot(t, [1e6 * x for x in d["y_pid_m"]], label="PID")
        ax.plot(t, [1e6 * x for x in d["y_pid_ff_m"]], label="PID + inverse PI")
        ax.plot(t, [1e6 * x for x in d["y_linear_m"]], ":", label="PID, no hysteresis")
        ax.set_title(title)
        ax.set_ylabel("displacement (um)")
        ax.legend(fontsize=7)
        ax = axes[1][c]
        for key, lab in [("y_pid_m", "PID"), ("y_pid_ff_m", "PID + inverse PI"), ("y_linear_m", "PID, no hysteresis")]:
            ax.plot(t, [1e6 * (a - b) for a, b in zip(d[key], d["reference_m"])], label=lab)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("tracking error (um)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hysteresis_compensation.png"), dpi=110)


if __name__ == "__main__":
    src = sys.argv[1] if len(sys.argv) > 1 else "."
    out = sys.argv[2] if len(sys.argv) > 2 else "."
    for f in (piezo, boucwen, compensation):
        try:
            f(src, out)
        except FileNotFoundError as e:
            print(f"skipped {f.__name__}: {e}")
