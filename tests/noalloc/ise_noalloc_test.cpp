// The ISE kernel allocates nothing: neither through Eigen (run-time guard)
// nor through operator new (counted). Each check is shown able to fail.
#include <sloop/sloop.hpp>

#include <catch2/catch.hpp>

#include "alloc_counter.hpp"

namespace noalloc_ise_noalloc_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {
auto paper_loop() {
    state_space<double, 2, 1, 1> piezo;
    piezo.A << 0, 1, -1.9512e7, -57018;
    piezo.B << 0.00591, -333.55;
    piezo.C << 1, 0;
    pid<double> c;
    c.kp = 10.3147;
    c.ki = 6.0e3;
    c.kd = 2.4951e-5;
    c.tf = 1e-5;
    pwm<double> r;
    r.amplitude = 1.5e-6;
    r.frequency = 100.0;
    r.duty_sequence = {0.2, 0.5, 0.8};
    return closed_loop(r, c, series(gain<double>{6.173e6}, saturation<double>{0.0, 180.0}), piezo);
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
    CHECK(j > 0);
    CHECK(a > 0);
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
    CHECK(peak <= 180.0);
    CHECK(peak > 0.0);
}
}  // namespace noalloc_ise_noalloc_test
