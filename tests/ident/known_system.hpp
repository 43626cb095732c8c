#pragma once
// Shared by the identification tests: known discrete systems, excited by a
// seeded random input, with optional white output noise.

#include <sloop/blocks/state_space.hpp>
#include <sloop/ident/fit.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <complex>
#include <random>
#include <vector>

namespace ident_test {

// Order 4, one input, one output: poles 0.9 +- 0.3i and 0.7, -0.5.
inline sloop::discrete_state_space<double, 4, 1, 1> siso4() {
    sloop::discrete_state_space<double, 4, 1, 1> m;
    m.A << 0.9, 0.3, 0, 0, -0.3, 0.9, 0, 0, 0, 0, 0.7, 0, 0, 0, 0, -0.5;
    m.B << 1.0, 0.5, -0.8, 0.6;
    m.C << 0.7, -0.4, 1.1, 0.5;
    return m;
}

// Order 3, two inputs, two outputs, with feedthrough.
inline sloop::discrete_state_space<double, 3, 2, 2> mimo3() {
    sloop::discrete_state_space<double, 3, 2, 2> m;
    m.A << 0.8, 0.2, 0.0, -0.2, 0.8, 0.0, 0.0, 0.0, 0.5;
    m.B << 1.0, 0.0, 0.3, 1.0, -0.7, 0.6;
    m.C << 1.0, 0.0, 0.5, 0.2, 1.0, -0.8;
    m.D << 0.1, 0.0, 0.0, -0.2;
    return m;
}

inline Eigen::MatrixXd white(Eigen::Index n, Eigen::Index channels, unsigned seed, double sigma = 1.0) {
    std::mt19937 gen(seed);
    std::normal_distribution<double> nd(0.0, sigma);
    Eigen::MatrixXd m(n, channels);
    for (Eigen::Index j = 0; j < channels; ++j)
        for (Eigen::Index i = 0; i < n; ++i) m(i, j) = nd(gen);
    return m;
}

// Eigenvalues sorted by real part then imaginary part, for comparison.
template <int N>
std::vector<std::complex<double>> sorted_poles(const sloop::matrix<double, N, N>& a) {
    Eigen::EigenSolver<sloop::matrix<double, N, N>> es(a);
    std::vector<std::complex<double>> p;
    for (int k = 0; k < N; ++k) p.push_back(es.eigenvalues()(k));
    std::sort(p.begin(), p.end(), [](auto x, auto y) { return x.real() < y.real() || (x.real() == y.real() && x.imag() < y.imag()); });
    return p;
}

template <int N>
double max_pole_error(const sloop::matrix<double, N, N>& a, const sloop::matrix<double, N, N>& b) {
    const auto pa = sorted_poles<N>(a), pb = sorted_poles<N>(b);
    double e = 0;
    for (int k = 0; k < N; ++k) e = std::max(e, std::abs(pa[static_cast<std::size_t>(k)] - pb[static_cast<std::size_t>(k)]));
    return e;
}

template <class M>
auto dc_gain(const M& m) {
    using A = decltype(m.A);
    return (m.C * (A::Identity() - m.A).inverse() * m.B + m.D).eval();
}

// Largest difference of the Markov parameters D, CB, CAB, ... up to k terms,
// relative to the largest of the true ones.
template <class M>
double markov_error(const M& est, const M& truth, int terms) {
    double worst = (est.D - truth.D).cwiseAbs().maxCoeff(), scale = truth.D.cwiseAbs().maxCoeff();
    auto pe = est.B, pt = truth.B;
    for (int k = 0; k < terms; ++k) {
        worst = std::max(worst, (est.C * pe - truth.C * pt).cwiseAbs().maxCoeff());
        scale = std::max(scale, (truth.C * pt).cwiseAbs().maxCoeff());
        pe = (est.A * pe).eval();
        pt = (truth.A * pt).eval();
    }
    return worst / scale;
}

}  // namespace ident_test
