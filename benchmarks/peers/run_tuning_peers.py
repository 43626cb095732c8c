#!/usr/bin/env python3
"""Runs, in one go, sloop's scenario-B tuning benchmark, SciPy's Nelder-Mead
over a NumPy loop and Octave's fminsearch over a scripted loop (same loop
arithmetic, bounds, start, normalisation and tolerances), and prints the
ratios of wall time, CPU time and time per evaluation.

usage: run_tuning_peers.py BUILD_DIR   (BUILD_DIR holds benchmarks/sloop_bench_tune)"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def parse(line):
    return {k: v for k, v in (kv.split("=", 1) for kv in line.split())}


def peer(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=HERE, timeout=3600)
    lines = [l for l in out.stdout.splitlines() if l.startswith("peer=")]
    if not lines:
        print(out.stdout, out.stderr)
        raise SystemExit(f"peer {cmd[0]} printed no result")
    return parse(lines[-1])


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "build", "optim")
    bench = os.path.join(build, "benchmarks", "sloop_bench_tune")
    out = subprocess.run([bench, "--benchmark_repetitions=9", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True)
    rows = {b["run_name"]: b for b in json.loads(out.stdout)["benchmarks"] if b.get("aggregate_name") == "median"}

    def ms(name, key):
        b = rows[name]
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        return b[key] * scale

    peers = [peer(["/usr/bin/python3", "tuning_peers.py"]), peer(["octave", "--no-gui", "-q", "tuning_peers.m"])]
    ref = "tune_with/nelder_mead_fminsearch_rules"
    s_wall, s_cpu = ms(ref, "real_time"), ms(ref, "cpu_time")
    s_evals = rows[ref]["evaluations"]
    eval_cpu_ms = ms("objective_double", "cpu_time")
    print("sloop (median of 9):")
    for name in rows:
        if name.startswith("tune_with/"):
            print(f"  {name:45s} wall {ms(name, 'real_time'):9.3f} ms  cpu {ms(name, 'cpu_time'):9.3f} ms  "
                  f"evaluations {rows[name]['evaluations']:.0f}  ise {rows[name]['ise']:.4g}")
    print(f"  objective (double)  cpu {eval_cpu_ms * 1e3:.1f} us per evaluation; "
          f"dual gradient cpu {ms('objective_dual_gradient', 'cpu_time') * 1e3:.1f} us")
    print(f"peers against sloop {ref} (same algorithm and settings):")
    for p in peers:
        wall, cpu, ev = 1e3 * float(p["seconds"]), 1e3 * float(p["cpu_seconds"]), float(p["evaluations"])
        print(f"  {p['peer']:7s} wall {wall:10.1f} ms  cpu {cpu:10.1f} ms  evaluations {ev:.0f}  ise {p['ise']}  "
              f"-> wall ratio {wall / s_wall:8.0f}x  cpu ratio {cpu / s_cpu:8.0f}x  "
              f"per-evaluation cpu ratio {(cpu / ev) / (s_cpu / s_evals):8.0f}x")


if __name__ == "__main__":
    main()
