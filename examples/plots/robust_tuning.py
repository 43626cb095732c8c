"""Cost distributions of the nominal and the two robust tunings (examples/robust_tuning.cpp).

Reads <folder>/robust_costs.csv and writes <folder>/robust_tuning.png: the
three ISE histograms on a log axis, and each plant's ISE against its
resonance change.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(folder):
    rows = list(csv.DictReader(open(f"{folder}/robust_costs.csv")))
    nominal = [float(r["ise_nominal_tuning"]) for r in rows]
    mean = [float(r["ise_mean_tuning"]) for r in rows]
    worst = [float(r["ise_worst_tuning"]) for r in rows]
    dw = [100.0 * float(r["resonance_change"]) for r in rows]
    finite = [x for x in nominal + mean + worst if math.isfinite(x) and x > 0]
    lo, hi = math.log10(min(finite)), math.log10(max(finite))
    bins = [10 ** (lo + (hi - lo) * k / 40) for k in range(41)]

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    series = [(nominal, "tuned on the nominal plant"), (mean, "tuned on the mean of 32"), (worst, "tuned on the worst of 32")]
    for values, label in series:
        a.hist([x for x in values if math.isfinite(x)], bins=bins, alpha=0.5, label=label)
    a.set_xscale("log")
    a.set_xlabel("ISE (m$^2$ s)")
    a.set_ylabel("plants")
    a.set_title(f"ISE over {len(rows)} plants, resonance and gain $\\pm$20 %")
    a.legend()
    for values, label in series:
        b.scatter(dw, values, s=5, label=label)
    b.set_yscale("log")
    b.set_xlabel("resonance frequency change (%)")
    b.set_ylabel("ISE (m$^2$ s)")
    b.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/robust_tuning.png", dpi=110)
    print(f"wrote {folder}/robust_tuning.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "robust_tuning")
