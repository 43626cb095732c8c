// expect: lower and upper must have one entry per tunable parameter
// A PI tuned with bounds of three entries: Eigen would convert them to two
// and assert at run time; tune says it at the call.
#include <sloop/blocks/state_space.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/reference/references.hpp>
#include <sloop/tune/tune.hpp>

struct pi_controller {
    using scalar_type = double;
    static constexpr int inputs = 1, outputs = 1, parameter_count = 2;
    double kp = 1.0, ki = 1.0;
    struct state_type {
        double z = 0.0;
    };
    state_type initial_state() const { return {}; }
    sloop::vector<double, 1> step(state_type& s, const sloop::vector<double, 1>& r, const sloop::vector<double, 1>& y,
                                  double dt, const sloop::limits<double, 1>&) const {
        const double e = r(0) - y(0);
        const double u = kp * e + s.z;
        s.z += ki * dt * e;
        return sloop::vector<double, 1>::Constant(u);
    }
    sloop::vector<double, 2> parameters() const { return {kp, ki}; }
    template <class T>
    auto with_parameters(const sloop::vector<T, 2>& p) const;
};
template <class T>
struct pi_on {
    using scalar_type = T;
    static constexpr int inputs = 1, outputs = 1;
    struct state_type {};
    state_type initial_state() const { return {}; }
    sloop::vector<T, 1> step(state_type&, const sloop::vector<T, 1>& r, const sloop::vector<T, 1>& y, T,
                             const sloop::limits<T, 1>&) const {
        return r - y;
    }
};
template <class T>
auto pi_controller::with_parameters(const sloop::vector<T, 2>&) const {
    return pi_on<T>{};
}

int main() {
    using namespace sloop;
    state_space<double, 1, 1, 1> p;
    p.A << -1.0;
    p.B << 1.0;
    p.C << 1.0;
    const auto loop = closed_loop(step<double>{}, pi_controller{}, p);
    const horizon<double> h{.dt = 1e-2, .duration = 1.0};
#ifdef SLOOP_FAILTEST_OK
    const auto t = tune(loop, h, nelder_mead{}, vector<double, 2>(0, 0), vector<double, 2>(2, 2));
#else
    const auto t = tune(loop, h, nelder_mead{}, vector<double, 3>(0, 0, 0), vector<double, 3>(2, 2, 0));
#endif
    return static_cast<int>(t.cost > 0.0);
}
