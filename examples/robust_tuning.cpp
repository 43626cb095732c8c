// Robust tuning of the paper's scenario-B loop (issue 13, item 6): the
// piezo stage's resonance and gain drift with load and temperature, so a PI
// tuned on the nominal Table 1 plant is compared with PIs tuned against the
// mean and the worst of a design set of 32 plants, all three then run on 1000 plants whose
// resonance frequency and gain each vary uniformly by +-20 %. Prints the three
// cost distributions and writes them as CSV (and a plot, when python3 with
// matplotlib is there).
//
//   sloop_robust_tuning [output-folder] [plants]

#include "common/paper_system.hpp"

#include <sloop/cost/ise.hpp>
#include <sloop/optim/differential_evolution.hpp>
#include <sloop/parallel/robust.hpp>
#include <sloop/parallel/sweeps.hpp>
#include <sloop/tune/tune.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using plant_type = sloop::state_space<double, 2, 1, 1>;

struct variation {
    double resonance = 0.0, gain = 0.0;  // relative changes, e.g. 0.1 = +10 %
};

// The Table 1 plant with every natural frequency scaled by 1 + dw (A and B
// scaled by it: time runs 1 + dw times faster, so the damping ratio and the
// static gain stay) and its gain by 1 + dk. Scaling only the stiffness term
// of A would not do: the identified B has two entries whose contributions
// to the static gain nearly cancel (b B1 - B2 = -337 + 333.55), so a 20 %
// change of one term of A flips the sign of the plant's gain.
plant_type varied(const variation& v) {
    plant_type p = paper::plant();
    p.A *= 1.0 + v.resonance;
    p.B *= (1.0 + v.resonance) * (1.0 + v.gain);
    return p;
}

// Plant i of a set: its own generator, seeded by the set and i, so that the
// plant is the same whatever the thread count or the order of evaluation.
variation draw(std::uint64_t set, long long i) {
    std::mt19937_64 g(set * 1000003u + static_cast<std::uint64_t>(i));
    const auto u = [&] { return -0.2 + 0.4 * static_cast<double>(g() >> 11) * 0x1.0p-53; };
    const double dw = u();
    return {dw, u()};
}

struct summary {
    const char* name;
    sloop::pid<double> controller;
    double nominal_ise;
    sloop::cost_distribution d;
};

}  // namespace

int main(int argc, char** argv) {
    using namespace sloop;
    const std::filesystem::path out = argc > 1 ? argv[1] : "robust_tuning";
    const long long n = argc > 2 ? std::atoll(argv[2]) : 1000;
    if (n < 2) {
        std::fprintf(stderr, "robust_tuning: plants must be at least 2 (given %s)\n", argv[2]);
        return 2;
    }
    std::filesystem::create_directories(out);

    // Scenario B: the PI of the paper's PWM tracking, 100 kHz, 20 ms of PWM.
    auto start = paper::controller(paper::nominal, 5e-5);
    start.kd = 0.0;
    const auto loop = closed_loop(paper::pwm_reference(), start, paper::drive(), paper::plant());
    const horizon<double> h{.dt = 1e-5, .duration = 0.02};
    const auto ise_h = [h](const auto& l) { return ise(l, h); };
    const Eigen::Vector3d lower(0, 0, 0), upper(20, 2e4, 0);  // kp, ki; kd held at 0

    // The design set: the four corners of the +-20 % box, the nominal plant
    // and 27 random plants of another stream than the evaluation set's.
    std::vector<plant_type> design{paper::plant()};
    for (double dw : {-0.2, 0.2})
        for (double dk : {-0.2, 0.2}) design.push_back(varied({dw, dk}));
    for (long long i = 0; i < 27; ++i) design.push_back(varied(draw(2, i)));

    // Differential evolution for all three: the worst case over plants is a
    // max of costs, kinked where the worst plant changes, on which a simplex
    // started at small gains stalls. Each generation of the nominal tuning
    // is one batch in lanes (batched); the robust costs run their 32 plants
    // in lanes (over_plants).
    differential_evolution de;
    de.population_size = 24;
    de.max_generations = 60;
    de.tolerance = 0.0;  // the generation budget decides
    const auto t0 = std::chrono::steady_clock::now();
    const auto nominal = tune(loop, batched(ise_h), de, lower, upper);
    const auto t1 = std::chrono::steady_clock::now();
    const auto mean = tune(loop, over_plants(design, ise_h, plant_aggregate::mean), de, lower, upper);
    const auto worst = tune(loop, over_plants(design, ise_h, plant_aggregate::worst), de, lower, upper);
    const auto t2 = std::chrono::steady_clock::now();

    const batch_options opt{.threads = batch_threads_available() ? 0 : 1};
    const auto sampler = [](long long i) { return varied(draw(1, i)); };
    std::vector<summary> rows;
    for (const auto& [name, tuned] : {std::pair{"nominal plant", nominal.controller},
                                      std::pair{"mean of 32 plants", mean.controller},
                                      std::pair{"worst of 32 plants", worst.controller}}) {
        const auto l = loop.with_controller(tuned);
        rows.push_back({name, tuned, ise(l, h), monte_carlo(l, sampler, n, ise_h, opt)});
    }
    const auto t3 = std::chrono::steady_clock::now();
    const auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

    std::printf("Robust tuning of scenario B (PI, 100 kHz, 20 ms of PWM), ISE in m^2 s\n");
    std::printf("evaluated on %lld plants, resonance and gain each uniform in +-20 %%\n\n", n);
    std::printf("| tuning | kp | ki | ISE nominal plant | mean | median | 95 %% | worst | diverged |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& r : rows)
        std::printf("| %s | %.4g | %.4g | %.4e | %.4e | %.4e | %.4e | %.4e | %lld |\n", r.name, r.controller.kp,
                    r.controller.ki, r.nominal_ise, r.d.mean, r.d.quantile(0.5), r.d.quantile(0.95), r.d.worst,
                    r.d.diverged);
    std::printf("\ntuning (differential evolution, %d x %ld): nominal %.2f s (%ld evaluations), the two robust "
                "ones %.2f s (%ld + %ld evaluations of 32 plants); Monte Carlo of the three: %.2f s on %s\n",
                de.population_size, de.max_generations, secs(t0, t1), nominal.evaluations, secs(t1, t2),
                mean.evaluations, worst.evaluations, secs(t2, t3),
                batch_threads_available() ? "every core (OpenMP)" : "one thread");

    std::ofstream csv(out / "robust_costs.csv");
    csv << "plant,resonance_change,gain_change,ise_nominal_tuning,ise_mean_tuning,ise_worst_tuning\n";
    csv.precision(17);
    for (long long i = 0; i < n; ++i) {
        const auto v = draw(1, i);
        const auto k = static_cast<std::size_t>(i);
        csv << i << ',' << v.resonance << ',' << v.gain << ',' << rows[0].d.costs[k] << ',' << rows[1].d.costs[k]
            << ',' << rows[2].d.costs[k] << '\n';
    }
    csv.close();
    std::printf("wrote %s\n", (out / "robust_costs.csv").string().c_str());
    paper::plot("robust_tuning.py", out.string());
    // What the robust tuning is for: a better worst case than the nominal
    // tuning's on plants it was not tuned on, at little cost on the nominal plant.
    const bool better_worst = rows[2].d.worst <= rows[0].d.worst;
    const bool nominal_close = rows[2].nominal_ise <= 1.05 * rows[0].nominal_ise;
    std::printf("checks: worst-case tuning's worst ISE <= the nominal tuning's %s, within 5 %% on the nominal plant "
                "%s\n",
                better_worst ? "PASS" : "FAIL", nominal_close ? "PASS" : "FAIL");
    return better_worst && nominal_close ? 0 : 1;
}
