// expect: bfgs: the objective cannot be run on dual numbers and has no gradient
// An objective written for double only: bfgs needs its gradient and says so
// at compile time, pointing to finite_difference_bfgs.
#include <sloop/optim/bfgs.hpp>

int main() {
    using namespace sloop;
    const auto plain = [](const Eigen::Vector2d& x) { return x.squaredNorm(); };
#ifdef SLOOP_FAILTEST_OK
    const auto r = finite_difference_bfgs{}.minimize(plain, vector<double, 2>(1.0, 1.0));
#else
    const auto r = bfgs{}.minimize(plain, vector<double, 2>(1.0, 1.0));
#endif
    return static_cast<int>(r.value > 1.0);
}
