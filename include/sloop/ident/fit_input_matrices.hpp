#pragma once
// The input matrices B and D and the initial state x0 of a discrete model
// whose A and C are known, by linear least squares on the SIMULATED output:
// y[k] is linear in (x0, B, D) once A and C are fixed, so the
// simulation-error optimum over these parameters is one QR solve. This is
// how subspace methods finish.

#include <sloop/ident/data.hpp>

#include <Eigen/QR>

#include <array>
#include <stdexcept>

namespace sloop {

template <int Nx, int Nu, int Ny>
struct fit_input_matrices_result {
    matrix<double, Nx, Nu> B = matrix<double, Nx, Nu>::Zero();
    matrix<double, Ny, Nu> D = matrix<double, Ny, Nu>::Zero();
    vector<double, Nx> x0 = vector<double, Nx>::Zero();
};

// u: N x Nu, y: N x Ny. feedthrough = false keeps D = 0; estimate_x0 = false
// keeps x0 = 0 (data that start at rest).
template <int Nx, int Nu, int Ny, class DU, class DY>
[[nodiscard]] fit_input_matrices_result<Nx, Nu, Ny> fit_input_matrices(const matrix<double, Nx, Nx>& A,
                                                                       const matrix<double, Ny, Nx>& C,
                                                                       const Eigen::MatrixBase<DU>& u,
                                                                       const Eigen::MatrixBase<DY>& y,
                                                                       bool feedthrough = false,
                                                                       bool estimate_x0 = true) {
    detail::check_io(u, y, 2, "fit_input_matrices");
    if (u.cols() != Nu || y.cols() != Ny)
        throw std::invalid_argument(
            "fit_input_matrices: the data channels do not match the model's inputs and outputs");
    const Eigen::Index n = u.rows();
    const Eigen::Index n_x0 = estimate_x0 ? Nx : 0;
    const Eigen::Index n_b = Nx * Nu;
    const Eigen::Index n_d = feedthrough ? Ny * Nu : 0;
    const Eigen::Index np = n_x0 + n_b + n_d;
    if (n * Ny < np)
        throw std::invalid_argument("fit_input_matrices: fewer output samples than parameters to estimate");

    // Row k*Ny + r of phi is output r at sample k; each column is the output
    // caused by one unit parameter.
    Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n * Ny, np);
    matrix<double, Nx, Nx> free = matrix<double, Nx, Nx>::Identity();
    std::array<matrix<double, Nx, Nx>, static_cast<std::size_t>(Nu)> forced{};
    for (auto& z : forced) z.setZero();
    for (Eigen::Index k = 0; k < n; ++k) {
        auto rows = phi.middleRows(k * Ny, Ny);
        if (estimate_x0) rows.leftCols(Nx).noalias() = C.lazyProduct(free);
        for (int j = 0; j < Nu; ++j) {
            auto& z = forced[static_cast<std::size_t>(j)];
            rows.middleCols(n_x0 + j * Nx, Nx).noalias() = C.lazyProduct(z);
            const matrix<double, Nx, Nx> next = A.lazyProduct(z);  // coefficient-wise: no aliasing temporary
            z = next;
            z.diagonal().array() += u(k, j);
        }
        if (feedthrough)
            for (int j = 0; j < Nu; ++j)
                for (int r = 0; r < Ny; ++r) rows(r, n_x0 + n_b + j * Ny + r) = u(k, j);
        if (estimate_x0) {
            const matrix<double, Nx, Nx> next = A.lazyProduct(free);
            free = next;
        }
    }
    if (!phi.allFinite())
        throw std::domain_error("fit_input_matrices: the simulated responses overflow; A is unstable over this record");

    // Equilibrate the columns: free and forced responses differ by orders of
    // magnitude, and the rank decision must not depend on units.
    Eigen::VectorXd scale = phi.colwise().norm().transpose();
    for (Eigen::Index c = 0; c < np; ++c) scale(c) = scale(c) > 0.0 ? scale(c) : 1.0;
    phi = phi * scale.cwiseInverse().asDiagonal();
    Eigen::VectorXd rhs(n * Ny);
    for (Eigen::Index k = 0; k < n; ++k)
        for (int r = 0; r < Ny; ++r) rhs(k * Ny + r) = y(k, r);
    // phi = Q R by blocked Householder QR (phi is tall: N Ny rows, a few
    // dozen columns), then the rank-revealing minimum-norm solve on the small
    // R: the same solution as a complete orthogonal decomposition of phi,
    // whose column pivoting cannot be blocked and cost three times as much.
    Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(phi);  // in place
    const Eigen::VectorXd qtb = (qr.householderQ().transpose() * rhs).head(np);
    const Eigen::MatrixXd rfac = qr.matrixQR().topRows(np).template triangularView<Eigen::Upper>();
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(rfac);
    cod.setThreshold(1e-12);
    const Eigen::VectorXd theta = cod.solve(qtb).cwiseQuotient(scale);

    fit_input_matrices_result<Nx, Nu, Ny> e;
    if (estimate_x0) e.x0 = theta.head(Nx);
    for (int j = 0; j < Nu; ++j) e.B.col(j) = theta.segment(n_x0 + j * Nx, Nx);
    if (feedthrough)
        for (int j = 0; j < Nu; ++j)
            for (int r = 0; r < Ny; ++r) e.D(r, j) = theta(n_x0 + n_b + j * Ny + r);
    return e;
}

// The names before issue 16 (header ident/bd_x0.hpp), kept for one release
// (README, changelog).
template <int Nx, int Nu, int Ny>
using bd_x0_estimate [[deprecated("use fit_input_matrices_result")]] = fit_input_matrices_result<Nx, Nu, Ny>;

template <int Nx, int Nu, int Ny, class DU, class DY>
[[deprecated("use fit_input_matrices")]] [[nodiscard]] fit_input_matrices_result<Nx, Nu, Ny> estimate_bd_x0(
    const matrix<double, Nx, Nx>& A, const matrix<double, Ny, Nx>& C, const Eigen::MatrixBase<DU>& u,
    const Eigen::MatrixBase<DY>& y, bool feedthrough = false, bool estimate_x0 = true) {
    return fit_input_matrices<Nx, Nu, Ny>(A, C, u, y, feedthrough, estimate_x0);
}

}  // namespace sloop
