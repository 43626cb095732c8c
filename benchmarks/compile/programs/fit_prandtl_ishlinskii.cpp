// A ten-play Prandtl-Ishlinskii model fitted to a synthetic loop, and its inverse.
#include <sloop/hysteresis/fit_operators.hpp>

#include <cmath>
#include <cstdio>

int main() {
    const int n = 2000;
    Eigen::VectorXd v(n), y(n);
    for (int k = 0; k < n; ++k) {
        v(k) = 50.0 * (1.0 - std::cos(0.01 * k)) * (1.0 + 0.3 * std::sin(0.0013 * k));
        y(k) = 0.8 * v(k) + 5.0 * std::tanh(0.05 * (v(k) - (k > 0 ? v(k - 1) : 0.0)) * 100.0);
    }
    const auto pi = sloop::fit_prandtl_ishlinskii<10>(v, y);
    const Eigen::VectorXd back = pi.inverse().response(pi.response(v));
    std::printf("%.6e\n", (back - v).cwiseAbs().maxCoeff());
}
