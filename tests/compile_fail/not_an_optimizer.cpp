// expect: BoundedOptimizerFor
// tune with a policy that cannot minimize inside bounds: the Optimizer concept
// names the part that is missing, at the call.
#include <sloop/blocks/state_space.hpp>
#include <sloop/blocks/static_blocks.hpp>
#include <sloop/control/pid.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/tune.hpp>

// Unbounded search only (it forwards to Nelder-Mead).
struct unbounded_only {
    template <class F, int N>
    auto minimize(const F& f, const sloop::vector<double, N>& x0) const {
        return sloop::nelder_mead{}.minimize(f, x0);
    }
#ifdef SLOOP_FAILTEST_OK
    template <class F, int N>
    auto minimize(const F& f, const sloop::vector<double, N>& x0, const sloop::box<N>& b) const {
        return sloop::nelder_mead{}.minimize(f, x0, b);
    }
#endif
};

int main() {
    using namespace sloop;
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    const auto loop = closed_loop(step<double>{}, pid<double>{.kp = 1.0}, gain<double>{1.0}, p);
    const auto t = tune(loop, horizon<double>{.dt = 1e-2, .duration = 1.0}, unbounded_only{},
                        vector<double, 3>(0, 0, 0), vector<double, 3>(2, 2, 0));
    return static_cast<int>(t.cost > 0.0);
}
