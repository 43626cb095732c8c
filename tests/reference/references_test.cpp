// Reference signals: values at chosen instants, rest before t = 0, edges,
// the segment walk against an exact integer construction of the edges, and
// the parameter checks.
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include "float_edge_pwm.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace reference_references_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

double below(double t) { return std::nextafter(t, -inf); }

using sloop_test::float_edge_pwm;

// Every segment of the first `count`: contiguous from t = 0, non-empty,
// alternating, and value(t) / next_change(t) agree with it at its first
// instant, its midpoint and its last representable instant.
template <class R>
void check_walk_consistent(const R& r, int count) {
    auto walk = r.segments();
    double prev_end = 0.0, prev_value = 0.0;
    for (int i = 0; i < count; ++i) {
        const auto s = walk.next();
        INFO("segment " << i << " [" << s.start << ", " << s.end << ") value " << s.value);
        REQUIRE(s.start == prev_end);
        REQUIRE(s.end > s.start);
        if (i > 0) REQUIRE(s.value != prev_value);
        CHECK(r.value(s.start) == s.value);
        if (s.start > 0.0) CHECK(r.value(below(s.start)) == prev_value);
        CHECK(r.next_change(s.start) == s.end);
        if (std::isinf(s.end)) break;
        const double mid = s.start + (s.end - s.start) / 2;
        CHECK(r.value(mid) == s.value);
        CHECK(r.next_change(mid) == s.end);
        CHECK(r.value(below(s.end)) == s.value);
        prev_end = s.end;
        prev_value = s.value;
    }
}

// A pwm's walker refers to the pwm: walking a temporary does not compile.
template <class R>
concept walkable_temporary = requires { std::declval<const R&&>().segments(); };
static_assert(!walkable_temporary<pwm<double>> && walkable_temporary<step<double>>);

}  // namespace

TEST_CASE("step is zero before t = 0 and before its time", "[reference]") {
    const step<double> s{.amplitude = 2.0, .time = 0.5};
    CHECK(s.value(-1.0) == 0.0);
    CHECK(s.value(0.25) == 0.0);
    CHECK(s.value(0.5) == 2.0);
    CHECK(s.next_change(0.0) == 0.5);
    CHECK(std::isinf(s.next_change(0.5)));
    CHECK_NOTHROW(s.validate());
}

TEST_CASE("step segments: one or two pieces from t = 0", "[reference][segments]") {
    auto w = step<double>{.amplitude = 2.0, .time = 0.5, .offset = 1.0}.segments();
    auto a = w.next();
    CHECK((a.start == 0.0 && a.end == 0.5 && a.value == 1.0));
    a = w.next();
    CHECK((a.start == 0.5 && std::isinf(a.end) && a.value == 3.0));
    // at or before t = 0 the step is one piece at the high level
    for (double t0 : {0.0, -1.0}) {
        auto w0 = step<double>{.amplitude = 2.0, .time = t0}.segments();
        const auto b = w0.next();
        CHECK((b.start == 0.0 && std::isinf(b.end) && b.value == 2.0));
    }
    // a step that does not change the level is one piece too
    auto wz = step<double>{.amplitude = 0.0, .time = 0.5, .offset = 1.0}.segments();
    const auto z = wz.next();
    CHECK((z.start == 0.0 && std::isinf(z.end) && z.value == 1.0));
    check_walk_consistent(step<double>{.amplitude = -1.5, .time = 0.1}, 4);
}

TEST_CASE("pwm starts high, spends duty of each period high", "[reference][pwm]") {
    const pwm<double> p{.amplitude = 1.5e-6, .frequency = 100.0, .duty = 0.3, .offset = 1e-7};
    CHECK(p.value(-1e-9) == 0.0);
    CHECK(p.value(0.0) == Approx(1.6e-6));
    CHECK(p.value(0.0029) == Approx(1.6e-6));
    CHECK(p.value(0.0031) == Approx(1e-7));
    CHECK(p.value(0.0101) == Approx(1.6e-6));
    CHECK(p.next_change(0.0) == Approx(0.003));
    CHECK(p.next_change(0.004) == Approx(0.01));
    CHECK(p.next_change(0.0105) == Approx(0.013));
    CHECK_NOTHROW(p.validate());
}

TEST_CASE("pwm duty_sequence applies one duty per period, cyclically", "[reference][pwm]") {
    pwm<double> p{.amplitude = 1.0, .frequency = 10.0};
    p.duty_sequence = {0.2, 0.6, 1.0, 0.0};
    CHECK(p.value(0.01) == 1.0);   // period 0, duty 0.2
    CHECK(p.value(0.03) == 0.0);
    CHECK(p.value(0.15) == 1.0);   // period 1, duty 0.6
    CHECK(p.value(0.17) == 0.0);
    CHECK(p.value(0.29) == 1.0);   // period 2, duty 1: high throughout
    CHECK(p.value(0.31) == 0.0);   // period 3, duty 0: low throughout
    CHECK(p.value(0.41) == 1.0);   // period 4 = period 0 again
    // edges: 0.02 fall, 0.1 rise, 0.16 fall, 0.2 rise, (0.3 fall as duty 1 ends into duty 0), 0.4 rise
    CHECK(p.next_change(0.0) == Approx(0.02));
    CHECK(p.next_change(0.02) == Approx(0.1));
    CHECK(p.next_change(0.17) == Approx(0.2));
    CHECK(p.next_change(0.2) == Approx(0.3));
    CHECK(p.next_change(0.3) == Approx(0.4));
    // the walk merges the high pieces of periods 1 -> 2 (0.6 then 1.0) into [0.2, 0.3)
    auto w = p.segments();
    const double starts[] = {0.0, 0.02, 0.1, 0.16, 0.2, 0.3, 0.4};
    for (double s0 : starts) CHECK(w.next().start == Approx(s0));
    check_walk_consistent(p, 40);
    p.duty_sequence = {0.5, 1.5};
    CHECK_THROWS_WITH(p.validate(), Catch::Contains("duty_sequence"));
    CHECK_THROWS_AS((pwm<double>{.frequency = 0.0}.validate()), std::invalid_argument);
}

TEST_CASE("pwm: the value at an edge is the new level (issue 14, item 1)", "[reference][pwm][segments]") {
    // At f = 3 Hz, duty 0.1 the falling edge (k + 0.1) / 3 multiplied back by
    // 3 rounds below k + 0.1 for some k: read back from t * f the edge
    // instant was still high, and exact_ise integrated the low piece as high.
    const pwm<double> p{.amplitude = 1.0, .frequency = 3.0, .duty = 0.1};
    const float_edge_pwm old;
    int old_wrong = 0;
    auto w = p.segments();
    for (int i = 0; i < 100; ++i) {
        const auto s = w.next();
        CHECK(p.value(s.start) == s.value);
        old_wrong += old.value(s.start) != s.value;
    }
    CHECK(old_wrong > 0);  // the defect this guards against is real at these parameters
    check_walk_consistent(p, 100);
}

TEST_CASE("pwm segments against an exact integer construction of the edges", "[reference][pwm][segments]") {
    // Integer frequency F and dyadic duties a / 1024 make every edge the exact
    // rational (1024 k + a) / (1024 F); the walk must return each edge within
    // an ulp, each segment at the level its index says, across scales of f.
    std::mt19937_64 rng(20240614);
    std::uniform_int_distribution<int> dfreq(1, 200000), dduty(0, 1024), dlen(0, 4), dexp(-3, 3);
    int cases = 0;
    for (int c = 0; c < 300; ++c) {
        const long long f = dfreq(rng);
        const int scale = dexp(rng);  // f * 2^scale keeps the edges exact rationals
        const double freq = std::ldexp(static_cast<double>(f), scale);
        pwm<double> p{.amplitude = 2.0, .frequency = freq, .offset = -1.0};
        std::vector<long long> num;  // duty numerators over 1024
        const int len = dlen(rng);
        if (len == 0) {
            num.push_back(dduty(rng));
            p.duty = static_cast<double>(num[0]) / 1024.0;
        } else {
            for (int i = 0; i < len; ++i) {
                // extremes often: duties 0 and 1 merge or remove edges
                const int pick = dduty(rng);
                num.push_back(pick < 100 ? 0 : (pick > 924 ? 1024 : pick));
                p.duty_sequence.push_back(static_cast<double>(num.back()) / 1024.0);
            }
        }
        REQUIRE_NOTHROW(p.validate());
        // Exact elementary pieces [start, end) with level, merged where the level repeats.
        struct piece {
            long double start;  // the exact rational, to long double
            bool high;
        };
        std::vector<piece> want;
        const auto n = static_cast<long long>(num.size());
        const long double den = 1024.0L * std::ldexp(static_cast<long double>(f), scale);
        for (long long k = 0; k < 60; ++k) {
            const long long a = num[static_cast<std::size_t>(k % n)];
            if (a > 0 && (want.empty() || !want.back().high))
                want.push_back({static_cast<long double>(1024 * k) / den, true});
            if (a < 1024 && (want.empty() || want.back().high))
                want.push_back({static_cast<long double>(1024 * k + a) / den, false});
        }
        auto w = p.segments();
        bool all_same = true;
        for (long long a : num) all_same = all_same && (a == 0 || a == 1024) && a == num[0];
        const std::size_t check = all_same ? 1 : want.size() - 1;
        for (std::size_t i = 0; i < check; ++i) {
            const auto s = w.next();
            INFO("f " << freq << " duty numerators " << num.size() << " segment " << i);
            const long double tol = 2.0L * std::numeric_limits<double>::epsilon() * want[i].start;
            CHECK(std::abs(static_cast<long double>(s.start) - want[i].start) <= tol);
            CHECK(s.value == (want[i].high ? 1.0 : -1.0));
            if (all_same) CHECK(std::isinf(s.end));
        }
        ++cases;
    }
    CHECK(cases == 300);
}

TEST_CASE("pwm: value and next_change agree with the walk over random parameters", "[reference][pwm][segments]") {
    std::mt19937_64 rng(1406);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int c = 0; c < 200; ++c) {
        pwm<double> p;
        p.frequency = std::pow(10.0, -1.0 + 6.0 * u01(rng));  // 0.1 Hz .. 100 kHz
        p.amplitude = 1.0 + u01(rng);
        p.offset = u01(rng) - 0.5;
        if (c % 3 == 0)
            for (int i = 0; i < 3; ++i) p.duty_sequence.push_back(u01(rng) < 0.2 ? std::round(u01(rng)) : u01(rng));
        else
            p.duty = u01(rng);
        INFO("f " << p.frequency << " duty " << p.duty << " sequence " << p.duty_sequence.size());
        check_walk_consistent(p, 60);
    }
}

TEST_CASE("pwm: a constant pattern is one segment", "[reference][pwm][segments]") {
    for (const auto& p : {pwm<double>{.duty = 1.0}, pwm<double>{.duty = 0.0, .offset = 0.25},
                          pwm<double>{.amplitude = 0.0, .duty = 0.5, .offset = 2.0}}) {
        auto w = p.segments();
        const auto s = w.next();
        CHECK(s.start == 0.0);
        CHECK(std::isinf(s.end));
        CHECK(s.value == p.value(0.7));
        CHECK(std::isinf(p.next_change(0.3)));
    }
}

TEST_CASE("generic segments: a user type read at each piece's midpoint", "[reference][segments]") {
    const float_edge_pwm old;
    static_assert(PiecewiseConstantReference<float_edge_pwm> && !SegmentedReference<float_edge_pwm>);
    static_assert(SegmentedReference<pwm<double>> && SegmentedReference<step<double>>);
    auto g = segments_of(old);
    const pwm<double> p{.amplitude = 1.0, .frequency = 3.0, .duty = 0.1};
    auto w = p.segments();
    for (int i = 0; i < 100; ++i) {
        const auto a = g.next();
        const auto b = w.next();
        CHECK(a.start == Approx(b.start).margin(1e-15));
        CHECK(a.value == b.value);  // the edge instant would have misread some of these
    }
    // a next_change that does not advance is an error, not a hang
    struct stuck {
        using scalar_type = double;
        [[nodiscard]] double value(double) const { return 1.0; }
        [[nodiscard]] double next_change(double t) const { return t; }
    };
    const stuck st;
    auto s = segments_of(st);
    CHECK_THROWS_AS(s.next(), std::domain_error);
}

TEST_CASE("references validate their parameters (issue 17)", "[reference][validate]") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    using Catch::Contains;
    CHECK_THROWS_WITH((pwm<double>{.frequency = nan}.validate()),
                      "pwm: frequency = nan, expected a finite value > 0 (Hz)");
    CHECK_THROWS_WITH((pwm<double>{.frequency = -100.0}.validate()), Contains("pwm: frequency = -100"));
    CHECK_THROWS_WITH((pwm<double>{.frequency = inf}.validate()), Contains("pwm: frequency = inf"));
    CHECK_THROWS_WITH((pwm<double>{.duty = nan}.validate()), "pwm: duty = nan, expected a value in [0, 1]");
    CHECK_THROWS_WITH((pwm<double>{.duty = 2.0}.validate()), Contains("pwm: duty = 2,"));
    CHECK_THROWS_WITH((pwm<double>{.duty = -0.1}.validate()), Contains("pwm: duty = -0.1,"));
    CHECK_THROWS_WITH((pwm<double>{.amplitude = inf}.validate()), Contains("pwm: amplitude = inf"));
    CHECK_THROWS_WITH((pwm<double>{.offset = nan}.validate()), Contains("pwm: offset = nan"));
    pwm<double> seq;
    seq.duty_sequence = {0.5, 0.2, nan};
    CHECK_THROWS_WITH(seq.validate(), "pwm: duty_sequence[2] = nan, expected a value in [0, 1]");
    CHECK_THROWS_WITH((step<double>{.time = nan}.validate()), Contains("step: time = nan, expected a finite"));
    CHECK_THROWS_WITH((step<double>{.amplitude = -inf}.validate()), Contains("step: amplitude = -inf"));
    CHECK_THROWS_WITH((step<double>{.offset = nan}.validate()), Contains("step: offset = nan"));
    CHECK_THROWS_WITH((triangle<double>{.frequency = 0.0}.validate()), Contains("triangle: frequency = 0,"));
    CHECK_THROWS_WITH((sine<double>{.phase = inf}.validate()), Contains("sine: phase = inf"));
    CHECK_THROWS_WITH((sine<double>{.frequency = nan}.validate()), Contains("sine: frequency = nan"));
    CHECK_NOTHROW(triangle<double>{}.validate());
    CHECK_NOTHROW(sine<double>{}.validate());
    CHECK_NOTHROW((pwm<double>{.duty = 0.0}.validate()));
    CHECK_NOTHROW((pwm<double>{.duty = 1.0}.validate()));
}

TEST_CASE("pwm: times it cannot resolve are an error, not undefined behaviour", "[reference][pwm][validate]") {
    // Not validated on purpose: a NaN frequency with a duty sequence used to
    // reach a cast of NaN to long long. Now t * f is checked first.
    pwm<double> p;
    p.frequency = std::numeric_limits<double>::quiet_NaN();
    p.duty_sequence = {0.3, 0.6};
    CHECK_THROWS_AS(p.value(0.5), std::invalid_argument);
    CHECK_THROWS_AS(p.next_change(0.5), std::invalid_argument);
    const pwm<double> q{.frequency = 1e6};
    CHECK_THROWS_WITH(q.value(1e10), Catch::Contains("below 2^52 periods"));
    CHECK_THROWS_AS(q.value(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    CHECK(q.value(1e9 + 0.25e-6) == 1.0);  // 1e15 periods in: still resolved
}

TEST_CASE("triangle rises from offset to the peak at half a period", "[reference]") {
    const triangle<double> tr{.amplitude = 90.0, .frequency = 100.0};
    CHECK(tr.value(0.0) == 0.0);
    CHECK(tr.value(0.0025) == Approx(45.0));
    CHECK(tr.value(0.005) == Approx(90.0));
    CHECK(tr.value(0.0075) == Approx(45.0));
    CHECK(tr.value(0.0125) == Approx(45.0));
    CHECK(tr.value(-0.001) == 0.0);
}

TEST_CASE("sine with phase and offset", "[reference]") {
    const sine<double> s{.amplitude = 2.0, .frequency = 5.0, .phase = std::numbers::pi / 2, .offset = 1.0};
    CHECK(s.value(0.0) == Approx(3.0));
    CHECK(s.value(0.1) == Approx(1.0 + 2.0 * std::cos(std::numbers::pi)));
    CHECK(s.value(-0.1) == 0.0);
}
}  // namespace reference_references_test
