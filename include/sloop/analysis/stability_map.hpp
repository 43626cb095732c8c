#pragma once
// Stability over a grid of two PID gains: continuous (Routh-Hurwitz on the
// characteristic polynomial) or sampled at dt (spectral radius of the
// sampled-data loop matrix, drive limits ignored).

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/analysis/stable_interval.hpp>

#include <vector>

namespace sloop {

struct stability_point {
    double g1 = 0.0, g2 = 0.0;
    bool stable = false;
};

// dt == 0: continuous time; dt > 0: the sampled loop at that sample time.
template <class L>
[[nodiscard]] std::vector<stability_point> stability_map(const L& loop, double pid<double>::*g1,
                                                         const std::vector<double>& values1, double pid<double>::*g2,
                                                         const std::vector<double>& values2, double dt = 0.0) {
    if (!detail::is_pid_gain(g1) || !detail::is_pid_gain(g2) || g1 == g2)
        throw std::invalid_argument("stability_map: two different gains among kp, ki, kd are needed");
    if (!(dt >= 0.0)) throw std::invalid_argument("stability_map: dt must be >= 0 (0 = continuous)");
    std::vector<stability_point> out;
    out.reserve(values1.size() * values2.size());
    for (double a : values2)
        for (double b : values1) {
            L l = loop;
            l.controller.*g1 = b;
            l.controller.*g2 = a;
            bool ok = false;
            if (dt == 0.0) {
                try {
                    ok = routh_hurwitz(characteristic_polynomial(l)).stable;
                } catch (const std::domain_error&) {
                    ok = false;
                }
            } else {
                ok = sampled_stable(l, dt);
            }
            out.push_back({b, a, ok});
        }
    return out;
}

}  // namespace sloop
