// An external optimizer (NLopt) adapted to sloop's Optimizer concept: the
// adapter lives in the tests (the library never depends on NLopt) and is
// described in docs/optimizers.md. Gradient algorithms get dual gradients.
#include <sloop/optim/concepts.hpp>
#include <sloop/optim/gradient.hpp>
#include <sloop/optim/test_problems.hpp>

#include <nlopt.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace optim_nlopt_adapter_test {  // the names of this file stay its own in a unity build

using namespace sloop;

namespace {

struct nlopt_policy {
    nlopt::algorithm algorithm = nlopt::LN_NELDERMEAD;
    double xtol_abs = 1e-10;
    int max_evaluations = 20000;

    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0) const {
        return minimize(f, x0, box<N>::unbounded());
    }

    template <class F, int N>
    optimization_result<N> minimize(const F& f, const vector<double, N>& x0, const box<N>& b) const {
        struct context {
            const F& f;
            long evaluations = 0;
        } ctx{f};
        nlopt::opt opt(algorithm, N);
        opt.set_lower_bounds(std::vector<double>(b.lower.data(), b.lower.data() + N));
        opt.set_upper_bounds(std::vector<double>(b.upper.data(), b.upper.data() + N));
        opt.set_xtol_abs(xtol_abs);
        opt.set_maxeval(max_evaluations);
        opt.set_min_objective(
            [](unsigned, const double* x, double* grad, void* data) {
                auto& c = *static_cast<context*>(data);
                ++c.evaluations;
                const vector<double, N> xv = Eigen::Map<const vector<double, N>>(x);
                if (grad == nullptr) return static_cast<double>(c.f(xv));
                if constexpr (DifferentiableObjective<F, N>) {
                    vector<double, N> g;
                    const double v = value_and_gradient<N>(c.f, xv, g);
                    for (int i = 0; i < N; ++i) grad[i] = g(i);
                    return v;
                } else {
                    throw std::invalid_argument("nlopt_policy: a gradient algorithm needs a differentiable objective");
                }
            },
            &ctx);
        std::vector<double> x(x0.data(), x0.data() + N);
        double value = 0.0;
        optimization_result<N> r;
        const nlopt::result code = opt.optimize(x, value);
        r.x = Eigen::Map<const vector<double, N>>(x.data());
        r.value = value;
        r.evaluations = ctx.evaluations;
        r.converged = code == nlopt::XTOL_REACHED || code == nlopt::FTOL_REACHED || code == nlopt::SUCCESS;
        r.reason = code == nlopt::MAXEVAL_REACHED ? stop_reason::max_evaluations : stop_reason::tolerance;
        return r;
    }
};
static_assert(Optimizer<nlopt_policy>, "the NLopt adapter is an Optimizer");

}  // namespace

TEST_CASE("NLopt behind the Optimizer concept reaches the known minima", "[optim][nlopt]") {
    for (const auto algorithm : {nlopt::LN_NELDERMEAD, nlopt::LD_LBFGS, nlopt::LN_BOBYQA}) {
        const nlopt_policy policy{algorithm};
        INFO("algorithm " << nlopt::algorithm_name(algorithm));
        const test_problems::rosenbrock<2> r;
        const auto a = policy.minimize(r, r.start());
        CHECK((a.x - r.minimum()).cwiseAbs().maxCoeff() < 1e-4);
        const test_problems::bounded_quadratic q;
        const auto b = policy.minimize(q, q.start(), q.bounds());
        CHECK(b.x(0) == Approx(1.0).margin(1e-6));
        CHECK(b.x(1) == Approx(0.5).margin(1e-4));
        WARN(nlopt::algorithm_name(algorithm) << ": rosenbrock " << a.evaluations << ", bounded " << b.evaluations
                                              << " evaluations");
    }
}
}  // namespace optim_nlopt_adapter_test
