#!/usr/bin/env python3
"""Figures 12 to 14 of the paper from sloop_pwm_tracking's CSV traces:
reference, controlled and uncontrolled displacement, and the tracking error."""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(folder, label="controlled (PI, 1 MHz)"):
    folder = pathlib.Path(folder)
    for name, title, fig in (("pwm", "100 Hz, 1.5 µm PWM", "fig12"),
                             ("duty_pwm", "duty-cycle PWM", "fig13")):
        if not (folder / f"{name}_controlled.csv").exists():
            continue
        c = read(folder / f"{name}_controlled.csv")
        u = read(folder / f"{name}_uncontrolled.csv")
        t_ms = [1e3 * t for t in c["t"]]
        fig_, ax = plt.subplots(figsize=(8, 4.2), constrained_layout=True)
        ax.plot(t_ms, [1e6 * v for v in c["r"]], color="black", lw=1.0, label="reference X*")
        ax.plot(t_ms, [1e6 * v for v in u["y"]], color="tab:orange", lw=1.0, label="uncontrolled (open loop)")
        ax.plot(t_ms, [1e6 * v for v in c["y"]], color="tab:blue", lw=1.2, ls="--", label=label)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("displacement [µm]")
        ax.set_title(f"Closed-loop response to the {title}")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, fontsize=9, frameon=False)
        fig_.savefig(folder / f"{fig}_{name}_tracking.png", dpi=120)
        plt.close(fig_)
        if name == "pwm" and (folder / "pwm_controlled.csv").exists():
            fig_, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
            ax.plot(t_ms, [1e9 * e for e in c["e"]], color="tab:red", lw=1.0, label="X* - X, controlled")
            ax.set_xlabel("time [ms]")
            ax.set_ylabel("error [nm]")
            ax.set_title("Difference between reference and controlled displacement")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper right", fontsize=9)
            fig_.savefig(folder / "fig14_pwm_error.png", dpi=120)
            plt.close(fig_)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "pwm_tracking_out")
