#pragma once
// The random stream of the population methods (differential_evolution,
// cma_es, multi_start): seeded, and the same sequence with every standard
// library, so that one seed gives one search everywhere.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace sloop {

namespace detail {

// Uniforms and normals made here from std::mt19937_64's bits (whose sequence
// the standard fixes), not by std::uniform_real_distribution or
// std::normal_distribution (whose algorithms it leaves to the library): the
// same seed gives the same search with every standard library.
class seeded_random {
public:
    explicit seeded_random(std::uint64_t seed) : gen_(seed) {}

    // [0, 1) on the 2^-53 grid: the top 53 bits of one draw.
    double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

    // 0 .. n-1 for n >= 1.
    int index(int n) { return std::min(static_cast<int>(uniform() * static_cast<double>(n)), n - 1); }

    // Standard normal by Marsaglia's polar method: only a log and a sqrt,
    // no trigonometry; the second deviate of each pair is kept for the next call.
    double normal() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        double u = 0.0, v = 0.0, s = 0.0;
        do {
            u = 2.0 * uniform() - 1.0;
            v = 2.0 * uniform() - 1.0;
            s = u * u + v * v;
        } while (s >= 1.0 || s == 0.0);
        const double k = std::sqrt(-2.0 * std::log(s) / s);
        spare_ = v * k;
        has_spare_ = true;
        return u * k;
    }

private:
    std::mt19937_64 gen_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

// A value as the population methods rank it: NaN is +inf (an unstable
// candidate), never a number that compares false with everything.
[[nodiscard]] inline double rank_value(double v) { return std::isnan(v) ? std::numeric_limits<double>::infinity() : v; }

}  // namespace detail

}  // namespace sloop
