#!/usr/bin/env python3
"""Fails when a header of include/sloop/ includes one of a higher layer.

The order is the table between `<!-- layers: begin -->` and
`<!-- layers: end -->` in docs/layers.md. Usage:
  check_layers.py [ROOT]              check ROOT/include/sloop (default: this repository)
  check_layers.py --self-test [ROOT]  show that the check fails: copy the tree,
                                      add an include of hysteresis/ to core/, check the copy
"""
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

args = sys.argv[1:]
self_test = bool(args) and args[0] == "--self-test"
if self_test:
    args = args[1:]
root = pathlib.Path(args[0] if args else pathlib.Path(__file__).resolve().parents[2])

if self_test:
    with tempfile.TemporaryDirectory() as tmp:
        copy = pathlib.Path(tmp)
        shutil.copytree(root / "include", copy / "include")
        shutil.copytree(root / "docs", copy / "docs", ignore=shutil.ignore_patterns("figures", "paper"))
        victim = copy / "include" / "sloop" / "core" / "types.hpp"
        victim.write_text(victim.read_text() + "\n#include <sloop/hysteresis/operator.hpp>\n")
        run = subprocess.run([sys.executable, __file__, str(copy)], capture_output=True, text=True)
        said = "core/types.hpp" in run.stdout and "includes hysteresis" in run.stdout
        print(run.stdout, end="")
        if run.returncode == 1 and said:
            print("layers self-test: an include of hysteresis/ from core/ is caught")
            sys.exit(0)
        print("layers self-test: the injected include was NOT caught")
        sys.exit(1)
doc = (root / "docs" / "layers.md").read_text()
table = re.search(r"<!-- layers: begin -->(.*?)<!-- layers: end -->", doc, re.S)
if not table:
    sys.exit("check_layers: docs/layers.md has no layers table")
order = {}
for line in table.group(1).splitlines():
    m = re.match(r"\|\s*(\d+)\s*\|\s*`([a-z_]+)`\s*\|", line)
    if m:
        order[m.group(2)] = int(m.group(1))
if len(order) < 2:
    sys.exit("check_layers: the layers table lists fewer than two folders")

include = root / "include" / "sloop"
problems, checked = [], 0
for header in sorted(include.rglob("*.hpp")):
    rel = header.relative_to(include)
    if len(rel.parts) == 1:  # sloop.hpp, the umbrella, may include everything
        continue
    layer = rel.parts[0]
    text = header.read_text()
    if layer not in order:
        problems.append(f"{rel}: folder '{layer}' is not in the table of docs/layers.md")
        continue
    if "// sloop: forwarding header" in text:
        continue
    for n, line in enumerate(text.splitlines(), 1):
        m = re.match(r"\s*#\s*include\s*<sloop/([a-z_]+)/", line)
        if not m:
            continue
        checked += 1
        target = m.group(1)
        if target not in order:
            problems.append(f"{rel}:{n}: includes folder '{target}', which is not in docs/layers.md")
        elif order[target] > order[layer]:
            problems.append(f"{rel}:{n}: {layer} (layer {order[layer]}) includes {target} "
                            f"(layer {order[target]}): {line.strip()}")
for p in problems:
    print("layers:", p)
print(f"layers: {checked} includes checked, {len(problems)} against the order")
sys.exit(1 if problems else 0)
