#pragma once
// Small-signal stability of the loop as it runs at sample time dt (drive
// limits ignored): the spectral radius of the sampled closed-loop matrix, and
// its characteristic polynomial in z for the Jury test.
//
// The library's verdict is sampled_stable (the eigenvalues of the balanced
// matrix). jury(sampled_characteristic_polynomial(...)) builds the
// polynomial from those eigenvalues and tests it exactly, so it can differ
// only through the rounding of the coefficients, and a polynomial in
// coefficient form cannot hold a cluster of roots more accurately than that
// rounding allows. Measured (tests/analysis/sampled_test.cpp): on the
// paper's loops within 5e-5 of the circle it agrees except within 1e-9 of
// it (2 of 240); on loops with three or more roots within 1e-3 of z = 1
// (slow modes sampled fast, |lambda| dt << 1) it is not to be trusted at all.

#include <sloop/analysis/eigenvalues.hpp>
#include <sloop/analysis/jury.hpp>
#include <sloop/loop/sampled_closed_loop.hpp>

#include <utility>

namespace sloop {

namespace detail {

// Eigenvalues of Phi over the states the run moves (the others are zero
// rows and columns: eigenvalue 0, no effect on stability), and their count.
template <class L>
auto sampled_active_eigenvalues(const L& loop, double dt) {
    const auto m = sampled_closed_loop(loop, dt);
    constexpr int K = std::remove_cvref_t<decltype(m)>::size;
    matrix<double, K, K> act = matrix<double, K, K>::Zero();
    std::array<int, static_cast<std::size_t>(K)> idx{};
    int n = 0;
    for (int i = 0; i < K; ++i)
        if (m.active[static_cast<std::size_t>(i)]) idx[static_cast<std::size_t>(n++)] = i;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) act(i, j) = m.Phi(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(j)]);
    return std::pair{balanced_eigenvalues<K>(act, n, "sampled_spectral_radius"), n};
}

}  // namespace detail

// Largest |eigenvalue| of the sampled closed-loop matrix (balanced, so a
// stiff plant's slow modes keep their digits).
template <class L>
[[nodiscard]] double sampled_spectral_radius(const L& loop, double dt) {
    const auto [ev, n] = detail::sampled_active_eigenvalues(loop, dt);
    double r = 0.0;
    for (int i = 0; i < n; ++i) r = std::max(r, std::abs(ev[static_cast<std::size_t>(i)]));
    return r;
}

// The library's answer to "is the sampled loop stable?": spectral radius < 1.
template <class L>
[[nodiscard]] bool sampled_stable(const L& loop, double dt) {
    return sampled_spectral_radius(loop, dt) < 1.0;
}

// det(z I - Phi) over the active states, highest first: the product of
// (z - lambda) over the eigenvalues of the balanced matrix, conjugate pairs
// as real quadratics. (Faddeev-LeVerrier traces moved a cluster of roots near
// z = 1 outside the circle by up to 3.5e-3; from the eigenvalues only the
// coefficients' rounding is left.)
template <class L>
[[nodiscard]] auto sampled_characteristic_polynomial(const L& loop, double dt) {
    const auto [ev, n] = detail::sampled_active_eigenvalues(loop, dt);
    constexpr int K = static_cast<int>(std::tuple_size_v<std::remove_cvref_t<decltype(ev)>>);
    polynomial<K> p;
    p.degree = n;
    detail::monic_from_roots(ev.data(), n, p.c.data());
    return p;
}

}  // namespace sloop
