// expect: needs a linear drive
// The exact analysis of a loop whose drive saturates: rejected with a sentence
// that says what to pass instead (the small-signal loop).
#include <sloop/analysis/poles.hpp>
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/reference/references.hpp>

int main() {
    using namespace sloop;
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
#ifdef SLOOP_FAILTEST_OK
    const auto drive = gain<double>{2.0};
#else
    const auto drive = series(gain<double>{2.0}, saturation<double>{0.0, 10.0});
#endif
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, drive, p);
    return static_cast<int>(closed_loop_poles(loop).n);
}
