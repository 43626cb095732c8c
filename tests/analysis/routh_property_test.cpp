// Seeded randomized property test of routh_hurwitz's counts (issue 14):
// polynomials multiplied out from known integer factors, so the truth (roots
// in the right half-plane, on the axis) is known by construction and the
// coefficients are exact doubles. The factors include pure imaginary pairs,
// roots at 0, symmetric pairs s^2 - c^2 and quartets (rows of zeros),
// repeated roots, and textbook polynomials whose tables meet a zero first
// entry. Each polynomial is also checked scaled by powers of two (exact),
// by 3 2^663 ~ 1.2e200 and 3 2^-666 ~ 1e-200 (exact too), and by 1e+-200
// (rounded: only what rounding cannot change is checked there).
#include <catch2/catch.hpp>

#include "roots_to_coefficients.hpp"

#include <sloop/analysis/routh_hurwitz.hpp>

#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

namespace analysis_routh_property_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

constexpr int max_degree = 12;
using coeffs = std::array<double, max_degree + 1>;

struct factor {
    std::vector<long long> c;  // highest first
    int rhp = 0, axis = 0;
};

struct built {
    std::vector<long long> c{1};
    int rhp = 0, axis = 0;
    bool fits = true;
};

void times(built& b, const factor& f) {
    std::vector<long long> r(b.c.size() + f.c.size() - 1, 0);
    for (std::size_t i = 0; i < b.c.size(); ++i)
        for (std::size_t j = 0; j < f.c.size(); ++j) {
            long long prod = 0;
            if (__builtin_mul_overflow(b.c[i], f.c[j], &prod) || __builtin_add_overflow(r[i + j], prod, &r[i + j]))
                b.fits = false;
        }
    b.c = r;
    b.rhp += f.rhp;
    b.axis += f.axis;
}

// A random factor with its counts: real roots +-a, s, s^2 + b^2, s^2 - c^2,
// s^2 + p s + q (either half-plane), (s^2 + 2 d s + 2 d^2)(s^2 - 2 d s + 2 d^2).
factor random_factor(std::mt19937_64& g) {
    auto pick = [&g](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); };
    switch (pick(0, 7)) {
        case 0: {
            const int a = pick(1, 9);
            return {{1, a}, 0, 0};
        }
        case 1: {
            const int a = pick(1, 9);
            return {{1, -a}, 1, 0};
        }
        case 2:
            return {{1, 0}, 0, 1};
        case 3: {
            const int b = pick(1, 5);
            return {{1, 0, b * b}, 0, 2};
        }
        case 4: {
            const int c = pick(1, 5);
            return {{1, 0, -c * c}, 1, 0};
        }
        case 5:
        case 6: {
            const int p = pick(1, 6) * (pick(0, 1) ? 1 : -1), q = pick(1, 12);
            return {{1, p, q}, p < 0 ? 2 : 0, 0};
        }
        default: {
            const int d = pick(1, 2);
            // roots d(+-1 +-j): symmetric about the origin, two on each side
            return {{1, 0, 0, 0, 4LL * d * d * d * d}, 2, 0};
        }
    }
}

// Textbook polynomials whose tables meet a zero first entry (epsilon
// method), whose epsilon cancels later, or that are a row of zeros at once,
// with their counts (checked by an independent root finder below).
const std::vector<factor>& special_factors() {
    static const std::vector<factor> f = {
        {{1, 2, 2, 4, 11, 10}, 2, 0},   // Ogata, Nise: zero first entry at s^3
        {{1, 0, 0, 2, 0, 1}, 2, 0},     // s^5 + 2 s^2 + 1 (issue 14)
        {{1, 4, 1, 4, 3, 3, 1}, 2, 0},  // issue 14
        {{1, 1, 2, 2, 3}, 2, 0},        // zero first entry at s^2
        {{1, 1, 3, 3, 2}, 2, 0},        // zero first entry at s^2
        {{1, 2, 3, 6, 5, 3}, 2, 0},     // zero first entry at s^3
        {{1, 1, 1, 1, 2, 2}, 2, 0},     // zero row at s^3: roots +-0.676 +- 0.978j and -1
    };
    return f;
}

// Roots by the Durand-Kerner iteration in complex long double: a method
// that shares nothing with the Routh table (for the special factors only,
// degree <= 6, simple roots).
std::vector<std::complex<long double>> dk_roots(const std::vector<long long>& c) {
    const int n = static_cast<int>(c.size()) - 1;
    std::vector<std::complex<long double>> z(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) z[static_cast<std::size_t>(i)] = std::pow(std::complex<long double>(0.4L, 0.9L), i);
    for (int it = 0; it < 500; ++it)
        for (int i = 0; i < n; ++i) {
            std::complex<long double> num = 0.0L, den = 1.0L;
            for (long long v : c) num = num * z[static_cast<std::size_t>(i)] + static_cast<long double>(v);
            for (int j = 0; j < n; ++j)
                if (j != i) den *= z[static_cast<std::size_t>(i)] - z[static_cast<std::size_t>(j)];
            z[static_cast<std::size_t>(i)] -= num / den;
        }
    return z;
}

coeffs to_coeffs(const built& b, int& degree) {
    coeffs c{};
    degree = static_cast<int>(b.c.size()) - 1;
    for (std::size_t i = 0; i < b.c.size(); ++i) c[i] = static_cast<double>(b.c[i]);
    return c;
}

routh_result<max_degree> counts_of(const coeffs& c, int degree) {
    polynomial<max_degree> p;
    p.degree = degree;
    p.c = c;
    return routh_hurwitz(p);
}

}  // namespace

TEST_CASE("the special factors' counts agree with an independent root finder", "[routh][property]") {
    for (const auto& f : special_factors()) {
        int rhp = 0, axis = 0;
        for (auto z : dk_roots(f.c)) {
            // the nearest of these roots is 0.05 from the axis: no doubt at 1e-6
            if (z.real() > 1e-6L) ++rhp;
            else if (z.real() > -1e-6L) ++axis;
        }
        CHECK(rhp == f.rhp);
        CHECK(axis == f.axis);
        coeffs c{};
        for (std::size_t i = 0; i < f.c.size(); ++i) c[i] = static_cast<double>(f.c[i]);
        const auto r = counts_of(c, static_cast<int>(f.c.size()) - 1);
        CHECK(r.rhp == f.rhp);
        CHECK(r.on_axis == f.axis);
        CHECK((r.epsilon_used || r.auxiliary_used));
    }
}

TEST_CASE("routh_hurwitz counts equal the truth by construction, at every scale", "[routh][property]") {
    std::mt19937_64 g(20240514);
    int cases = 0, eps_cases = 0, aux_cases = 0;
    const auto& special = special_factors();
    while (cases < 400) {
        built b;
        const int target = std::uniform_int_distribution<int>(1, max_degree)(g);
        // a third of the cases start from a special polynomial
        if (cases % 3 == 0) {
            const auto& s = special[static_cast<std::size_t>(cases / 3) % special.size()];
            times(b, s);
        }
        while (static_cast<int>(b.c.size()) - 1 < target) {
            const factor f = random_factor(g);
            if (static_cast<int>(b.c.size() + f.c.size()) - 2 > max_degree) break;
            times(b, f);
        }
        long long biggest = 0;
        for (long long v : b.c) biggest = std::max(biggest, v < 0 ? -v : v);
        // exact as doubles, and exact times 3 (the 1.2e200 scale)
        if (!b.fits || biggest >= (1LL << 51) || b.c.size() < 2) continue;
        ++cases;
        int n = 0;
        const coeffs c = to_coeffs(b, n);
        const auto r = counts_of(c, n);
        INFO("case " << cases << ", degree " << n << ", truth (" << b.rhp << ", " << b.axis << ")");
        CHECK(r.rhp == b.rhp);
        CHECK(r.on_axis == b.axis);
        CHECK(r.stable == (b.rhp == 0 && b.axis == 0));
        eps_cases += r.epsilon_used;
        aux_cases += r.auxiliary_used;
        // exact scalings: the counts may not move
        for (double k : {0x1p-1000, 0x1p-300, 0x1p-60, 0x1p60, 0x1p300, 0x1p900, 3 * 0x1p663, 3 * 0x1p-666}) {
            coeffs sc = c;
            for (int i = 0; i <= n; ++i) sc[static_cast<std::size_t>(i)] *= k;
            const auto rs = counts_of(sc, n);
            INFO("scale " << k);
            CHECK(rs.rhp == b.rhp);
            CHECK(rs.on_axis == b.axis);
        }
        // 1e+-200 rounds every coefficient (relative 1.1e-16): roots off the
        // axis cannot cross it (their real parts are >= 0.05 here, and the
        // rounding moves a root of multiplicity m <= 6 by ~(1e-16 C)^(1/m)
        // with C a few hundred for these small integer roots), roots on the
        // axis may leave it to either side.
        for (double k : {1e200, 1e-200}) {
            coeffs sc = c;
            for (int i = 0; i <= n; ++i) sc[static_cast<std::size_t>(i)] *= k;
            const auto rs = counts_of(sc, n);
            const int lhp = n - b.rhp - b.axis, lhp_s = n - rs.rhp - rs.on_axis;
            INFO("rounded scale " << k << ": (" << rs.rhp << ", " << rs.on_axis << ")");
            CHECK(rs.rhp >= b.rhp);
            CHECK(lhp_s >= lhp);
            CHECK(rs.on_axis <= b.axis);
            if (b.axis == 0) {
                CHECK(rs.rhp == b.rhp);
                CHECK(rs.on_axis == 0);
            }
        }
    }
    // the sweep reaches the special cases it is meant to test
    CHECK(eps_cases >= 40);
    CHECK(aux_cases >= 100);
}

TEST_CASE("routh_hurwitz on stiff polynomials in double agrees with its roots", "[routh][property]") {
    // Roots with magnitudes over nine decades, each at least 5 % of its size
    // from the axis; coefficients multiplied out in double (rounded). The
    // product's relative rounding (a few ulps per coefficient, every term of
    // one sign when all roots are on one side) moves no root by 5 %.
    std::mt19937_64 g(77);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
        const int pairs = std::uniform_int_distribution<int>(0, 3)(g);
        const int reals = std::uniform_int_distribution<int>(pairs == 0 ? 1 : 0, 4)(g);
        std::vector<std::complex<double>> roots;
        int rhp = 0;
        for (int i = 0; i < pairs + reals; ++i) {
            const double mag = std::pow(10.0, -3.0 + 9.0 * u(g));
            const bool right = u(g) < 0.3;
            if (i < pairs) {
                const double angle = 0.05 + (1.5208 - 0.05) * u(g);  // from the real axis, below 87 degrees
                const double re = mag * std::cos(angle) * (right ? 1 : -1), im = mag * std::sin(angle);
                roots.push_back({re, im});
                roots.push_back({re, -im});
                rhp += right ? 2 : 0;
            } else {
                roots.push_back({right ? mag : -mag, 0.0});
                rhp += right ? 1 : 0;
            }
        }
        const auto c = sloop_test::coefficients_of_roots(roots);
        coeffs cc{};
        for (std::size_t i = 0; i < c.size(); ++i) cc[i] = c[i].real();
        const int n = static_cast<int>(roots.size());
        const auto res = counts_of(cc, n);
        INFO("case " << k << ", degree " << n);
        CHECK(res.rhp == rhp);
        CHECK(res.on_axis == 0);
        ++checked;
    }
    CHECK(checked == 300);
}
}  // namespace analysis_routh_property_test
