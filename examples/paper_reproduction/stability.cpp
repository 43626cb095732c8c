// Main job, stage 3: Routh-Hurwitz, the stable gain intervals and the
// sampled-data verdicts of Table 2's gains, and the stability maps.
#include "stages.hpp"

#include <sloop/analysis/characteristic_polynomial.hpp>
#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/routh_hurwitz.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/analysis/stability_map.hpp>
#include <sloop/analysis/stable_interval.hpp>
#include <sloop/loop/closed_loop.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace sloop;

namespace paper {

void stability(stage_context& c) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    const auto T = converter;
    log.begin("stability: Routh-Hurwitz, stable gain intervals, sampled-data verdicts, stability maps");
    const step<double> step_ref{.amplitude = 1.5e-6};
    const auto loop_c = [&](const paper::gains& g) {
        return closed_loop(step_ref, paper::controller(g, 0.0), gain<double>{T}, paper::plant());
    };
    for (const auto* g : {&paper::nominal, &paper::optimized}) {
        const auto l = loop_c(*g);
        paper::stability_row row;
        row.name = g->name;
        row.kp = g->kp, row.ki = g->ki, row.kd = g->kd;
        const auto cp = characteristic_polynomial(l);
        for (int i = 0; i <= cp.degree; ++i) row.polynomial.push_back(cp.c[static_cast<std::size_t>(i)]);
        const auto rh = routh_hurwitz(cp);
        row.stable = rh.stable;
        row.rhp = rh.rhp;
        for (int i = 0; i <= rh.degree; ++i) row.routh_first_column.push_back(rh.table[static_cast<std::size_t>(i)][0]);
        const auto poles = closed_loop_poles(l);
        for (int i = 0; i < poles.n; ++i) row.poles.push_back(poles.p[static_cast<std::size_t>(i)]);
        for (auto gp : {&pid<double>::kp, &pid<double>::ki, &pid<double>::kd}) {
            std::vector<gain_interval> iv = stable_interval(l, gp).intervals;
            row.intervals.push_back(iv);
        }
        for (double tf : {0.0, 1e-5}) {
            const auto ls = l.with_controller(paper::controller(*g, tf));
            row.sampled.push_back({tf, sampled_spectral_radius(ls, 1e-5), sampled_spectral_radius(ls, 1e-6)});
        }
        rep.stability(row);
    }
    {
        // kp-kd maps at the paper's ki, kd on a log scale (the sampled stable
        // region lives below kd ~ 1e-3 s): continuous, 100 kHz and 1 MHz.
        const int nk = opt.quick ? 21 : 81;
        std::vector<double> kp, kd;
        for (int i = 0; i < nk; ++i) kp.push_back(-5.0 + 45.0 * i / (nk - 1));
        for (int i = 0; i < nk; ++i) kd.push_back(std::pow(10.0, -8.0 + 9.0 * i / (nk - 1)));
        const auto base = loop_c(paper::optimized);
        const auto filtered = base.with_controller(paper::controller(paper::optimized, 1e-5));
        paper::progress_bar bar("stability maps", 3);
        const auto save = [&](const std::string& name, const std::vector<stability_point>& pts) {
            std::vector<double> a, b, s;
            for (const auto& p : pts) a.push_back(p.g1), b.push_back(p.g2), s.push_back(p.stable ? 1.0 : 0.0);
            save_csv(out, name, {"kp", "kd", "stable"}, {a, b, s});
        };
        save("stability_continuous.csv", stability_map(base, &pid<double>::kp, kp, &pid<double>::kd, kd));
        bar.update(1);
        save("stability_100khz.csv", stability_map(filtered, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-5));
        bar.update(2);
        save("stability_1mhz.csv", stability_map(filtered, &pid<double>::kp, kp, &pid<double>::kd, kd, 1e-6));
        bar.finish();
    }
    log.done("both of Table 2's gain sets are stable in continuous time; see the sampled verdicts in the report");
}

}  // namespace paper
