#pragma once
// The pwm of sloop before its segments were walked by index, kept as a
// user's own reference type (value and next_change only): the level is read
// back from t * f, which may round either way at an edge. The generic
// segment walker must still integrate it right (it reads each piece at its
// midpoint), and the by-index pwm must agree with it away from the edges.

#include <cmath>

namespace sloop_test {

struct float_edge_pwm {
    using scalar_type = double;
    double frequency = 3.0, duty = 0.1;
    [[nodiscard]] double value(double t) const {
        if (t < 0.0) return 0.0;
        const double p = t * frequency;
        return p - std::floor(p) < duty ? 1.0 : 0.0;
    }
    [[nodiscard]] double next_change(double t) const {
        if (t < 0.0) return 0.0;
        // from one period early: t * f may round either way at an edge
        for (double k = std::floor(t * frequency) - 1.0;; k += 1.0) {
            if ((k + duty) / frequency > t) return (k + duty) / frequency;
            if ((k + 1.0) / frequency > t) return (k + 1.0) / frequency;
        }
    }
};

}  // namespace sloop_test
