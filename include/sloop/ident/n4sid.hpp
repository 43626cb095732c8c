#pragma once
// N4SID (Van Overschee & De Moor, Automatica 30(1), 1994): the extended
// observability matrix from the SVD of the oblique projection of the future
// outputs along the future inputs onto the past data, weighted as
// options.weighting says (by default the best-fitting of the plain 1994
// projection, MOESP's and CVA's weights, a stable one before any unstable
// one; result.weighting says which). An unstable model is returned with
// result.stable == false, not thrown. The order is a template parameter: the
// result is a fixed-size model.

#include <sloop/ident/subspace.hpp>

namespace sloop {

// u: N x Nu, y: N x Ny, one row per sample (an Eigen::VectorXd for one channel).
template <int Nx, int Nu = 1, int Ny = 1, class DU, class DY>
[[nodiscard]] subspace_result<Nx, Nu, Ny> n4sid(const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y,
                                                 const subspace_options& options = {}) {
    return detail::subspace_identify<Nx, Nu, Ny>(u, y, options, options.weighting, "n4sid");
}

// From checked data; the model takes the data's sample time.
template <int Nx, int Nu = 1, int Ny = 1>
[[nodiscard]] subspace_result<Nx, Nu, Ny> n4sid(const identification_data& d, subspace_options options = {}) {
    options.dt = d.dt;
    return detail::subspace_identify<Nx, Nu, Ny>(d.u, d.y, options, options.weighting, "n4sid");
}

}  // namespace sloop
