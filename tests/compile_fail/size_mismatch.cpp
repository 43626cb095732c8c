// expect: the drive's output count must equal the plant's input count
// A SISO PID and drive in front of a plant with two inputs.
#include <sloop/sloop.hpp>

int main() {
    using namespace sloop;
#ifdef SLOOP_FAILTEST_OK
    state_space<double, 2, 1, 1> plant;
#else
    state_space<double, 2, 2, 1> plant;
#endif
    const auto loop = closed_loop(step<double>{}, pid<double>{}, gain<double>{1.0}, plant);
    return static_cast<int>(ise(loop, horizon<double>{.dt = 1e-3, .duration = 1e-2}) > 0.0);
}
