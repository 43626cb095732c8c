// Main job, stage 4: scenario A (the continuous loop, exact ISE, Nelder-Mead)
// and scenario B (sampled, 0..180 V drive, Nelder-Mead and BFGS), and the
// step responses of Fig. 11.
#include "stages.hpp"
#include "step_response.hpp"

#include <sloop/analysis/poles.hpp>
#include <sloop/analysis/sampled_stable.hpp>
#include <sloop/cost/exact_ise.hpp>
#include <sloop/cost/ise.hpp>
#include <sloop/loop/linear_loop.hpp>
#include <sloop/loop/simulate.hpp>
#include <sloop/loop/small_signal.hpp>
#include <sloop/optim/bfgs.hpp>
#include <sloop/optim/nelder_mead.hpp>
#include <sloop/sim/discretize.hpp>
#include <sloop/tune/sampled_stability.hpp>
#include <sloop/tune/tune.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

using namespace sloop;

namespace paper {

tuned_gains tuning(stage_context& c) {
    const auto& opt = c.opt;
    const auto& out = c.out;
    auto& rep = c.rep;
    auto& log = c.log;
    const double dt_b = c.dt_b;
    const auto T = converter;
    const step<double> step_ref{.amplitude = 1.5e-6};
    const auto loop_c = [&](const gains& g) {
        return closed_loop(step_ref, controller(g, 0.0), gain<double>{T}, plant());
    };
    log.begin("tuning: scenario A (continuous, exact ISE) and scenario B (sampled, 0..180 V drive)");
    const auto pwm_ref = paper::pwm_reference();
    const double horizon_a = 0.02;
    const auto loop_a = closed_loop(pwm_ref, paper::controller(paper::nominal), gain<double>{T}, paper::plant());
    const Eigen::Vector3d lo_a(0.1, 1.0, 0.1), hi_a(20.0, 1e4, 5.0);  // contain Table 2's gains
    long evals_a = 0;
    const long budget_a = opt.quick ? 300 : 2000;
    paper::progress_bar bar_a("scenario A", budget_a);
    const auto exact_cost = value_only([&](const auto& l) {
        bar_a.update(++evals_a);
        return exact_ise(l, horizon_a);
    });
    const auto ta = tune(loop_a, exact_cost, nelder_mead{.max_evaluations = budget_a}, lo_a, hi_a);
    bar_a.finish();
    for (const auto* g : {&paper::nominal, &paper::optimized}) {
        const auto l = loop_a.with_controller(paper::controller(*g));
        rep.scenario_a({g->name, g->kp, g->ki, g->kd, exact_ise(l, horizon_a), exact_ise(loop_c(*g)),
                        closed_loop_poles(l).abscissa(), 0, 0.0});
    }
    {
        const auto& c = ta.controller;
        const auto l = loop_a.with_controller(c);
        const auto ls = closed_loop(step_ref, c, gain<double>{T}, paper::plant());
        rep.scenario_a({"sloop Nelder-Mead", c.kp, c.ki, c.kd, ta.cost, exact_ise(ls), closed_loop_poles(l).abscissa(),
                        ta.evaluations, ta.seconds});
    }

    const double tf_b = 5e-5;
    const horizon<double> h_b{.dt = dt_b, .duration = 0.02};
    const auto loop_b = closed_loop(pwm_ref, sampled_pid(2, 8, 5, tf_b), paper::drive(), paper::plant());
    const Eigen::Vector3d lo_b(0, 0, 0), hi_b(20, 2e4, 1e-3);
    const auto row_b = [&](const char* name, const pid<double>& c, long evals, double secs) {
        const auto l = loop_b.with_controller(c);
        const auto tr = simulate(l, h_b);
        const double radius = sampled_spectral_radius(small_signal_loop(l), dt_b);
        rep.scenario_b({name, c.kp, c.ki, c.kd, ise(l, h_b), rail_fraction(tr), radius, evals, secs});
    };
    row_b("nominal (Table 2)", sampled_pid(2, 8, 5, tf_b), 0, 0.0);
    row_b("paper-optimized (Table 2)", sampled_pid(10.3147, 6.0e3, 2.4951, tf_b), 0, 0.0);
    long evals_b = 0;
    paper::progress_bar bar_b("scenario B", opt.quick ? 400 : 1500);
    const auto sampled_cost = [&](const auto& l) {
        bar_b.update(++evals_b);
        return ise(l, h_b);
    };
    const auto tb_nm = tune(loop_b, sampled_cost, nelder_mead{}, lo_b, hi_b, {}, sampled_stability{dt_b});
    const auto tb_bf = tune(loop_b, sampled_cost, bfgs{}, lo_b, hi_b, {}, sampled_stability{dt_b});
    bar_b.finish();
    row_b("sloop Nelder-Mead", tb_nm.controller, tb_nm.evaluations, tb_nm.seconds);
    row_b("sloop BFGS (dual gradients)", tb_bf.controller, tb_bf.evaluations, tb_bf.seconds);
    const pid<double> tuned_b = tb_nm.cost <= tb_bf.cost ? tb_nm.controller : tb_bf.controller;
    rep.tuning_notes(horizon_a, dt_b, tf_b);
    log.done("scenario A ISE " + paper::fmt("%.3e", ta.cost) + " m^2 s, scenario B ISE " +
             paper::fmt("%.3e", std::min(tb_nm.cost, tb_bf.cost)) + " m^2 s in " +
             paper::fmt("%.1f", 1e3 * (tb_nm.seconds + tb_bf.seconds)) + " ms of tuning");

    // Fig. 11: step responses, continuous (Table 2 gains, scenario A) and sampled (scenario B).
    {
        const double dt_s = 2e-6;
        const int n = 2500;
        const auto yn = continuous_step_response(loop_c(paper::nominal), 1.5e-6, dt_s, n);
        const auto yo = continuous_step_response(loop_c(paper::optimized), 1.5e-6, dt_s, n);
        const auto ya = continuous_step_response(
            closed_loop(step_ref, ta.controller, gain<double>{T}, paper::plant()), 1.5e-6, dt_s, n);
        const auto tr = simulate(closed_loop(step_ref, tuned_b, paper::drive(), paper::plant()),
                                 horizon<double>{.dt = dt_b, .duration = n * dt_s});
        std::vector<double> t, yb;
        for (int k = 0; k < n; ++k) t.push_back(k * dt_s);
        for (int k = 0; k < n; ++k) {
            const auto j = std::min(tr.size() - 1, static_cast<std::size_t>(k * dt_s / dt_b));
            yb.push_back(tr.output[j](0));
        }
        save_csv(out, "step_responses.csv", {"t_s", "nominal_m", "paper_m", "sloop_a_m", "sloop_b_m"},
                 {t, yn, yo, ya, yb});
        // The error on log axes, over a horizon that shows the slowest pole of
        // each loop: the nominal gains' is near -0.3 rad/s, so the continuous
        // loops run to 20 s (exact at log-spaced times); the sampled loop's
        // slowest mode decays in about 2 ms and is simulated over 200 ms.
        std::vector<double> tl, el[3];
        const pid<double> cs[3] = {paper::controller(paper::nominal, 0.0), paper::controller(paper::optimized, 0.0),
                                   ta.controller};
        for (int k = 0; k <= 168; ++k) tl.push_back(dt_s * std::pow(10.0, k / 24.0));  // 2 us .. 20 s
        for (int i = 0; i < 3; ++i) el[i] = continuous_step_response_at(
                                        closed_loop(step_ref, cs[i], gain<double>{T}, paper::plant()), 1.5e-6, tl);
        save_csv(out, "step_errors_continuous.csv", {"t_s", "nominal_m", "paper_m", "sloop_a_m"},
                 {tl, el[0], el[1], el[2]});
        const auto trl = simulate(closed_loop(step_ref, tuned_b, paper::drive(), paper::plant()),
                                  horizon<double>{.dt = dt_b, .duration = 0.2});
        std::vector<double> tb, ybl;
        for (std::size_t j = 1; j < trl.size(); j = std::max(j + 1, static_cast<std::size_t>(j * 1.05)))
            tb.push_back(trl.time[j]), ybl.push_back(trl.output[j](0));
        save_csv(out, "step_errors_sampled.csv", {"t_s", "sloop_b_m"}, {tb, ybl});
    }
    return {ta.controller, tuned_b, tf_b};
}

}  // namespace paper
