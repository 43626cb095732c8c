#pragma once
// Closed-loop poles of the continuous linear loop: eigenvalues of the exact
// closed-loop matrix after balancing (active states only).

#include <sloop/loop/linear_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>

#include <complex>
#include <limits>
#include <utility>

namespace sloop {

template <int N>
struct pole_set {
    std::array<std::complex<double>, static_cast<std::size_t>(N)> p{};
    int n = 0;
    [[nodiscard]] double abscissa() const {  // largest real part
        double a = -std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) a = std::max(a, p[static_cast<std::size_t>(i)].real());
        return a;
    }
};

template <int N>
[[nodiscard]] pole_set<N> model_poles(const linear_loop_model<N>& m) {
    matrix<double, N, N> a = m.A;
    detail::balance_in_place<double, N>(a);
    using dm = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    const dm act = a.topLeftCorner(m.n, m.n);
    const Eigen::EigenSolver<dm> es(act, false);
    if (es.info() != Eigen::Success) throw std::runtime_error("closed_loop_poles: eigenvalues did not converge");
    pole_set<N> r;
    r.n = m.n;
    for (int i = 0; i < m.n; ++i) r.p[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
    // insertion sort, slowest (rightmost) pole first
    for (std::size_t i = 1; i < r.p.size(); ++i)
        for (std::size_t j = i; j > 0 && r.p[j].real() > r.p[j - 1].real() && static_cast<int>(j) < r.n; --j)
            std::swap(r.p[j], r.p[j - 1]);
    return r;
}

template <class L>
[[nodiscard]] auto closed_loop_poles(const L& loop) {
    return model_poles(linear_closed_loop(loop));
}

}  // namespace sloop
