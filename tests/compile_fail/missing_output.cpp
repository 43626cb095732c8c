// expect: HasOutputMap
// A plant block that forgets its output equation: the concept that fails is named.
#include <sloop/sloop.hpp>

struct half_plant {
    using scalar_type = double;
    using state_type = sloop::vector<double, 1>;
    static constexpr int states = 1, inputs = 1, outputs = 1;
    state_type initial_state() const { return state_type::Zero(); }
    state_type derivative(const state_type& x, const sloop::vector<double, 1>& u) const { return -x + u; }
#ifdef SLOOP_FAILTEST_OK
    sloop::vector<double, 1> output(const state_type& x, const sloop::vector<double, 1>&) const { return x; }
#endif
};

int main() {
    using namespace sloop;
    const auto loop = closed_loop(step<double>{}, pid<double>{}, half_plant{});
    return static_cast<int>(ise(loop, horizon<double>{.dt = 1e-3, .duration = 1e-2}) > 0.0);
}
