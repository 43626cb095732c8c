#!/usr/bin/env python3
"""sloop against Octave (control package) and SciPy on the same work, in one run.

  a) ISE of the paper's loop (benchmarks/cost/bench_ise.cpp): PI at 1 MHz,
     converter, 0..180 V, 100 Hz 1.5 um PWM, 20 000 steps.
  b) Scenario B tuned by Nelder-Mead (benchmarks/tune/): same start, cost,
     scaled space, normalisation and fminsearch rules.
  c) n4sid on the real data sets in data/ (Octave: SLICOT).

sloop times come from the Google Benchmark programs (5 repetitions, median
CPU time); the peers time themselves (median CPU time of several runs). The
answers are checked against each other with the tolerances stated below, and
one markdown table is printed (and written with --markdown FILE).

usage: /usr/bin/python3 benchmarks/peers/run_peers.py BUILD_DIR [--markdown OUT.md]
       [--data DIR] [--parts ise,tune,ident,margins] [--ise-reps N] [--tune-reps N] [--ident-reps N]
BUILD_DIR is a build of the `bench` preset (holds benchmarks/sloop_bench_*).
The Octave side is octave_peers.m next to this file."""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))

# Stated tolerances (see docs/performance.md for why these values).
ISE_REL_TOL = 1e-9      # a) same recursion, same order: only the ZOH matrices' last bits differ
EVAL_REL_TOL = 1e-6     # b) one cost evaluated by all three at the same gains (stable loops)
TUNE_REL_TOL = 0.01     # b) final costs of the three Nelder-Mead runs
FIT_TOL_PP = 0.5        # c) issue 5: sloop's fit within 0.5 percentage point of Octave's, or better

try:
    import numpy as np
    from scipy.optimize import minimize
    from scipy.signal import cont2discrete
    HAVE_SCIPY = True
except ImportError:
    HAVE_SCIPY = False

OCTAVE = shutil.which("octave")
SKIP_OCTAVE = "SKIPPED: octave not installed"
SKIP_SCIPY = "SKIPPED: scipy not installed"


# ---------------------------------------------------------------- sloop side

def gbench(build, name, regex):
    """Median rows of one Google Benchmark program: run_name -> row (times in seconds)."""
    exe = os.path.join(build, "benchmarks", name)
    if not os.path.exists(exe):
        raise SystemExit(f"{exe} not found: cmake --preset bench && cmake --build --preset bench -j1")
    out = subprocess.run([exe, f"--benchmark_filter={regex}", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True)
    rows = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        b["cpu_s"], b["wall_s"] = b["cpu_time"] * scale, b["real_time"] * scale
        rows[b["run_name"]] = b
    return rows


# ---------------------------------------------------------------- Octave side

def octave(*args):
    """key=value dicts of the lines octave_peers.m prints, or None without octave."""
    if not OCTAVE:
        return None
    out = subprocess.run([OCTAVE, "--no-gui", "-q", "octave_peers.m", *map(str, args)], cwd=HERE,
                         capture_output=True, text=True, timeout=7200, env=single_thread_env())
    lines = [l for l in out.stdout.splitlines() if l.startswith("peer=octave")]
    if not lines:
        print(out.stdout, out.stderr, file=sys.stderr)
        raise SystemExit(f"octave_peers.m {args[0]} printed no result")
    return [dict(kv.split("=", 1) for kv in l.split()) for l in lines]


def single_thread_env():
    # sloop runs on one thread; so do the peers' BLAS calls (CPU time stays honest).
    env = dict(os.environ)
    for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[k] = "1"
    return env


# ---------------------------------------------------------------- SciPy side
# The same recursion as sloop's kernel and octave_peers.m, on Python floats
# (a 2x2 NumPy product per step is 17 times slower than scalars here).

def paper_loop(dt, steps, tf):
    a = np.array([[0.0, 1.0], [-1.9512e7, -57018.0]])
    b = np.array([[0.00591], [-333.55]])
    ad, bd, _, _, _ = cont2discrete((a, b, np.array([[1.0, 0.0]]), np.zeros((1, 1))), dt, method="zoh")
    t = 6.173e6
    return dict(dt=dt, steps=steps, tf=tf, amp=1.5e-6, freq=100.0, duty=0.5, T=t, vmin=0.0, vmax=180.0,
                ulo=0.0 / t, uhi=180.0 / t, a=[float(v) for v in ad.ravel()], b=[float(v) for v in bd.ravel()])


def loop_ise(p, kp, ki, kd):
    a11, a12, a21, a22 = p["a"]
    b1, b2 = p["b"]
    dt, tf, amp, freq, duty = p["dt"], p["tf"], p["amp"], p["freq"], p["duty"]
    t_gain, vmin, vmax, ulo, uhi = p["T"], p["vmin"], p["vmax"], p["ulo"], p["uhi"]
    floor, isfinite = math.floor, math.isfinite
    x1 = x2 = integral = filtered = previous = total = 0.0
    for k in range(p["steps"]):
        periods = (k * dt) * freq
        r = amp if periods - floor(periods) < duty else 0.0
        e = r - x1
        if not isfinite(e):
            return math.inf
        d = (tf * filtered + kd * (e - previous)) / (tf + dt)
        u = kp * e + integral + d
        push = ki * e
        if not ((u > uhi and push > 0.0) or (u < ulo and push < 0.0)):
            integral += ki * dt * e
        filtered, previous = d, e
        v = min(max(t_gain * u, vmin), vmax)
        total += e * e
        n1 = a11 * x1 + a12 * x2 + b1 * v
        x2 = a21 * x1 + a22 * x2 + b2 * v
        x1 = n1
    total *= dt
    return total if isfinite(total) else math.inf


def timed(fn, reps):
    """Median CPU and wall seconds of reps calls, and the last result."""
    cpu, wall = [], []
    for _ in range(reps):
        c0, w0 = time.process_time(), time.perf_counter()
        res = fn()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return statistics.median(cpu), statistics.median(wall), res


PAPER_GAINS = (10.3147, 6.0e3, 0.0)
B_UPPER = (20.0, 2e4, 1e-3)
B_START = (2.0, 8.0, 5.0)


def scipy_ise(reps):
    return timed(lambda: loop_ise(paper_loop(1e-6, 20000, 1e-5), *PAPER_GAINS), reps)


def scipy_tune(reps, start):
    p = paper_loop(1e-5, 2000, 5e-5)
    upper = np.array(B_UPPER)
    z0 = np.clip(np.array(start), 0.0, upper) / upper
    out = {}

    def run():
        evaluations = 1
        j0 = loop_ise(p, *(z0 * upper))

        def objective(z):
            nonlocal evaluations
            evaluations += 1
            return loop_ise(p, *(np.clip(z, 0.0, 1.0) * upper)) / j0

        res = minimize(objective, z0, method="Nelder-Mead",
                       options={"xatol": 1e-6, "fatol": 1e-8, "maxfev": 20000, "maxiter": 100000})
        out.update(gains=tuple(np.clip(res.x, 0.0, 1.0) * upper), ise=res.fun * j0, start_ise=j0,
                   evaluations=evaluations)
        return out

    cpu, wall, res = timed(run, reps)
    return cpu, wall, res


def scipy_eval(gains):
    p = paper_loop(1e-5, 2000, 5e-5)
    return [loop_ise(p, *g) for g in gains]


# ---------------------------------------------------------------- formatting

def fmt_time(s):
    if s is None:
        return ""
    for unit, f in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if s >= f:
            v = s / f
            return f"{v:.3g} {unit}" if v < 1000 else f"{v:.0f} {unit}"
    return f"{s:.3g} s"


def fmt_ratio(peer, ref):
    if peer is None or ref is None:
        return ""
    r = peer / ref
    return f"{r:.0f}x" if r >= 100 else f"{r:.3g}x"


def rel(a, b):
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


# ---------------------------------------------------------------- the work

def part_ise(build, reps, sections, verdicts, summary):
    rows = gbench(build, "sloop_bench_ise", ".")
    s = rows["BM_sloop_ise"]
    steps = 20000
    oc = octave("ise", reps)
    sc = scipy_ise(reps) if HAVE_SCIPY else None
    j = s["J"]
    body = [["sloop `ise` (Google Benchmark)", fmt_time(s["cpu_s"]), "1", f"{j:.17g}", ""]]
    agree = []
    for name in ("BM_hand_written_ise", "BM_dynamic_eigen_ise"):
        r = rows[name]
        d = rel(r["J"], j)
        agree.append(d <= ISE_REL_TOL)
        body.append([{"BM_hand_written_ise": "hand-written C++ scalar loop",
                         "BM_dynamic_eigen_ise": "C++ on dynamic-size Eigen"}[name],
                        fmt_time(r["cpu_s"]), fmt_ratio(r["cpu_s"], s["cpu_s"]), f"{r['J']:.17g}", f"{d:.1e}"])
    if oc is None:
        body.append(["Octave (c2d, script loop)", SKIP_OCTAVE, "", "", ""])
    else:
        o = oc[0]
        jo, co = float(o["J"]), float(o["cpu_s"])
        d = rel(jo, j)
        agree.append(d <= ISE_REL_TOL)
        body.append(["Octave (c2d, script loop)", fmt_time(co), fmt_ratio(co, s["cpu_s"]), f"{jo:.17g}", f"{d:.1e}"])
    if sc is None:
        body.append(["SciPy (cont2discrete, Python loop)", SKIP_SCIPY, "", "", ""])
    else:
        cs, _, js = sc
        d = rel(js, j)
        agree.append(d <= ISE_REL_TOL)
        body.append(["SciPy (cont2discrete, Python loop)", fmt_time(cs), fmt_ratio(cs, s["cpu_s"]), f"{js:.17g}",
                        f"{d:.1e}"])
    o_cpu = float(oc[0]["cpu_s"]) if oc else None
    s_cpu = sc[0] if sc else None
    diffs = []
    if oc:
        diffs.append(f"Octave {rel(float(oc[0]['J']), j):.0e}")
    if sc:
        diffs.append(f"SciPy {rel(sc[2], j):.0e}")
    summary.append([f"a) ISE of the paper's loop, {steps} steps", fmt_time(s["cpu_s"]),
                    fmt_time(o_cpu) if oc else SKIP_OCTAVE, fmt_ratio(o_cpu, s["cpu_s"]),
                    fmt_time(s_cpu) if sc else SKIP_SCIPY, fmt_ratio(s_cpu, s["cpu_s"]),
                    f"J = {j:.6e}; rel. diff " + ", ".join(diffs) + f" (tolerance {ISE_REL_TOL:g})"])
    verdicts.append(f"a) ISE: every J within {ISE_REL_TOL:g} (relative) of sloop's: "
                    + ("yes" if all(agree) else "NO"))
    sections.append("a) ISE of the paper's loop (PI at 1 MHz, converter, 0..180 V, 100 Hz PWM, "
                    f"{steps} steps, ZOH inside the timed call), CPU time per call:\n\n"
                    + table(["run", "CPU time", "ratio to sloop", "J [m^2 s]", "rel. diff of J"], body))
    kernel = [["`sloop::ise`", fmt_time(s["time_per_step"]), "1"]]
    for name, label in (("BM_hand_written_ise", "hand-written scalar loop"),
                        ("BM_dynamic_eigen_ise", "dynamic-size Eigen loop")):
        r = rows[name]
        kernel.append([label, fmt_time(r["time_per_step"]), fmt_ratio(r["cpu_s"], s["cpu_s"])])
    orders = [f"{n}: {fmt_time(rows[f'BM_sloop_ise_order/{n}']['time_per_step'])}"
              for n in (2, 4, 8, 16) if f"BM_sloop_ise_order/{n}" in rows]
    sections.append("ISE kernel, time per step (same run):\n\n"
                    + table(["loop", "time per step", "CPU ratio to sloop"], kernel)
                    + "\n\nsloop per step against plant order (`BM_sloop_ise_order/N`): " + ", ".join(orders))


STABLE_START = (1.0, 1e3, 1e-4)


def spectral_radius(g):
    """Small-signal one-sample map of scenario B (drive = its gain T, no rail):
    state (x1, x2, integral, filtered derivative, previous error)."""
    p = paper_loop(1e-5, 2000, 5e-5)
    kp, ki, kd = g
    dt, tf, t_gain = p["dt"], p["tf"], p["T"]
    a11, a12, a21, a22 = p["a"]
    b1, b2 = p["b"]
    m = np.zeros((5, 5))
    for j in range(5):
        s = np.zeros(5)
        s[j] = 1.0
        x1, x2, i, f, prev = s
        e = -x1
        d = (tf * f + kd * (e - prev)) / (tf + dt)
        v = t_gain * (kp * e + i + d)
        m[:, j] = [a11 * x1 + a12 * x2 + b1 * v, a21 * x1 + a22 * x2 + b2 * v, i + ki * dt * e, d, e]
    return max(abs(np.linalg.eigvals(m)))


def sloop_tune_row(rows, name, label):
    r = rows[name]
    return dict(label=label, cpu=r["cpu_s"], ev=r["evaluations"], g=(r["kp"], r["ki"], r["kd"]), ise=r["ise"],
                start=r["start_ise"] if r["start_ise"] >= 0 else math.inf)


def peer_tune_rows(reps, start):
    out = []
    oc = octave("tune", reps, *start)
    if oc is None:
        out.append(dict(label="Octave `fminsearch`", skip=SKIP_OCTAVE))
    else:
        o = oc[0]
        out.append(dict(label="Octave `fminsearch`", cpu=float(o["cpu_s"]), ev=int(o["evaluations"]),
                        g=(float(o["kp"]), float(o["ki"]), float(o["kd"])), ise=float(o["ise"]),
                        start=float(o["start_ise"])))
    label = "SciPy `minimize(method='Nelder-Mead')`"
    if HAVE_SCIPY:
        cs, _, res = scipy_tune(reps, start)
        out.append(dict(label=label, cpu=cs, ev=res["evaluations"], g=res["gains"], ise=res["ise"],
                        start=res["start_ise"]))
    else:
        out.append(dict(label=label, skip=SKIP_SCIPY))
    return out


def part_tune(build, reps, sections, verdicts, summary):
    rows = gbench(build, "sloop_bench_tune",
                  "^(objective_double|tune_with/nelder_mead|tune_with/nelder_mead_fminsearch_rules|"
                  "tune_unconstrained_with/.*|clamped_objective_nelder_mead/.*)$")
    fm = "tune_unconstrained_with/nelder_mead_fminsearch_rules"
    cl = "clamped_objective_nelder_mead/fminsearch_rules"
    same_form = "sloop `nelder_mead` on the peers' objective (no box, gains clamped inside)"
    box_form = "sloop `tune`, fminsearch rules, no stability constraint (simplex projected on the box)"
    starts = [
        (B_START, [sloop_tune_row(rows, cl, same_form),
                   sloop_tune_row(rows, fm, box_form),
                   sloop_tune_row(rows, "tune_with/nelder_mead_fminsearch_rules",
                                  "sloop `tune`, fminsearch rules, stability constraint (own start)"),
                   sloop_tune_row(rows, "tune_with/nelder_mead",
                                  "sloop `tune`, `nelder_mead` defaults, stability constraint (own start)")]),
        (STABLE_START, [sloop_tune_row(rows, cl + "_stable_start", same_form),
                        sloop_tune_row(rows, fm + "_stable_start", box_form)]),
    ]
    for start, runs in starts:
        runs += peer_tune_rows(reps, start)

    # Every optimum evaluated by each peer's recursion: the same cost at the same gains?
    done = [r for _, runs in starts for r in runs if "skip" not in r]
    if OCTAVE:
        for r, d in zip(done, octave("eval", *[f"{v:.17g}" for r in done for v in r["g"]])):
            r["by_octave"] = float(d["ise"])
    if HAVE_SCIPY:
        for r, j in zip(done, scipy_eval([r["g"] for r in done])):
            r["by_scipy"] = j
            r["radius"] = spectral_radius(r["g"])
    worst_stable, worst_cycle = 0.0, 0.0
    for r in done:
        for k in ("by_octave", "by_scipy"):
            if k in r:
                d = rel(r[k], r["ise"])
                if r.get("radius", 0.0) < 1.0:
                    worst_stable = max(worst_stable, d)
                else:
                    worst_cycle = max(worst_cycle, d)
    verdicts.append(f"b) tuning, same cost: at every optimum whose sampled loop is stable, Octave's and SciPy's "
                    f"recursions give the reporter's ISE within {EVAL_REL_TOL:g} (worst {worst_stable:.1e}): "
                    + ("yes" if worst_stable <= EVAL_REL_TOL else "NO")
                    + (f"; at limit-cycling points (spectral radius > 1) they differ by up to {worst_cycle:.1%}"
                       if worst_cycle > 0 else ""))

    header = ["run", "CPU time", "ratio to sloop (first row)", "evaluations", "kp, ki, kd", "start ISE",
              "final ISE", "final ISE by Octave / SciPy recursion", "spectral radius"]
    text = []
    for start, runs in starts:
        ref = runs[0]
        body = []
        for r in runs:
            if "skip" in r:
                body.append([r["label"], r["skip"]] + [""] * (len(header) - 2))
                continue
            by = " / ".join(f"{r[k]:.5g}" if k in r else "" for k in ("by_octave", "by_scipy"))
            body.append([r["label"], fmt_time(r["cpu"]), fmt_ratio(r["cpu"], ref["cpu"]), f"{r['ev']:.0f}",
                         f"{r['g'][0]:.5g}, {r['g'][1]:.5g}, {r['g'][2]:.3g}", f"{r['start']:.5g}",
                         f"{r['ise']:.5g}", by, f"{r['radius']:.3g}" if "radius" in r else ""])
        peers = [r for r in runs if "skip" not in r and r["label"].startswith(("Octave", "SciPy"))]
        same = [rel(r["ise"], ref["ise"]) <= TUNE_REL_TOL for r in peers]
        verdicts.append(f"b) tuning from {start}: peers' final ISE within {TUNE_REL_TOL:.0%} of sloop's "
                        "(same objective and rules): "
                        + ("yes" if same and all(same) else "NO: "
                           + "; ".join(f"{r['label'].split()[0]} {r['ise']:.4g} vs {ref['ise']:.4g}" for r in peers)))
        for r in peers:
            dg = max(abs(a - b) / max(abs(a), abs(b), 1e-300) if a != b else 0.0 for a, b in zip(r["g"], ref["g"]))
            verdicts.append(f"b) tuning from {start}, {r['label'].split()[0]} against sloop: {r['ev']:.0f} vs "
                            f"{ref['ev']:.0f} evaluations, gains differ by {dg:.1e} (largest relative)")
        o = next((r for r in runs if r["label"].startswith("Octave")), None)
        sp = next((r for r in runs if r["label"].startswith("SciPy")), None)
        summary.append([f"b) tune scenario B, Nelder-Mead from {start}", fmt_time(ref["cpu"]),
                        fmt_time(o.get("cpu")) if "cpu" in o else SKIP_OCTAVE,
                        fmt_ratio(o.get("cpu"), ref["cpu"]),
                        fmt_time(sp.get("cpu")) if "cpu" in sp else SKIP_SCIPY,
                        fmt_ratio(sp.get("cpu"), ref["cpu"]),
                        "final ISE sloop " + " / ".join(
                            [f"{ref['ise']:.4g}"] + [f"{r['label'].split()[0]} {r['ise']:.4g}" for r in peers])
                        + f" (evaluations {ref['ev']:.0f}" + "".join(f" / {r['ev']:.0f}" for r in peers) + ")"])
        text.append(f"Start {start}" + (" (kd clamped to 1e-3; this start limit-cycles on the rails)"
                                        if start == B_START else " (stable)") + ":\n\n" + table(header, body))
    sections.append("b) Scenario B tuned by Nelder-Mead: z = gain / upper bound, cost J / J_start, fminsearch's "
                    "initial simplex, TolX 1e-6, TolFun 1e-8; CPU time per whole tuning; sloop's objective costs "
                    f"{fmt_time(rows['objective_double']['cpu_s'])} CPU per evaluation.\n\n" + "\n\n".join(text))


def part_ident(build, data, reps, sections, verdicts, summary):
    rows = gbench(build, "sloop_bench_n4sid", "n4sid_|moesp_")
    oc = octave("ident", data, reps)
    octave_rows = {(d.get("method"), d["data"]): d for d in oc} if oc else {}
    body = []
    for method in ("n4sid", "moesp"):
        for key, label, bench in (("ib01", "SLICOT ib01, order 4, 15 block rows", "run_siso/{}_ib01"),
                                  ("robot_arm", "DaISy robot arm, order 4", "run_siso/{}_robot_arm"),
                                  ("cd_player", "DaISy CD player arm, order 8, 2x2", "run_mimo/{}_cd_player")):
            issue5 = method == "n4sid"  # issue 5's target is about n4sid
            s = rows.get(bench.format(method))
            if s is None:
                body.append([method, label, f"SKIPPED: {bench.format(method)} gave no result (data missing?)"]
                            + [""] * 6)
                continue
            sfit = [s[k] for k in ("fit1", "fit2") if k in s]
            sfit_txt = ", ".join(f"{f:.2f}" for f in sfit)
            o = octave_rows.get((method, key))
            if o is None or "cpu_s" not in o:
                why = SKIP_OCTAVE if not OCTAVE else "SKIPPED: data missing"
                body.append([method, label, fmt_time(s["cpu_s"]), why, "", "n/a", sfit_txt, "", ""])
                if issue5:
                    summary.append([f"c) n4sid, {label}", fmt_time(s["cpu_s"]), why, "", "n/a", "",
                                    f"fit % sloop {sfit_txt}"])
                continue
            ocpu = float(o["cpu_s"])
            ofit = [float(f) for f in o["fit"].split(",")]
            ofit_txt = ", ".join(f"{f:.2f}" for f in ofit)
            speed = s["cpu_s"] <= ocpu
            fit_ok = all(a >= b - FIT_TOL_PP for a, b in zip(sfit, ofit))
            verdict = f"speed {'met' if speed else 'not met'}, fit {'met' if fit_ok else 'not met'}"
            body.append([method, label, fmt_time(s["cpu_s"]), fmt_time(ocpu), fmt_ratio(ocpu, s["cpu_s"]), "n/a",
                         sfit_txt, ofit_txt, verdict if issue5 else ""])
            if issue5:
                summary.append([f"c) n4sid, {label}", fmt_time(s["cpu_s"]), fmt_time(ocpu),
                                fmt_ratio(ocpu, s["cpu_s"]), "n/a", "",
                                f"fit % sloop {sfit_txt}, Octave {ofit_txt}; issue 5: {verdict}"])
                verdicts.append(f"c) {key}: sloop n4sid no slower than Octave's: {'met' if speed else 'NOT met'}; "
                                f"fit within {FIT_TOL_PP} pp of Octave's or better: {'met' if fit_ok else 'NOT met'}")
    sections.append("c) Subspace identification on the real data sets (D estimated; fit = NRMSE % of the output "
                    "simulated from the estimated x0), CPU time per call; issue 5's target (no slower, fit within "
                    f"{FIT_TOL_PP} pp or better) is about n4sid:\n\n"
                    + table(["method", "data", "sloop", "Octave (SLICOT)", "Octave / sloop", "SciPy", "sloop fit %",
                             "Octave fit %", "issue 5 target"], body))


MARGIN_TOL = 1e-8  # issue 11: margins agree with Octave's to 1e-8 relative
MARGIN_GOAL = 100.0  # and are computed 100x faster


def part_margins(build, reps, sections, verdicts, summary):
    rows = gbench(build, "sloop_bench_margins", "margins_")
    oc = octave("margins", reps)
    by_loop = {d["loop"]: d for d in oc} if oc else {}
    body = []
    for key, label in (("paper_pi", "paper loop, PI, continuous"),
                       ("paper_tuned_100khz", "paper loop, tuned scenario B, sampled at 100 kHz"),
                       ("resonant6", "6 states: three resonances in series, PI")):
        s = rows.get(f"BM_margins_{key}")
        o = by_loop.get(key)
        if s is None:
            body.append([label, "SKIPPED: no sloop result", "", "", "", ""])
            continue
        if o is None:
            body.append([label, fmt_time(s["cpu_s"]), SKIP_OCTAVE, "", "", ""])
            continue
        ocpu = float(o["cpu_s"])
        # agreement of each margin Octave reports (inf / NaN: no crossover there)
        worst, notes = 0.0, []
        # the phase margin as Octave reports it: 180 + arg L in (0, 360], the
        # smallest over the gain crossovers (sloop's own is MATLAB's, in (-180, 180])
        for k, sk in (("gm", "gm"), ("pm", "pm_octave"), ("wpc", "wpc"), ("wgc", "wgc_octave")):
            a, b = s[sk], float(o[k])
            if math.isfinite(a) and math.isfinite(b) and not (k == "pm" and b == 180.0):
                worst = max(worst, rel(a, b))
            elif math.isfinite(a) != math.isfinite(b):
                notes.append(f"{k}: sloop {a:.6g}, Octave {b:.6g}")
        agree = worst <= MARGIN_TOL
        ratio = ocpu / s["cpu_s"]
        body.append([label, fmt_time(s["cpu_s"]), fmt_time(ocpu), fmt_ratio(ocpu, s["cpu_s"]),
                     f"{worst:.1e}" + (" (" + "; ".join(notes) + ")" if notes else ""),
                     f"speed {'met' if ratio >= MARGIN_GOAL else 'not met'}, answers {'met' if agree else 'NOT met'}"])
        summary.append([f"d) margins, {label}", fmt_time(s["cpu_s"]), fmt_time(ocpu), fmt_ratio(ocpu, s["cpu_s"]),
                        "n/a", "", f"worst relative difference {worst:.1e}"])
        verdicts.append(f"d) {key}: margins {MARGIN_GOAL:.0f}x faster than Octave's: {'met' if ratio >= MARGIN_GOAL else 'NOT met'} "
                        f"({ratio:.0f}x); agreement to {MARGIN_TOL:g}: {'met' if agree else 'NOT met'}")
    sections.append("d) Stability margins (gain and phase margin, both crossovers), CPU time per call:\n\n"
                    + table(["loop", "sloop", "Octave margin", "Octave / sloop", "worst rel. difference",
                             "issue 11 target"], body))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build", help="build directory of the bench preset (e.g. build/bench)")
    ap.add_argument("--markdown", help="also write the tables to this file")
    ap.add_argument("--data", default=os.path.join(ROOT, "data"))
    ap.add_argument("--parts", default="ise,tune,ident,margins")
    ap.add_argument("--margins-reps", type=int, default=20)
    ap.add_argument("--ise-reps", type=int, default=5)
    ap.add_argument("--tune-reps", type=int, default=3)
    ap.add_argument("--ident-reps", type=int, default=20)
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    parts = a.parts.split(",")
    sections, verdicts, summary = [], [], []
    if "ise" in parts:
        part_ise(build, a.ise_reps, sections, verdicts, summary)
    if "tune" in parts:
        part_tune(build, a.tune_reps, sections, verdicts, summary)
    if "ident" in parts:
        part_ident(build, a.data, a.ident_reps, sections, verdicts, summary)
    if "margins" in parts:
        part_margins(build, a.margins_reps, sections, verdicts, summary)
    peers = []
    if OCTAVE:
        v = subprocess.run([OCTAVE, "--version"], capture_output=True, text=True).stdout.splitlines()[0].split()[-1]
        c = subprocess.run([OCTAVE, "--no-gui", "-q", "--eval", "disp(pkg('list','control'){1}.version)"],
                           capture_output=True, text=True).stdout.strip()
        peers.append(f"Octave {v}, control {c}")
    else:
        peers.append(SKIP_OCTAVE)
    if HAVE_SCIPY:
        import scipy
        peers.append(f"SciPy {scipy.__version__}, NumPy {np.__version__}, Python {sys.version.split()[0]}")
    else:
        peers.append(SKIP_SCIPY)
    head = (f"Peers: {'; '.join(peers)}; single-threaded BLAS. sloop: median of 5 repetitions (Google Benchmark), "
            f"peers: median of {a.ise_reps} (ISE), {a.tune_reps} (tuning), {a.ident_reps} (n4sid) runs; CPU time. "
            "Shared 2-core machine: times are noisy, ratios within one run are the steadier figure.")
    overview = table(["work", "sloop", "Octave", "Octave / sloop", "SciPy", "SciPy / sloop", "answers"], summary)
    text = head + "\n\n" + overview + "\n\n" + "\n\n".join(sections) + "\n\nChecks:\n\n" + "\n".join(f"- {v}" for v in verdicts) + "\n"
    print(text)
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
