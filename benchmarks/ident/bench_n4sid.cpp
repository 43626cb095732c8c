// Subspace identification time on the real data sets, with the fit of each
// model as a counter, so benchmarks/peers/run_peers.py can set them beside
// Octave's n4sid / moesp (SLICOT) on the same data in one run.

#include <benchmark/benchmark.h>

#include <sloop/ident/fit.hpp>
#include <sloop/ident/moesp.hpp>
#include <sloop/ident/n4sid.hpp>

#include <filesystem>
#include <string>

namespace {

struct data_set {
    Eigen::MatrixXd u, y;
    bool ok = false;
};

data_set load(const std::string& rel, int nu) {
    const std::string path = std::string(SLOOP_DATA_DIR) + "/" + rel;
    data_set d;
    if (!std::filesystem::exists(path)) return d;
    const sloop::table t = sloop::read_csv(path);
    const auto rows = static_cast<Eigen::Index>(t.rows());
    d.u.resize(rows, nu);
    d.y.resize(rows, static_cast<Eigen::Index>(t.names.size()) - nu);
    for (std::size_t j = 0; j < t.names.size(); ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        if (jj < nu) d.u.col(jj) = t.vector_of(t.names[j]);
        else d.y.col(jj - nu) = t.vector_of(t.names[j]);
    }
    d.ok = true;
    return d;
}

// method 0: n4sid, 1: moesp; D estimated as Octave's n4sid does.
template <int Nx, int Nu, int Ny>
void run(benchmark::State& state, const std::string& rel, int block_rows, int method) {
    const data_set d = load(rel, Nu);
    if (!d.ok) {
        state.SkipWithError(("SKIPPED: " + rel + " missing").c_str());
        return;
    }
    const sloop::subspace_options o{.block_rows = block_rows, .feedthrough = true};
    auto identify = [&] { return method == 0 ? sloop::n4sid<Nx, Nu, Ny>(d.u, d.y, o) : sloop::moesp<Nx, Nu, Ny>(d.u, d.y, o); };
    for (auto _ : state) {
        auto id = identify();
        benchmark::DoNotOptimize(id.model.A.data());
    }
    const auto id = identify();
    const Eigen::VectorXd fit = sloop::goodness_of_fit_per_output(d.y, sloop::simulate_output(id.model, id.x0, d.u));
    for (Eigen::Index j = 0; j < fit.size(); ++j) state.counters["fit" + std::to_string(j + 1)] = fit(j);
}

// BENCHMARK_CAPTURE pastes its first argument into a name, so each
// instantiation gets a plain function name of its own.
void run_siso(benchmark::State& s, const char* rel, int i, int method) { run<4, 1, 1>(s, rel, i, method); }
void run_mimo(benchmark::State& s, const char* rel, int i, int method) { run<8, 2, 2>(s, rel, i, method); }

}  // namespace

BENCHMARK_CAPTURE(run_siso, n4sid_ib01, "slicot/ib01_example.csv", 15, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_siso, moesp_ib01, "slicot/ib01_example.csv", 15, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_siso, n4sid_robot_arm, "daisy/robot_arm.csv", 0, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_siso, moesp_robot_arm, "daisy/robot_arm.csv", 0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_mimo, n4sid_cd_player, "daisy/cd_player_arm.csv", 0, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_mimo, moesp_cd_player, "daisy/cd_player_arm.csv", 0, 1)->Unit(benchmark::kMillisecond);
