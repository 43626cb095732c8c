// Fourth-order subspace identification of a simulated record.
#include <sloop/ident/n4sid.hpp>

#include <cstdio>
#include <cmath>

int main() {
    const int n = 2000;
    Eigen::VectorXd u(n), y(n);
    double x1 = 0, x2 = 0, x3 = 0, x4 = 0;
    for (int k = 0; k < n; ++k) {
        u(k) = std::sin(0.05 * k) + std::sin(0.31 * k) + std::sin(1.7 * k);
        y(k) = x1 + 0.5 * x3;
        const double n1 = 1.6 * x1 - 0.8 * x2 + u(k), n3 = 0.9 * x3 - 0.3 * x4 + u(k);
        x2 = x1; x1 = n1; x4 = x3; x3 = n3;
    }
    const auto id = sloop::n4sid<4>(u, y);
    std::printf("%.6f\n", id.model.A.trace());
}
