#pragma once
// What every optimizer policy returns: the best point, its value, how much
// work it took, and why it stopped (a converged flag alone hides whether a
// budget ran out or the search met a wall of +inf).

#include <sloop/core/types.hpp>

#include <string_view>

namespace sloop {

enum class stop_reason {
    tolerance,           // simplex size and value spread (or step and change) below the tolerances
    gradient,            // gradient norm below its tolerance
    max_evaluations,     // the evaluation budget ran out
    max_iterations,      // the iteration budget ran out
    line_search_failed,  // no step satisfying the Wolfe conditions along a descent direction
    non_finite_start,    // the objective is +inf or NaN everywhere the search could start
};

[[nodiscard]] constexpr std::string_view to_string(stop_reason r) {
    switch (r) {
        case stop_reason::tolerance: return "tolerance";
        case stop_reason::gradient: return "gradient";
        case stop_reason::max_evaluations: return "max_evaluations";
        case stop_reason::max_iterations: return "max_iterations";
        case stop_reason::line_search_failed: return "line_search_failed";
        case stop_reason::non_finite_start: return "non_finite_start";
    }
    return "unknown";
}

template <int N>
struct optimization_result {
    vector<double, N> x = vector<double, N>::Zero();
    double value = 0.0;
    long evaluations = 0;           // objective values (a value-and-gradient call counts once)
    long gradient_evaluations = 0;  // of which also gave a gradient
    long iterations = 0;
    int restarts = 0;
    bool converged = false;
    stop_reason reason = stop_reason::max_evaluations;
};

}  // namespace sloop
