// The ISE kernel allocates nothing: neither through Eigen (run-time guard)
// nor through operator new (counted). Each check is shown able to fail.
#include <sloop/sloop.hpp>

#include <catch2/catch.hpp>

#include "alloc_counter.hpp"
#include "paper_fixture.hpp"

namespace noalloc_ise_noalloc_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
auto paper_loop() {
    pwm<double> r = sloop_test::paper_pwm();
    r.duty_sequence = {0.2, 0.5, 0.8};
    const pid<double> c = sloop_test::make_pid(sloop_test::table2_kp, sloop_test::table2_ki, 2.4951e-5, 1e-5);
    return closed_loop(r, c, sloop_test::paper_drive(), sloop_test::paper_plant());
}

struct malloc_guard {
    malloc_guard() { Eigen::internal::set_is_malloc_allowed(false); }
    ~malloc_guard() { Eigen::internal::set_is_malloc_allowed(true); }
};
}  // namespace

TEST_CASE("the guards catch an allocation", "[noalloc]") {
    const auto before = sloop_test::allocations();
    // a direct call of the replaceable function, which no compiler may elide
    void* p = ::operator new(16);
    ::operator delete(p);
    CHECK(sloop_test::allocations() == before + 1);
    malloc_guard g;
    CHECK_THROWS_AS(Eigen::VectorXd(16), std::logic_error);
}

TEST_CASE("ise, iae and itae allocate nothing", "[noalloc]") {
    const auto loop = paper_loop();
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    double j = 0, a = 0, t = 0;
    const auto before = sloop_test::allocations();
    {
        malloc_guard g;
        j = ise(loop, h);
        a = iae(loop, h);
        t = itae(loop, h);
    }
    CHECK(sloop_test::allocations() == before);
    // The three sums ran: Cauchy-Schwarz bounds the IAE by the ISE,
    // (sum |e| dt)^2 <= (n dt) sum e^2 dt, and t <= T bounds the ITAE.
    CHECK(j > 0);
    CHECK(a * a <= h.duration * j * (1 + 1e-12));
    CHECK(t <= h.duration * a * (1 + 1e-12));
    CHECK(t > 0);
}

TEST_CASE("run with an observer allocates nothing", "[noalloc]") {
    const auto loop = paper_loop();
    double peak = 0;
    const auto before = sloop_test::allocations();
    {
        malloc_guard g;
        run(loop, horizon<double>{.dt = 1e-6, .duration = 0.01}, [&](const sample_t<decltype(loop)>& s) {
            peak = std::max(peak, s.v(0));
        });
    }
    CHECK(sloop_test::allocations() == before);
    CHECK(peak <= sloop_test::drive_upper);
    // at least the first sample's drive, by hand: T e (kp + kd / (tf + dt)), e = 1.5 um
    const auto& c = loop.controller;
    CHECK(peak >= sloop_test::converter * 1.5e-6 * (c.kp + c.kd / (c.filter_time + 1e-6)) * (1 - 1e-12));
}
TEST_CASE("the batched ISE allocates nothing per candidate group", "[noalloc][parallel]") {
    // This loop's PWM holds a duty sequence (a std::vector): the batch copies
    // the loop once into its worker, and every group then only writes gains.
    const auto loop = paper_loop();
    const horizon<double> h{.dt = 1e-5, .duration = 0.005};
    const auto cost = [&](const auto& l) { return ise(l, h); };
    const auto allocations_for = [&](int n) {
        std::vector<vector<double, 3>> cand;
        for (int i = 0; i < n; ++i) cand.emplace_back(1.0 + 0.5 * i, 1e3 * i, 0.0);
        std::vector<double> costs(cand.size());
        const auto before = sloop_test::allocations();
        {
            malloc_guard g;
            cost_batch(loop, std::span<const vector<double, 3>>(cand), cost, std::span<double>(costs));
        }
        const auto used = sloop_test::allocations() - before;
        // and the costs are those of the scalar kernel, candidate by candidate
        for (std::size_t i = 0; i < cand.size(); ++i)
            CHECK(costs[i] == Approx(ise(loop.with_controller(loop.controller.with_parameters(cand[i])), h)).epsilon(1e-15));
        return used;
    };
    const auto for_3_groups = allocations_for(19);
    const auto for_6_groups = allocations_for(43);
    CHECK(for_3_groups == for_6_groups);  // none per group
    CHECK(for_3_groups == 1);             // the worker's copy of the duty sequence
    // A loop whose blocks hold no heap memory: no allocation at all.
    const auto plain = sloop_test::scenario_b_loop();
    std::vector<vector<double, 3>> cand(20, vector<double, 3>(2.0, 5e3, 0.0));
    std::vector<double> costs(cand.size());
    const auto before = sloop_test::allocations();
    {
        malloc_guard g;
        cost_batch(plain, std::span<const vector<double, 3>>(cand), cost, std::span<double>(costs));
    }
    CHECK(sloop_test::allocations() == before);
}
}  // namespace noalloc_ise_noalloc_test
