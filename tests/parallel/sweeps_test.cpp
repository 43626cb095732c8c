// Sweeps on the batched path (issue 13, items 3 and 4): plants in lanes,
// Monte Carlo distributions, cost maps and robust costs, each checked
// against the scalar ise of every plant or grid point computed here, and
// the distribution's statistics against closed forms.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/core/dual.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/small_signal.hpp>
#include <sloop/optim/differential_evolution.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/parallel/robust.hpp>
#include <sloop/parallel/sweeps.hpp>
#include <sloop/tune/tune.hpp>

#include <catch2/catch.hpp>

#include "paper_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace parallel_sweeps_test {  // the names of this file stay its own in a unity build

using namespace sloop;
using plant = state_space<double, 2, 1, 1>;

namespace {

#ifdef __FMA__
constexpr double lane_tol = 1e-15;
#else
constexpr double lane_tol = 0.0;  // no contraction in either path: the same bits
#endif

bool close(double a, double b, double tol) {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= tol * std::abs(b);
}

// The paper's stage with its natural frequencies (A and B scaled together:
// the damping ratio and static gain stay) and its gain (B) each off by up to
// +-20 %, drawn from a generator seeded by i.
plant varied_plant(long long i) {
    std::mt19937_64 g(1000 + static_cast<std::uint64_t>(i));
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    plant p = sloop_test::paper_plant();
    const double dw = u(g), dk = u(g);
    p.A *= 1.0 + dw;
    p.B *= (1.0 + dw) * (1.0 + dk);
    return p;
}

// A batched cost that counts the batches reaching cost_batch, and the candidates in them.
template <class Cost>
struct counting {
    batched_cost<Cost> inner;
    mutable long batches = 0, candidates = 0;
    template <class L>
    auto operator()(const L& l) const {
        return inner(l);
    }
    template <class L>
    void evaluate_controllers(const L& l, std::span<const vector<double, 3>> p, std::span<double> c) const {
        ++batches;
        candidates += static_cast<long>(p.size());
        inner.evaluate_controllers(l, p, c);
    }
};

}  // namespace

TEST_CASE("plant_batch: each plant's cost is the scalar cost around that plant", "[parallel][sweeps]") {
    const auto loop = sloop_test::scenario_b_loop(sloop_test::scenario_b_tuned_pid());
    const horizon<double> h{.dt = 1e-5, .duration = 0.01};
    const auto cost = [&](const auto& l) { return ise(l, h); };
    std::vector<plant> plants;
    for (long long i = 0; i < 19; ++i) plants.push_back(varied_plant(i));
    std::vector<double> j(plants.size());
    plant_batch(loop, std::span<const plant>(plants), cost, std::span<double>(j));
    for (std::size_t i = 0; i < plants.size(); ++i) {
        INFO("plant " << i);
        REQUIRE(close(j[i], ise(loop.with_plant(plants[i]), h), lane_tol));
    }
    // The nominal plant in every lane gives the nominal cost.
    std::vector<plant> nominal(8, sloop_test::paper_plant());
    std::vector<double> jn(8);
    plant_batch(loop, std::span<const plant>(nominal), cost, std::span<double>(jn));
    for (double x : jn) REQUIRE(close(x, ise(loop, h), lane_tol));
}

TEST_CASE("monte_carlo: the distribution of the costs, independent of threads and lanes", "[parallel][sweeps]") {
    const auto loop = sloop_test::scenario_b_loop(sloop_test::scenario_b_tuned_pid());
    const horizon<double> h{.dt = 1e-5, .duration = 0.01};
    const auto cost = [&](const auto& l) { return ise(l, h); };
    const long long n = 37;
    const auto d = monte_carlo(loop, varied_plant, n, cost);
    REQUIRE(d.costs.size() == static_cast<std::size_t>(n));
    std::vector<double> want;
    for (long long i = 0; i < n; ++i) want.push_back(ise(loop.with_plant(varied_plant(i)), h));
    for (std::size_t i = 0; i < want.size(); ++i) REQUIRE(close(d.costs[i], want[i], lane_tol));
    // Statistics from the scalar costs, by a second formula (sum of squares about zero).
    double s = 0.0, s2 = 0.0;
    for (double x : want) {
        s += x;
        s2 += x * x;
    }
    const double mean = s / static_cast<double>(n);
    const double var = (s2 - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1);
    CHECK(d.mean == Approx(mean).epsilon(1e-13));
    CHECK(d.stddev == Approx(std::sqrt(var)).epsilon(1e-6));
    CHECK(d.worst == *std::max_element(want.begin(), want.end()));
    CHECK(d.best == *std::min_element(want.begin(), want.end()));
    CHECK(d.diverged == 0);
    std::vector<double> sorted = want;
    std::sort(sorted.begin(), sorted.end());
    CHECK(d.quantile(0.5) == Approx(sorted[18]).epsilon(1e-15));  // odd n: the middle value
    CHECK(d.quantile(0.0) == d.best);
    CHECK(d.quantile(1.0) == d.worst);
    // Scalar path (W = 1) and two threads: the same costs.
    const auto d1 = monte_carlo<1>(loop, varied_plant, n, cost);
    for (std::size_t i = 0; i < want.size(); ++i) REQUIRE(d1.costs[i] == want[i]);
    if (batch_threads_available()) {
        const auto d2 = monte_carlo(loop, varied_plant, n, cost, {.threads = 2});
        REQUIRE(d2.costs == d.costs);
    }
}

TEST_CASE("cost_distribution: quantiles and moments of known values; divergence is not hidden",
          "[parallel][sweeps]") {
    std::vector<double> v;
    for (int i = 1; i <= 11; ++i) v.push_back(static_cast<double>(12 - i));  // 11, 10, ..., 1
    const auto d = summarize_costs(v);
    CHECK(d.mean == 6.0);
    CHECK(d.stddev == Approx(std::sqrt(11.0)).epsilon(1e-15));  // sum (k - 6)^2 / 10 = 110 / 10
    CHECK(d.quantile(0.25) == 3.5);                            // position 0.25 * 10 = 2.5
    CHECK(d.quantile(0.95) == Approx(10.5).epsilon(1e-15));    // position 9.5
    CHECK(d.quantile(0.5) == 6.0);
    v.push_back(std::numeric_limits<double>::infinity());
    const auto di = summarize_costs(v);
    CHECK(di.diverged == 1);
    CHECK(std::isinf(di.mean));
    CHECK(std::isinf(di.stddev));
    CHECK(std::isinf(di.worst));
    CHECK(di.quantile(0.5) == 6.5);
    REQUIRE_THROWS_WITH(d.quantile(1.5), Catch::Contains("p = 1.5") && Catch::Contains("[0, 1]"));
    REQUIRE_THROWS_WITH(summarize_costs({}).quantile(0.5), Catch::Contains("empty"));
}

TEST_CASE("cost_map: the cost at each grid point, in the order of stability_map", "[parallel][sweeps]") {
    const auto loop = sloop_test::scenario_b_loop();
    const horizon<double> h{.dt = 1e-5, .duration = 0.005};
    const auto cost = [&](const auto& l) { return ise(l, h); };
    const std::vector<double> kp{1.0, 4.0, 9.0}, ki{1e3, 5e3, 1e4, 2e4};
    const auto m = cost_map(loop, 0, kp, 1, ki, cost);
    REQUIRE(m.costs.size() == 12);
    for (std::size_t r = 0; r < ki.size(); ++r)
        for (std::size_t c = 0; c < kp.size(); ++c) {
            auto pid = loop.controller;
            pid.kp = kp[c];
            pid.ki = ki[r];
            REQUIRE(close(m.at(c, r), ise(loop.with_controller(pid), h), lane_tol));
        }
    REQUIRE_THROWS_WITH(cost_map(loop, 0, kp, 3, ki, cost), Catch::Contains("cost_map: parameter2 = 3") &&
                                                               Catch::Contains("0 .. 2"));
    REQUIRE_THROWS_WITH(cost_map(loop, 1, kp, 1, ki, cost), Catch::Contains("other than parameter1 = 1"));
}

TEST_CASE("over_plants: mean and worst ISE over a plant set, on double (lanes) and on dual numbers",
          "[parallel][robust]") {
    const auto loop = sloop_test::scenario_b_loop(sloop_test::scenario_b_tuned_pid());
    const horizon<double> h{.dt = 1e-5, .duration = 0.01};
    const auto ise_h = [h](const auto& l) { return ise(l, h); };
    std::vector<plant> plants;
    for (long long i = 0; i < 10; ++i) plants.push_back(varied_plant(i));
    std::vector<double> each;
    for (const auto& p : plants) each.push_back(ise(loop.with_plant(p), h));
    double sum = 0.0;
    for (double x : each) sum += x;
    const auto mean_cost = over_plants(plants, ise_h);
    const auto worst_cost = over_plants(plants, ise_h, plant_aggregate::worst);
    CHECK(close(mean_cost(loop), sum / 10.0, 1e-15));
    CHECK(close(worst_cost(loop), *std::max_element(each.begin(), each.end()), lane_tol));
    // On dual numbers: the same value, and a gradient that matches central
    // differences. Without the amplifier's limits, so that the cost is
    // smooth in the gains (a limit switching in or out is a kink that a
    // difference step may straddle).
    const auto smooth = closed_loop(sloop_test::paper_pwm(), sloop_test::scenario_b_pid(1.0, 1e3, 0.0),
                                    gain<double>{sloop_test::converter}, sloop_test::paper_plant());
    using D = dual<double, 3>;
    const vector<D, 3> g = seed(vector<double, 3>(1.0, 1e3, 0.0));
    const D jd = mean_cost(smooth.with_controller(smooth.controller.with_parameters(g)));
    CHECK(jd.value() == Approx(mean_cost(smooth)).epsilon(1e-14));
    for (int k = 0; k < 2; ++k) {
        const double step_k = 1e-5 * std::abs(g(k).value());
        vector<double, 3> lo(1.0, 1e3, 0.0), hi = lo;
        lo(k) -= step_k;
        hi(k) += step_k;
        const double fd = (mean_cost(smooth.with_controller(smooth.controller.with_parameters(hi))) -
                           mean_cost(smooth.with_controller(smooth.controller.with_parameters(lo)))) /
                          (2.0 * step_k);
        INFO("parameter " << k << ": dual " << jd.derivative(k) << ", central difference " << fd);
        CHECK(std::abs(jd.derivative(k) - fd) <= 1e-6 * std::abs(fd));
    }
    REQUIRE_THROWS_WITH(over_plants(std::vector<plant>{}, ise_h), Catch::Contains("plants is empty"));
}

TEST_CASE("tune against the worst plant: a worst-case ISE no higher than the nominal tuning's", "[parallel][robust]") {
    const auto loop = sloop_test::scenario_b_loop(sloop_test::scenario_b_tuned_pid());
    const horizon<double> h{.dt = 1e-5, .duration = 0.01};
    const auto ise_h = [h](const auto& l) { return ise(l, h); };
    std::vector<plant> plants{sloop_test::paper_plant()};
    for (long long i = 0; i < 15; ++i) plants.push_back(varied_plant(i));
    const auto worst = over_plants(plants, ise_h, plant_aggregate::worst);
    const Eigen::Vector3d lower(0, 0, 0), upper(20, 2e4, 0);  // PI, as the paper's scenario B tunes
    nelder_mead nm;
    nm.max_evaluations = 400;
    const auto nominal = tune(loop, ise_h, nm, lower, upper);
    const auto robust = tune(loop, worst, nm, lower, upper);
    const auto nominal_loop = loop.with_controller(nominal.controller);
    const auto robust_loop = loop.with_controller(robust.controller);
    const double worst_of_nominal = worst(nominal_loop);
    const double worst_of_robust = worst(robust_loop);
    INFO("worst-case ISE: nominal tuning " << worst_of_nominal << ", robust tuning " << worst_of_robust
                                           << "; evaluations " << nominal.evaluations << ", " << robust.evaluations);
    CHECK(robust.evaluations > 20);
    CHECK(worst_of_robust <= worst_of_nominal * (1.0 + 1e-9));
    CHECK(robust.cost == Approx(worst_of_robust).epsilon(1e-12));
    // and the nominal tuning is at least as good on the nominal plant
    CHECK(ise(nominal_loop, h) <= ise(robust_loop, h) * (1.0 + 1e-9));
}

TEST_CASE("tune with a batched cost: each generation is one batch, and the search is the scalar one",
          "[parallel][robust]") {
    const auto loop = sloop_test::scenario_b_loop();
    const horizon<double> h{.dt = 1e-5, .duration = 0.005};
    const auto ise_h = [h](const auto& l) { return ise(l, h); };
    const counting<std::remove_cvref_t<decltype(ise_h)>> cost{batched(ise_h)};
    differential_evolution de;
    de.population_size = 12;
    de.max_generations = 15;
    const Eigen::Vector3d lower(0, 0, 0), upper(20, 2e4, 1e-3);
    const auto fast = tune(loop, cost, de, lower, upper);
    const auto plain = tune(loop, ise_h, de, lower, upper);
    CHECK(cost.batches >= 15);                 // the initial population and each generation
    CHECK(cost.candidates >= 12 * 15);
    // The batched costs are the scalar ones, so DE takes the same path.
    for (int k = 0; k < 3; ++k) CHECK(close(fast.controller.parameters()(k), plain.controller.parameters()(k), lane_tol * 1e3));
    CHECK(close(fast.cost, plain.cost, lane_tol * 1e3));
    CHECK(fast.cost <= fast.start_cost);
}

TEST_CASE("stability_map on threads: the serial map, point for point", "[parallel][sweeps]") {
    // A PI (kd = 0): continuous, stable on the whole grid; sampled at 100
    // kHz, stable on a third of it (a map with its boundary inside).
    const auto loop = small_signal_loop(sloop_test::scenario_b_loop(sloop_test::scenario_b_pid(2.0, 8.0, 0.0)));
    std::vector<double> kp, ki;
    for (int i = 0; i < 9; ++i) kp.push_back(2.5 * i);
    for (int i = 0; i < 7; ++i) ki.push_back(4e3 * i);
    for (double dt : {0.0, 1e-5}) {
        const auto serial = stability_map(loop, &pid<double>::kp, kp, &pid<double>::ki, ki, dt);
        const int threads = batch_threads_available() ? 2 : 1;
        const auto threaded = stability_map(loop, &pid<double>::kp, kp, &pid<double>::ki, ki, dt, {.threads = threads});
        REQUIRE(threaded.size() == serial.size());
        int stable = 0;
        for (std::size_t i = 0; i < serial.size(); ++i) {
            REQUIRE(threaded[i].g1 == serial[i].g1);
            REQUIRE(threaded[i].g2 == serial[i].g2);
            REQUIRE(threaded[i].stable == serial[i].stable);
            stable += serial[i].stable ? 1 : 0;
        }
        INFO("dt " << dt << ": " << stable << " of " << serial.size() << " points stable");
        CHECK(stable > 0);
        if (dt > 0.0) CHECK(stable < static_cast<int>(serial.size()));  // the sampled map crosses the boundary
    }
    REQUIRE_THROWS_WITH(stability_map(loop, &pid<double>::kp, kp, &pid<double>::kp, ki, 0.0, {}),
                        Catch::Contains("two different gains"));
}

}  // namespace parallel_sweeps_test
