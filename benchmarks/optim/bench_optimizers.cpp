// The policies on the test problems: time per minimization and evaluations.
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/optim/test_problems.hpp>

#include <benchmark/benchmark.h>

using namespace sloop;

template <class Problem, class Policy>
static void minimize_with(benchmark::State& state, Policy policy) {
    const Problem p;
    long evaluations = 0;
    for (auto _ : state) {
        const auto r = policy.minimize(p, Problem::start());
        benchmark::DoNotOptimize(r.value);
        evaluations = r.evaluations;
    }
    state.counters["evaluations"] = static_cast<double>(evaluations);
}
using rosen2 = test_problems::rosenbrock<2>;
using rosen5 = test_problems::rosenbrock<5>;
static void rosen2_nelder_mead(benchmark::State& s) { minimize_with<rosen2>(s, nelder_mead{}); }
static void rosen2_bfgs(benchmark::State& s) { minimize_with<rosen2>(s, bfgs{}); }
static void rosen5_nelder_mead(benchmark::State& s) { minimize_with<rosen5>(s, nelder_mead{}); }
static void rosen5_nelder_mead_adaptive(benchmark::State& s) { minimize_with<rosen5>(s, nelder_mead{.adaptive = true}); }
static void rosen5_bfgs(benchmark::State& s) { minimize_with<rosen5>(s, bfgs{}); }
static void beale_bfgs_finite_differences(benchmark::State& s) {
    minimize_with<test_problems::beale>(s, finite_difference_bfgs{});
}
BENCHMARK(rosen2_nelder_mead);
BENCHMARK(rosen2_bfgs);
BENCHMARK(rosen5_nelder_mead);
BENCHMARK(rosen5_nelder_mead_adaptive);
BENCHMARK(rosen5_bfgs);
BENCHMARK(beale_bfgs_finite_differences);
