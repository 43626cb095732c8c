#pragma once
// PO-MOESP (Verhaegen, Automatica 30(1), 1994): the extended observability
// matrix from the SVD of the future outputs projected onto the orthogonal
// complement of the future inputs, instrumented by the past data.
// The order is a template parameter: the result is a fixed-size model. An
// unstable model is returned with result.stable == false, not thrown.

#include <sloop/ident/subspace.hpp>

namespace sloop {

// u: N x Nu, y: N x Ny, one row per sample (an Eigen::VectorXd for one channel).
template <int Nx, int Nu = 1, int Ny = 1, class DU, class DY>
[[nodiscard]] subspace_result<Nx, Nu, Ny> moesp(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y,
                                                 const subspace_options& options = {}) {
    return detail::subspace_identify<Nx, Nu, Ny>(u, y, options, subspace_weighting::moesp, "moesp");
}

// From checked data; the model takes the data's sample time.
template <int Nx, int Nu = 1, int Ny = 1>
[[nodiscard]] subspace_result<Nx, Nu, Ny> moesp(const identification_data& d, subspace_options options = {}) {
    options.dt = d.dt;
    return detail::subspace_identify<Nx, Nu, Ny>(d.u, d.y, options, subspace_weighting::moesp, "moesp");
}

}  // namespace sloop
