#pragma once
// Distributed sweeps over MPI: distributed_evaluate(comm, candidates, values,
// batch) splits a candidate set over the ranks of comm, each rank evaluates
// its part, and every rank gets every value; distributed_ise(comm, loop,
// candidates, h) is the sampled ISE of a loop for each vector of controller
// parameters (a PID's kp, ki, kd).
//
// Optional: this header needs MPI (<mpi.h>, the CMake component sloop::mpi,
// find_package(sloop COMPONENTS mpi)), and nothing in sloop.hpp includes it,
// so that sloop itself never depends on MPI (docs/parallel.md).
//
// Why contiguous blocks and one MPI_Allgatherv: candidate i is evaluated by
// one rank, by the same code as in one process, and its value is copied back
// to slot i unchanged (doubles travel bit for bit). No reduction reorders a
// sum, so the values are the single-process answer, in its order, whatever
// the rank count. Blocks differ by at most one candidate (the first ranks
// take the extra), so a sweep of equally costly candidates is balanced.
//
// Every rank must pass the same candidates (the same count at least; the
// count is checked across ranks before the values are gathered). MPI must be
// initialized. While a call runs, comm's error handler is MPI_ERRORS_RETURN,
// so that a failing MPI call is a std::runtime_error naming it; the user's
// handler is restored on return.

#include <sloop/cost/ise.hpp>
#include <sloop/loop/closed_loop.hpp>
#include <sloop/parallel/batch.hpp>
#include <sloop/sim/horizon.hpp>
#include <sloop/tune/tune.hpp>

// The C API only: the C++ bindings (removed in MPI 3.0) are not needed, and
// their headers warn under -Wextra. A user who wants them includes <mpi.h> first.
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <climits>
#include <cstddef>
#include <exception>
#include <span>
#include <stdexcept>
#include <cmath>
#include <string>
#include <vector>

namespace sloop {

namespace detail {

// An MPI return code that is not MPI_SUCCESS: a sentence naming the call.
inline void mpi_check(int code, const char* call) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    std::string what = std::string("distributed_evaluate: ") + call + " failed";
    if (MPI_Error_string(code, text, &length) == MPI_SUCCESS) what += std::string(": ") + std::string(text, length);
    throw std::runtime_error(what);
}

// comm's error handler is MPI_ERRORS_RETURN for the guard's lifetime: with
// the default MPI_ERRORS_ARE_FATAL a failing call would abort the job before
// the return code could be read.
class mpi_errors_return {
public:
    explicit mpi_errors_return(MPI_Comm comm) : comm_(comm) {
        mpi_check(MPI_Comm_get_errhandler(comm_, &saved_), "MPI_Comm_get_errhandler");
        mpi_check(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
    }
    ~mpi_errors_return() {
        // No throwing from a destructor: a failure here leaves the handler set.
        if (MPI_Comm_set_errhandler(comm_, saved_) == MPI_SUCCESS) MPI_Errhandler_free(&saved_);
    }
    mpi_errors_return(const mpi_errors_return&) = delete;
    mpi_errors_return& operator=(const mpi_errors_return&) = delete;

private:
    MPI_Comm comm_;
    MPI_Errhandler saved_ = MPI_ERRHANDLER_NULL;
};

// Rank r of p takes the block [offset(r), offset(r) + count(r)) of n.
struct block_split {
    int n, ranks;
    [[nodiscard]] int count(int r) const { return n / ranks + (r < n % ranks ? 1 : 0); }
    [[nodiscard]] int offset(int r) const { return r * (n / ranks) + (r < n % ranks ? r : n % ranks); }
};

}  // namespace detail

// batch(part, part_values) evaluates a contiguous part of the candidates
// into part_values (same size); it is not called on an empty part. On
// return, values holds every candidate's value on every rank. On an error
// values is unspecified. Errors: values of another size than candidates, or
// more than INT_MAX candidates, std::invalid_argument (before any
// communication); another candidate count on some rank, std::invalid_argument
// on every rank; a failing MPI call, std::runtime_error naming it; batch
// throwing on some ranks, on each of those its own exception and on the
// others a std::runtime_error naming the first failing rank and its message.
template <class T, class BatchFn>
void distributed_evaluate(MPI_Comm comm, std::span<const T> candidates, std::span<double> values, BatchFn&& batch) {
    if (comm == MPI_COMM_NULL) throw std::invalid_argument("distributed_evaluate: comm is MPI_COMM_NULL");
    if (values.size() != candidates.size())
        throw std::invalid_argument("distributed_evaluate: values has " + std::to_string(values.size()) +
                                    " entries, candidates " + std::to_string(candidates.size()) +
                                    "; give one value slot per candidate");
    // MPI counts and displacements are int.
    if (candidates.size() > static_cast<std::size_t>(INT_MAX))
        throw std::invalid_argument("distributed_evaluate: candidates has more than INT_MAX entries; split the sweep");
    int initialized = 0, finalized = 0;
    detail::mpi_check(MPI_Initialized(&initialized), "MPI_Initialized");
    detail::mpi_check(MPI_Finalized(&finalized), "MPI_Finalized");
    if (!initialized || finalized)
        throw std::runtime_error("distributed_evaluate: MPI is not initialized (call MPI_Init first) or is finalized");

    const detail::mpi_errors_return guard(comm);
    int rank = 0, ranks = 1;
    detail::mpi_check(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
    detail::mpi_check(MPI_Comm_size(comm, &ranks), "MPI_Comm_size");
    const int n = static_cast<int>(candidates.size());
    const detail::block_split split{n, ranks};
    const int first = split.offset(rank), count = split.count(rank);

    // Each rank writes its block in place; the gather then fills the others.
    std::exception_ptr failure;
    if (count > 0) {
        try {
            batch(candidates.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(count)),
                  values.subspan(static_cast<std::size_t>(first), static_cast<std::size_t>(count)));
        } catch (...) {
            failure = std::current_exception();
        }
    }

    // One agreement before the gather, so that a rank whose batch threw
    // never leaves the others waiting in MPI_Allgatherv: the first failing
    // rank (ranks if none) and the least and greatest candidate count.
    long long agree[3] = {failure ? rank : ranks, n, -static_cast<long long>(n)};
    detail::mpi_check(MPI_Allreduce(MPI_IN_PLACE, agree, 3, MPI_LONG_LONG, MPI_MIN, comm), "MPI_Allreduce");
    if (agree[1] != -agree[2])
        throw std::invalid_argument("distributed_evaluate: the ranks passed different candidate counts (" +
                                    std::to_string(agree[1]) + " to " + std::to_string(-agree[2]) +
                                    "); every rank must pass the same candidates");
    if (agree[0] < ranks) {
        const int failed = static_cast<int>(agree[0]);
        // The first failing rank's message, to the ranks that have none.
        std::string message;
        if (rank == failed) {
            try {
                std::rethrow_exception(failure);
            } catch (const std::exception& e) {
                message = e.what();
            } catch (...) {
                message = "an exception not derived from std::exception";
            }
        }
        int length = static_cast<int>(message.size());
        detail::mpi_check(MPI_Bcast(&length, 1, MPI_INT, failed, comm), "MPI_Bcast");
        message.resize(static_cast<std::size_t>(length));
        detail::mpi_check(MPI_Bcast(message.data(), length, MPI_CHAR, failed, comm), "MPI_Bcast");
        if (failure) std::rethrow_exception(failure);
        throw std::runtime_error("distributed_evaluate: the batch failed on rank " + std::to_string(failed) + " of " +
                                 std::to_string(ranks) + ": " + message);
    }

    std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
    for (int r = 0; r < ranks; ++r) {
        counts[static_cast<std::size_t>(r)] = split.count(r);
        offsets[static_cast<std::size_t>(r)] = split.offset(r);
    }
    detail::mpi_check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values.data(), counts.data(), offsets.data(),
                                     MPI_DOUBLE, comm),
                      "MPI_Allgatherv");
}

namespace detail {

// The values of one part of a sweep, one ise per candidate as in one
// process: in SIMD lanes (cost_batch) for a Tunable controller, one
// candidate at a time for a controller of the older kp/ki/kd shape.
// first: the part's index in the whole candidate set, for the sentence
// that names a bad candidate.
template <ClosedLoop L>
void ise_part(const L& loop, std::span<const parameter_vector<L>> part, const horizon<double>& h,
              std::span<double> out, std::size_t first) {
    for (std::size_t i = 0; i < part.size(); ++i)
        for (int k = 0; k < part[i].size(); ++k)
            if (!std::isfinite(part[i](k)))
                throw parameter_error("distributed_ise",
                                      "candidates[" + std::to_string(first + i) + "](" + std::to_string(k) + ")",
                                      part[i](k), "a finite parameter value");
    if constexpr (Tunable<typename L::controller_type>) {
        cost_batch(loop, part, [&](const auto& l) { return ise(l, h); }, out);
    } else {
        for (std::size_t i = 0; i < part.size(); ++i)
            out[i] = ise(loop.with_controller(tuned_access<L>::with(loop.controller, part[i])), h);
    }
}

}  // namespace detail

// The sampled ISE over h of loop with each candidate's controller parameters
// (parameter_vector<L>: kp, ki, kd for a pid), as tune builds them; the same
// vector on every rank, equal bit for bit to ise(...) in one process.
template <ClosedLoop L>
    requires TunableController<typename L::controller_type>
[[nodiscard]] std::vector<double> distributed_ise(MPI_Comm comm, const L& loop,
                                                  std::span<const parameter_vector<L>> candidates,
                                                  const horizon<double>& h) {
    h.validate();  // here, so that a bad horizon is not reported as a failed rank
    std::vector<double> values(candidates.size());
    distributed_evaluate(comm, candidates, std::span<double>(values),
                         [&](std::span<const parameter_vector<L>> part, std::span<double> out) {
                             const auto first = static_cast<std::size_t>(part.data() - candidates.data());
                             detail::ise_part(loop, part, h, out, first);
                         });
    return values;
}

}  // namespace sloop
