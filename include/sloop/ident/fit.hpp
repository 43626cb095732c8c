#pragma once
// Simulated output of a discrete model from a given initial state, and the
// goodness of fit that MATLAB's compare and SIPPY report, the NRMSE fit in
// percent: 100 (1 - ||y - yhat|| / ||y - mean(y)||), yhat simulated, not
// predicted (100 is a perfect fit; it has no lower bound).

#include <sloop/blocks/state_space.hpp>
#include <sloop/ident/data.hpp>

#include <limits>
#include <stdexcept>

namespace sloop {

// Output of x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] from x[0] = x0;
// u is N x Nu (one row per sample). The state stays fixed-size.
template <class S, int Nx, int Nu, int Ny, class DU>
[[nodiscard]] Eigen::Matrix<S, Eigen::Dynamic, Ny> simulate_output(const discrete_state_space<S, Nx, Nu, Ny>& m,
                                                                   const vector<S, Nx>& x0,
                                                                   const Eigen::MatrixBase<DU>& u) {
    if (u.cols() != Nu)
        throw std::invalid_argument("simulate_output: the input has " + std::to_string(u.cols()) +
                                    " columns, the model has " + std::to_string(Nu) + " inputs");
    Eigen::Matrix<S, Eigen::Dynamic, Ny> y(u.rows(), Ny);
    vector<S, Nx> x = x0;
    for (Eigen::Index k = 0; k < u.rows(); ++k) {
        const vector<S, Nu> uk = u.row(k).transpose().template cast<S>();
        y.row(k) = (m.C * x + m.D * uk).transpose();
        x = m.A * x + m.B * uk;
    }
    return y;
}

// Per-channel goodness of fit of yhat against y (both N x Ny), in percent.
template <class DY, class DH>
[[nodiscard]] Eigen::VectorXd goodness_of_fit_per_output(const Eigen::MatrixBase<DY>& y,
                                                          const Eigen::MatrixBase<DH>& yhat) {
    if (y.rows() != yhat.rows() || y.cols() != yhat.cols())
        throw std::invalid_argument("goodness_of_fit: the measured and the model outputs differ in size");
    if (y.rows() < 2) throw std::invalid_argument("goodness_of_fit: at least two samples are needed");
    Eigen::VectorXd f(y.cols());
    for (Eigen::Index j = 0; j < y.cols(); ++j) {
        const Eigen::VectorXd yj = y.col(j).template cast<double>();
        const double spread = (yj.array() - yj.mean()).matrix().norm();
        if (!(spread > 0.0))
            throw std::domain_error("goodness_of_fit: output channel " + std::to_string(j) +
                                    " is constant, the NRMSE fit is undefined");
        const double err = (yj - yhat.col(j).template cast<double>()).norm();
        f(j) = std::isfinite(err) ? 100.0 * (1.0 - err / spread) : -std::numeric_limits<double>::infinity();
    }
    return f;
}

// Goodness of fit of a model simulated from x0, in percent: a double for one
// output, a vector of per-output fits for several.
template <class S, int Nx, int Nu, int Ny, class DU, class DY>
[[nodiscard]] auto goodness_of_fit(const discrete_state_space<S, Nx, Nu, Ny>& m, const vector<S, Nx>& x0,
                                   const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y) {
    detail::check_io(u, y, 2, "goodness_of_fit");
    if (y.cols() != Ny)
        throw std::invalid_argument("goodness_of_fit: the output has " + std::to_string(y.cols()) +
                                    " columns, the model has " + std::to_string(Ny) + " outputs");
    const Eigen::VectorXd f = goodness_of_fit_per_output(y, simulate_output(m, x0, u));
    if constexpr (Ny == 1) {
        return f(0);
    } else {
        return vector<double, Ny>(f);
    }
}

// Anything that carries an identified model and its initial state.
template <class R, class DU, class DY>
    requires requires(const R& r) {
        r.model;
        r.x0;
    }
[[nodiscard]] auto goodness_of_fit(const R& id, const Eigen::MatrixBase<DU>& u, const Eigen::MatrixBase<DY>& y) {
    return goodness_of_fit(id.model, id.x0, u, y);
}

// The names before issue 16 (a score does not start with fit_), kept for one
// release (README, changelog).
template <class... Args>
[[deprecated("use goodness_of_fit_per_output")]] [[nodiscard]] auto fit_percent_per_output(const Args&... args)
    -> decltype(goodness_of_fit_per_output(args...)) {
    return goodness_of_fit_per_output(args...);
}
template <class... Args>
[[deprecated("use goodness_of_fit")]] [[nodiscard]] auto fit_percent(const Args&... args)
    -> decltype(goodness_of_fit(args...)) {
    return goodness_of_fit(args...);
}

}  // namespace sloop
