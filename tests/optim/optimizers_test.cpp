// Every policy on the test problems with known minima (More, Garbow & Hillstrom
// 1981), the contract, bounds, +inf walls, budgets and a user policy.
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/optim/test_problems.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace optim_optimizers_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

// A user's own policy: pure random search in the box (or around x0). It
// satisfies Optimizer without deriving from anything.
struct random_search {
    long samples = 4000;
    double radius = 2.0;
    unsigned seed = 7;

    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        box<N> b;
        b.lower = x0.array() - radius;
        b.upper = x0.array() + radius;
        return minimize(f, x0, b);
    }
    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        std::mt19937 gen(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        optimization_result<N> r;
        r.x = b.project(x0);
        r.value = static_cast<double>(f(r.x));
        for (long k = 0; k < samples; ++k) {
            vector<double, N> x;
            for (int i = 0; i < N; ++i) x(i) = b.lower(i) + u(gen) * (b.upper(i) - b.lower(i));
            const double v = static_cast<double>(f(x));
            if (v < r.value) {
                r.x = x;
                r.value = v;
            }
        }
        r.evaluations = samples + 1;
        r.converged = false;
        r.reason = stop_reason::max_evaluations;
        return r;
    }
};
static_assert(Optimizer<random_search>, "a user policy plugs in through the Optimizer concept");

struct policy_case {
    const char* name;
    double tol;  // accuracy of x expected from the policy's own tolerances
};

template <class Problem, class Policy>
void check_problem(const char* problem, const Policy& policy, const char* name, double tol_x) {
    const Problem p;
    const auto r = policy.minimize(p, Problem::start());
    std::ostringstream os;
    os << problem << " / " << name << ": " << r.evaluations << " evaluations, " << r.iterations
       << " iterations, stop " << to_string(r.reason) << ", |x - x*| = " << (r.x - Problem::minimum()).norm();
    WARN(os.str());  // the evaluation counts the issue asks to report
    CHECK(r.converged);
    CHECK((r.x - Problem::minimum()).cwiseAbs().maxCoeff() < tol_x);
    CHECK(r.value == Approx(Problem::minimum_value).margin(1e-8));
    CHECK(r.value == Approx(static_cast<double>(p(r.x))));
}

template <class Problem>
void check_all_policies(const char* problem) {
    // Nelder-Mead stops on a simplex of size tol_x = 1e-6; on curved valleys
    // its best vertex sits within a few 1e-6 of the minimum, so 1e-4 is safe.
    check_problem<Problem>(problem, nelder_mead{}, "nelder_mead", 1e-4);
    check_problem<Problem>(problem, nelder_mead{.adaptive = true}, "nelder_mead adaptive", 1e-4);
    // BFGS stops on |g| < 1e-8; with Hessian eigenvalues >= 0.1 that is 1e-7 in x.
    check_problem<Problem>(problem, bfgs{}, "bfgs (dual gradient)", 1e-6);
    check_problem<Problem>(problem, bfgs{.gradient = gradient_source::finite_differences}, "bfgs (central differences)",
                           1e-5);
}

}  // namespace

TEST_CASE("the issue's contract: a generic Rosenbrock lambda through nelder_mead and bfgs", "[optim][contract]") {
    const auto rosen = [](const auto& x) {
        const auto a = x[1] - x[0] * x[0];
        const auto b = 1.0 - x[0];
        return 100.0 * a * a + b * b;
    };
    const auto r1 = nelder_mead{}.minimize(rosen, Eigen::Vector2d(-1.2, 1.0));
    const auto r2 = bfgs{}.minimize(rosen, Eigen::Vector2d(-1.2, 1.0));
    for (const auto* r : {&r1, &r2}) {
        CHECK(r->converged);
        CHECK(r->x(0) == Approx(1.0).margin(1e-4));
        CHECK(r->x(1) == Approx(1.0).margin(1e-4));
        CHECK(r->value < 1e-8);
        CHECK(r->evaluations > 0);
    }
    CHECK(r1.reason == stop_reason::tolerance);
    CHECK(r2.reason == stop_reason::gradient);
    // Exact gradients make BFGS far cheaper than the simplex on this valley.
    CHECK(r2.evaluations < r1.evaluations);
}

TEST_CASE("Rosenbrock 2-D", "[optim]") { check_all_policies<test_problems::rosenbrock<2>>("rosenbrock 2-D"); }
TEST_CASE("Rosenbrock 5-D", "[optim]") { check_all_policies<test_problems::rosenbrock<5>>("rosenbrock 5-D"); }
TEST_CASE("Booth", "[optim]") { check_all_policies<test_problems::booth>("booth"); }
TEST_CASE("Beale", "[optim]") { check_all_policies<test_problems::beale>("beale"); }

TEST_CASE("a bounded problem whose minimum lies on a bound", "[optim][bounds]") {
    const test_problems::bounded_quadratic p;
    const auto b = p.bounds();
    const auto nm = nelder_mead{}.minimize(p, p.start(), b);
    const auto nma = nelder_mead{.adaptive = true}.minimize(p, p.start(), b);
    const auto bf = bfgs{}.minimize(p, p.start(), b);
    WARN("bounded quadratic: nelder_mead " << nm.evaluations << ", adaptive " << nma.evaluations << ", bfgs "
                                           << bf.evaluations << " evaluations");
    for (const auto* r : {&nm, &nma, &bf}) {
        CHECK(b.contains(r->x));
        CHECK(r->x(0) == Approx(1.0).margin(1e-6));
        CHECK(r->x(1) == Approx(0.5).margin(1e-4));
        CHECK(r->value == Approx(1.0).margin(1e-8));
    }
    // A start outside the box is projected first.
    const auto out = nelder_mead{}.minimize(p, vector<double, 2>(5.0, -7.0), b);
    CHECK(b.contains(out.x));
    CHECK(out.x(0) == Approx(1.0).margin(1e-6));
}

TEST_CASE("+inf values (unstable candidates) are walls, not failures", "[optim][inf]") {
    // Rosenbrock that is +inf outside the disc of radius 1.6: the minimum (1, 1)
    // (norm 1.414) lies inside, close to the wall.
    const auto walled = [](const auto& x) {
        using S = std::decay_t<decltype(x[0])>;
        if (value_of(x.squaredNorm()) > 1.6 * 1.6) return S(std::numeric_limits<double>::infinity());
        const S a = x[1] - x[0] * x[0];
        const S b = 1.0 - x[0];
        return S(100.0 * a * a + b * b);
    };
    const vector<double, 2> x0(-1.2, 1.0);
    const auto nm = nelder_mead{}.minimize(walled, x0);
    const auto bf = bfgs{}.minimize(walled, x0);
    for (const auto* r : {&nm, &bf}) {
        CHECK(std::isfinite(r->value));
        CHECK(r->x(0) == Approx(1.0).margin(1e-4));
        CHECK(r->x(1) == Approx(1.0).margin(1e-4));
    }
    const auto nowhere = [](const auto&) { return std::numeric_limits<double>::infinity(); };
    const auto r = nelder_mead{}.minimize(nowhere, x0);
    CHECK_FALSE(r.converged);
    CHECK(r.reason == stop_reason::non_finite_start);
    const auto nan = [](const auto&) { return std::numeric_limits<double>::quiet_NaN(); };
    CHECK(nelder_mead{}.minimize(nan, x0).reason == stop_reason::non_finite_start);
    CHECK(finite_difference_bfgs{}.minimize(nan, x0).reason == stop_reason::non_finite_start);
}

TEST_CASE("budgets stop the search and say so", "[optim]") {
    const test_problems::rosenbrock<2> p;
    const auto nm = nelder_mead{.max_evaluations = 50}.minimize(p, p.start());
    CHECK_FALSE(nm.converged);
    CHECK(nm.reason == stop_reason::max_evaluations);
    CHECK(nm.evaluations <= 50 + 3);  // one iteration uses at most n + 1 = 3 evaluations
    const auto bf = bfgs{.max_iterations = 3}.minimize(p, p.start());
    CHECK_FALSE(bf.converged);
    CHECK(bf.reason == stop_reason::max_iterations);
    CHECK(bf.iterations == 3);
    // Even cut short, both went downhill from the start (f(x0) = 24.2).
    CHECK(nm.value < 24.2);
    CHECK(bf.value < 24.2);
}

TEST_CASE("restarts after a collapse do not lose the minimum", "[optim]") {
    const test_problems::rosenbrock<2> p;
    const auto once = nelder_mead{.max_restarts = 0}.minimize(p, p.start());
    const auto twice = nelder_mead{.max_restarts = 2}.minimize(p, p.start());
    CHECK(once.restarts == 0);
    CHECK(twice.restarts >= 1);
    CHECK(twice.value <= once.value);
}

TEST_CASE("a user's random-search policy plugs in", "[optim][concept]") {
    const test_problems::booth p;
    const auto r = random_search{}.minimize(p, p.start());
    // 4000 uniform samples in a 4 x 4 square around (0, 0) reach the basin of (1, 3)
    // only at its edge (the square ends at y = 2): the best value is that of the
    // bounded minimum on y = 2, at x = 1.8 with f = 1.8.
    CHECK(r.x(1) == Approx(2.0).margin(0.1));
    CHECK(r.value == Approx(1.8).margin(0.3));
}

TEST_CASE("nelder_mead holds a coordinate whose bounds are equal and searches the others", "[optim]") {
    // f = (x - 1)^2 + 10 (y - 2)^2 + (z - x)^2 with z held at 0.5: the
    // minimum over (x, y) is x = 0.75, y = 2, f = 0.125 (closed form). A zero
    // edge for z made two vertices coincide: the simplex was flat from the
    // start and stopped far from the minimum.
    const auto f = [](const auto& v) {
        return (v(0) - 1.0) * (v(0) - 1.0) + 10.0 * (v(1) - 2.0) * (v(1) - 2.0) + (v(2) - v(0)) * (v(2) - v(0));
    };
    const box<3> b{vector<double, 3>(-5.0, -5.0, 0.5), vector<double, 3>(5.0, 5.0, 0.5)};
    const auto r = nelder_mead{.tol_x = 1e-10, .tol_f = 1e-14}.minimize(f, vector<double, 3>(3.0, -1.0, 0.5), b);
    CHECK(r.converged);
    CHECK(r.x(2) == 0.5);
    CHECK(r.x(0) == Approx(0.75).margin(1e-7));
    CHECK(r.x(1) == Approx(2.0).margin(1e-7));
    CHECK(r.value == Approx(0.125).margin(1e-12));
    // Every coordinate held: the start is the answer, after one evaluation.
    const box<3> all{vector<double, 3>(1.0, 2.0, 3.0), vector<double, 3>(1.0, 2.0, 3.0)};
    const auto fixed = nelder_mead{}.minimize(f, vector<double, 3>(0.0, 0.0, 0.0), all);
    CHECK(fixed.x == vector<double, 3>(1.0, 2.0, 3.0));
    CHECK(fixed.evaluations == 1);
}

TEST_CASE("bad input is refused with a sentence", "[optim]") {
    const test_problems::booth p;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(nelder_mead{}.minimize(p, vector<double, 2>(nan, 0.0)), std::invalid_argument);
    CHECK_THROWS_AS(bfgs{}.minimize(p, vector<double, 2>(0.0, nan)), std::invalid_argument);
    const box<2> bad{vector<double, 2>(1.0, 0.0), vector<double, 2>(0.0, 1.0)};
    CHECK_THROWS_AS(nelder_mead{}.minimize(p, p.start(), bad), std::invalid_argument);
    CHECK_THROWS_AS(nelder_mead{.tol_x = -1.0}.minimize(p, p.start()), std::invalid_argument);
    // A value-only objective asks for finite differences by its type: bfgs{}
    // refuses it at compile time (tests/compile_fail/bfgs_not_differentiable.cpp).
    const auto plain = [](const Eigen::Vector2d& x) { return x.squaredNorm(); };
    STATIC_REQUIRE_FALSE(DifferentiableObjective<decltype(plain), 2>);
    const auto fd = finite_difference_bfgs{}.minimize(plain, vector<double, 2>(1.0, 1.0));
    CHECK(fd.x.norm() < 1e-6);
    CHECK(fd.evaluations >= 5 * fd.gradient_evaluations);  // 1 + 2N evaluations per gradient
}
}  // namespace optim_optimizers_test
