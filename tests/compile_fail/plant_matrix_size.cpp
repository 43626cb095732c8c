// expect: HasInputMatrix
// A user's plant declares two states but carries a B of three rows: the
// concept names the matrix at the call, not an Eigen assertion in a stepper.
#include <sloop/sloop.hpp>

struct two_state_plant {
    using scalar_type = double;
    using state_type = sloop::vector<double, 2>;
    static constexpr int states = 2, inputs = 1, outputs = 1;
    sloop::matrix<double, 2, 2> A = sloop::matrix<double, 2, 2>::Identity() * -1.0;
#ifdef SLOOP_FAILTEST_OK
    sloop::matrix<double, 2, 1> B = sloop::matrix<double, 2, 1>::Ones();
#else
    sloop::matrix<double, 3, 1> B = sloop::matrix<double, 3, 1>::Ones();
#endif
    sloop::matrix<double, 1, 2> C = sloop::matrix<double, 1, 2>::Ones();
    sloop::matrix<double, 1, 1> D = sloop::matrix<double, 1, 1>::Zero();
    state_type initial_state() const { return state_type::Zero(); }
    state_type derivative(const state_type& x, const sloop::vector<double, 1>& u) const {
        return A * x + (B * u).head<2>();
    }
    sloop::vector<double, 1> output(const state_type& x, const sloop::vector<double, 1>&) const { return C * x; }
};

int main() {
    using namespace sloop;
    static_assert(LinearPlant<two_state_plant>);
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, two_state_plant{});
    return static_cast<int>(ise(loop, horizon<double>{.dt = 1e-3, .duration = 1e-2}) > 0.0);
}
