#pragma once
// Closed-loop poles of the continuous linear loop: eigenvalues of the exact
// closed-loop matrix after balancing (active states only).

#include <sloop/analysis/eigenvalues.hpp>
#include <sloop/loop/linear_loop.hpp>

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
    pole_set<N> r;
    r.n = m.n;
    r.p = detail::balanced_eigenvalues<N>(m.A, m.n, "closed_loop_poles");
    // insertion sort, slowest (rightmost) pole first
    for (int i = 1; i < r.n; ++i)
        for (int j = i; j > 0 && r.p[static_cast<std::size_t>(j)].real() > r.p[static_cast<std::size_t>(j - 1)].real(); --j)
            std::swap(r.p[static_cast<std::size_t>(j)], r.p[static_cast<std::size_t>(j - 1)]);
    return r;
}

template <class L>
[[nodiscard]] auto closed_loop_poles(const L& loop) {
    return model_poles(linear_closed_loop(loop));
}

}  // namespace sloop
