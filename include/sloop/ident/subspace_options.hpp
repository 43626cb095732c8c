#pragma once
// What N4SID and MOESP take and return: the choice of weighting, the options
// (block rows, feedthrough, x0, sample time, rank threshold) and the result
// (the model, its initial state and the diagnostics of the identification).

#include <sloop/blocks/state_space.hpp>

#include <Eigen/Core>

#include <string_view>

namespace sloop {

// The weights of the projection whose SVD gives the extended observability
// matrix (Van Overschee & De Moor's unifying theorem, Automatica 32(12), 1996;
// MATLAB's n4sid calls the choice N4Weight). All three see the same subspace
// on ideal data; they differ in how noise and coloured inputs bias it.
enum class subspace_weighting {
    none,   // the plain oblique projection of Yf along Uf on the past (W1 = W2 = I)
    moesp,  // W2 removes the future inputs: Yf projected on the complement of Uf
    cva,    // canonical variates: W1 = (Yf P Yf')^(-1/2) as well, P that projector
    automatic,  // all three from one LQ factor; keep the smallest simulation error
};

[[nodiscard]] constexpr std::string_view to_string(subspace_weighting w) {
    switch (w) {
        case subspace_weighting::none: return "none";
        case subspace_weighting::moesp: return "moesp";
        case subspace_weighting::cva: return "cva";
        case subspace_weighting::automatic: return "automatic";
    }
    return "unknown";
}

struct subspace_options {
    // Block rows i of the Hankel matrix (SLICOT's NOBR, Octave's 's'); 0 takes
    // the rule of Octave's control package: min(2 Nx, Nx + 10), capped at
    // floor((N + 1) / (2 (Nu + Ny + 1))) so that the Hankel matrix is tall.
    int block_rows = 0;
    bool feedthrough = false;  // estimate D (Octave's n4sid does; MATLAB's default does not)
    bool estimate_x0 = true;   // false: the record starts at rest, x0 = 0
    double dt = 1.0;           // sample time stored in the model
    double rcond = 0.0;        // relative rank threshold of the pseudo-inverses; 0: machine precision
    // n4sid only (moesp always weighs as MOESP). No weighting wins on every
    // record: on the DaISy robot arm (order 4) the plain projection gives an
    // unstable model and CVA fits 96 %; on the P-885 piezo record the plain
    // one fits best. automatic, the default, computes the three models from
    // the one LQ factor and keeps the one whose simulated output is closest
    // to the data (the criterion goodness_of_fit reports). Where the future
    // outputs are noise-free, CVA's weight does not exist and MOESP's is used.
    subspace_weighting weighting = subspace_weighting::automatic;
};

template <int Nx, int Nu, int Ny>
struct subspace_result {
    discrete_state_space<double, Nx, Nu, Ny> model;
    vector<double, Nx> x0 = vector<double, Nx>::Zero();  // estimated initial state
    Eigen::VectorXd singular_values;                     // of the weighted projection, i*Ny of them
    int block_rows = 0;
    subspace_weighting weighting = subspace_weighting::moesp;  // the one used (never automatic)
    // An unstable model is returned, not thrown, so that it can be seen:
    // stable is false when A has an eigenvalue on or outside the unit circle.
    // Its simulated output grows without bound over a long record (the fit
    // of goodness_of_fit is then -inf or far below 0), so its B, D and x0 are
    // fitted on the first fitted_samples samples only, over which A^k grows
    // by at most about 1e6; a stable model is fitted on the whole record.
    // fitted_samples is 0 (and B, D, x0 are 0) if even that prefix overflowed.
    bool stable = true;
    double spectral_radius = 0.0;  // largest |eigenvalue| of A
    Eigen::Index fitted_samples = 0;
};

}  // namespace sloop
