// wolfe_line_search (optim/line_search.hpp), the line search under bfgs
// (issue 16, item 5). Every accepted step is checked against the strong
// Wolfe conditions computed here, on lines where the minimizer is known in
// closed form, where the first trial overshoots or undershoots by decades,
// and where the function stops being finite part of the way.
#include <sloop/optim/line_search.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace optim_line_search_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

// The strong Wolfe conditions, written out.
bool strong_wolfe(const line_point& p, const line_point& p0, const wolfe_line_search_options& o) {
    return p.value <= p0.value + o.c1 * p.step * p0.slope && std::abs(p.slope) <= -o.c2 * p0.slope;
}

}  // namespace

TEST_CASE("a quadratic line: the step satisfies strong Wolfe, and c2 -> 0 finds its minimizer", "[optim][line_search]") {
    // phi(t) = (t - 3)^2 - 9: slope -6 at 0, minimizer t = 3.
    const auto phi = [](double t) { return line_point{t, (t - 3.0) * (t - 3.0) - 9.0, 2.0 * (t - 3.0)}; };
    const line_point p0 = phi(0.0);
    for (const double first : {1e-4, 0.1, 1.0, 3.0, 50.0, 1e4}) {
        const wolfe_line_search_options o{};
        const auto r = wolfe_line_search(phi, p0, first, o);
        INFO("first step " << first);
        CHECK(r.satisfied);
        CHECK(strong_wolfe(r.best, p0, o));
        CHECK(r.evaluations <= o.max_evaluations);
        // A tight curvature condition pins the step to the minimizer: |phi'| <= 0.6 c2.
        const wolfe_line_search_options tight{.c2 = 1e-6};
        const auto t = wolfe_line_search(phi, p0, first, tight);
        CHECK(t.satisfied);
        CHECK(t.best.step == Approx(3.0).margin(1e-6));
    }
}

TEST_CASE("a non-quadratic line needs the zoom: exp(t) - 4 t", "[optim][line_search]") {
    // phi'(t) = exp(t) - 4: minimizer ln 4; from t = 0 the slope is -3.
    const auto phi = [](double t) { return line_point{t, std::exp(t) - 4.0 * t, std::exp(t) - 4.0}; };
    const line_point p0 = phi(0.0);
    const wolfe_line_search_options o{.c2 = 0.1};
    const auto r = wolfe_line_search(phi, p0, 10.0, o);  // overshoots into the steep exponential
    CHECK(r.satisfied);
    CHECK(strong_wolfe(r.best, p0, o));
    CHECK(std::abs(r.best.slope) <= 0.3);
    CHECK(std::abs(r.best.step - std::log(4.0)) < 0.2);
}

TEST_CASE("a line that stops being finite: the step is cut back to where it is", "[optim][line_search]") {
    // Finite only for t < 0.5 (an unstable candidate beyond), minimizer at 2 out of reach.
    const double inf = std::numeric_limits<double>::infinity();
    const auto phi = [&](double t) {
        if (t >= 0.5) return line_point{t, inf, std::numeric_limits<double>::quiet_NaN()};
        return line_point{t, (t - 2.0) * (t - 2.0), 2.0 * (t - 2.0)};
    };
    const line_point p0 = phi(0.0);
    const auto r = wolfe_line_search(phi, p0, 1.0);
    CHECK(std::isfinite(r.best.value));
    CHECK(r.best.step > 0.0);
    CHECK(r.best.step < 0.5);
    CHECK(r.best.value < p0.value);  // it still went downhill
}

TEST_CASE("the evaluation budget is kept", "[optim][line_search]") {
    int calls = 0;
    // A slope that never flattens enough for c2 = 1e-12: the search must stop by its budget.
    const auto phi = [&](double t) {
        ++calls;
        return line_point{t, -t - std::sin(10.0 * t) * 0.01, -1.0 - 0.1 * std::cos(10.0 * t)};
    };
    const wolfe_line_search_options o{.c2 = 1e-12, .max_step = 100.0, .max_evaluations = 25};
    const auto r = wolfe_line_search(phi, phi(0.0), 1.0, o);
    CHECK_FALSE(r.satisfied);
    CHECK(r.evaluations <= 25);
    CHECK(calls <= 26);
    CHECK(std::isfinite(r.best.value));
}

}  // namespace optim_line_search_test
