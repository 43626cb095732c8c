#!/usr/bin/env python3
"""The figures of the main job's report (sloop_paper_reproduction), drawn
from the CSV files it writes: the paper's Fig. 6, 7, 8, 11, 12, 13 and 14,
the stability maps and the hysteresis compensation."""
import csv
import pathlib
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError:
    print("matplotlib/numpy missing: figures skipped")
    sys.exit(0)

import pwm_tracking  # noqa: E402  (beside this file)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def save(fig, path):
    fig.savefig(path, dpi=120)
    plt.close(fig)


def measured_vs_model(x, measured_m, model_m, xlabel, model_label, title, legend_at, path, size=(8, 4)):
    """Measured and model displacement (m, drawn in um) against x: Fig. 7 and 8."""
    fig, ax = plt.subplots(figsize=size, constrained_layout=True)
    ax.plot(x, 1e6 * measured_m, color="tab:blue", lw=1.0, label="measured")
    ax.plot(x, 1e6 * model_m, color="tab:red", lw=1.0, ls="--", label=model_label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("displacement [µm]")
    ax.set_title(title)
    if legend_at == "below":  # under the axes, where no data can be
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2, fontsize=9, frameon=False)
    else:
        ax.legend(loc=legend_at, fontsize=9)
    ax.grid(alpha=0.3)
    save(fig, path)


def experiment(folder):
    d = read(folder / "experiment.csv")
    t = 1e3 * d["t_s"]
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    ax.plot(t, d["voltage_V"], color="tab:gray", lw=1.0, label="input voltage")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("voltage [V]")
    ax2 = ax.twinx()
    ax2.plot(t, 1e6 * d["measured_m"], color="tab:blue", lw=1.0, label="measured displacement")
    ax2.set_ylabel("displacement [µm]")
    ax.set_title("Fig. 6: response to a 90 V, 100 Hz triangle (simulated actuator with hysteresis)")
    lines = ax.get_lines() + ax2.get_lines()
    ax.legend(lines, [l.get_label() for l in lines], loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=9, frameon=False)
    ax.grid(alpha=0.3)
    save(fig, folder / "fig06_experiment.png")

    n = len(t) // 3  # Fig. 8 skips the first period's start-up
    measured_vs_model(t, d["measured_m"], d["model_m"], "time [ms]", "identified linear model",
                      "Fig. 7: measured and model displacement", "below", folder / "fig07_model_vs_measured.png")
    measured_vs_model(d["voltage_V"][n:], d["measured_m"][n:], d["model_m"][n:], "input voltage [V]", "linear model",
                      "Fig. 8: displacement against voltage", "upper left", folder / "fig08_hysteresis.png",
                      size=(6, 5))


def stability_maps(folder):
    names = [("stability_continuous.csv", "continuous, ideal derivative"),
             ("stability_100khz.csv", "sampled at 100 kHz, tf = 10 µs"),
             ("stability_1mhz.csv", "sampled at 1 MHz, tf = 10 µs")]
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.2), constrained_layout=True, sharey=True)
    for ax, (name, title) in zip(axes, names):
        d = read(folder / name)
        kp, kd = np.unique(d["kp"]), np.unique(d["kd"])
        grid = d["stable"].reshape(len(kd), len(kp))
        ax.pcolormesh(kp, kd, grid, shading="nearest", cmap="RdYlGn", vmin=0, vmax=1)
        ax.set_yscale("log")
        ax.set_xlabel("kp")
        ax.set_title(title, fontsize=10)
        ax.plot([2, 10.3147], [5, 2.4951], "k*", ms=9, label="Table 2 gains")
    axes[0].set_ylabel("kd [s]")
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Stable (green) and unstable (red) gains at ki = 6000 1/s")
    save(fig, folder / "stability_maps.png")


def step_responses(folder):
    d = read(folder / "step_responses.csv")
    t = d["t_s"]
    curves = [("nominal_m", "nominal gains, continuous", "-"),
              ("paper_m", "paper-optimized gains, continuous", "-"),
              ("sloop_a_m", "sloop scenario A gains, continuous", "--"),
              ("sloop_b_m", "sloop scenario B gains, sampled, 0..180 V", "-")]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    ax.axhline(1.5, color="black", lw=0.8, label="reference 1.5 µm")
    for key, label, ls in curves:
        ax.plot(1e3 * t, 1e6 * d[key], lw=1.0, ls=ls, label=label)
    # The error over a longer horizon, in the same units as the left panel:
    # the continuous loops to 20 s (the nominal gains' slowest pole is near
    # -0.3 rad/s), the sampled loop over 200 ms.
    lc = read(folder / "step_errors_continuous.csv")
    ls_ = read(folder / "step_errors_sampled.csv")
    for key, label, ls in curves:
        src = ls_ if key == "sloop_b_m" else lc
        err = np.abs(1.5e-6 - src[key])
        ax2.loglog(1e3 * src["t_s"], np.maximum(1e6 * err, 1e-12), lw=1.0, ls=ls, label=label)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("displacement [µm]")
    ax.set_title("Fig. 11: step responses")
    ax.grid(alpha=0.3)
    ax2.set_xlabel("time [ms]")
    ax2.set_ylabel("|X* - X| [µm]")
    ax2.set_title("the error on log axes, to 20 s")
    ax2.grid(alpha=0.3, which="both")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=9, frameon=False, bbox_to_anchor=(0.5, -0.12))
    fig.savefig(folder / "fig11_step_responses.png", dpi=120, bbox_inches="tight")
    plt.close(fig)


def compensation(folder):
    d = read(folder / "compensation.csv")
    t = 1e3 * d["t_s"]
    fig, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
    ax.plot(t, 1e6 * d["reference_m"], color="black", lw=0.9, label="reference")
    ax.plot(t, 1e6 * d["pid_m"], lw=1.0, label="PID, actuator with hysteresis")
    ax.plot(t, 1e6 * d["pid_ff_m"], lw=1.0, ls="--", label="PID + inverse PI feed-forward")
    ax.plot(t, 1e6 * d["linear_m"], lw=0.8, ls=":", label="PID, actuator without hysteresis")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("displacement [µm]")
    ax.set_title("Hysteresis compensation on the paper's loop")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=9, frameon=False)
    ax.grid(alpha=0.3)
    save(fig, folder / "fig_compensation.png")


def crossings(x, y, level):
    """x where y crosses level, by linear interpolation between samples."""
    out = []
    for i in range(1, len(y)):
        a, b = y[i - 1] - level, y[i] - level
        if a == 0.0 or a * b < 0.0:
            out.append(x[i - 1] + (x[i] - x[i - 1]) * (a / (a - b) if a != b else 0.0))
    return out


FREQUENCY_LOOPS = [("continuous", "continuous", "-"), ("100khz", "sampled, 100 kHz", "--"), ("1mhz", "sampled, 1 MHz", ":")]


def bode_nyquist(folder):
    """Bode and Nyquist plots of the tuned scenario-B loop, margins marked."""
    if not (folder / "bode_continuous.csv").exists():
        return
    fig, (am, ap) = plt.subplots(2, 1, figsize=(8, 6.4), sharex=True, constrained_layout=True)
    for tag, label, ls in FREQUENCY_LOOPS:
        d = read(folder / f"bode_{tag}.csv")
        w, mag, ph = d["w_rad_s"], d["magnitude_db"], d["phase_deg"]
        line, = am.semilogx(w, mag, ls=ls, lw=1.1, label=label)
        ap.semilogx(w, ph, ls=ls, lw=1.1, color=line.get_color())
        # phase margin at each gain crossover, gain margin at each -180 deg crossing
        for wc in crossings(w, mag, 0.0):
            pc = np.interp(wc, w, ph)
            ap.plot([wc, wc], [-180.0, pc], color=line.get_color(), lw=2.0)
        for k in range(-3, 2):
            for wp in crossings(w, ph, -180.0 + 360.0 * k):
                mp = np.interp(wp, w, mag)
                am.plot([wp, wp], [mp, 0.0], color=line.get_color(), lw=2.0)
    am.axhline(0.0, color="black", lw=0.7)
    ap.axhline(-180.0, color="black", lw=0.7)
    am.set_ylabel("|L| [dB]")
    ap.set_ylabel("arg L [deg]")
    ap.set_xlabel("frequency [rad/s]")
    am.set_title("Bode plot of the tuned loop L = C T P (bars: gain and phase margins)")
    am.legend(fontsize=9)
    am.grid(alpha=0.3, which="both")
    ap.grid(alpha=0.3, which="both")
    save(fig, folder / "fig_bode.png")

    fig, ax = plt.subplots(figsize=(6.4, 6.0), constrained_layout=True)
    for tag, label, ls in FREQUENCY_LOOPS:
        d = read(folder / f"nyquist_{tag}.csv")
        line, = ax.plot(d["re"], d["im"], ls=ls, lw=1.1, label=label)
        ax.plot(d["re"], -d["im"], ls=ls, lw=0.6, color=line.get_color(), alpha=0.5)
    ax.plot([-1.0], [0.0], "k+", ms=12, label="-1")
    circle = np.linspace(0.0, 2.0 * np.pi, 200)
    ax.plot(np.cos(circle), np.sin(circle), color="gray", lw=0.6, ls=":", label="|L| = 1")
    ax.set_xlim(-3.0, 3.0)
    ax.set_ylim(-3.0, 3.0)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.set_title("Nyquist plot of the tuned loop, near -1")
    ax.legend(fontsize=9, loc="upper left")
    ax.grid(alpha=0.3)
    save(fig, folder / "fig_nyquist.png")


def ms_tradeoff(folder):
    """Scenario B's ISE against its Ms, one point per limit on Ms."""
    if not (folder / "ms_tradeoff.csv").exists():
        return
    d = read(folder / "ms_tradeoff.csv")
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    ax.plot(d["ms"], d["ise_m2s"], "o-", color="tab:blue")
    for limit, ms, j in zip(d["ms_limit"], d["ms"], d["ise_m2s"]):
        ax.annotate("no limit" if limit == 0 else f"Ms <= {limit:g}", (ms, j), textcoords="offset points",
                    xytext=(6, 4), fontsize=8)
    ax.set_xlabel("Ms = max |S| of the tuned loop (sampled)")
    ax.set_ylabel("ISE of the 100 Hz PWM [m² s]")
    ax.set_yscale("log")
    ax.set_title("Scenario B: what robustness costs in ISE")
    ax.grid(alpha=0.3, which="both")
    save(fig, folder / "fig_ms_tradeoff.png")


def main(folder):
    folder = pathlib.Path(folder)
    experiment(folder)
    stability_maps(folder)
    step_responses(folder)
    pwm_tracking.main(folder, label="controlled (scenario B gains)")
    compensation(folder)
    bode_nyquist(folder)
    ms_tradeoff(folder)
    print(f"figures written to {folder}")


if __name__ == "__main__":
    # The main job runs this with an argument vector (no shell): the folder
    # arrives as one argument whatever characters its name holds.
    if len(sys.argv) > 2:
        print("usage: paper_report.py [report-folder]", file=sys.stderr)
        sys.exit(2)
    target = sys.argv[1] if len(sys.argv) > 1 else "report"
    if not pathlib.Path(target).is_dir():
        print(f"paper_report.py: {target!r} is not a folder", file=sys.stderr)
        sys.exit(2)
    main(target)
