#pragma once
// Many loops at once: the cost of one loop for each of many candidate
// parameter vectors (cost_batch, ise_batch, iae_batch, itae_batch) or each
// of many plants (plant_batch), evaluated W candidates at a time in the
// lanes of lanes<double, W> (one recursion steps W loops), and the groups
// of W spread over threads (OpenMP) when asked.
//
// The result is one cost per candidate, +inf for one whose loop diverges,
// and it does not depend on the thread count: candidate i is always in
// lane i % W of group i / W, and each group is one independent run.
// On lanes the arithmetic of each lane is that of the scalar kernel, so
// the costs equal the scalar ise to the last bit where the compiler makes
// the same choices for both (docs/parallel.md gives the measured
// differences: none in the tests' builds).
//
// A loop runs on lanes when its controller, drive and plant say they are
// lane-safe (every branch on a signal written with select; pid, gain,
// saturation, identity, series and linear plants are); any other loop is
// evaluated one candidate at a time, on the same threads.

#include <sloop/core/lanes.hpp>
#include <sloop/core/tunable.hpp>
#include <sloop/cost/ise.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sloop {

struct batch_options {
    // Threads for the groups of candidates: 1 (the default) runs in the
    // calling thread; 0 takes OpenMP's default (every core); n > 1 needs a
    // program built with OpenMP (the CMake target sloop::openmp).
    int threads = 1;
    run_options run{};
};

// Whether this program can run batches on threads (built with OpenMP).
[[nodiscard]] constexpr bool batch_threads_available() {
#ifdef _OPENMP
    return true;
#else
    return false;
#endif
}

template <class C>
using parameters_of = vector<double, C::parameter_count>;

// The default lane count: four registers of the target's native width, so
// that one step of the recursion runs four independent dependency chains.
// Measured on the ISE kernel (docs/parallel.md): under AVX-512 (8 doubles a
// register) 32 lanes give 6.7x the scalar ise, 16 give 5.6x and 8 give 4.7x;
// on plain x86-64 (SSE2, 2 doubles) 8 lanes are the best, 2.2x.
inline constexpr int default_batch_lanes = 4 * detail::lane_storage<double, 1>::native_width;

namespace detail {

inline void require_batch_options(std::string_view who, const batch_options& opt) {
    if (opt.threads < 0)
        throw parameter_error(who, "options.threads", opt.threads, "a thread count >= 1, or 0 for OpenMP's default");
    if (opt.threads != 1 && !batch_threads_available())
        throw parameter_error(who, "options.threads", opt.threads,
                              "1: this program was built without OpenMP (link the CMake target sloop::openmp, or "
                              "compile with -fopenmp) to run batches on threads");
}

inline void require_batch_sizes(std::string_view who, std::size_t candidates, std::size_t costs) {
    if (candidates != costs)
        throw std::invalid_argument(std::string(who) + ": costs has " + std::to_string(costs) +
                                    " entries, expected one per candidate (" + std::to_string(candidates) + ")");
}

// Runs every group g in [0, n_groups) on the threads asked for. Each thread
// first makes its worker, make_worker(), then calls worker(g) for its
// groups: the worker holds the thread's own copy of the loop, so that a
// group only writes parameters into it (copying a loop may allocate: a PWM's
// duty sequence). The first exception thrown is rethrown here once every
// thread is done.
template <class MakeWorker>
void for_each_group(long long n_groups, const batch_options& opt, const MakeWorker& make_worker) {
    if (n_groups < 1) return;
    if (opt.threads == 1 || n_groups < 2) {
        auto worker = make_worker();
        for (long long g = 0; g < n_groups; ++g) worker(g);
        return;
    }
#ifdef _OPENMP
    std::exception_ptr failure;
    const int threads = opt.threads == 0 ? omp_get_max_threads() : opt.threads;
#pragma omp parallel num_threads(threads)
    {
        try {
            auto worker = make_worker();
#pragma omp for schedule(dynamic, 1)
            for (long long g = 0; g < n_groups; ++g) {
                try {
                    worker(g);
                } catch (...) {
#pragma omp critical(sloop_batch_failure)
                    if (!failure) failure = std::current_exception();
                }
            }
        } catch (...) {  // the worker could not be made: this thread's share is not done
#pragma omp critical(sloop_batch_failure)
            if (!failure) failure = std::current_exception();
        }
    }
    if (failure) std::rethrow_exception(failure);
#endif
}

// A batch's cost: the cost, or +inf for a loop that diverged (NaN included).
inline double finite_or_inf(double j) { return std::isfinite(j) ? j : std::numeric_limits<double>::infinity(); }

template <class L>
constexpr bool loop_is_lane_safe =
    lane_safe_v<typename L::controller_type> && lane_safe_v<typename L::drive_type> &&
    (LinearPlant<typename L::plant_type> || lane_safe_v<typename L::plant_type>);

}  // namespace detail

// cost(loop) for each candidate parameter vector of the loop's controller:
// costs[i] = cost(loop.with_controller(loop.controller.with_parameters(candidates[i]))).
// The cost is any callable written generically over the loop (it receives
// loops on double, or on lanes<double, W> for lane-safe loops, and returns
// the loop's scalar), e.g. [&](const auto& l) { return ise(l, h); }.
// A non-finite candidate is an error naming it; a diverging loop costs +inf.
template <int W = default_batch_lanes, ClosedLoop L, class Cost>
    requires Tunable<typename L::controller_type>
void cost_batch(const L& loop, std::span<const parameters_of<typename L::controller_type>> candidates,
                const Cost& cost, std::span<double> costs, batch_options opt = {}) {
    static_assert(W >= 1, "cost_batch: the lane count W must be at least 1");
    using C = typename L::controller_type;
    constexpr int P = C::parameter_count;
    detail::require_batch_sizes("cost_batch", candidates.size(), costs.size());
    detail::require_batch_options("cost_batch", opt);
    for (std::size_t i = 0; i < candidates.size(); ++i)
        for (int k = 0; k < P; ++k)
            if (!std::isfinite(candidates[i](k)))
                throw detail::parameter_error("cost_batch",
                                      "candidates[" + std::to_string(i) + "](" + std::to_string(k) + ")",
                                      candidates[i](k), "a finite parameter value");
    const auto n = static_cast<long long>(candidates.size());
    if (n == 0) return;
    if constexpr (detail::loop_is_lane_safe<L> && W > 1) {
        using K = lanes<double, W>;
        detail::for_each_group((n + W - 1) / W, opt, [&] {
            auto lane_loop = loop.with_controller(loop.controller.with_parameters(vector<K, P>(vector<K, P>::Zero())));
            return [&, lane_loop = std::move(lane_loop)](long long g) mutable {
                const long long first = g * W;
                const int used = static_cast<int>(std::min<long long>(W, n - first));
                vector<K, P> p;
                for (int k = 0; k < P; ++k)
                    for (int lane = 0; lane < W; ++lane)  // a short last group repeats its last candidate
                        p(k).set(lane, candidates[static_cast<std::size_t>(first + std::min(lane, used - 1))](k));
                lane_loop.controller = loop.controller.with_parameters(p);
                const K j = cost(std::as_const(lane_loop));
                for (int lane = 0; lane < used; ++lane)
                    costs[static_cast<std::size_t>(first + lane)] = detail::finite_or_inf(j[lane]);
            };
        });
    } else {
        detail::for_each_group(n, opt, [&] {
            auto one = loop.with_controller(loop.controller.with_parameters(candidates[0]));
            return [&, one = std::move(one)](long long i) mutable {
                one.controller = loop.controller.with_parameters(candidates[static_cast<std::size_t>(i)]);
                costs[static_cast<std::size_t>(i)] = detail::finite_or_inf(static_cast<double>(cost(std::as_const(one))));
            };
        });
    }
}

template <int W = default_batch_lanes, ClosedLoop L, class Cost>
    requires Tunable<typename L::controller_type>
[[nodiscard]] std::vector<double> cost_batch(const L& loop,
                                             std::span<const parameters_of<typename L::controller_type>> candidates,
                                             const Cost& cost, batch_options opt = {}) {
    std::vector<double> costs(candidates.size());
    cost_batch<W>(loop, candidates, cost, std::span<double>(costs), opt);
    return costs;
}

// The sampled ISE, IAE and ITAE of cost/ise.hpp for each candidate.
template <int W = default_batch_lanes, ClosedLoop L>
    requires Tunable<typename L::controller_type>
[[nodiscard]] std::vector<double> ise_batch(const L& loop,
                                            std::span<const parameters_of<typename L::controller_type>> candidates,
                                            const horizon<double>& h, batch_options opt = {}) {
    h.validate();
    return cost_batch<W>(loop, candidates, [&](const auto& l) { return ise(l, h, opt.run); }, opt);
}

template <int W = default_batch_lanes, ClosedLoop L>
    requires Tunable<typename L::controller_type>
[[nodiscard]] std::vector<double> iae_batch(const L& loop,
                                            std::span<const parameters_of<typename L::controller_type>> candidates,
                                            const horizon<double>& h, batch_options opt = {}) {
    h.validate();
    return cost_batch<W>(loop, candidates, [&](const auto& l) { return iae(l, h, opt.run); }, opt);
}

template <int W = default_batch_lanes, ClosedLoop L>
    requires Tunable<typename L::controller_type>
[[nodiscard]] std::vector<double> itae_batch(const L& loop,
                                             std::span<const parameters_of<typename L::controller_type>> candidates,
                                             const horizon<double>& h, batch_options opt = {}) {
    h.validate();
    return cost_batch<W>(loop, candidates, [&](const auto& l) { return itae(l, h, opt.run); }, opt);
}

// A cost of a loop that also costs many controllers at once: batched(cost)
// is cost itself for one loop (on double, or dual numbers for a gradient)
// and, for tune, evaluate_controllers(loop, parameter vectors, costs) runs
// them through cost_batch. So a population policy's generation is one
// batch in lanes and threads:
//   tune(loop, batched([&](const auto& l) { return ise(l, h); }), differential_evolution{}, lower, upper)
template <class Cost, int W = default_batch_lanes>
struct batched_cost {
    Cost cost;
    batch_options options{};

    template <ClosedLoop L>
    [[nodiscard]] auto operator()(const L& loop) const {
        return cost(loop);
    }
    template <ClosedLoop L>
        requires Tunable<typename L::controller_type>
    void evaluate_controllers(const L& loop, std::span<const parameters_of<typename L::controller_type>> parameters,
                              std::span<double> costs) const {
        cost_batch<W>(loop, parameters, cost, costs, options);
    }
};

template <int W = default_batch_lanes, class Cost>
[[nodiscard]] batched_cost<Cost, W> batched(Cost cost, batch_options options = {}) {
    return {std::move(cost), options};
}

}  // namespace sloop
