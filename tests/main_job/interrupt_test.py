#!/usr/bin/env python3
"""The main job interrupted: SIGINT or SIGTERM during a run over an earlier
report must leave that earlier report exactly as it was (the new one is
built in a temporary folder beside --out and only swapped in at the end),
leave no temporary folder behind, and end the process by that signal.

    interrupt_test.py EXE OUT
"""
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time


def digest(folder):
    """Names and contents of every file under folder."""
    h = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                h[os.path.relpath(p, folder)] = hashlib.sha256(fh.read()).hexdigest()
    return h


def siblings(out):
    parent, name = os.path.split(os.path.abspath(out))
    return sorted(e for e in os.listdir(parent) if e.startswith(name) and e != name)


def main():
    exe, out = sys.argv[1], sys.argv[2]
    shutil.rmtree(out, ignore_errors=True)
    first = subprocess.run([exe, "--quick", "--out", out], capture_output=True, text=True)
    if first.returncode != 0:
        sys.exit(f"the first run failed ({first.returncode}): {first.stderr[-500:]}")
    before = digest(out)
    others_before = siblings(out)
    if "report.md" not in before:
        sys.exit("the first run wrote no report.md")
    interrupted = 0
    for sig in (signal.SIGINT, signal.SIGTERM):
        # Send the signal early and, should a fast machine finish first, again
        # earlier: a run that completed proves nothing about interruption.
        for delay in (0.4, 0.15, 0.05):
            p = subprocess.Popen([exe, "--quick", "--out", out], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE, text=True)
            time.sleep(delay)
            p.send_signal(sig)
            try:
                _, err = p.communicate(timeout=120)
            except subprocess.TimeoutExpired:
                p.kill()
                sys.exit(f"{sig.name}: the run did not stop within 120 s")
            if p.returncode == 0:
                before = digest(out)  # it finished and replaced the report: try again sooner
                continue
            if p.returncode != -sig:
                sys.exit(f"{sig.name}: expected death by the signal, got exit status {p.returncode}: {err[-500:]}")
            after = digest(out)
            if after != before:
                changed = sorted(set(after.items()) ^ set(before.items()))
                sys.exit(f"{sig.name}: the earlier report changed: {changed[:5]}")
            left = [s for s in siblings(out) if s not in others_before]
            if left:
                sys.exit(f"{sig.name}: temporary folders left beside --out: {left}")
            interrupted += 1
            print(f"{sig.name} after {delay} s: died by the signal, earlier report intact")
            break
    if interrupted != 2:
        sys.exit(f"only {interrupted} of 2 runs could be interrupted before they finished")
    print("interrupt: ok")


if __name__ == "__main__":
    main()
