#pragma once
// Small-signal stability of the loop as it runs at sample time dt (drive
// limits ignored): the spectral radius of the sampled closed-loop matrix, and
// its characteristic polynomial in z for the Jury test.

#include <sloop/analysis/jury.hpp>
#include <sloop/loop/linear_sampled_loop.hpp>
#include <sloop/sim/expm.hpp>

#include <Eigen/Eigenvalues>

namespace sloop {

template <class L>
[[nodiscard]] double sampled_spectral_radius(const L& loop, double dt) {
    const auto m = sampled_closed_loop(loop, dt);
    constexpr int K = std::remove_cvref_t<decltype(m)>::size;
    matrix<double, K, K> a = m.Phi;
    detail::balance_in_place<double, K>(a);
    const Eigen::EigenSolver<matrix<double, K, K>> es(a, false);
    if (es.info() != Eigen::Success) throw std::runtime_error("sampled_spectral_radius: eigenvalues did not converge");
    return es.eigenvalues().cwiseAbs().maxCoeff();
}

template <class L>
[[nodiscard]] bool sampled_stable(const L& loop, double dt) {
    return sampled_spectral_radius(loop, dt) < 1.0;
}

// det(z I - Phi) over the active states (Faddeev-LeVerrier on the balanced matrix).
template <class L>
[[nodiscard]] auto sampled_characteristic_polynomial(const L& loop, double dt) {
    const auto m = sampled_closed_loop(loop, dt);
    constexpr int K = std::remove_cvref_t<decltype(m)>::size;
    matrix<double, K, K> full = m.Phi;
    detail::balance_in_place<double, K>(full);
    int n = 0;
    std::array<int, K> idx{};
    for (int i = 0; i < K; ++i)
        if (m.active[static_cast<std::size_t>(i)]) idx[static_cast<std::size_t>(n++)] = i;
    using dm = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, K, K>;
    dm a(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) a(i, j) = full(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(j)]);
    polynomial<K> p;
    p.degree = n;
    p.c[0] = 1.0;
    dm mk = dm::Identity(n, n);
    for (int k = 1; k <= n; ++k) {
        if (k > 1) mk = (a * mk).eval() + p.c[static_cast<std::size_t>(k - 1)] * dm::Identity(n, n);
        p.c[static_cast<std::size_t>(k)] = -(a * mk).trace() / double(k);
    }
    return p;
}

}  // namespace sloop
