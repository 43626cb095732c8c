// expect: without a drive the command goes straight to the plant
// closed_loop(reference, controller, plant) with a plant of two inputs: the
// sentence speaks of the controller and the plant, not of a drive the user
// never wrote.
#include <sloop/sloop.hpp>

int main() {
    using namespace sloop;
#ifdef SLOOP_FAILTEST_OK
    state_space<double, 2, 1, 1> plant;
#else
    state_space<double, 2, 2, 1> plant;
#endif
    const auto loop = closed_loop(step<double>{}, pid<double>{}, plant);
    return static_cast<int>(loop.plant.A.rows());
}
