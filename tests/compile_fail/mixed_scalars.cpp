// expect: the controller and the plant run on different arithmetic types
// A float plant under a double PID would run silently in double.
#include <sloop/sloop.hpp>

int main() {
    using namespace sloop;
#ifdef SLOOP_FAILTEST_OK
    state_space<double, 1, 1, 1> plant;
#else
    state_space<float, 1, 1, 1> plant;
#endif
    plant.A << -1.0f;
    plant.B << 1.0f;
    plant.C << 1.0f;
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, plant);
    return static_cast<int>(loop.controller.kp);
}
