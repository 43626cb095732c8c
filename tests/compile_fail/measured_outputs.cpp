// expect: the controller must measure as many signals as the plant outputs
// A plant with two outputs under a SISO controller.
#include <sloop/sloop.hpp>

int main() {
    using namespace sloop;
#ifdef SLOOP_FAILTEST_OK
    state_space<double, 2, 1, 1> plant;
#else
    state_space<double, 2, 1, 2> plant;
#endif
    const auto loop = closed_loop(step<double>{}, pid<double>{}, plant);
    return static_cast<int>(ise(loop, horizon<double>{.dt = 1e-3, .duration = 1e-2}) > 0.0);
}
