// The wall time of distributed_ise on a sweep of scenario B's loop (the
// paper's plant, converter and rails, the filtered PID), over the ranks of
// mpirun: 100 000 PID gain vectors at 2000 steps each, five times, the
// median. A plain program, not Google Benchmark, since it runs under mpirun;
// benchmarks/parallel/run-mpi runs it on 1 and 2 ranks and prints the ratio.
//   mpirun -n 2 sloop_mpi_sweep [candidates] [repeats]
#include "../support/paper_fixture.hpp"

#include <sloop/parallel/mpi.hpp>

#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <vector>

using gains = sloop::vector<double, 3>;  // kp, ki, kd

// Spread over scenario B's bounds from a fixed seed (splitmix64): every rank
// builds the same set, and its cost is spread evenly over the blocks.
static std::vector<gains> candidates(std::size_t n) {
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

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
    const sloop::horizon<double> h = sloop_bench::scenario_b_horizon;  // 100 kHz, 20 ms: 2000 steps
    const auto loop = sloop_bench::scenario_b_loop();
    const std::vector<gains> c = candidates(n);
    int rc = 0;
    try {
        // Untimed warm-up: page faults, MPI's first connections.
        (void)sloop::distributed_ise(MPI_COMM_WORLD, loop, std::span<const gains>(c).first(std::min<std::size_t>(n, 1000)), h);
        std::vector<double> seconds, values;
        for (int k = 0; k < repeats; ++k) {
            MPI_Barrier(MPI_COMM_WORLD);
            const double t0 = MPI_Wtime();
            values = sloop::distributed_ise(MPI_COMM_WORLD, loop, std::span<const gains>(c), h);
            double t = MPI_Wtime() - t0;
            // The sweep takes as long as its slowest rank.
            MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
            seconds.push_back(t);
        }
        std::sort(seconds.begin(), seconds.end());
        const double median = seconds[seconds.size() / 2];
        double checksum = 0.0;  // the same on every rank count (same values, same order)
        for (double v : values) checksum += v;
        if (rank == 0)
            std::printf("mpi sweep: %d rank%s, %zu candidates, %lld steps, median %.4f s of %d (min %.4f, max %.4f), "
                        "%.0f candidates/s, checksum %.17g\nmedian_seconds=%.6f\n",
                        ranks, ranks == 1 ? "" : "s", n, h.steps(), median, repeats, seconds.front(), seconds.back(),
                        static_cast<double>(n) / median, checksum, median);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rank %d: %s\n", rank, e.what());
        rc = 1;
    }
    MPI_Finalize();
    return rc;
}
