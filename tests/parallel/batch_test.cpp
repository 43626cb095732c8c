// lanes<double, W> and the batched costs (issue 13, items 1 and 2): every
// lane is checked against the scalar kernel run on that lane's candidate
// alone. Where the compiler cannot fuse a multiply and an add differently in
// the two (no FMA instructions in the build, as in CI), the two must agree to
// the last bit; otherwise to 1e-15 relative.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/filters.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/lanes.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/parallel/batch.hpp>
#include <sloop/reference/references.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace parallel_batch_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using L8 = lanes<double, 8>;
using candidate = vector<double, 3>;

namespace {

#ifdef __FMA__
constexpr bool exact_arithmetic = false;  // the compiler may contract a * b + c in one path only
#else
constexpr bool exact_arithmetic = true;
#endif

// Equal to the last bit where the arithmetic is the same, else to 1e-15 relative; inf == inf.
bool same_cost(double batch, double scalar) {
    if (std::isinf(batch) || std::isinf(scalar)) return batch == scalar;
    if (exact_arithmetic) return batch == scalar;
    return std::abs(batch - scalar) <= 1e-15 * std::abs(scalar);
}

std::vector<candidate> random_gains(std::mt19937_64& g, int n) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<candidate> c(static_cast<std::size_t>(n));
    for (auto& x : c) x = candidate(20.0 * u(g), 2e4 * u(g), 1e-3 * u(g));
    return c;
}

template <class Loop>
std::vector<double> scalar_ise(const Loop& loop, const std::vector<candidate>& c, const horizon<double>& h) {
    std::vector<double> j;
    for (const auto& x : c) j.push_back(ise(loop.with_controller(loop.controller.with_parameters(x)), h));
    return j;
}

// A stable random plant with n states: real poles spread over `decades`
// decades from 1e3 rad/s, gain scaled by `scale` in B and 1/scale in C.
template <int N>
state_space<double, N, 1, 1> random_plant(std::mt19937_64& g, double decades, double scale) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    state_space<double, N, 1, 1> p;
    for (int i = 0; i < N; ++i) {
        p.A(i, i) = -1e3 * std::pow(10.0, decades * u(g));
        if (i + 1 < N) p.A(i, i + 1) = 1e3 * (u(g) - 0.5);
        p.B(i) = scale * (u(g) + 0.1);
        p.C(i) = (u(g) + 0.1) / scale;
    }
    return p;
}

}  // namespace

TEST_CASE("lanes: arithmetic, selects and masks agree with the scalar lane by lane", "[parallel][lanes]") {
    std::mt19937_64 g(41);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_real_distribution<double> e(-300.0, 300.0);
    int checked = 0;
    for (int rep = 0; rep < 200; ++rep) {
        std::array<double, 8> a{}, b{};
        for (int i = 0; i < 8; ++i) {
            // normal values, and values over the whole exponent range
            a[static_cast<std::size_t>(i)] = rep % 2 ? u(g) : u(g) * std::pow(10.0, e(g));
            b[static_cast<std::size_t>(i)] = rep % 2 ? u(g) + 2.0 : (u(g) + 2.0) * std::pow(10.0, e(g));
        }
        const L8 la = L8::from_array(a), lb = L8::from_array(b);
        const L8 sum = la + lb, diff = la - lb, prod = la * lb, quot = la / lb, root = sqrt(abs(la));
        const auto less = la < lb;
        const L8 chosen = select(less, la, lb);
        for (int i = 0; i < 8; ++i) {
            const double x = a[static_cast<std::size_t>(i)], y = b[static_cast<std::size_t>(i)];
            REQUIRE(sum[i] == x + y);
            REQUIRE(diff[i] == x - y);
            REQUIRE(prod[i] == x * y);
            REQUIRE(quot[i] == x / y);
            REQUIRE(root[i] == std::sqrt(std::abs(x)));  // IEEE: correctly rounded in both
            REQUIRE(less[i] == (x < y));
            REQUIRE(chosen[i] == (x < y ? x : y));
            ++checked;
        }
        const L8 ex = exp(L8(u(g)) * la / (abs(la) + L8(1.0)));
        for (int i = 0; i < 8; ++i) REQUIRE(std::isfinite(ex[i]));
    }
    CHECK(checked == 1600);

    std::array<double, 8> v{1.0, -2.0, std::numeric_limits<double>::infinity(), 4.0,
                            std::numeric_limits<double>::quiet_NaN(), 6.0, -7.0, 8.0};
    const L8 l = L8::from_array(v);
    const auto finite = finite_mask(l);
    for (int i = 0; i < 8; ++i) CHECK(finite[i] == std::isfinite(v[static_cast<std::size_t>(i)]));
    CHECK(any_lane(finite));
    CHECK_FALSE(all_lanes(finite));
    CHECK_FALSE(is_finite(l));  // a parameter check wants every lane finite
    CHECK(is_finite(L8(3.0)));
    CHECK(lane_value(l, 3) == 4.0);
    CHECK(std::numeric_limits<L8>::infinity()[5] == std::numeric_limits<double>::infinity());
    CHECK(lane_count_v<L8> == 8);
    // 16 lanes, held in registers of the native width: every lane reachable.
    using L16 = lanes<double, 16>;
    std::array<double, 16> w{};
    for (int i = 0; i < 16; ++i) w[static_cast<std::size_t>(i)] = i == 11 ? std::numeric_limits<double>::infinity() : 0.5 * i;
    const L16 l16 = L16::from_array(w);
    const auto f16 = finite_mask(l16);
    const L16 sq = l16 * l16 - L16(1.0);
    for (int i = 0; i < 16; ++i) {
        CHECK(l16[i] == w[static_cast<std::size_t>(i)]);
        CHECK(f16[i] == (i != 11));
        if (i != 11) CHECK(sq[i] == w[static_cast<std::size_t>(i)] * w[static_cast<std::size_t>(i)] - 1.0);
    }
    CHECK(l16.to_array() == w);
    CHECK(lane_count_v<double> == 1);
    static_assert(std::is_same_v<real_scalar_t<L8>, double>);
}

TEST_CASE("lanes: a pid on lanes steps as eight scalar pids, in every anti-windup and derivative mode",
          "[parallel][lanes]") {
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int compared = 0;
    for (auto windup : {anti_windup::none, anti_windup::clamping, anti_windup::back_calculation})
        for (auto derivative : {derivative_on::error, derivative_on::measurement})
            for (double tracking : {0.0, 3e-4}) {
                std::array<pid<double>, 8> scalar;
                std::array<pid<double>::state_type, 8> ss{};
                pid<L8> lane;
                lane.windup = windup;
                lane.derivative = derivative;
                lane.tracking_time = L8(tracking);
                lane.filter_time = L8(5e-5);
                for (int i = 0; i < 8; ++i) {
                    auto& c = scalar[static_cast<std::size_t>(i)];
                    c.kp = 20.0 * u(g);
                    c.ki = i == 3 ? 0.0 : 2e4 * u(g);  // lanes without an integral or a derivative term
                    c.kd = i == 5 ? 0.0 : 1e-3 * u(g);
                    c.filter_time = 5e-5;
                    c.windup = windup;
                    c.derivative = derivative;
                    c.tracking_time = tracking;
                    lane.kp.set(i, c.kp);
                    lane.ki.set(i, c.ki);
                    lane.kd.set(i, c.kd);
                }
                auto ls = lane.initial_state();
                const limits<double, 1> range{vector<double, 1>::Constant(-0.2), vector<double, 1>::Constant(0.3)};
                const limits<L8, 1> lrange{vector<L8, 1>::Constant(L8(-0.2)), vector<L8, 1>::Constant(L8(0.3))};
                for (int k = 0; k < 400; ++k) {
                    const double r = 1e-5 * std::sin(0.05 * k), y = 1e-5 * (u(g) - 0.5);
                    const auto lu = lane.step(ls, vector<L8, 1>::Constant(L8(r)), vector<L8, 1>::Constant(L8(y)),
                                              L8(1e-5), lrange);
                    for (int i = 0; i < 8; ++i) {
                        const auto su = scalar[static_cast<std::size_t>(i)].step(
                            ss[static_cast<std::size_t>(i)], vector<double, 1>::Constant(r),
                            vector<double, 1>::Constant(y), 1e-5, range);
                        REQUIRE(same_cost(lu(0)[i], su(0)));
                        REQUIRE(same_cost(ls.integral[i], ss[static_cast<std::size_t>(i)].integral));
                        ++compared;
                    }
                }
            }
    CHECK(compared == 3 * 2 * 2 * 400 * 8);
}

TEST_CASE("ise_batch: each candidate's ISE is the scalar ise of that candidate", "[parallel][batch]") {
    const auto h = sloop_test::scenario_b_horizon;
    std::mt19937_64 g(2026);
    for (auto windup : {anti_windup::none, anti_windup::clamping, anti_windup::back_calculation}) {
        auto c = sloop_test::scenario_b_pid();
        c.windup = windup;
        const auto loop = sloop_test::scenario_b_loop(c);
        for (int n : {1, 7, 8, 9, 21, 35}) {
            const auto cand = random_gains(g, n);
            const auto want = scalar_ise(loop, cand, h);
            const auto got_default = ise_batch(loop, std::span<const candidate>(cand), h);
            const auto got16 = ise_batch<16>(loop, std::span<const candidate>(cand), h);
            const auto got8 = ise_batch<8>(loop, std::span<const candidate>(cand), h);
            const auto got4 = ise_batch<4>(loop, std::span<const candidate>(cand), h);
            const auto got1 = ise_batch<1>(loop, std::span<const candidate>(cand), h);
            REQUIRE(got8.size() == cand.size());
            for (std::size_t i = 0; i < cand.size(); ++i) {
                INFO("windup " << static_cast<int>(windup) << ", n " << n << ", candidate " << i);
                REQUIRE(std::isfinite(want[i]));
                REQUIRE(same_cost(got_default[i], want[i]));  // default_batch_lanes
                REQUIRE(same_cost(got16[i], want[i]));
                REQUIRE(same_cost(got8[i], want[i]));
                REQUIRE(same_cost(got4[i], want[i]));
                REQUIRE(got1[i] == want[i]);  // W = 1 is the scalar path itself
            }
        }
    }
}

TEST_CASE("ise_batch: a diverging candidate costs +inf and leaves its lane-mates exact", "[parallel][batch]") {
    // No saturation: a large negative kp drives the plant unstable.
    const auto loop = closed_loop(sloop_test::paper_pwm(), sloop_test::scenario_b_pid(), gain<double>{sloop_test::converter},
                                  sloop_test::paper_plant());
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<candidate> cand(16);
    for (auto& x : cand) x = candidate(0.5 + u(g), 2e3 * u(g), 0.0);  // stable without the amplifier's limits
    for (std::size_t i : {1u, 6u, 9u}) cand[i](0) = -50.0 - 10.0 * static_cast<double>(i);
    const auto want = scalar_ise(loop, cand, h);
    const auto got = ise_batch(loop, std::span<const candidate>(cand), h);
    int diverged = 0;
    for (std::size_t i = 0; i < cand.size(); ++i) {
        INFO("candidate " << i);
        REQUIRE(same_cost(got[i], want[i]));
        diverged += std::isinf(got[i]) ? 1 : 0;
    }
    CHECK(diverged == 3);  // the three unstable ones, found by the scalar kernel as well
}

TEST_CASE("iae_batch and itae_batch agree with the scalar iae and itae", "[parallel][batch]") {
    const auto loop = sloop_test::scenario_b_loop();
    const auto h = sloop_test::scenario_b_horizon;
    std::mt19937_64 g(11);
    const auto cand = random_gains(g, 13);
    const auto a = iae_batch(loop, std::span<const candidate>(cand), h);
    const auto t = itae_batch(loop, std::span<const candidate>(cand), h);
    for (std::size_t i = 0; i < cand.size(); ++i) {
        const auto l = loop.with_controller(loop.controller.with_parameters(cand[i]));
        REQUIRE(same_cost(a[i], iae(l, h)));
        REQUIRE(same_cost(t[i], itae(l, h)));
    }
}

TEST_CASE("ise_batch: random plants, normal, stiff and badly scaled, 2 and 4 states", "[parallel][batch]") {
    std::mt19937_64 g(99);
    const horizon<double> h{.dt = 1e-5, .duration = 0.005};
    const step<double> r{.amplitude = 1.0};
    struct kind {
        double decades, scale;
    };
    for (kind k : {kind{0.5, 1.0}, kind{5.0, 1.0}, kind{1.0, 1e-6}, kind{1.0, 1e6}}) {
        const auto p2 = random_plant<2>(g, k.decades, k.scale);
        const auto p4 = random_plant<4>(g, k.decades, k.scale);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<candidate> cand(11);
        for (auto& x : cand) x = candidate(u(g), 1e3 * u(g), 1e-5 * u(g));
        const auto check = [&](const auto& plant, double tol) {
            const auto loop = closed_loop(r, sloop_test::scenario_b_pid(), gain<double>{1.0 / (k.scale * k.scale)}, plant);
            const auto want = scalar_ise(loop, cand, h);
            const auto got = ise_batch(loop, std::span<const candidate>(cand), h);
            for (std::size_t i = 0; i < cand.size(); ++i) {
                INFO("decades " << k.decades << ", scale " << k.scale << ", candidate " << i);
                if (std::isinf(want[i]))
                    REQUIRE(std::isinf(got[i]));
                else
                    REQUIRE(std::abs(got[i] - want[i]) <= tol * std::abs(want[i]));
            }
        };
        // 2 states: the same sums in the same order; 4 states: Eigen may sum
        // a double product in another order than a lanes one.
        check(p2, exact_arithmetic ? 0.0 : 1e-15);
        check(p4, 1e-13);
    }
}

TEST_CASE("cost_batch: a controller that is not lane-safe runs one candidate at a time", "[parallel][batch]") {
    const double dt = 1e-5;
    const auto c = series(sloop_test::scenario_b_pid(), low_pass(2.0 * 3.14159265358979 * 5e3, 0.7, dt));
    static_assert(!lane_safe_v<decltype(c)>);
    const auto loop = closed_loop(sloop_test::paper_pwm(), c, sloop_test::paper_drive(), sloop_test::paper_plant());
    const horizon<double> h{.dt = dt, .duration = 0.01};
    std::mt19937_64 g(3);
    const auto cand = random_gains(g, 5);
    const auto got = ise_batch(loop, std::span<const candidate>(cand), h);
    for (std::size_t i = 0; i < cand.size(); ++i)
        REQUIRE(got[i] == ise(loop.with_controller(loop.controller.with_parameters(cand[i])), h));
}

TEST_CASE("ise_batch: the answer does not depend on the thread count", "[parallel][batch][threads]") {
    const auto loop = sloop_test::scenario_b_loop();
    const horizon<double> h{.dt = 1e-5, .duration = 0.005};
    std::mt19937_64 g(8);
    const auto cand = random_gains(g, 45);
    const auto one = ise_batch(loop, std::span<const candidate>(cand), h);
    if (batch_threads_available()) {
        for (int threads : {0, 2, 3}) {
            const auto many = ise_batch(loop, std::span<const candidate>(cand), h, {.threads = threads});
            for (std::size_t i = 0; i < cand.size(); ++i) REQUIRE(many[i] == one[i]);
        }
    } else {
        REQUIRE_THROWS_WITH(ise_batch(loop, std::span<const candidate>(cand), h, {.threads = 2}),
                            Catch::Contains("options.threads = 2") && Catch::Contains("without OpenMP"));
    }
}

TEST_CASE("ise_batch: bad input is an error that names it", "[parallel][batch][errors]") {
    const auto loop = sloop_test::scenario_b_loop();
    const auto h = sloop_test::scenario_b_horizon;
    std::vector<candidate> cand(10, candidate(1.0, 1.0, 0.0));
    cand[3](1) = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(ise_batch(loop, std::span<const candidate>(cand), h),
                        Catch::Contains("cost_batch: candidates[3](1) = nan") && Catch::Contains("finite"));
    cand[3](1) = 1.0;
    REQUIRE_THROWS_WITH(ise_batch(loop, std::span<const candidate>(cand), h, {.threads = -1}),
                        Catch::Contains("options.threads = -1"));
    std::vector<double> costs(4);
    const auto cost = [&](const auto& l) { return ise(l, h); };
    REQUIRE_THROWS_WITH(cost_batch(loop, std::span<const candidate>(cand), cost, std::span<double>(costs)),
                        Catch::Contains("costs has 4 entries, expected one per candidate (10)"));
    // A parameter the candidates do not set is checked lane by lane, as the scalar loop checks it.
    auto bad = loop;
    bad.controller.filter_time = -1.0;
    REQUIRE_THROWS_WITH(ise_batch(bad, std::span<const candidate>(cand), h), Catch::Contains("pid: filter_time = -1"));
    REQUIRE_THROWS_WITH(ise_batch(loop, std::span<const candidate>(cand), horizon<double>{.dt = 0.0, .duration = 1.0}),
                        Catch::Contains("horizon: dt = 0"));
    // No candidates: no costs, no run.
    REQUIRE(ise_batch(loop, std::span<const candidate>(), h).empty());
}

}  // namespace parallel_batch_test
