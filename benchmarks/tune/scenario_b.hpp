#pragma once
// Scenario B (docs/tuning.md), shared by the tuning benchmarks: the paper's
// plant sampled at 100 kHz, 0..180 V drive, filtered-derivative PID with
// clamping anti-windup, 100 Hz 1.5 um PWM over 20 ms. The peers in
// benchmarks/peers/ (run_peers.py, octave_peers.m) use exactly these numbers,
// which live in benchmarks/support/paper_fixture.hpp (sloop_bench::scenario_b_*).

#include "../support/paper_fixture.hpp"
