#pragma once
// A loop's small-signal linear model: its drive replaced by the drive's gain
// in the middle of its linear range. What the analysis of a loop with a
// saturating drive takes (sampled stability in tune/, the frequency
// response and margins in frequency/).

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <cmath>

namespace sloop {

// Small-signal gain of a single-channel static drive, taken in the middle of
// the range where it acts linearly (a saturation's rail would read 0).
template <class D>
double drive_gain(const D& drive) {
    const auto lim = drive.input_limits();
    const double lo = value_of(lim.lower(0)), hi = value_of(lim.upper(0));
    double mid = 0.0, h = 1e-6;
    if (std::isfinite(lo) && std::isfinite(hi)) {
        mid = 0.5 * (lo + hi);
        h = 1e-6 * (hi - lo);
    }
    using S = scalar_t<D>;
    const auto a = drive(vector<S, 1>::Constant(S(mid + h)));
    const auto b = drive(vector<S, 1>::Constant(S(mid - h)));
    return (value_of(a(0)) - value_of(b(0))) / (2.0 * h);
}

// The loop with its drive replaced by the drive's small-signal gain: what
// the analysis layer's sampled-data tests take.
template <class L>
[[nodiscard]] auto small_signal_loop(const L& loop) {
    return closed_loop(loop.reference, loop.controller, gain<double>{drive_gain(loop.drive)}, loop.plant);
}

}  // namespace sloop
