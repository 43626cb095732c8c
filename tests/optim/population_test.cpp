// The population policies (differential_evolution, cma_es) and multi_start
// against independent answers: the known minima of the test problems, the
// closed-form minima of random shifted and scaled quadratics, Rastrigin's
// global minimum 0 at 0, a wall of +inf, the box, seeds, batches and budgets.
#include <sloop/optim/cma_es.hpp>
#include <sloop/optim/differential_evolution.hpp>
#include <sloop/optim/multi_start.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/optim/test_problems.hpp>

#include <catch2/catch.hpp>

#include <Eigen/QR>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <sstream>
#include <vector>

namespace optim_population {  // the names of this file stay its own in a unity build

using namespace sloop;

static_assert(Optimizer<differential_evolution>);
static_assert(Optimizer<cma_es>);
static_assert(Optimizer<multi_start_policy<nelder_mead>>);
static_assert(Optimizer<multi_start_policy<cma_es>, test_problems::rosenbrock<4>, 4>);

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Modest populations and tight tolerances: accurate minima at a cost that
// keeps this file fast under the sanitizers.
const differential_evolution de_small{.population_size = 20, .max_generations = 5000, .tolerance = 1e-12,
                                      .tolerance_window = 30};

template <class R, int N>
std::string describe(const char* what, const R& r, const vector<double, N>& x_star) {
    std::ostringstream os;
    os << what << ": " << r.evaluations << " evaluations, " << r.iterations << " iterations, stop "
       << to_string(r.reason) << ", |x - x*|_inf = " << (r.x - x_star).cwiseAbs().maxCoeff() << ", f = " << r.value;
    return os.str();
}

template <class Problem, class Policy>
void check_known_minimum(const char* what, const Policy& policy, double tol_x) {
    const Problem p;
    const auto r = policy.minimize(p, Problem::start());
    WARN(describe(what, r, Problem::minimum()));  // the evaluation counts the report quotes
    CHECK(r.converged);
    CHECK(r.reason == stop_reason::tolerance);
    CHECK((r.x - Problem::minimum()).cwiseAbs().maxCoeff() < tol_x);
    CHECK(r.value == Approx(Problem::minimum_value).margin(1e-8));
    CHECK(r.value == static_cast<double>(p(r.x)));  // the reported value is the objective's at x
}

// Rastrigin 2-D: 20 + sum x_i^2 - 10 cos(2 pi x_i), global minimum 0 at 0,
// local minima near every integer point (value ~ sum of their squares).
struct rastrigin {
    template <class V>
    auto operator()(const V& x) const {
        using S = typename V::Scalar;
        S s = S(20.0);
        for (int i = 0; i < 2; ++i) s += x[i] * x[i] - 10.0 * cos(2.0 * std::numbers::pi * x[i]);
        return s;
    }
};

// Counts the calls a policy makes, by kind, and the size of each batch.
struct counting_objective {
    mutable long single_calls = 0;
    mutable std::vector<std::size_t> batch_sizes;
    double operator()(const vector<double, 2>& x) const {
        ++single_calls;
        return test_problems::rosenbrock<2>{}(x);
    }
    void evaluate_batch(std::span<const vector<double, 2>> xs, std::span<double> values) const {
        batch_sizes.push_back(xs.size());
        for (std::size_t i = 0; i < xs.size(); ++i) values[i] = test_problems::rosenbrock<2>{}(xs[i]);
    }
};
static_assert(BatchObjective<counting_objective, 2>);

// Keeps every point it is asked about.
template <class Inner, int N>
struct recording_objective {
    Inner inner;
    std::vector<vector<double, N>>* seen;
    double operator()(const vector<double, N>& x) const {
        seen->push_back(x);
        return static_cast<double>(inner(x));
    }
};

// The independent random stream of the property test.
struct test_random {
    std::mt19937_64 gen;
    double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(gen() >> 11) * 0x1.0p-53; }
};

// f(x) = (x - c)' Q' diag(a) Q (x - c): minimum 0 at c, whatever Q and a.
struct quadratic3 {
    vector<double, 3> c;
    vector<double, 3> a;
    matrix<double, 3, 3> q = matrix<double, 3, 3>::Identity();
    double operator()(const vector<double, 3>& x) const {
        const vector<double, 3> d = q * (x - c);
        return d.dot(a.cwiseProduct(d));
    }
    // The error that a value tolerance controls: |x - c| measured in the metric of f.
    [[nodiscard]] double scaled_error(const vector<double, 3>& x) const {
        return (a.cwiseSqrt().cwiseProduct(q * (x - c))).cwiseAbs().maxCoeff();
    }
};

}  // namespace

TEST_CASE("population policies find the known minima of the test problems", "[optim][population]") {
    using namespace test_problems;
    // DE stops when its best value gained < 1e-12 over 30 generations and
    // the members agree within 1e-12; the best is then within ~1e-7 of the
    // minimum (measured <= 6e-8).
    check_known_minimum<rosenbrock<2>>("DE rosenbrock 2-D", de_small, 1e-6);
    check_known_minimum<booth>("DE booth", de_small, 1e-6);
    check_known_minimum<beale>("DE beale", de_small, 1e-6);
    // 4-D Rosenbrock's curved valley needs a larger population and a longer window.
    check_known_minimum<rosenbrock<4>>("DE rosenbrock 4-D",
                                       differential_evolution{.population_size = 40, .max_generations = 20000,
                                                              .tolerance = 1e-14, .tolerance_window = 60},
                                       1e-6);
    // CMA-ES stops on sigma sqrt(C_ii) < 1e-10 or a value range < 1e-12 (measured <= 1.1e-8).
    check_known_minimum<rosenbrock<2>>("CMA-ES rosenbrock 2-D", cma_es{}, 1e-7);
    check_known_minimum<rosenbrock<4>>("CMA-ES rosenbrock 4-D", cma_es{}, 1e-7);
    check_known_minimum<booth>("CMA-ES booth", cma_es{}, 1e-7);
    check_known_minimum<beale>("CMA-ES beale", cma_es{}, 1e-7);
    check_known_minimum<rosenbrock<2>>("multi_start(nelder_mead, 5) rosenbrock 2-D", multi_start(nelder_mead{}, 5), 1e-4);
    check_known_minimum<beale>("multi_start(nelder_mead, 5) beale", multi_start(nelder_mead{}, 5), 1e-4);

    SECTION("the minimum on an active bound") {
        const bounded_quadratic p;
        const auto b = p.bounds();
        const auto de = de_small.minimize(p, p.start(), b);
        const auto cma = cma_es{}.minimize(p, p.start(), b);
        const auto ms = multi_start(nelder_mead{}, 5).minimize(p, p.start(), b);
        WARN(describe("DE bounded quadratic", de, p.minimum()));
        WARN(describe("CMA-ES bounded quadratic", cma, p.minimum()));
        WARN(describe("multi_start bounded quadratic", ms, p.minimum()));
        CHECK(de.converged);
        CHECK(cma.converged);
        // nelder_mead's best run here ends on a flat simplex against the bound
        // (reason tolerance, converged false): multi_start reports it as it is.
        CHECK(ms.reason == stop_reason::tolerance);
        for (const auto* r : {&de, &cma, &ms}) {
            CHECK(b.contains(r->x));
            CHECK(r->x(0) == Approx(1.0).margin(1e-6));
            CHECK(r->x(1) == Approx(0.5).margin(1e-5));
            CHECK(r->value == Approx(1.0).margin(1e-8));
        }
    }
}

TEST_CASE("random shifted and scaled quadratics: the minimum is the shift", "[optim][population][property]") {
    test_random rng{std::mt19937_64(20240613)};
    int cases = 0;
    for (int kind = 0; kind < 3; ++kind) {
        for (int rep = 0; rep < 2; ++rep) {
            quadratic3 f;
            for (int i = 0; i < 3; ++i) f.c(i) = rng.uniform(-5.0, 5.0);
            if (kind == 0) {  // curvatures 0.5 .. 5
                for (int i = 0; i < 3; ++i) f.a(i) = rng.uniform(0.5, 5.0);
            } else if (kind == 1) {  // badly scaled: one axis per decade band 1e-4 .. 1e4
                f.a = vector<double, 3>(std::pow(10.0, rng.uniform(-4.0, -3.0)), std::pow(10.0, rng.uniform(-1.0, 1.0)),
                                        std::pow(10.0, rng.uniform(3.0, 4.0)));
            } else {  // stiff: eigenvalues 1, 1e3, 1e6 along a random rotation
                f.a = vector<double, 3>(1.0, 1e3, 1e6);
                matrix<double, 3, 3> m;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) m(i, j) = rng.uniform(-1.0, 1.0);
                f.q = Eigen::HouseholderQR<matrix<double, 3, 3>>(m).householderQ();
            }
            vector<double, 3> x0;
            for (int i = 0; i < 3; ++i) x0(i) = rng.uniform(-5.0, 5.0);
            const std::uint64_t seed = 100u + static_cast<std::uint64_t>(cases);
            ++cases;

            const auto cma = cma_es{.seed = seed}.minimize(f, x0);
            INFO("kind " << kind << " rep " << rep << ": CMA-ES " << cma.evaluations << " evaluations, scaled error "
                         << f.scaled_error(cma.x));
            CHECK(cma.converged);
            CHECK(f.scaled_error(cma.x) < 1e-6);  // a value within 1e-12 of the minimum
            CHECK(cma.value < 1e-12);
            if (kind < 2) {
                // DE/rand/1/bin is not rotation invariant; on the axis-aligned
                // cases it must reach the minimum too.
                const auto de = differential_evolution{.population_size = 20, .max_generations = 5000,
                                                       .tolerance = 1e-14, .tolerance_window = 30, .seed = seed}
                                    .minimize(f, x0);
                INFO("DE " << de.evaluations << " evaluations, scaled error " << f.scaled_error(de.x));
                CHECK(de.converged);
                CHECK(f.scaled_error(de.x) < 1e-6);
                CHECK(de.value < 1e-12);
            }
        }
    }
    CHECK(cases == 6);
}

TEST_CASE("Rastrigin: DE and multi_start find the global minimum a single nelder_mead misses",
          "[optim][population][multimodal]") {
    const rastrigin f;
    const vector<double, 2> x0(3.1, -2.2);
    const box<2> wide{vector<double, 2>(-5.12, -5.12), vector<double, 2>(5.12, 5.12)};
    const box<2> narrow{vector<double, 2>(-2.0, -2.0), vector<double, 2>(2.0, 2.0)};

    // One simplex from x0 settles in the local minimum it starts near.
    const auto nm_wide = nelder_mead{}.minimize(f, x0, wide);
    const auto nm_narrow = nelder_mead{}.minimize(f, x0, narrow);
    CHECK(nm_wide.converged);
    CHECK(nm_wide.value > 0.9);  // the global minimum is 0; the nearest local ones are ~1 and above
    CHECK(nm_narrow.value > 0.9);

    // DE with 20 members over the usual domain [-5.12, 5.12]^2, eight seeds:
    // each reaches 0 (measured: 8 of 8).
    int de_found = 0, ms_found = 0;
    for (std::uint64_t s = 1; s <= 8; ++s) {
        const auto de = differential_evolution{.population_size = 20, .tolerance = 1e-10, .tolerance_window = 30, .seed = s}
                            .minimize(f, x0, wide);
        if (de.value < 1e-8 && de.x.cwiseAbs().maxCoeff() < 1e-4) ++de_found;
        // Twenty simplexes from a Latin hypercube over [-2, 2]^2 (basins of
        // width 1: one start in four lands in the global one's square).
        const auto ms = multi_start(nelder_mead{}, 20, s).minimize(f, x0, narrow);
        CHECK(ms.restarts == 20);
        if (ms.value < 1e-8 && ms.x.cwiseAbs().maxCoeff() < 1e-4) ++ms_found;
    }
    WARN("Rastrigin: DE found 0 with " << de_found << " of 8 seeds, multi_start(nelder_mead, 20) with " << ms_found);
    CHECK(de_found == 8);
    CHECK(ms_found >= 6);  // measured: 7 of 8
    // And with the default seeds.
    CHECK(differential_evolution{}.minimize(f, x0, wide).value < 1e-4);
    CHECK(multi_start(nelder_mead{}, 20).minimize(f, x0, narrow).value < 1e-8);
}

TEST_CASE("+inf and NaN (unstable candidates) are walls, never results", "[optim][population][inf]") {
    // (x - 2)^2 + (y - 0.5)^2, +inf for x > 1: the minimum against the wall is (1, 0.5), value 1.
    const auto walled = [](const vector<double, 2>& x) {
        if (x(0) > 1.0) return inf;
        return (x(0) - 2.0) * (x(0) - 2.0) + (x(1) - 0.5) * (x(1) - 0.5);
    };
    const vector<double, 2> x0(-1.0, -1.0);
    const auto de = de_small.minimize(walled, x0);
    const auto cma = cma_es{}.minimize(walled, x0);
    const auto ms = multi_start(nelder_mead{}, 6).minimize(walled, x0);
    for (const auto* r : {&de, &cma, &ms}) {
        CHECK(std::isfinite(r->value));
        CHECK(r->x(0) <= 1.0);
        CHECK(r->x(0) == Approx(1.0).margin(1e-3));
        CHECK(r->x(1) == Approx(0.5).margin(1e-3));
        CHECK(r->value == Approx(1.0).margin(2e-3));
    }
    // A start on the wrong side: the population finds the finite side.
    const auto from_wall = de_small.minimize(walled, vector<double, 2>(1.5, 0.0));
    CHECK(std::isfinite(from_wall.value));
    CHECK(from_wall.value == Approx(1.0).margin(2e-3));
    const auto cma_wall = cma_es{}.minimize(walled, vector<double, 2>(1.2, 0.0));
    CHECK(std::isfinite(cma_wall.value));

    // NaN ranks as +inf: a NaN band on y > 2 does not capture the search.
    const auto nan_band = [](const vector<double, 2>& x) {
        return x(1) > 2.0 ? std::numeric_limits<double>::quiet_NaN() : test_problems::booth{}(x);
    };
    const auto dn = de_small.minimize(nan_band, vector<double, 2>(0.0, 0.0));
    CHECK(std::isfinite(dn.value));
    CHECK(dn.x(1) <= 2.0);
    // Booth on y <= 2 (convex, the bound active): on y = 2, (x - 3)^2 + (2x - 3)^2 is least at x = 1.8, f = 1.8.
    CHECK(dn.x(0) == Approx(1.8).margin(1e-3));
    CHECK(dn.value == Approx(1.8).margin(5e-3));
    const auto nowhere = [](const vector<double, 2>&) { return inf; };
    const auto nan = [](const vector<double, 2>&) { return std::numeric_limits<double>::quiet_NaN(); };
    for (const auto& r : {de_small.minimize(nowhere, x0), cma_es{}.minimize(nowhere, x0),
                         multi_start(nelder_mead{}, 4).minimize(nowhere, x0), de_small.minimize(nan, x0),
                         cma_es{}.minimize(nan, x0), multi_start(cma_es{}, 4).minimize(nan, x0)}) {
        CHECK_FALSE(r.converged);
        CHECK(r.reason == stop_reason::non_finite_start);
    }
}

TEST_CASE("no evaluated point leaves the box", "[optim][population][bounds]") {
    // Rosenbrock in a box that cuts its valley: the minimum (1, 1) is outside.
    const box<2> b{vector<double, 2>(-0.5, -2.0), vector<double, 2>(0.8, 0.6)};
    std::vector<vector<double, 2>> seen;
    const recording_objective<test_problems::rosenbrock<2>, 2> f{{}, &seen};
    const vector<double, 2> x0(-0.3, 0.5);
    const auto check_all = [&](const char* who, const auto& r) {
        INFO(who << ": " << seen.size() << " points");
        CHECK(static_cast<long>(seen.size()) == r.evaluations);
        long outside = 0;
        for (const auto& x : seen) outside += b.contains(x) ? 0 : 1;
        CHECK(outside == 0);
        CHECK(b.contains(r.x));
        seen.clear();
    };
    const auto de = de_small.minimize(f, x0, b);
    check_all("DE", de);
    const auto cma = cma_es{}.minimize(f, x0, b);
    check_all("CMA-ES", cma);
    const auto ms = multi_start(nelder_mead{}, 5).minimize(f, x0, b);
    check_all("multi_start", ms);
    // All three agree on the bounded minimum, which lies on y = 0.6 (the
    // valley y = x^2 crosses it at x = 0.775 < 0.8).
    CHECK(de.x(1) == Approx(0.6).margin(1e-6));
    CHECK(cma.x(1) == Approx(0.6).margin(1e-6));
    CHECK(de.value == Approx(cma.value).margin(1e-8));
    CHECK(ms.value == Approx(cma.value).margin(1e-7));
    // A start outside the box is projected first.
    CHECK(b.contains(cma_es{}.minimize(f, vector<double, 2>(5.0, -7.0), b).x));
    seen.clear();
}

TEST_CASE("a seed fixes the search bit for bit", "[optim][population]") {
    const test_problems::rosenbrock<2> p;
    const auto de1 = de_small.minimize(p, p.start());
    const auto de2 = de_small.minimize(p, p.start());
    CHECK(de1.x == de2.x);
    CHECK(de1.value == de2.value);
    CHECK(de1.evaluations == de2.evaluations);
    auto other = de_small;
    other.seed = 99;
    CHECK(other.minimize(p, p.start()).x != de1.x);  // another stream, another path (same minimum)

    const auto c1 = cma_es{.seed = 3}.minimize(p, p.start());
    const auto c2 = cma_es{.seed = 3}.minimize(p, p.start());
    CHECK(c1.x == c2.x);
    CHECK(c1.value == c2.value);
    CHECK(cma_es{.seed = 4}.minimize(p, p.start()).x != c1.x);

    const box<2> b{vector<double, 2>(-2.0, -2.0), vector<double, 2>(2.0, 2.0)};
    const auto m1 = multi_start(nelder_mead{}, 6, 11).minimize(p, p.start(), b);
    const auto m2 = multi_start(nelder_mead{}, 6, 11).minimize(p, p.start(), b);
    CHECK(m1.x == m2.x);
    CHECK(m1.evaluations == m2.evaluations);
}

TEST_CASE("each generation is one batch", "[optim][population][batch]") {
    const counting_objective f;
    const vector<double, 2> x0(-1.2, 1.0);
    SECTION("differential_evolution: the initial population, then one batch a generation") {
        const auto r = differential_evolution{.population_size = 12, .max_generations = 40}.minimize(f, x0);
        CHECK(f.single_calls == 0);
        CHECK(static_cast<long>(f.batch_sizes.size()) == r.iterations + 1);
        for (const auto n : f.batch_sizes) CHECK(n == 12u);
        CHECK(r.evaluations == 12 * (r.iterations + 1));
    }
    SECTION("cma_es: x0 joins the first generation, then one batch a generation") {
        const auto r = cma_es{.max_iterations = 30}.minimize(f, x0);
        const auto lam = static_cast<std::size_t>(cma_es::default_lambda(2));
        CHECK(lam == 6u);  // 4 + floor(3 ln 2)
        CHECK(f.single_calls == 0);
        CHECK(static_cast<long>(f.batch_sizes.size()) == r.iterations);
        REQUIRE_FALSE(f.batch_sizes.empty());
        CHECK(f.batch_sizes.front() == lam + 1);
        for (std::size_t k = 1; k < f.batch_sizes.size(); ++k) CHECK(f.batch_sizes[k] == lam);
        CHECK(r.evaluations == 6 * r.iterations + 1);
    }
    SECTION("multi_start: the starts in one batch, then each run's own") {
        const auto r = multi_start(differential_evolution{.population_size = 8, .max_generations = 15}, 4).minimize(f, x0);
        CHECK(f.single_calls == 0);
        CHECK(r.restarts == 4);
        REQUIRE_FALSE(f.batch_sizes.empty());
        CHECK(f.batch_sizes.front() == 4u);
        // 1 batch of starts + per run (1 initial population + its generations).
        CHECK(static_cast<long>(f.batch_sizes.size()) == 1 + r.restarts + r.iterations);
        CHECK(r.evaluations == 4 + 8 * (r.restarts + r.iterations));
    }
}

TEST_CASE("population methods: budgets stop the search and say so", "[optim][population]") {
    const test_problems::rosenbrock<2> p;  // f(x0) = 24.2
    const auto de = differential_evolution{.population_size = 20, .max_evaluations = 500}.minimize(p, p.start());
    CHECK_FALSE(de.converged);
    CHECK(de.reason == stop_reason::max_evaluations);
    CHECK(de.evaluations <= 500);
    CHECK(de.evaluations > 500 - 20);  // it stops only when one more generation would not fit
    const auto deg = differential_evolution{.population_size = 20, .max_generations = 3}.minimize(p, p.start());
    CHECK(deg.reason == stop_reason::max_iterations);
    CHECK(deg.iterations == 3);
    CHECK(deg.evaluations == 80);

    const auto cma = cma_es{.max_evaluations = 100}.minimize(p, p.start());
    CHECK_FALSE(cma.converged);
    CHECK(cma.reason == stop_reason::max_evaluations);
    CHECK(cma.evaluations <= 100);
    const auto cmi = cma_es{.max_iterations = 5}.minimize(p, p.start());
    CHECK(cmi.reason == stop_reason::max_iterations);
    CHECK(cmi.iterations == 5);
    // Cut short, each still went downhill from the start.
    CHECK(de.value < 24.2);
    CHECK(cma.value < 24.2);
    CHECK(cmi.value < 24.2);
}

TEST_CASE("multi_start: a Latin hypercube of starts, keep, and the sums", "[optim][population]") {
    const box<2> b{vector<double, 2>(-1.0, 10.0), vector<double, 2>(3.0, 12.0)};
    const vector<double, 2> x0(0.0, 11.0);
    const auto ms = multi_start(nelder_mead{}, 9, 42);
    const auto pts = ms.start_points<2>(x0, b);
    REQUIRE(pts.size() == 9u);
    CHECK(pts[0] == x0);
    // One of the 8 points in each of the 8 strata of each coordinate.
    for (int i = 0; i < 2; ++i) {
        std::vector<int> hits(8, 0);
        for (std::size_t k = 1; k < pts.size(); ++k) {
            CHECK(b.contains(pts[k]));
            const double t = (pts[k](i) - b.lower(i)) / (b.upper(i) - b.lower(i)) * 8.0;
            ++hits[static_cast<std::size_t>(std::floor(t))];
        }
        for (const int h : hits) CHECK(h == 1);
    }
    const test_problems::booth p;
    const auto all = ms.minimize(p, x0, b);
    auto three = ms;
    three.keep = 3;
    const auto some = three.minimize(p, x0, b);
    CHECK(all.restarts == 9);
    CHECK(some.restarts == 3);
    CHECK(some.evaluations < all.evaluations);
    // Booth's minimum (1, 3) is outside; on y >= 10 it is at the bound y = 10:
    // d/dx [(x + 13)^2 + (2x + 5)^2] = 0 -> x = -23/5 -> -1 (the bound), f = 12^2 + 3^2 = 153.
    CHECK(all.x(1) == Approx(10.0).margin(1e-6));
    CHECK(all.x(0) == Approx(-1.0).margin(1e-6));
    CHECK(all.value == Approx(153.0).margin(1e-6));
    // The sum of the runs: more than one run's worth.
    CHECK(all.evaluations > nelder_mead{}.minimize(p, x0, b).evaluations);
}

TEST_CASE("a coordinate whose bounds are equal is held", "[optim][population][bounds]") {
    // (x - 1)^2 + 10 (y - 2)^2 + (z - x)^2 with z held at 0.5: minimum
    // x = 0.75, y = 2, f = 0.125 (closed form).
    const auto f = [](const vector<double, 3>& v) {
        return (v(0) - 1.0) * (v(0) - 1.0) + 10.0 * (v(1) - 2.0) * (v(1) - 2.0) + (v(2) - v(0)) * (v(2) - v(0));
    };
    const box<3> b{vector<double, 3>(-5.0, -5.0, 0.5), vector<double, 3>(5.0, 5.0, 0.5)};
    const vector<double, 3> x0(3.0, -1.0, 0.5);
    const auto cma = cma_es{}.minimize(f, x0, b);
    const auto de = de_small.minimize(f, x0, b);
    for (const auto* r : {&cma, &de}) {
        CHECK(r->converged);
        CHECK(r->x(2) == 0.5);
        CHECK(r->x(0) == Approx(0.75).margin(1e-7));
        CHECK(r->x(1) == Approx(2.0).margin(1e-7));
        CHECK(r->value == Approx(0.125).margin(1e-12));
    }
    const box<3> all{vector<double, 3>(1.0, 2.0, 3.0), vector<double, 3>(1.0, 2.0, 3.0)};
    const auto fixed = cma_es{}.minimize(f, vector<double, 3>(0.0, 0.0, 0.0), all);
    CHECK(fixed.x == vector<double, 3>(1.0, 2.0, 3.0));
    CHECK(fixed.evaluations == 1);
}

TEST_CASE("bad options are refused with a sentence that names them", "[optim][population]") {
    const test_problems::booth p;
    const vector<double, 2> x0(0.0, 0.0);
    REQUIRE_THROWS_WITH(differential_evolution{.population_size = 3}.minimize(p, x0), Catch::Contains("population_size"));
    REQUIRE_THROWS_WITH(differential_evolution{.crossover_rate = 1.5}.minimize(p, x0), Catch::Contains("crossover_rate"));
    REQUIRE_THROWS_WITH(differential_evolution{.differential_weight = 0.0}.minimize(p, x0),
                        Catch::Contains("differential_weight"));
    REQUIRE_THROWS_WITH(differential_evolution{.tolerance = -1.0}.minimize(p, x0), Catch::Contains("tolerance"));
    REQUIRE_THROWS_WITH(differential_evolution{.max_evaluations = 0}.minimize(p, x0), Catch::Contains("max_evaluations"));
    REQUIRE_THROWS_WITH(differential_evolution{.initial_spread = 0.0}.minimize(p, x0), Catch::Contains("initial_spread"));
    REQUIRE_THROWS_WITH(cma_es{.lambda = 1}.minimize(p, x0), Catch::Contains("lambda"));
    REQUIRE_THROWS_WITH(cma_es{.initial_sigma = -0.3}.minimize(p, x0), Catch::Contains("initial_sigma"));
    REQUIRE_THROWS_WITH(cma_es{.tol_x = std::numeric_limits<double>::quiet_NaN()}.minimize(p, x0),
                        Catch::Contains("tol_x"));
    REQUIRE_THROWS_WITH(cma_es{.max_iterations = 0}.minimize(p, x0), Catch::Contains("max_iterations"));
    REQUIRE_THROWS_WITH(multi_start(nelder_mead{}, 0).minimize(p, x0), Catch::Contains("starts"));
    auto ms = multi_start(nelder_mead{}, 4);
    ms.keep = 5;
    REQUIRE_THROWS_WITH(ms.minimize(p, x0), Catch::Contains("keep"));
    // The inner policy's own check still runs.
    REQUIRE_THROWS_WITH(multi_start(cma_es{.lambda = 1}, 3).minimize(p, x0), Catch::Contains("lambda"));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(cma_es{}.minimize(p, vector<double, 2>(nan, 0.0)), std::invalid_argument);
    CHECK_THROWS_AS(differential_evolution{}.minimize(p, vector<double, 2>(0.0, nan)), std::invalid_argument);
    const box<2> bad{vector<double, 2>(1.0, 0.0), vector<double, 2>(0.0, 1.0)};
    CHECK_THROWS_AS(cma_es{}.minimize(p, x0, bad), std::invalid_argument);
}

}  // namespace optim_population
