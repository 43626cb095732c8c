// Runs under mpirun (not Catch2: every rank must run the same checks and
// take part in each collective call). distributed_ise over the ranks must
// equal, bit for bit, plain ise in one process on the same candidates; the
// uneven splits, the errors and a batch that throws on one rank only are
// checked too. Prints "mpi sweep: ok" on rank 0; exits non-zero on any failure.
#include "paper_fixture.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/parallel/mpi.hpp>

#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using sloop_test::scenario_b_loop;
using gains = sloop::vector<double, 3>;  // kp, ki, kd

int rank = 0, ranks = 1, failures = 0;

void fail(const std::string& what) {
    std::fprintf(stderr, "rank %d of %d: FAILED: %s\n", rank, ranks, what.c_str());
    ++failures;
}

// Spread over scenario B's bounds, from a fixed seed (splitmix64), so that
// every rank builds the same candidates without any communication.
std::vector<gains> candidates(std::size_t n) {
    std::uint64_t s = 0x5100b;
    const auto uniform = [&] {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1p-53;
    };
    std::vector<gains> c(n);
    for (auto& g : c) {
        const double kp = 0.5 + 19.5 * uniform(), ki = 2e4 * uniform(), kd = 1e-3 * uniform();
        g = gains(kp, ki, kd);
    }
    return c;
}

// The answer of one process: plain ise, as tune builds each loop.
std::vector<double> single_process(std::span<const gains> c, const sloop::horizon<double>& h) {
    const auto loop = scenario_b_loop();
    std::vector<double> v;
    for (const gains& g : c) v.push_back(sloop::ise(loop.with_controller(loop.controller.with_parameters(g)), h));
    return v;
}

void check_identical(std::size_t n, const sloop::horizon<double>& h) {
    const std::vector<gains> c = candidates(n);
    const std::vector<double> got = sloop::distributed_ise(MPI_COMM_WORLD, scenario_b_loop(), std::span<const gains>(c), h);
    const std::vector<double> want = single_process(c, h);
    if (got.size() != want.size()) return fail(std::to_string(n) + " candidates: wrong value count");
    std::size_t differ = 0, finite = 0;
    for (std::size_t i = 0; i < n; ++i) {
        differ += std::memcmp(&got[i], &want[i], sizeof(double)) != 0;
        finite += std::isfinite(want[i]);
    }
    if (differ)
        fail(std::to_string(n) + " candidates: " + std::to_string(differ) + " values differ from one process");
    if (n > 0 && finite == 0) fail(std::to_string(n) + " candidates: no finite cost, the check proves little");
}

// The call must throw E on this rank, with `expect` in its message.
template <class E>
void expect_throw(const char* what, const std::function<void()>& call, const std::string& expect) {
    try {
        call();
        fail(std::string(what) + ": no exception");
    } catch (const E& e) {
        if (std::string(e.what()).find(expect) == std::string::npos)
            fail(std::string(what) + ": message '" + e.what() + "' lacks '" + expect + "'");
    } catch (const std::exception& e) {
        fail(std::string(what) + ": wrong exception type: " + e.what());
    }
}

}  // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    try {
        // Scenario B (2000 steps): ~2000 candidates take a fraction of a second.
        const sloop::horizon<double> h = sloop_test::scenario_b_horizon;
        check_identical(2003, h);                            // not divisible by 2 (nor 3, 4)
        check_identical(static_cast<std::size_t>(ranks) + 1, h);  // one rank takes two
        if (ranks > 1) check_identical(static_cast<std::size_t>(ranks) - 1, h);  // fewer candidates than ranks
        check_identical(0, h);

        // The split itself: contiguous, covering, sizes within one, extra first.
        for (int n : {0, 1, 5, 2003})
            for (int p : {1, 2, 3, 7}) {
                const sloop::detail::block_split s{n, p};
                int next = 0;
                for (int r = 0; r < p; ++r) {
                    if (s.offset(r) != next || s.count(r) < s.count(p - 1) || s.count(r) > s.count(0) ||
                        s.count(0) - s.count(p - 1) > 1)
                        fail("block_split " + std::to_string(n) + " over " + std::to_string(p));
                    next += s.count(r);
                }
                if (next != n) fail("block_split " + std::to_string(n) + " does not cover");
            }

        // A batch that throws on rank 1 only: every rank throws, none hangs.
        const std::vector<gains> c = candidates(64);
        std::vector<double> v(c.size());
        const auto throws_on_rank_1 = [&] {
            sloop::distributed_evaluate(MPI_COMM_WORLD, std::span<const gains>(c), std::span<double>(v),
                                        [](std::span<const gains>, std::span<double> out) {
                                            if (rank == 1) throw std::domain_error("rank one's batch gave up");
                                            for (double& x : out) x = 1.0;
                                        });
        };
        if (ranks == 1)
            throws_on_rank_1();  // no rank 1: no failure
        else if (rank == 1)
            expect_throw<std::domain_error>("failing rank", throws_on_rank_1, "rank one's batch gave up");
        else
            expect_throw<std::runtime_error>("other rank", throws_on_rank_1, "rank 1 of " + std::to_string(ranks) +
                                                                                 ": rank one's batch gave up");
        // A bad candidate (a NaN gain, named by its index in the whole set)
        // on the last rank's block, through distributed_ise.
        std::vector<gains> bad = candidates(10);
        bad.back() = gains(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
        const auto bad_call = [&] {
            (void)sloop::distributed_ise(MPI_COMM_WORLD, scenario_b_loop(), std::span<const gains>(bad), h);
        };
        if (rank == ranks - 1)
            expect_throw<std::invalid_argument>("bad gain, its rank", bad_call, "distributed_ise: candidates[9](0) = nan");
        else
            expect_throw<std::runtime_error>("bad gain, other rank", bad_call, "failed on rank " + std::to_string(ranks - 1));

        // Sizes that differ: invalid_argument naming values, on every rank.
        std::vector<double> short_values(c.size() - 1);
        expect_throw<std::invalid_argument>(
            "size mismatch",
            [&] {
                sloop::distributed_evaluate(MPI_COMM_WORLD, std::span<const gains>(c), std::span<double>(short_values),
                                            [](std::span<const gains>, std::span<double>) {});
            },
            "values has 63 entries, candidates 64");
        // Candidate counts that differ between ranks: found before the gather.
        if (ranks > 1) {
            const std::vector<gains> mine = candidates(rank == 0 ? 5 : 6);
            std::vector<double> out(mine.size());
            expect_throw<std::invalid_argument>(
                "counts differ across ranks",
                [&] {
                    sloop::distributed_evaluate(MPI_COMM_WORLD, std::span<const gains>(mine), std::span<double>(out),
                                                [](std::span<const gains>, std::span<double>) {});
                },
                "different candidate counts (5 to 6)");
        }
        // A failing MPI call's sentence names it.
        expect_throw<std::runtime_error>(
            "MPI failure", [] { sloop::detail::mpi_check(MPI_ERR_COUNT, "MPI_Allgatherv"); },
            "MPI_Allgatherv failed");
        // The user's error handler is back after a call.
        MPI_Errhandler eh;
        MPI_Comm_get_errhandler(MPI_COMM_WORLD, &eh);
        if (eh != MPI_ERRORS_ARE_FATAL) fail("the error handler of MPI_COMM_WORLD was not restored");
        MPI_Errhandler_free(&eh);
    } catch (const std::exception& e) {
        fail(std::string("unexpected exception: ") + e.what());
    }
    int all = 0;
    MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (rank == 0 && all == 0) std::printf("mpi sweep: ok (%d rank%s)\n", ranks, ranks == 1 ? "" : "s");
    MPI_Finalize();
    return all == 0 ? 0 : 1;
}
