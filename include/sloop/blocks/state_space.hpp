#pragma once
// Continuous-time linear state-space model dx/dt = A x + B u, y = C x + D u,
// with its sizes as template parameters.

#include <sloop/blocks/static_blocks.hpp>
#include <sloop/core/concepts.hpp>

namespace sloop {

template <class S, int Nx, int Nu, int Ny>
struct state_space {
    static_assert(Nx > 0 && Nu > 0 && Ny > 0, "state_space sizes must be positive");
    using scalar_type = S;
    using state_type = vector<S, Nx>;
    static constexpr int states = Nx;
    static constexpr int inputs = Nu;
    static constexpr int outputs = Ny;

    matrix<S, Nx, Nx> A = matrix<S, Nx, Nx>::Zero();
    matrix<S, Nx, Nu> B = matrix<S, Nx, Nu>::Zero();
    matrix<S, Ny, Nx> C = matrix<S, Ny, Nx>::Zero();
    matrix<S, Ny, Nu> D = matrix<S, Ny, Nu>::Zero();

    [[nodiscard]] state_type initial_state() const { return state_type::Zero(); }

    [[nodiscard]] state_type derivative(const state_type& x, const vector<S, Nu>& u) const {
        return A * x + B * u;
    }
    [[nodiscard]] vector<S, Ny> output(const state_type& x, const vector<S, Nu>& u) const {
        return C * x + D * u;
    }

    // Checked once where a loop or a cost is built (never per step).
    void validate() const {
        detail::require_finite_entries("state_space", "A", A, "a finite entry (the state matrix)");
        detail::require_finite_entries("state_space", "B", B, "a finite entry (the input matrix)");
        detail::require_finite_entries("state_space", "C", C, "a finite entry (the output matrix)");
        detail::require_finite_entries("state_space", "D", D, "a finite entry (the feedthrough matrix)");
    }

    // The same model on another scalar (float, or an automatic-differentiation type).
    template <class T>
    [[nodiscard]] state_space<T, Nx, Nu, Ny> cast() const {
        return {A.template cast<T>(), B.template cast<T>(), C.template cast<T>(), D.template cast<T>()};
    }
};

// Discrete-time counterpart x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k],
// what exact discretization and identification produce.
template <class S, int Nx, int Nu, int Ny>
struct discrete_state_space {
    using scalar_type = S;
    using state_type = vector<S, Nx>;
    static constexpr int states = Nx;
    static constexpr int inputs = Nu;
    static constexpr int outputs = Ny;

    matrix<S, Nx, Nx> A = matrix<S, Nx, Nx>::Zero();
    matrix<S, Nx, Nu> B = matrix<S, Nx, Nu>::Zero();
    matrix<S, Ny, Nx> C = matrix<S, Ny, Nx>::Zero();
    matrix<S, Ny, Nu> D = matrix<S, Ny, Nu>::Zero();
    S dt = S(1);

    [[nodiscard]] state_type initial_state() const { return state_type::Zero(); }
    [[nodiscard]] state_type next(const state_type& x, const vector<S, Nu>& u) const { return A * x + B * u; }
    void validate() const {
        detail::require_finite_entries("discrete_state_space", "A", A, "a finite entry (the state matrix)");
        detail::require_finite_entries("discrete_state_space", "B", B, "a finite entry (the input matrix)");
        detail::require_finite_entries("discrete_state_space", "C", C, "a finite entry (the output matrix)");
        detail::require_finite_entries("discrete_state_space", "D", D, "a finite entry (the feedthrough matrix)");
        detail::require_sample_time("discrete_state_space", "dt", dt);
    }
    [[nodiscard]] vector<S, Ny> output(const state_type& x, const vector<S, Nu>& u) const {
        return C * x + D * u;
    }
};

}  // namespace sloop
