#pragma once
// Stability of a sampled PID loop around a linear plant: the spectral radius
// of the analysis layer's sampled closed loop, with the drive replaced by its
// small-signal gain. A saturating drive can hide an unstable linear loop
// behind a bounded limit cycle (finite ISE), so tune rejects such gains
// with this test.

#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/loop/small_signal.hpp>

namespace sloop {

// The constraint tune uses on sampled loops: spectral radius below 1 - margin.
struct sampled_stability {
    double dt = 1e-5;
    double margin = 1e-9;
    template <class L>
    bool operator()(const L& loop) const {
        return sampled_spectral_radius(small_signal_loop(loop), dt) < 1.0 - margin;
    }
};

}  // namespace sloop
