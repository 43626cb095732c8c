#!/bin/sh
# Subspace identification, sloop vs Octave's n4sid/moesp (control package,
# SLICOT), on the same real data sets in one run: time per call and fit.
# Usage: benchmarks/peers/ident_peers.sh <build dir with benchmarks on> [data dir]
# e.g.   cmake -S . -B build/ident -DCMAKE_BUILD_TYPE=Release -DSLOOP_BUILD_BENCHMARKS=ON
#        cmake --build build/ident --target sloop_bench_n4sid -j1
#        benchmarks/peers/ident_peers.sh build/ident
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?give the build directory}
data=${2:-$here/../../../shared/data}
bench=$(find "$build" -name sloop_bench_n4sid -type f | head -n 1)
[ -x "$bench" ] || { echo "sloop_bench_n4sid not found under $build (configure with -DSLOOP_BUILD_BENCHMARKS=ON)"; exit 1; }
echo "== sloop (Google Benchmark, median of 5 repetitions) =="
"$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"
if command -v octave >/dev/null 2>&1; then
  echo "== Octave $(octave --version | head -n 1 | awk '{print $NF}') control package =="
  (cd "$here" && octave --no-gui -q ident_peers.m "$data" 20 2>/dev/null) || true
else
  echo "SKIPPED: octave not installed"
fi
